//! The physics scenes' harness: maps, bodies, and one run of a body over a
//! map's colliders in rapier 0.36 (60 Hz, friction 0 everywhere). Shared by
//! `tests/physics.rs` (assertions) and `examples/scenes.rs` (the README's table).
#![allow(dead_code)] // each user takes its own subset

use rapier2d::prelude::*;
use tilepoly::{Colliders, Grid, LiveMap, LiveOptions, Transform};
use tilepoly_rapier::{grid_colliders, ColliderShape, LiveColliders, RapierOptions};

pub const DT: f32 = 1.0 / 60.0;
/// A step whose upward velocity exceeds this is a spike: a bump no flat floor should give.
pub const SPIKE: f32 = 0.05;

/// The bodies of the scenes: each about 0.8 tiles across.
#[derive(Clone, Copy, Debug)]
pub enum Body {
    /// A ball 0.8 across.
    Ball,
    /// An upright capsule 0.6 across, 1.0 tall.
    Capsule,
    /// A box 0.8 across.
    Box,
}

impl Body {
    pub const ALL: [Body; 3] = [Body::Ball, Body::Capsule, Body::Box];

    /// A collider of this body scaled by `scale` (1: about 0.8 tiles across),
    /// and its half height.
    pub fn collider(self, scale: f32) -> (ColliderBuilder, f32) {
        let c = match self {
            Body::Ball => ColliderBuilder::ball(0.4 * scale),
            Body::Capsule => ColliderBuilder::capsule_y(0.2 * scale, 0.3 * scale),
            Body::Box => ColliderBuilder::cuboid(0.4 * scale, 0.4 * scale),
        };
        let half = match self {
            Body::Ball | Body::Box => 0.4 * scale,
            Body::Capsule => 0.5 * scale,
        };
        (c.friction(0.0).restitution(0.0), half)
    }
}

/// How colliders for the map are made: one of the crate's shapes, or one
/// cuboid per solid tile (what the crate replaces).
#[derive(Clone, Copy, Debug)]
pub enum Ground {
    /// One of the crate's shapes.
    Shape(ColliderShape),
    /// One cuboid per solid tile.
    TileCuboids,
    /// A live map's colliders, per polygon or per chunk of this size
    /// (`tilepoly_rapier::LiveColliders`, oriented polylines for chains).
    Live(Colliders, u32),
}

/// The shapes this crate recommends for bodies that slide: the default and
/// the floor-safe closed one.
pub const DEFAULT_SHAPES: [ColliderShape; 2] = [
    ColliderShape::OrientedPolylines,
    ColliderShape::FloorSafeRects,
];

/// A world with the map's colliders (y up, one unit per tile, friction 0).
pub fn world(grid: &Grid, ground: Ground) -> PhysicsWorld {
    let mut w = PhysicsWorld::default();
    w.integration_parameters.dt = DT;
    let colliders = match ground {
        Ground::Shape(shape) => grid_colliders(
            grid,
            &RapierOptions::default()
                .with_shape(shape)
                .with_friction(0.0),
        )
        .expect("rapier accepts every tilepoly collider"),
        Ground::TileCuboids => {
            let h = grid.height() as f32;
            let mut v = Vec::new();
            for y in 0..grid.height() {
                for x in 0..grid.width() {
                    if grid.get(x, y) {
                        let centre = Vector::new(x as f32 + 0.5, h - y as f32 - 0.5);
                        v.push(
                            ColliderBuilder::cuboid(0.5, 0.5)
                                .translation(centre)
                                .friction(0.0),
                        );
                    }
                }
            }
            v
        }
        Ground::Live(colliders, size) => {
            let opts = LiveOptions::default()
                .with_colliders(colliders)
                .with_chunk_size(size);
            let live = LiveMap::new(grid.clone(), &opts);
            let t = Transform::for_grid(grid).with_y_up();
            let rapier = RapierOptions::default().with_friction(0.0);
            LiveColliders::new(&live, &t, &rapier, &mut w).expect("rapier accepts live colliders");
            Vec::new()
        }
    };
    for c in colliders {
        w.colliders.insert(c);
    }
    w
}

/// What one body did.
#[derive(Debug)]
pub struct Run {
    pub spikes: usize,
    pub start_x: f32,
    pub end: Vector,
}

/// How a body moves: where it starts, its velocity, for how long, and
/// whether its horizontal velocity is held (pushed, like a crate a player
/// walks into) or left to the physics.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    pub at: Vector,
    pub v: Vector,
    pub seconds: f32,
    pub pushed: bool,
}

impl Motion {
    /// A body of `body` × `scale` resting on a floor whose top is at
    /// `floor`, at x, sent along x at `vx` for `seconds`.
    pub fn on_floor(body: Body, scale: f32, x: f32, floor: f32, vx: f32, seconds: f32) -> Motion {
        let (_, half) = body.collider(scale);
        Motion {
            at: Vector::new(x, floor + half + 0.01),
            v: Vector::new(vx, 0.0),
            seconds,
            pushed: false,
        }
    }

    /// The same, its horizontal velocity held.
    pub fn pushed(self) -> Motion {
        Motion {
            pushed: true,
            ..self
        }
    }
}

/// Runs one body over `grid`'s colliders, its rotation locked (a pushed
/// crate, a player's capsule) unless it is a ball.
pub fn slide(grid: &Grid, ground: Ground, body: Body, scale: f32, m: Motion) -> Run {
    let Motion {
        at,
        v,
        seconds,
        pushed: push,
    } = m;
    let mut w = world(grid, ground);
    let mut rb = RigidBodyBuilder::dynamic().translation(at).linvel(v);
    if !matches!(body, Body::Ball) {
        rb = rb.lock_rotations();
    }
    let handle = w.bodies.insert(rb);
    let (collider, _) = body.collider(scale);
    w.colliders
        .insert_with_parent(collider, handle, &mut w.bodies);
    let mut spikes = 0;
    for _ in 0..(seconds / DT) as usize {
        if push {
            // Pushed along at constant speed (a player walking into a crate):
            // only the horizontal velocity is held.
            let b = &mut w.bodies[handle];
            let vy = b.linvel().y;
            b.set_linvel(Vector::new(v.x, vy), true);
        }
        w.step();
        if w.bodies[handle].linvel().y > SPIKE {
            spikes += 1;
        }
    }
    let b = &w.bodies[handle];
    Run {
        spikes,
        start_x: at.x,
        end: b.translation(),
    }
}

/// A floor `thick` tiles thick, `len` tiles long, with walls 10 high at both ends.
pub fn floor(len: u32, thick: u32) -> Grid {
    Grid::from_fn(len, thick + 10, |x, y| y >= 10 || x == 0 || x == len - 1).unwrap()
}

/// The distance a body sliding at 8 m/s for 10 s should cover, less what it covered.
pub fn lost(run: &Run, v: f32, seconds: f32) -> f32 {
    v * seconds - (run.end.x - run.start_x)
}

/// A floor 3 tiles thick whose top is flat and whose underside steps: the
/// fewest rectangles cut it with vertical seams that reach the floor.
pub fn stepped_underside(len: u32) -> Grid {
    Grid::from_fn(len, 14, |x, y| {
        let depth = 1 + (x / 7) % 3; // 1 to 3 tiles deep, changing every 7 tiles
        (10..10 + depth).contains(&y) || x == 0 || x == len - 1
    })
    .unwrap()
}

/// A floor 2 tiles thick that steps down by one tile every 50 tiles.
pub fn steps_down(len: u32) -> Grid {
    let steps = len / 50;
    Grid::from_fn(len, steps + 12, |x, y| {
        let top = 10 + x / 50; // row of the floor's top, one lower every 50 tiles
        (top..top + 2).contains(&y) || x == len - 1
    })
    .unwrap()
}

/// Whether world point `p` lies in a solid cell of `grid` (y up, one unit per tile).
pub fn inside_solid(grid: &Grid, p: Vector) -> bool {
    let (x, y) = (
        p.x.floor() as i64,
        grid.height() as i64 - 1 - p.y.floor() as i64,
    );
    grid.get_i(x, y)
}

/// A floor 2 tiles thick whose top steps down one tile at x = 50 and back up
/// one tile at x = 100, and so on every 50 tiles.
pub fn steps_down_and_up(len: u32) -> Grid {
    Grid::from_fn(len, 13, |x, y| {
        let top = 10 + (x / 50) % 2; // row of the floor's top
        (top..top + 2).contains(&y) || x == len - 1
    })
    .unwrap()
}
