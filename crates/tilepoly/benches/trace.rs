//! `outlines` and `bridged` on testkit's generated maps at 1024² and 4096².
//!
//! Run: `cargo bench -p tilepoly --bench trace` (add a filter such as `outlines/caves`).
//! `grid/*` times building a 4096² grid from bytes and bools beside a `memcpy`.
//! The grid is built once per map; only tracing is timed, with a reused
//! [`Tracer`] and output buffer, as an engine re-tracing a level uses them.
//! `fresh/*` allocates a new output each time, for the two largest outputs:
//! on a machine where first-touch page faults are slow, that dominates.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;
use testkit::MapKind;
use tilepoly::{Bridged, OutlineOptions, Outlines, Tracer};

fn bench(c: &mut Criterion) {
    let opts = OutlineOptions::default();
    for mode in ["outlines", "bridged"] {
        let mut group = c.benchmark_group(mode);
        group
            .sample_size(20)
            .warm_up_time(Duration::from_millis(500));
        for size in [1024u32, 4096] {
            group.measurement_time(Duration::from_secs(if size > 1024 { 6 } else { 2 }));
            for kind in MapKind::ALL {
                let grid = kind.generate(size, size, 7);
                group.throughput(Throughput::Elements(size as u64 * size as u64));
                let mut tracer = Tracer::new();
                let (mut out, mut ring) = (Outlines::default(), Bridged::default());
                group.bench_with_input(BenchmarkId::new(kind.name(), size), &grid, |b, grid| {
                    b.iter(|| {
                        if mode == "outlines" {
                            tracer.outlines_into(grid, &opts, &mut out);
                            black_box(out.num_vertices())
                        } else {
                            tracer.bridged_into(grid, &opts, &mut ring);
                            black_box(ring.num_vertices())
                        }
                    })
                });
            }
        }
        group.finish();
    }
    let mut group = c.benchmark_group("fresh");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(6));
    for kind in [MapKind::Noise, MapKind::Checker] {
        let grid = kind.generate(4096, 4096, 7);
        let mut tracer = Tracer::new();
        group.bench_with_input(BenchmarkId::new(kind.name(), 4096), &grid, |b, grid| {
            b.iter(|| black_box(tracer.outlines(grid, &opts).num_vertices()))
        });
    }
    group.finish();
}

/// Grid building from a byte grid at 4096², beside a copy of the bytes
/// (what "memory speed" means here): `grid/from_bytes`, `grid/from_bools`,
/// `grid/memcpy`.
fn grids(c: &mut Criterion) {
    let mut group = c.benchmark_group("grid");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3));
    let n = 4096u32;
    let grid = MapKind::Caves.generate(n, n, 7);
    let bytes: Vec<u8> = (0..n * n).map(|i| grid.get(i % n, i / n) as u8).collect();
    let bools: Vec<bool> = bytes.iter().map(|&b| b != 0).collect();
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    let mut copy = vec![0u8; bytes.len()];
    group.bench_function("memcpy", |b| {
        b.iter(|| {
            copy.copy_from_slice(black_box(&bytes));
            black_box(copy[0])
        })
    });
    group.bench_function("from_bytes", |b| {
        b.iter(|| black_box(tilepoly::Grid::from_bytes(n, n, black_box(&bytes)).unwrap()))
    });
    group.bench_function("from_bools", |b| {
        b.iter(|| black_box(tilepoly::Grid::from_bools(n, n, black_box(&bools)).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench, grids);
criterion_main!(benches);
