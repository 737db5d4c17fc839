//! The piece modes on testkit's generated maps at 1024² and 4096², each as
//! `build` makes it (tracing included), and two triangulators, i_triangle
//! (which tilepoly uses) and spade, side by side.
//!
//! Run: `cargo bench -p tilepoly --bench pieces` (filters: `rects/caves`,
//! `triangulator`, …).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use i_triangle::advanced::delaunay::IntDelaunay;
use i_triangle::i_overlay::i_float::int::point::IntPoint;
use i_triangle::int::triangulator::IntTriangulator;
use i_triangle::int::unchecked::IntUncheckedTriangulatable;
use std::hint::black_box;
use std::time::Duration;
use testkit::MapKind;
use tilepoly::{outlines, BuildOptions, Mode, OutlineOptions, Tracer};

fn bench(c: &mut Criterion) {
    let opts = OutlineOptions::default();
    let mut tracer = Tracer::new();
    for mode in [Mode::Triangles, Mode::Convex, Mode::Rects] {
        let mut group = c.benchmark_group(mode.name());
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300));
        for size in [1024u32, 4096] {
            group.measurement_time(Duration::from_secs(if size > 1024 { 8 } else { 3 }));
            for kind in MapKind::ALL {
                let grid = kind.generate(size, size, 7);
                let build_opts = BuildOptions::default().with_mode(mode);
                group.bench_with_input(BenchmarkId::new(kind.name(), size), &grid, |b, grid| {
                    b.iter(|| black_box(tracer.build(grid, &build_opts).counts().0))
                });
            }
        }
        group.finish();
    }

    // i_triangle (integer core, Delaunay; what tilepoly uses) against spade
    // (constrained Delaunay, exact predicates), polygon by polygon, each
    // including the work to give tilepoly its triangles and inside test.
    let mut group = c.benchmark_group("triangulator");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for kind in [MapKind::Caves, MapKind::Platformer, MapKind::Noise] {
        let grid = kind.generate(1024, 1024, 7);
        let out = outlines(&grid, &opts);
        let shapes: Vec<Vec<Vec<IntPoint<i32>>>> = out
            .polygons()
            .map(|p| {
                p.rings()
                    .map(|r| r.iter().map(|q| IntPoint::new(q.x, q.y)).collect())
                    .collect()
            })
            .collect();
        // What `build` in triangles mode runs per polygon, from the same outlines.
        group.bench_with_input(
            BenchmarkId::new("tilepoly-i_triangle", kind.name()),
            &shapes,
            |b, shapes| {
                let mut solver = IntTriangulator::<i32, u32>::default();
                let mut mesh = IntDelaunay {
                    triangles: Vec::new(),
                    points: Vec::new(),
                };
                b.iter(|| {
                    shapes
                        .iter()
                        .map(|s| {
                            solver.uncheck_delaunay_shape_into(s, &mut mesh);
                            mesh.triangles.len()
                        })
                        .sum::<usize>()
                })
            },
        );
        group.bench_with_input(BenchmarkId::new("spade", kind.name()), &out, |b, out| {
            b.iter(|| black_box(out.polygons().map(spade_triangles).sum::<usize>()))
        });
        // The monotone sweep without Delaunay flips, which `convex` merges.
        group.bench_with_input(
            BenchmarkId::new("i_triangle-monotone", kind.name()),
            &shapes,
            |b, shapes| {
                b.iter(|| {
                    shapes
                        .iter()
                        .map(|s| s.uncheck_triangulate().triangle_indices::<u32>().len() / 3)
                        .sum::<usize>()
                })
            },
        );
        group.bench_with_input(
            BenchmarkId::new("i_triangle", kind.name()),
            &shapes,
            |b, shapes| {
                let mut t = IntTriangulator::<i32, u32>::default();
                let mut d = IntDelaunay {
                    triangles: Vec::new(),
                    points: Vec::new(),
                };
                b.iter(|| {
                    let mut n = 0;
                    for s in shapes {
                        t.delaunay_shape_into(s, &mut d);
                        n += d.triangles.len();
                    }
                    black_box(n)
                })
            },
        );
    }
    group.finish();
}

/// One polygon through spade's constrained Delaunay triangulation, with the
/// inside/outside flood fill tilepoly needs (as tilepoly did before it moved
/// to i_triangle); returns the number of triangles inside.
fn spade_triangles(poly: tilepoly::PolygonRef<'_>) -> usize {
    use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
    let mut index = std::collections::HashMap::new();
    let mut verts = Vec::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    for ring in poly.rings() {
        let first = edges.len();
        for &p in ring {
            let next = verts.len();
            let i = *index.entry(p).or_insert_with(|| {
                verts.push(Point2::new(p.x as f64, p.y as f64));
                next
            });
            edges.push([i, 0]);
        }
        let n = edges.len() - first;
        for k in 0..n {
            edges[first + k][1] = edges[first + (k + 1) % n][0];
        }
    }
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(verts, edges).unwrap();
    let mut inside = vec![u8::MAX; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for e in cdt.convex_hull() {
        if let Some(f) = e.rev().face().as_inner() {
            if inside[f.fix().index()] == u8::MAX {
                inside[f.fix().index()] = cdt.is_constraint_edge(e.as_undirected().fix()) as u8;
                stack.push(f.fix());
            }
        }
    }
    while let Some(fh) = stack.pop() {
        let mine = inside[fh.index()];
        for e in cdt.face(fh).adjacent_edges() {
            if let Some(g) = e.rev().face().as_inner() {
                if inside[g.fix().index()] == u8::MAX {
                    inside[g.fix().index()] =
                        mine ^ cdt.is_constraint_edge(e.as_undirected().fix()) as u8;
                    stack.push(g.fix());
                }
            }
        }
    }
    inside.iter().filter(|&&i| i == 1).count()
}

criterion_group!(benches, bench);
criterion_main!(benches);
