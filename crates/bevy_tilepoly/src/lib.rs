//! Tile-map collision for [Bevy](bevy) with [tilepoly](tilepoly): put a
//! [`TileColliders`] on an entity and [`TilepolyPlugin`] spawns exact
//! [avian2d] colliders under it, one per polygon or piece, each tagged with
//! its collision class ([`TileCollider`]), and rebuilds them whenever the
//! component changes.
//!
//! Colliders are in world units: one tile is [`TileColliders::tile_size`],
//! y grows up, and the map's bottom-left corner is the entity's origin (the
//! map's own origin added for infinite Tiled maps). The default shape,
//! [`TileShape::Polylines`], is one closed polyline per polygon (its outer
//! ring and holes): no seams anywhere along a floor, so nothing snags.
//!
//! With the `formats` feature (default), [`TileMapAsset`] loads `.tmx`,
//! `.tmj`, `.ldtk` and tilepoly's other inputs through the asset server, and
//! a [`TileMapHandle`] turns into a [`TileColliders`] once loaded.
//!
//! # Examples
//!
//! ```
//! use bevy::prelude::*;
//! use bevy_tilepoly::{TileColliders, TilepolyPlugin};
//! use tilepoly::Grid;
//!
//! fn setup(mut commands: Commands) {
//!     // A floor with a wall at each end, 16 px tiles.
//!     let grid = Grid::from_fn(20, 4, |x, y| y == 3 || x == 0 || x == 19).unwrap();
//!     commands.spawn(TileColliders::new(grid).with_tile_size(Vec2::splat(16.0)));
//! }
//!
//! let mut app = App::new();
//! app.add_plugins((MinimalPlugins, TransformPlugin, TilepolyPlugin))
//!     .add_systems(Startup, setup);
//! app.update();
//! ```

use bevy::prelude::*;
use tilepoly::{build, BuildOptions, Connectivity, Geometry, Grid, Mode, Transform as Lattice};

#[cfg(feature = "formats")]
mod asset;
mod live;
#[cfg(feature = "formats")]
pub use asset::{TileMapAsset, TileMapHandle, TileMapLoader};
pub use live::{LiveKey, LiveTileCollider, LiveTileColliders};

/// Which colliders [`TilepolyPlugin`] makes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect)]
#[non_exhaustive]
pub enum TileShape {
    /// One polyline per polygon, its outer ring and holes as closed loops:
    /// no seams along any floor.
    #[default]
    Polylines,
    /// One triangle mesh per polygon (constrained Delaunay).
    Trimesh,
    /// Floor-safe rectangles ([`Mode::Slabs`]), one collider each: closed
    /// shapes whose seams never end on a floor.
    FloorSafeRects,
    /// The fewest rectangles, one collider each (seams may reach a floor).
    Rects,
    /// Convex pieces of at most 8 corners, one collider each.
    Convex,
}

impl TileShape {
    /// The geometry it is made from.
    pub fn mode(self) -> Mode {
        match self {
            TileShape::Polylines | TileShape::Trimesh => Mode::Outlines,
            TileShape::FloorSafeRects => Mode::Slabs,
            TileShape::Rects => Mode::Rects,
            TileShape::Convex => Mode::Convex,
        }
    }
}

/// A tile map's collision: per class a grid, the tile size and the collider
/// shape. [`TilepolyPlugin`] spawns the colliders as children of the entity.
#[derive(Component, Clone, Debug)]
pub struct TileColliders {
    /// Collision classes, each its own colliders: name and solid cells.
    pub classes: Vec<(String, Grid)>,
    /// World size of one tile. Default: 1 × 1.
    pub tile_size: Vec2,
    /// Tile coordinates of the grids' cell (0, 0) (infinite Tiled maps). Default: (0, 0).
    pub origin: (i64, i64),
    /// Which colliders. Default: [`TileShape::Polylines`].
    pub shape: TileShape,
    /// Which cells form one polygon. Default: 4.
    pub connectivity: Connectivity,
}

impl TileColliders {
    /// One class, `solid`, of these cells.
    pub fn new(grid: Grid) -> TileColliders {
        TileColliders::with_classes(vec![("solid".into(), grid)])
    }

    /// These classes.
    pub fn with_classes(classes: Vec<(String, Grid)>) -> TileColliders {
        TileColliders {
            classes,
            tile_size: Vec2::ONE,
            origin: (0, 0),
            shape: TileShape::default(),
            connectivity: Connectivity::Four,
        }
    }

    /// Every class of a map read by `tilepoly-formats`, in the map's pixels
    /// (its tile size) and with its origin.
    #[cfg(feature = "formats")]
    pub fn from_map(map: &tilepoly_formats::Map) -> TileColliders {
        let (w, h) = map.tile_pixels.unwrap_or((1, 1));
        TileColliders {
            origin: map.origin,
            ..TileColliders::with_classes(
                map.classes
                    .iter()
                    .map(|c| (c.name.clone(), c.grid.clone()))
                    .collect(),
            )
        }
        .with_tile_size(Vec2::new(w as f32, h as f32))
    }

    /// Sets [`TileColliders::tile_size`].
    pub fn with_tile_size(mut self, tile_size: Vec2) -> Self {
        self.tile_size = tile_size;
        self
    }

    /// Sets [`TileColliders::shape`].
    pub fn with_shape(mut self, shape: TileShape) -> Self {
        self.shape = shape;
        self
    }

    /// Sets [`TileColliders::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }

    /// The grid of class `name`, to edit (the colliders follow).
    pub fn class_mut(&mut self, name: &str) -> Option<&mut Grid> {
        self.classes
            .iter_mut()
            .find(|(n, _)| n == name)
            .map(|(_, g)| g)
    }

    /// Lattice → world for a class's grid: tiles of `tile_size`, y up, the
    /// map's bottom edge at y = 0 (its origin added).
    pub fn lattice(&self, grid: &Grid) -> Lattice {
        Lattice::default()
            .for_map(self.origin, grid.height())
            .with_tile_size(self.tile_size.x as f64, self.tile_size.y as f64)
            .with_y_up()
    }

    /// Each class's geometry, in order.
    pub fn geometry(&self) -> Vec<(String, Geometry)> {
        let opts = BuildOptions::default()
            .with_mode(self.shape.mode())
            .with_connectivity(self.connectivity);
        self.classes
            .iter()
            .map(|(name, grid)| (name.clone(), build(grid, &opts)))
            .collect()
    }
}

/// On each collider the plugin spawns: its class and which polygon or piece
/// of that class it is (in the geometry's canonical order).
#[derive(Component, Clone, Debug, PartialEq, Eq, Reflect)]
pub struct TileCollider {
    /// The collision class.
    pub class: String,
    /// The polygon (polylines, trimesh) or piece (rects, convex), in order.
    pub index: usize,
}

/// Spawns and rebuilds the colliders of every [`TileColliders`].
pub struct TilepolyPlugin;

impl Plugin for TilepolyPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(PreUpdate, (rebuild, live::update_live));
        #[cfg(feature = "formats")]
        asset::register(app);
    }
}

/// Rebuilds the colliders of every [`TileColliders`] added or changed since
/// the last run: the old children tagged [`TileCollider`] go, new ones come.
fn rebuild(
    mut commands: Commands,
    maps: Query<(Entity, &TileColliders, Option<&Children>), Changed<TileColliders>>,
    tagged: Query<(), With<TileCollider>>,
) {
    for (entity, map, children) in &maps {
        for &child in children.into_iter().flatten() {
            if tagged.contains(child) {
                commands.entity(child).despawn();
            }
        }
        #[cfg(feature = "avian")]
        {
            let colliders = avian::colliders(map);
            commands
                .entity(entity)
                .insert_if_new(avian2d::prelude::RigidBody::Static)
                .with_children(|parent| {
                    for (tag, collider, at) in colliders {
                        parent.spawn((tag, collider, Transform::from_translation(at.extend(0.0))));
                    }
                });
        }
        #[cfg(not(feature = "avian"))]
        let _ = (entity, map);
    }
}

#[cfg(feature = "avian")]
/// Colliders for avian2d.
pub mod avian {
    use super::{TileCollider, TileColliders, TileShape};
    use avian2d::prelude::Collider;
    use bevy::math::Vec2;
    use tilepoly::{Geometry, Point};

    /// Every collider of `map`, tagged, with its place relative to the map
    /// entity: one per polygon (polylines, trimesh) or piece (rects, convex).
    /// Pieces that avian refuses (none that tilepoly makes, but a tile size
    /// of 0 would squash them) are left out with a warning.
    pub fn colliders(map: &TileColliders) -> Vec<(TileCollider, Collider, Vec2)> {
        let mut out = Vec::new();
        for ((name, geometry), (_, grid)) in map.geometry().iter().zip(&map.classes) {
            let t = map.lattice(grid);
            let world = |ring: &[Point]| -> Vec<Vec2> {
                t.ring_order(ring)
                    .map(|p| Vec2::from_array(t.apply_f32(p)))
                    .collect()
            };
            let tag = |index| TileCollider {
                class: name.clone(),
                index,
            };
            match (map.shape, geometry) {
                (TileShape::Polylines, g) => {
                    for (i, shape) in g.shapes().enumerate() {
                        let mut vertices = Vec::new();
                        let mut indices = Vec::new();
                        for ring in shape.rings() {
                            let (start, n) = (vertices.len() as u32, ring.len() as u32);
                            vertices.extend(world(ring));
                            indices.extend((0..n).map(|k| [start + k, start + (k + 1) % n]));
                        }
                        out.push((
                            tag(i),
                            Collider::polyline(vertices, Some(indices)),
                            Vec2::ZERO,
                        ));
                    }
                }
                (TileShape::Trimesh, Geometry::Outlines(o)) => {
                    for (i, mesh) in o.meshes().iter().enumerate() {
                        let vertices = mesh
                            .vertices
                            .iter()
                            .map(|&p| Vec2::from_array(t.apply_f32(p)))
                            .collect();
                        // Counterclockwise in the lattice, so clockwise once y is flipped.
                        let indices = mesh.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
                        match Collider::try_trimesh(vertices, indices) {
                            Ok(c) => out.push((tag(i), c, Vec2::ZERO)),
                            Err(e) => {
                                bevy::log::warn!("tilepoly: class '{name}', polygon {i}: {e:?}")
                            }
                        }
                    }
                }
                (TileShape::Rects | TileShape::FloorSafeRects, g) => {
                    for (i, ring) in g.rings().enumerate() {
                        let pts = world(ring);
                        let (lo, hi) = pts.iter().fold(
                            (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
                            |(lo, hi), &p| (lo.min(p), hi.max(p)),
                        );
                        let size = hi - lo;
                        let centre = lo + size * 0.5;
                        out.push((tag(i), Collider::rectangle(size.x, size.y), centre));
                    }
                }
                (_, g) => {
                    for (i, ring) in g.rings().enumerate() {
                        match Collider::convex_polyline(world(ring)) {
                            Some(c) => out.push((tag(i), c, Vec2::ZERO)),
                            None => bevy::log::warn!(
                                "tilepoly: class '{name}', piece {i}: not a convex polygon in f32"
                            ),
                        }
                    }
                }
            }
        }
        out
    }
}
