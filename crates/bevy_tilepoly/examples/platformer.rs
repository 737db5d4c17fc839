//! A platformer on tilepoly colliders: walk with A/D or the arrow keys, jump
//! with space, W or up; click to dig out a tile (right click: fill one) and
//! watch the colliders rebuild. avian's debug renderer draws the colliders.
//!
//! `cargo run -p bevy_tilepoly --example platformer --features window`

use avian2d::prelude::*;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_tilepoly::{TileColliders, TilepolyPlugin};

/// Pixels per tile.
const TILE: f32 = 16.0;

fn main() {
    App::new()
        .add_plugins((
            DefaultPlugins.set(WindowPlugin {
                primary_window: Some(Window {
                    title: "tilepoly platformer".into(),
                    resolution: (800, 420).into(),
                    ..default()
                }),
                ..default()
            }),
            PhysicsPlugins::default().with_length_unit(TILE),
            PhysicsDebugPlugin,
            TilepolyPlugin,
        ))
        .insert_resource(Gravity(Vec2::NEG_Y * 40.0 * TILE))
        .add_systems(Startup, setup)
        .add_systems(Update, (walk, dig))
        .run();
}

#[derive(Component)]
struct Player;

#[derive(Component)]
struct Level;

fn setup(mut commands: Commands) {
    let text = include_bytes!("../../../testdata/examples/platformer.txt");
    let map = tilepoly_formats::input::read_text(text, &Default::default())
        .expect("the bundled example map reads");
    let (w, h) = (map.width as f32 * TILE, map.height as f32 * TILE);
    commands.spawn((Camera2d, Transform::from_xyz(w / 2.0, h / 2.0, 0.0)));
    commands.spawn((
        Level,
        TileColliders::new(map.classes[0].grid.clone()).with_tile_size(Vec2::splat(TILE)),
        Transform::default(),
    ));
    commands.spawn((
        Player,
        RigidBody::Dynamic,
        Collider::capsule(0.35 * TILE, 0.5 * TILE),
        LockedAxes::ROTATION_LOCKED,
        Friction::ZERO,
        Transform::from_xyz(4.0 * TILE, h - 4.0 * TILE, 0.0),
    ));
}

/// Sideways speed from the keys; a jump when touching something below.
fn walk(
    keys: Res<ButtonInput<KeyCode>>,
    mut player: Query<(&mut LinearVelocity, &Transform), With<Player>>,
    spatial: SpatialQuery,
) {
    let Ok((mut v, at)) = player.single_mut() else {
        return;
    };
    let left = keys.any_pressed([KeyCode::KeyA, KeyCode::ArrowLeft]);
    let right = keys.any_pressed([KeyCode::KeyD, KeyCode::ArrowRight]);
    v.x = 10.0 * TILE * (right as i32 - left as i32) as f32;
    let jump = keys.any_just_pressed([KeyCode::Space, KeyCode::KeyW, KeyCode::ArrowUp]);
    let feet = at.translation.truncate() - Vec2::Y * 0.9 * TILE;
    let grounded = spatial
        .cast_ray(
            feet,
            Dir2::NEG_Y,
            0.2 * TILE,
            true,
            &SpatialQueryFilter::default(),
        )
        .is_some();
    if jump && grounded {
        v.y = 20.0 * TILE;
    }
}

/// Left click digs the tile under the cursor, right click fills it: the
/// grid changes, and the plugin rebuilds the colliders.
fn dig(
    buttons: Res<ButtonInput<MouseButton>>,
    window: Query<&Window, With<PrimaryWindow>>,
    camera: Query<(&Camera, &GlobalTransform)>,
    mut level: Query<&mut TileColliders, With<Level>>,
) {
    let solid = match (
        buttons.just_pressed(MouseButton::Left),
        buttons.just_pressed(MouseButton::Right),
    ) {
        (true, _) => false,
        (_, true) => true,
        _ => return,
    };
    let (Ok(window), Ok((camera, cam_at)), Ok(mut level)) =
        (window.single(), camera.single(), level.single_mut())
    else {
        return;
    };
    let Some(world) = window
        .cursor_position()
        .and_then(|c| camera.viewport_to_world_2d(cam_at, c).ok())
    else {
        return;
    };
    let Some(grid) = level.class_mut("solid") else {
        return;
    };
    let h = grid.height() as i64;
    let (x, y) = (
        (world.x / TILE).floor() as i64,
        h - 1 - (world.y / TILE).floor() as i64,
    );
    if (0..grid.width() as i64).contains(&x) && (0..h).contains(&y) {
        // Inside the grid, so set cannot fail.
        let _ = grid.set(x as u32, y as u32, solid);
    }
}
