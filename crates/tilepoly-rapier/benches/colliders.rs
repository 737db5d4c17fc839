//! Grid → rapier colliders inserted into a `ColliderSet`, per collider
//! shape, on generated caves and noise at 1024² and 4096², against one
//! cuboid per solid tile (what tilepoly replaces). Prints the collider
//! counts first.
//!
//! `cargo bench -p tilepoly-rapier --bench colliders` (filters: `caves/1024`, …)

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rapier2d::prelude::*;
use std::hint::black_box;
use std::time::Duration;
use testkit::MapKind;
use tilepoly::Grid;
use tilepoly_rapier::{grid_colliders, ColliderShape, RapierOptions};

const SHAPES: [ColliderShape; 6] = [
    ColliderShape::OrientedPolylines,
    ColliderShape::Polylines,
    ColliderShape::Trimesh,
    ColliderShape::Rects,
    ColliderShape::FloorSafeRects,
    ColliderShape::Convex,
];

/// tilepoly's colliders for `grid`, inserted into a fresh set.
fn tilepoly_set(grid: &Grid, shape: ColliderShape) -> ColliderSet {
    let mut set = ColliderSet::new();
    let options = RapierOptions::default().with_shape(shape);
    for c in grid_colliders(grid, &options).expect("rapier accepts tilepoly's colliders") {
        set.insert(c);
    }
    set
}

/// One cuboid per solid tile, y up, inserted into a fresh set.
fn tile_cuboids(grid: &Grid) -> ColliderSet {
    let mut set = ColliderSet::new();
    let h = grid.height() as f32;
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if grid.get(x, y) {
                let centre = Vector::new(x as f32 + 0.5, h - y as f32 - 0.5);
                set.insert(ColliderBuilder::cuboid(0.5, 0.5).translation(centre));
            }
        }
    }
    set
}

fn bench(c: &mut Criterion) {
    for kind in [MapKind::Caves, MapKind::Noise] {
        let mut group = c.benchmark_group(kind.name());
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300));
        for size in [1024u32, 4096] {
            group.measurement_time(Duration::from_secs(if size > 1024 { 20 } else { 5 }));
            let grid = kind.generate(size, size, 7);
            for shape in SHAPES {
                println!(
                    "{} {size}² {shape:?}: {} colliders",
                    kind.name(),
                    tilepoly_set(&grid, shape).len()
                );
                group.bench_with_input(
                    BenchmarkId::new(format!("{shape:?}"), size),
                    &grid,
                    |b, g| b.iter(|| black_box(tilepoly_set(g, shape).len())),
                );
            }
            println!(
                "{} {size}² one cuboid per tile: {} colliders",
                kind.name(),
                grid.count_solid()
            );
            group.bench_with_input(BenchmarkId::new("TileCuboids", size), &grid, |b, g| {
                b.iter(|| black_box(tile_cuboids(g).len()))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
