//! `outlines` and `bridged` on testkit's generated maps at 1024² and 4096².
//!
//! Run: `cargo bench -p tilepoly --bench trace` (add a filter such as `outlines/caves`).
//! The grid is built once per map; only tracing is timed, with a reused
//! [`Tracer`] as an engine reloading a level would use it.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;
use testkit::MapKind;
use tilepoly::{OutlineOptions, Tracer};

fn bench(c: &mut Criterion) {
    let opts = OutlineOptions::default();
    for mode in ["outlines", "bridged"] {
        let mut group = c.benchmark_group(mode);
        group
            .sample_size(20)
            .warm_up_time(Duration::from_millis(500));
        for size in [1024u32, 4096] {
            group.measurement_time(Duration::from_secs(if size > 1024 { 4 } else { 2 }));
            for kind in MapKind::ALL {
                let grid = kind.generate(size, size, 7);
                group.throughput(Throughput::Elements(size as u64 * size as u64));
                let mut tracer = Tracer::new();
                group.bench_with_input(BenchmarkId::new(kind.name(), size), &grid, |b, grid| {
                    b.iter(|| match mode {
                        "outlines" => black_box(tracer.outlines(grid, &opts).num_vertices()),
                        _ => black_box(tracer.bridged(grid, &opts).num_vertices()),
                    })
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
