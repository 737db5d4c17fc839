//! Tile shapes (`docs/shapes.md`): a 1024² testkit platformer traced with
//! full tiles, against the same map where 10 % of the solid tiles (chosen at
//! random, seeded) are slopes and half tiles (a random one of the 16 partial
//! built-ins each), traced by `shaped_outlines` (one sweep, 4-connectivity)
//! and by the splice it replaced, and where as many 45° slopes lie on its
//! surface only; and a map without shapes through `shaped_outlines`, which
//! must cost what `outlines` costs.
//!
//! Run: `cargo bench -p tilepoly --bench shapes`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use testkit::Rng;
use tilepoly::{BuiltinShape, Grid, OutlineOptions, ShapedGrid, Tracer};

/// The platformer with `share` of its solid tiles given partial shapes.
fn sloped(grid: &Grid, share: f64, seed: u64) -> ShapedGrid {
    let mut rng = Rng::new(seed);
    let partial: Vec<BuiltinShape> = BuiltinShape::ALL
        .into_iter()
        .filter(|b| *b != BuiltinShape::Full)
        .collect();
    let mut full = grid.clone();
    let mut picked = Vec::new();
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if grid.get(x, y) && rng.chance(share) {
                full.set(x, y, false).unwrap();
                picked.push((x, y, partial[rng.below(partial.len() as u32) as usize]));
            }
        }
    }
    let mut m = ShapedGrid::new(full).unwrap();
    for (x, y, b) in picked {
        m.add(x, y, &b.shape()).unwrap();
    }
    m
}

/// `grid` with `share` of its surface tiles (solid, empty above) turned
/// into 45° floor slopes.
fn surface(grid: &Grid, share: f64, seed: u64) -> ShapedGrid {
    let mut rng = Rng::new(seed);
    let mut full = grid.clone();
    let mut picked = Vec::new();
    for y in 1..grid.height() {
        for x in 0..grid.width() {
            if grid.get(x, y) && !grid.get(x, y - 1) && rng.chance(share) {
                full.set(x, y, false).unwrap();
                let c = if rng.chance(0.5) {
                    tilepoly::Corner::BottomLeft
                } else {
                    tilepoly::Corner::BottomRight
                };
                picked.push((x, y, BuiltinShape::Slope45(c)));
            }
        }
    }
    let mut m = ShapedGrid::new(full).unwrap();
    for (x, y, b) in picked {
        m.add(x, y, &b.shape()).unwrap();
    }
    m
}

fn bench(c: &mut Criterion) {
    let grid = testkit::platformer(1024, 1024, 7);
    let plain = ShapedGrid::new(grid.clone()).unwrap();
    let shaped = sloped(&grid, 0.10, 11);
    let opts = OutlineOptions::default();
    let mut tracer = Tracer::new();
    eprintln!(
        "platformer 1024²: {} solid tiles, {} with a partial shape",
        grid.count_solid(),
        shaped.num_shaped()
    );
    let mut g = c.benchmark_group("shapes/platformer_1024");
    g.sample_size(20);
    g.bench_function("full_tiles/outlines", |b| {
        b.iter(|| black_box(tracer.outlines(&grid, &opts)))
    });
    g.bench_function("full_tiles/shaped_outlines", |b| {
        b.iter(|| black_box(tracer.shaped_outlines(&plain, &opts)))
    });
    g.bench_function("slopes_10pct/shaped_outlines", |b| {
        b.iter(|| black_box(tracer.shaped_outlines(&shaped, &opts)))
    });
    // The splice the sweep replaced with 4-connectivity (still 8's path):
    // the same rings, timed in the same run.
    g.bench_function("slopes_10pct/splice", |b| {
        b.iter(|| {
            black_box(tilepoly::internals::shaped_outlines_spliced(
                &mut tracer,
                &shaped,
                &opts,
            ))
        })
    });
    g.bench_function("slopes_10pct/general_union", |b| {
        b.iter(|| black_box(tilepoly::internals::shaped_outlines_general(&shaped, &opts)))
    });
    // The same share of the solid tiles as 45° slopes, all on the surface
    // (where a platformer has them): about 14.5 % of its surface tiles.
    let on_surface = surface(&grid, 0.145, 11);
    eprintln!(
        "platformer 1024², slopes on the surface: {} with a partial shape",
        on_surface.num_shaped()
    );
    g.bench_function("surface_slopes/shaped_outlines", |b| {
        b.iter(|| black_box(tracer.shaped_outlines(&on_surface, &opts)))
    });
    g.finish();
    // Caves: one large connected terrain, a few slopes on its surface.
    let caves = testkit::caves(1024, 1024, 3);
    let sparse = surface(&caves, 0.02, 5);
    eprintln!(
        "caves 1024²: {} solid tiles, {} with a partial shape",
        caves.count_solid(),
        sparse.num_shaped()
    );
    let mut g = c.benchmark_group("shapes/caves_1024");
    g.sample_size(10);
    g.bench_function("full_tiles/outlines", |b| {
        b.iter(|| black_box(tracer.outlines(&caves, &opts)))
    });
    g.bench_function("surface_slopes/shaped_outlines", |b| {
        b.iter(|| black_box(tracer.shaped_outlines(&sparse, &opts)))
    });
    g.bench_function("surface_slopes/splice", |b| {
        b.iter(|| {
            black_box(tilepoly::internals::shaped_outlines_spliced(
                &mut tracer,
                &sparse,
                &opts,
            ))
        })
    });
    g.bench_function("surface_slopes/general_union", |b| {
        b.iter(|| black_box(tilepoly::internals::shaped_outlines_general(&sparse, &opts)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
