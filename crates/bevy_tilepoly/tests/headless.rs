//! The plugin under Bevy's MinimalPlugins, stepping avian2d: colliders are
//! spawned and rebuilt from `TileColliders`, bodies slide over them without
//! a bump, maps load through the asset server. Assertions are on simulated
//! quantities, never on time.

use avian2d::prelude::*;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_tilepoly::{
    LiveKey, LiveTileCollider, LiveTileColliders, TileCollider, TileColliders, TileMapHandle,
    TileShape, TilepolyPlugin,
};
use std::time::Duration;
use tilepoly::{Colliders, Grid, LiveOptions};

/// A headless app at 60 Hz, its assets read from `testdata/maps`.
fn app() -> App {
    let mut app = App::new();
    let maps = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/maps");
    app.add_plugins((
        MinimalPlugins,
        TransformPlugin,
        bevy::asset::AssetPlugin {
            file_path: maps.into(),
            ..default()
        },
        PhysicsPlugins::default(),
        TilepolyPlugin,
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f32(
        1.0 / 60.0,
    )));
    app.finish();
    app
}

/// A floor 1 tile thick and `len` long with a wall at each end.
fn floor(len: u32) -> Grid {
    Grid::from_fn(len, 11, |x, y| y == 10 || x == 0 || x == len - 1).unwrap()
}

/// Runs a ball from (5, 1.41) at 8 m/s for `steps`; its spikes (steps with an
/// upward velocity over 0.05 m/s) and where it ended.
fn roll(app: &mut App, steps: usize) -> (usize, Vec3) {
    let ball = app
        .world_mut()
        .spawn((
            RigidBody::Dynamic,
            Collider::circle(0.4),
            // No friction whatever the ground's: the ball keeps its speed unless it bumps.
            Friction::ZERO.with_combine_rule(CoefficientCombine::Min),
            LockedAxes::ROTATION_LOCKED,
            Transform::from_xyz(5.0, 1.41, 0.0),
            LinearVelocity(Vec2::new(8.0, 0.0)),
        ))
        .id();
    let mut spikes = 0;
    for _ in 0..steps {
        app.update();
        if app.world().get::<LinearVelocity>(ball).unwrap().y > 0.05 {
            spikes += 1;
        }
    }
    (
        spikes,
        app.world().get::<Transform>(ball).unwrap().translation,
    )
}

fn colliders(app: &mut App) -> Vec<TileCollider> {
    let mut q = app.world_mut().query::<&TileCollider>();
    q.iter(app.world()).cloned().collect()
}

#[test]
fn bodies_slide_over_the_default_colliders_without_a_bump() {
    for shape in [TileShape::Polylines, TileShape::FloorSafeRects] {
        let mut app = app();
        app.world_mut().spawn((
            TileColliders::new(floor(200)).with_shape(shape),
            Transform::default(),
        ));
        let (spikes, end) = roll(&mut app, 600);
        assert_eq!(spikes, 0, "{shape:?}: {end:?}");
        // 10 s at 8 m/s from x = 5, give or take a step.
        assert!((end.x - 85.0).abs() < 0.5, "{shape:?}: ended at {end:?}");
        assert!(end.y > 1.0, "{shape:?}: fell through, at {end:?}");
    }
}

#[test]
fn colliders_are_tagged_and_rebuilt_when_the_grid_changes() {
    let mut app = app();
    let map = app
        .world_mut()
        .spawn((TileColliders::new(floor(200)), Transform::default()))
        .id();
    app.update();
    let tags = colliders(&mut app);
    assert_eq!(
        tags,
        [TileCollider {
            class: "solid".into(),
            index: 0
        }]
    );
    // Dig a hole 8 tiles wide at x = 20..28 through the floor.
    {
        let mut entity = app.world_mut().entity_mut(map);
        let mut tiles = entity.get_mut::<TileColliders>().unwrap();
        let grid = tiles.class_mut("solid").unwrap();
        for x in 20..28 {
            grid.set(x, 10, false).unwrap();
        }
    }
    app.update();
    // Two polygons now, the old collider gone.
    assert_eq!(colliders(&mut app).len(), 2);
    let children = app.world().get::<Children>(map).unwrap().len();
    assert_eq!(children, 2);
    // A ball rolling from x = 5 falls through the hole.
    let (_, end) = roll(&mut app, 300);
    assert!(
        end.y < 0.0,
        "the ball should fall through the hole: {end:?}"
    );
}

#[test]
fn classes_and_piece_shapes_get_one_collider_each() {
    let mut app = app();
    let ground = Grid::from_fn(8, 4, |_, y| y == 3).unwrap();
    let ladder = Grid::from_fn(8, 4, |x, y| x == 2 && y < 3).unwrap();
    app.world_mut().spawn((
        TileColliders::with_classes(vec![("ground".into(), ground), ("ladder".into(), ladder)])
            .with_shape(TileShape::Rects),
        Transform::default(),
    ));
    app.update();
    let mut tags = colliders(&mut app);
    tags.sort_by(|a, b| (&a.class, a.index).cmp(&(&b.class, b.index)));
    assert_eq!(
        tags,
        [
            TileCollider {
                class: "ground".into(),
                index: 0
            },
            TileCollider {
                class: "ladder".into(),
                index: 0
            },
        ]
    );
}

#[test]
fn a_tiled_map_loads_through_the_asset_server() {
    let mut app = app();
    let handle = app
        .world()
        .resource::<AssetServer>()
        .load("tiled-examples/perspective_walls.tmx");
    let map = app
        .world_mut()
        .spawn((
            TileMapHandle {
                handle,
                level: None,
            },
            Transform::default(),
        ))
        .id();
    for _ in 0..200 {
        app.update();
        if app.world().get::<TileColliders>(map).is_some() && !colliders(&mut app).is_empty() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let tiles = app
        .world()
        .get::<TileColliders>(map)
        .expect("the map loaded");
    // The map's pixels (31 × 31 tiles) and its walls, traced as the CLI does.
    assert_eq!(tiles.tile_size, Vec2::splat(31.0));
    let polygons = tilepoly::build(&tiles.classes[0].1, &Default::default())
        .counts()
        .0;
    assert_eq!(colliders(&mut app).len(), polygons);
}

fn live_tags(app: &mut App) -> Vec<(Entity, LiveTileCollider)> {
    let mut q = app.world_mut().query::<(Entity, &LiveTileCollider)>();
    let mut v: Vec<_> = q.iter(app.world()).map(|(e, t)| (e, t.clone())).collect();
    v.sort_by_key(|(_, t)| t.key);
    v
}

#[test]
fn live_chunks_replace_only_what_an_edit_touched() {
    let mut app = app();
    let opts = LiveOptions::default()
        .with_colliders(Colliders::ChunkChains)
        .with_chunk_size(16);
    let map = app
        .world_mut()
        .spawn((
            LiveTileColliders::new(floor(200), &opts),
            Transform::default(),
        ))
        .id();
    app.update();
    let before = live_tags(&mut app);
    assert_eq!(before.len(), 13, "one collider per chunk with solid cells");
    // A ball rolls over the chunks (it bumps at their borders in avian:
    // see LiveTileColliders' docs) and stays on the floor.
    let (_, end) = roll(&mut app, 300);
    assert!(end.x > 20.0 && end.y > 1.0, "{end:?}");
    // Dig a hole at x = 100..104 (chunk 6): only that chunk's collider changes.
    {
        let mut tiles = app.world_mut().get_mut::<LiveTileColliders>(map).unwrap();
        for x in 100..104 {
            tiles.set("solid", x, 10, false).unwrap();
        }
    }
    app.update();
    let after = live_tags(&mut app);
    assert_eq!(after.len(), 13);
    let changed: Vec<LiveKey> = before
        .iter()
        .zip(&after)
        .filter(|(b, a)| b.0 != a.0)
        .map(|(_, a)| a.1.key)
        .collect();
    assert_eq!(changed, [LiveKey::Chunk(6, 0)]);
}

#[test]
fn live_polygons_keep_the_entities_of_untouched_polygons() {
    let mut app = app();
    let map = app
        .world_mut()
        .spawn((
            LiveTileColliders::new(floor(60), &LiveOptions::default()),
            Transform::default(),
        ))
        .id();
    app.update();
    let floor_entity = live_tags(&mut app)[0].0;
    // Whole polygons: nothing to bump on.
    let (spikes, end) = roll(&mut app, 300);
    assert_eq!(spikes, 0, "ended at {end:?}");
    for e in live_ball(&mut app) {
        app.world_mut().despawn(e);
    }
    // A block in the air: one collider more, the floor's entity kept.
    app.world_mut()
        .get_mut::<LiveTileColliders>(map)
        .unwrap()
        .set("solid", 30, 3, true)
        .unwrap();
    app.update();
    let tags = live_tags(&mut app);
    assert_eq!(tags.len(), 2);
    assert!(tags.iter().any(|(e, _)| *e == floor_entity));
    // Dig a hole 8 wide through the floor: the floor polygon is replaced by two.
    app.world_mut()
        .get_mut::<LiveTileColliders>(map)
        .unwrap()
        .set("solid", 20, 10, false)
        .unwrap();
    {
        let mut tiles = app.world_mut().get_mut::<LiveTileColliders>(map).unwrap();
        for x in 21..28 {
            tiles.set("solid", x, 10, false).unwrap();
        }
    }
    app.update();
    let tags = live_tags(&mut app);
    assert_eq!(tags.len(), 3);
    assert!(tags.iter().all(|(e, _)| *e != floor_entity));
    // A ball rolling from x = 5 falls through the hole.
    let (_, end) = roll(&mut app, 300);
    assert!(
        end.y < 0.0,
        "the ball should fall through the hole: {end:?}"
    );
}

/// The dynamic bodies (balls) in the world.
fn live_ball(app: &mut App) -> Vec<Entity> {
    let mut q = app.world_mut().query::<(Entity, &RigidBody)>();
    q.iter(app.world())
        .filter(|(_, b)| **b == RigidBody::Dynamic)
        .map(|(e, _)| e)
        .collect()
}
