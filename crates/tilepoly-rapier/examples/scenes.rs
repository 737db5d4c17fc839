//! The README's physics table: every collider shape and per-tile cuboids in
//! the scenes of `tests/physics.rs`, each body's upward-velocity spikes and
//! distance lost (rapier 0.36, 60 Hz, friction 0).
//!
//! `cargo run --release -p tilepoly-rapier --example scenes`

#[path = "../tests/scenes/mod.rs"]
mod scenes;

use scenes::*;
use tilepoly_rapier::ColliderShape;

fn main() {
    let grounds = [
        Ground::Shape(ColliderShape::OrientedPolylines),
        Ground::Shape(ColliderShape::FloorSafeRects),
        Ground::Shape(ColliderShape::Trimesh),
        Ground::Shape(ColliderShape::Polylines),
        Ground::Shape(ColliderShape::Rects),
        Ground::Shape(ColliderShape::Convex),
        Ground::TileCuboids,
    ];
    let flat = floor(1000, 1);
    let stepped = stepped_underside(1000);
    let steps = steps_down(250);
    let steps_top = (steps.height() - 10) as f32;
    println!("| colliders | ball, 1000-tile floor | capsule, same | box, same | ball, flat top over a stepped underside | box pushed over 4 steps down |");
    println!("|---|---|---|---|---|---|");
    for ground in grounds {
        let mut cells = slide_all(&flat, ground);
        let m = Motion::on_floor(Body::Ball, 1.0, 5.0, 4.0, 8.0, 10.0);
        let run = slide(&stepped, ground, Body::Ball, 1.0, m);
        cells.push(format!(
            "{} spikes, {:.1} m lost",
            run.spikes,
            lost(&run, 8.0, 10.0)
        ));
        let m = Motion::on_floor(Body::Box, 1.0, 5.0, steps_top, 8.0, 32.0).pushed();
        let run = slide(&steps, ground, Body::Box, 1.0, m);
        cells.push(if run.end.x > 248.0 {
            format!("passes, {} spikes", run.spikes)
        } else {
            format!("stuck at x = {:.1}", run.end.x)
        });
        let name = match ground {
            Ground::Shape(s) => format!("{s:?}"),
            Ground::TileCuboids => "one cuboid per tile".into(),
            Ground::Live(c, n) => format!("live {c:?}, chunks of {n}"),
        };
        println!("| {name} | {} |", cells.join(" | "));
    }
    live_chunks();
}

/// The live-map table (`docs/live.md`): a 100-tile floor cut every 16 tiles.
fn live_chunks() {
    use tilepoly::{Colliders, Mode};
    let grounds = [
        Ground::Live(Colliders::Polygons, 16),
        Ground::Live(Colliders::ChunkChains, 16),
        Ground::Live(Colliders::ChunkPieces(Mode::Outlines), 16),
        Ground::Live(Colliders::ChunkPieces(Mode::Slabs), 16),
        Ground::Live(Colliders::ChunkPieces(Mode::Rects), 16),
    ];
    let flat = floor(100, 1);
    println!();
    println!("| live colliders, 100-tile floor cut every 16 | ball | capsule | box |");
    println!("|---|---|---|---|");
    for ground in grounds {
        let cells = slide_all(&flat, ground);
        let Ground::Live(c, _) = ground else {
            unreachable!()
        };
        println!("| {c:?} | {} |", cells.join(" | "));
    }
}

/// Each body sliding at 8 m/s for 10 s over a floor whose top is at y = 1:
/// its spikes and distance lost, as table cells.
fn slide_all(grid: &tilepoly::Grid, ground: Ground) -> Vec<String> {
    Body::ALL
        .iter()
        .map(|&body| {
            let m = Motion::on_floor(body, 1.0, 5.0, 1.0, 8.0, 10.0);
            let run = slide(grid, ground, body, 1.0, m);
            format!("{} spikes, {:.1} m lost", run.spikes, lost(&run, 8.0, 10.0))
        })
        .collect()
}
