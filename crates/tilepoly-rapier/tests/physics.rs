//! Physics scenes in rapier 0.36: bodies sliding over tile floors, pushed
//! over steps and pits, dropped into a cave. Every assertion is on simulated
//! quantities (upward-velocity spikes, distance lost, where bodies end), never
//! on time. 60 Hz, friction 0 everywhere, 10 s per run unless said.

mod scenes;

use rapier2d::prelude::*;
use scenes::*;
use tilepoly::{Colliders, Grid};

#[test]
fn flat_floors_do_not_snag_with_the_default_shapes() {
    for thick in [1, 3] {
        let grid = floor(1000, thick);
        for shape in DEFAULT_SHAPES {
            for body in Body::ALL {
                let m = Motion::on_floor(body, 1.0, 5.0, thick as f32, 8.0, 10.0);
                let run = slide(&grid, Ground::Shape(shape), body, 1.0, m);
                assert_eq!(run.spikes, 0, "{shape:?} {body:?} thick {thick}: {run:?}");
                assert!(
                    lost(&run, 8.0, 10.0) < 0.5,
                    "{shape:?} {body:?} thick {thick}: {run:?}"
                );
            }
        }
    }
}

#[test]
fn per_tile_cuboids_snag_on_the_same_floor() {
    // The known failure, so these scenes can tell: bodies bump on the seams
    // between tile cuboids and lose distance, or stop dead.
    let grid = floor(1000, 1);
    for body in [Body::Ball, Body::Capsule] {
        let m = Motion::on_floor(body, 1.0, 5.0, 1.0, 8.0, 10.0);
        let run = slide(&grid, Ground::TileCuboids, body, 1.0, m);
        assert!(run.spikes > 10, "{body:?}: {run:?}");
        assert!(lost(&run, 8.0, 10.0) > 1.0, "{body:?}: {run:?}");
    }
}

#[test]
fn a_flat_top_over_a_stepped_underside_does_not_snag() {
    let grid = stepped_underside(1000);
    let top = 4.0; // the floor's top, in the y-up world: height 14, solid from row 10
    for shape in DEFAULT_SHAPES {
        for body in Body::ALL {
            let m = Motion::on_floor(body, 1.0, 5.0, top, 8.0, 10.0);
            let run = slide(&grid, Ground::Shape(shape), body, 1.0, m);
            assert_eq!(run.spikes, 0, "{shape:?} {body:?}: {run:?}");
            assert!(lost(&run, 8.0, 10.0) < 0.5, "{shape:?} {body:?}: {run:?}");
        }
    }
}

#[test]
fn bodies_pushed_over_steps_down_pass_every_step() {
    let grid = steps_down(250);
    let top = (grid.height() - 10) as f32; // y-up top of the first floor
    for shape in DEFAULT_SHAPES {
        for body in Body::ALL {
            let m = Motion::on_floor(body, 1.0, 5.0, top, 8.0, 32.0).pushed();
            let run = slide(&grid, Ground::Shape(shape), body, 1.0, m);
            // Past all four steps, against the far wall, and no bump on the way.
            assert!(
                run.end.x > 248.0,
                "{shape:?} {body:?}: stuck at x = {}",
                run.end.x
            );
            assert_eq!(run.spikes, 0, "{shape:?} {body:?}: {run:?}");
            assert!(!inside_solid(&grid, run.end), "{shape:?} {body:?}: {run:?}");
        }
    }
    // Per-tile cuboids: the pushed box stops at the first seam.
    let m = Motion::on_floor(Body::Box, 1.0, 5.0, top, 8.0, 32.0).pushed();
    let run = slide(&grid, Ground::TileCuboids, Body::Box, 1.0, m);
    assert!(run.end.x < 10.0, "per-tile cuboids: {run:?}");
}

#[test]
fn a_step_up_stops_a_pushed_body_at_its_wall() {
    // Down at x = 50, up again at x = 100: a body under a tile tall passes
    // the step down and is stopped by the step up's wall, not inside it.
    let grid = steps_down_and_up(300);
    let top = (grid.height() - 10) as f32;
    for shape in DEFAULT_SHAPES {
        for body in Body::ALL {
            let m = Motion::on_floor(body, 1.0, 5.0, top, 8.0, 15.0).pushed();
            let run = slide(&grid, Ground::Shape(shape), body, 1.0, m);
            assert!(
                (98.0..100.0).contains(&run.end.x),
                "{shape:?} {body:?}: should rest against the wall at x = 100: {run:?}"
            );
            assert_eq!(run.spikes, 0, "{shape:?} {body:?}: {run:?}");
            assert!(!inside_solid(&grid, run.end), "{shape:?} {body:?}: {run:?}");
        }
    }
}

#[test]
fn bodies_pushed_over_one_tile_pits_pass_every_pit() {
    // A floor 3 tiles thick with a pit one tile wide and one deep every 10 tiles.
    let grid = Grid::from_fn(600, 13, |x, y| {
        (y >= 10 && (x % 10 != 5 || y >= 11)) || x == 0 || x == 599
    })
    .unwrap();
    for shape in DEFAULT_SHAPES {
        for body in Body::ALL {
            let m = Motion::on_floor(body, 1.0, 3.0, 3.0, 8.0, 8.0).pushed();
            let run = slide(&grid, Ground::Shape(shape), body, 1.0, m);
            assert!(
                run.end.x > 66.0,
                "{shape:?} {body:?}: stuck at x = {}",
                run.end.x
            );
            assert!(!inside_solid(&grid, run.end), "{shape:?} {body:?}: {run:?}");
            // The box, flat underneath, crosses flat; round bodies dip into
            // every pit and climb out, which is the pits' doing, not a seam's.
            if matches!(body, Body::Box) {
                assert_eq!(run.spikes, 0, "{shape:?} {body:?}: {run:?}");
            }
        }
    }
    let m = Motion::on_floor(Body::Box, 1.0, 3.0, 3.0, 8.0, 8.0).pushed();
    let run = slide(&grid, Ground::TileCuboids, Body::Box, 1.0, m);
    assert!(run.end.x < 10.0, "per-tile cuboids: {run:?}");
}

#[test]
fn bodies_dropped_into_a_cave_stay_out_of_the_solid() {
    let mut grid = testkit::MapKind::Caves.generate(96, 64, 11);
    // A closed cave: solid border all round.
    for x in 0..96 {
        grid.set(x, 0, true).unwrap();
        grid.set(x, 63, true).unwrap();
    }
    for y in 0..64 {
        grid.set(0, y, true).unwrap();
        grid.set(95, y, true).unwrap();
    }
    // 150 places with a free 3 × 3 around them.
    let mut spots = Vec::new();
    'find: for y in 1..62 {
        for x in 1..94 {
            if (0..3).all(|dy| (0..3).all(|dx| !grid.get(x + dx, y + dy))) {
                spots.push(Vector::new(x as f32 + 1.5, 64.0 - y as f32 - 1.5));
                if spots.len() == 150 {
                    break 'find;
                }
            }
        }
    }
    assert_eq!(spots.len(), 150);
    for shape in DEFAULT_SHAPES {
        for drop in [0.0, -30.0, -90.0] {
            let mut w = world(&grid, Ground::Shape(shape));
            let handles: Vec<(RigidBodyHandle, Body)> = spots
                .iter()
                .enumerate()
                .map(|(i, &at)| {
                    let body = Body::ALL[i % 3];
                    let h = w.bodies.insert(
                        RigidBodyBuilder::dynamic()
                            .translation(at)
                            .linvel(Vector::new(0.0, drop)),
                    );
                    let (c, _) = body.collider(1.0);
                    w.colliders.insert_with_parent(c, h, &mut w.bodies);
                    (h, body)
                })
                .collect();
            for _ in 0..180 {
                w.step();
            }
            for (h, body) in handles {
                let p = w.bodies[h].translation();
                assert!(
                    !inside_solid(&grid, p) && p.y > 0.0,
                    "{shape:?}, dropped at {drop} m/s: a {body:?} ended at {p:?}"
                );
            }
        }
    }
}

#[test]
fn bodies_cross_chunk_borders_of_live_chains_without_snagging() {
    // A 100 m floor cut every 16 m: chains per chunk hold only the outline's
    // own edges, so the cuts are not there to bump on.
    let grid = floor(100, 1);
    for chunk in [16, 7] {
        for body in [Body::Ball, Body::Capsule, Body::Box] {
            let m = Motion::on_floor(body, 1.0, 5.0, 1.0, 8.0, 10.0);
            let run = slide(
                &grid,
                Ground::Live(Colliders::ChunkChains, chunk),
                body,
                1.0,
                m,
            );
            assert_eq!(run.spikes, 0, "chunk {chunk} {body:?}: {run:?}");
            assert!(
                lost(&run, 8.0, 10.0) < 0.5,
                "chunk {chunk} {body:?}: {run:?}"
            );
        }
    }
    // Whole live polygons: one ring, nothing to bump on either.
    for body in [Body::Ball, Body::Capsule] {
        let m = Motion::on_floor(body, 1.0, 5.0, 1.0, 8.0, 10.0);
        let run = slide(&grid, Ground::Live(Colliders::Polygons, 16), body, 1.0, m);
        assert_eq!(run.spikes, 0, "{body:?}: {run:?}");
    }
}

#[test]
fn closed_rings_per_chunk_snag_where_chains_do_not() {
    // The control: the same floor clipped into one closed ring per chunk
    // bumps at the cuts, as per-chunk cuboids do.
    let grid = floor(100, 1);
    for body in [Body::Ball, Body::Capsule] {
        let m = Motion::on_floor(body, 1.0, 5.0, 1.0, 8.0, 10.0);
        let ground = Ground::Live(Colliders::ChunkPieces(tilepoly::Mode::Outlines), 16);
        let run = slide(&grid, ground, body, 1.0, m);
        assert!(run.spikes > 10, "{body:?}: {run:?}");
        assert!(lost(&run, 8.0, 10.0) > 1.0, "{body:?}: {run:?}");
    }
}
