//! The writers' speed in MB/s of output: JSON, GeoJSON and SVG of the outlines of
//! testkit's caves and checker maps at 2048², written into a reused buffer.
//!
//! Run: `cargo bench -p tilepoly-formats --bench writers` (criterion prints the
//! throughput in MiB/s beside each time).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;
use testkit::MapKind;
use tilepoly::{BuildOptions, Tracer};
use tilepoly_formats::{Document, Map, OutputFormat, Transform};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("write");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for kind in [MapKind::Caves, MapKind::Checker] {
        let grid = kind.generate(2048, 2048, 7);
        let geometry = Tracer::new().build(&grid, &BuildOptions::default());
        let map = Map::solid(grid);
        let doc = Document::new(
            &map,
            Transform::default(),
            vec![("solid".to_string(), geometry)],
        );
        for (name, format) in [
            ("json", OutputFormat::Json),
            ("geojson", OutputFormat::GeoJson),
            ("svg", OutputFormat::Svg),
        ] {
            let mut out = Vec::new();
            format.write(&mut out, &doc).unwrap();
            group.throughput(Throughput::Bytes(out.len() as u64));
            group.bench_function(BenchmarkId::new(name, kind.name()), |b| {
                b.iter(|| {
                    out.clear();
                    format.write(&mut out, black_box(&doc)).unwrap();
                    black_box(out.len())
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
