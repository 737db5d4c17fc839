//! Live maps (`docs/live.md`) on testkit's caves and platformer at 1024² and 4096²:
//!
//! - `toggle/*`: one cell flipped and `update()`, in a small polygon, in the
//!   polygon spanning the map, and with chunked chains (default chunk size)
//!   in that same large polygon; criterion's medians, and a p99 and the
//!   largest printed from every timed toggle;
//! - `batch/*`: 1,000 random single-cell edits then one `update()` (each
//!   batch on the map itself: the edits are undone outside the timing), and
//!   a full re-trace of the same grid beside it; printed, what one batch
//!   re-emits and how long building those changes alone takes (a clone of
//!   them: a floor for any update that returns them);
//! - the memory of a live map per cell against a plain `Grid`, printed.
//!
//! Run: `cargo bench -p tilepoly --bench live`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::{Duration, Instant};
use testkit::{MapKind, Rng};
use tilepoly::{Colliders, Grid, LiveMap, LiveOptions, OutlineOptions, Tracer, DEFAULT_CHUNK_SIZE};

/// A cell of the smallest polygon of at least 16 cells, and one of the largest.
fn cells(live: &LiveMap) -> ((u32, u32), (u32, u32)) {
    let mut small = None;
    let mut large = None;
    for (_, p) in live.polygons() {
        let a = p.area();
        let v = p.outer()[0];
        let cell = (v.x as u32, v.y as u32);
        if a >= 16 && small.is_none_or(|(sa, _)| a < sa) {
            small = Some((a, cell));
        }
        if large.is_none_or(|(la, _)| a > la) {
            large = Some((a, cell));
        }
    }
    (
        small.expect("a small polygon").1,
        large.expect("a polygon").1,
    )
}

/// A batch: 1,000 random cells of a `size²` map set at random, each cell's
/// value before kept in `undo` (cleared first).
fn random_edits(live: &mut LiveMap, rng: &mut Rng, size: u32, undo: &mut Vec<(u32, u32, bool)>) {
    undo.clear();
    for _ in 0..1000 {
        let (x, y) = (rng.below(size), rng.below(size));
        undo.push((x, y, live.grid().get(x, y)));
        live.set(x, y, rng.chance(0.5)).unwrap();
    }
}

/// Sets back the cells `undo` kept, last first.
fn undo_edits(live: &mut LiveMap, undo: &[(u32, u32, bool)]) {
    for &(x, y, was) in undo.iter().rev() {
        live.set(x, y, was).unwrap();
    }
}

/// Times toggling `cell` and updating: each iteration flips it once.
fn toggle(
    c: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    size: u32,
    live: &mut LiveMap,
    cell: (u32, u32),
    report: &mut Vec<String>,
) {
    let mut times: Vec<Duration> = Vec::new();
    let mut solid = live.grid().get(cell.0, cell.1);
    c.bench_function(BenchmarkId::new(name, size), |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                solid = !solid;
                let t = Instant::now();
                live.set(cell.0, cell.1, solid).unwrap();
                black_box(live.update());
                let d = t.elapsed();
                total += d;
                times.push(d);
            }
            total
        })
    });
    if times.is_empty() {
        return; // filtered out
    }
    times.sort();
    let pick = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
    // The largest too: an update that grows or compacts a buffer shows
    // there, not in the median (a chain arena for the whole map once made
    // that 15 ms; `examples/latency.rs` toggles random cells).
    report.push(format!(
        "{name}/{size}: median {:.1} µs, p99 {:.1} µs, largest {:.1} µs over {} toggles",
        pick(0.5).as_secs_f64() * 1e6,
        pick(0.99).as_secs_f64() * 1e6,
        pick(1.0).as_secs_f64() * 1e6,
        times.len()
    ));
}

fn bench(c: &mut Criterion) {
    let mut report = Vec::new();
    let mut group = c.benchmark_group("toggle");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    // Chunked chains at the default chunk size (the batch group also tries others).
    let chunked = LiveOptions::default().with_colliders(Colliders::ChunkChains);
    for kind in [MapKind::Caves, MapKind::Platformer] {
        for size in [1024u32, 4096] {
            let grid = kind.generate(size, size, 7);
            let mut live = LiveMap::new(grid.clone(), &LiveOptions::default());
            let (small, large) = cells(&live);
            let k = kind.name();
            toggle(
                &mut group,
                &format!("{k}/small"),
                size,
                &mut live,
                small,
                &mut report,
            );
            group.sample_size(10);
            toggle(
                &mut group,
                &format!("{k}/spanning"),
                size,
                &mut live,
                large,
                &mut report,
            );
            group.sample_size(20);
            let mut chunks = LiveMap::new(grid, &chunked);
            toggle(
                &mut group,
                &format!("{k}/chunked"),
                size,
                &mut chunks,
                large,
                &mut report,
            );
            let m = live.memory();
            let cells = size as f64 * size as f64;
            report.push(format!(
                "memory {k}/{size}: grid {:.3} B/cell; live map {:.3} B/cell (grid + index; {:.2}× the grid) + output {:.2} B/cell (polygons and their bookkeeping); chunked: + output {:.2} B/cell",
                m.grid as f64 / cells,
                (m.grid + m.index) as f64 / cells,
                (m.grid + m.index) as f64 / m.grid as f64,
                m.output as f64 / cells,
                chunks.memory().output as f64 / cells,
            ));
        }
    }
    group.finish();

    let mut group = c.benchmark_group("batch");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(3));
    for kind in [MapKind::Caves, MapKind::Platformer] {
        for size in [1024u32, 4096] {
            let grid = kind.generate(size, size, 7);
            let k = kind.name();
            let mut runs = vec![("polygons".to_string(), LiveOptions::default())];
            for n in [8, 16, 32, 64] {
                runs.push((format!("chunked-{n}"), chunked.with_chunk_size(n)));
            }
            for (name, opts) in runs {
                let mut live = LiveMap::new(grid.clone(), &opts);
                let mut rng = Rng::new(11);
                // What one batch re-emits, outside the timing.
                {
                    let mut probe = LiveMap::new(grid.clone(), &opts);
                    // The other floor: the batch's 1,000 `set()` calls as
                    // timed below (with the undo list), without the update;
                    // the smallest of 21, each undone after.
                    let mut undo = Vec::with_capacity(1000);
                    let edits = (0..21)
                        .map(|_| {
                            let t = Instant::now();
                            random_edits(&mut probe, &mut Rng::new(12), size, &mut undo);
                            let d = t.elapsed();
                            undo_edits(&mut probe, &undo);
                            assert!(!probe.has_pending(), "undone");
                            d
                        })
                        .min()
                        .unwrap_or_default();
                    random_edits(&mut probe, &mut Rng::new(12), size, &mut undo);
                    let c = probe.update();
                    let vertices: usize = c
                        .added
                        .iter()
                        .map(|(_, p)| p.outer.len() + p.holes.iter().map(Vec::len).sum::<usize>())
                        .sum();
                    let chunk_points: usize = c
                        .chunks()
                        .map(|ch| ch.chains().map(|c| c.points.len()).sum::<usize>())
                        .sum();
                    // A floor for any update that returns these changes:
                    // building them alone (allocations and copies), as a
                    // clone does; the smallest of 21.
                    let copy = (0..21)
                        .map(|_| {
                            let t = Instant::now();
                            black_box(c.clone());
                            t.elapsed()
                        })
                        .min()
                        .unwrap_or_default();
                    report.push(format!(
                        "batch {k}/{name}/{size}: one batch re-emits {} polygons ({} vertices of {} in the map), {} chunks ({} chain points); building those changes alone takes {:.1} µs, its 1,000 set() calls {:.1} µs",
                        c.added.len(),
                        vertices,
                        probe.polygons().map(|(_, p)| p.rings().map(<[_]>::len).sum::<usize>()).sum::<usize>(),
                        c.chunks().len(),
                        chunk_points,
                        copy.as_secs_f64() * 1e6,
                        edits.as_secs_f64() * 1e6
                    ));
                }
                // Each timed batch starts from the map itself: its edits are
                // undone (and updated) outside the timing, so that thousands
                // of batches do not turn the map into noise.
                let mut undo: Vec<(u32, u32, bool)> = Vec::with_capacity(1000);
                group.bench_function(BenchmarkId::new(format!("{k}/{name}"), size), |b| {
                    b.iter_custom(|iters| {
                        let mut total = Duration::ZERO;
                        for _ in 0..iters {
                            let t = Instant::now();
                            random_edits(&mut live, &mut rng, size, &mut undo);
                            black_box(live.update());
                            total += t.elapsed();
                            undo_edits(&mut live, &undo);
                            black_box(live.update());
                        }
                        total
                    })
                });
            }
            let mut tracer = Tracer::new();
            let g: &Grid = &grid;
            group.bench_function(BenchmarkId::new(format!("{k}/full-retrace"), size), |b| {
                b.iter(|| {
                    black_box(
                        tracer
                            .outlines(g, &OutlineOptions::default())
                            .num_vertices(),
                    )
                })
            });
        }
    }
    group.finish();
    println!("\nchunk size {DEFAULT_CHUNK_SIZE}");
    for line in report {
        println!("{line}");
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
