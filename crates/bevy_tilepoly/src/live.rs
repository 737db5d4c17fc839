//! Live tile maps in Bevy: edit cells of a [`LiveTileColliders`] and the
//! plugin replaces only the colliders an update changed (`docs/live.md`).

use bevy::prelude::*;
use std::collections::BTreeMap;
use tilepoly::{
    ChunkColliders, GridError, LiveMap, LiveOptions, Point, Polygon, PolygonId,
    Transform as Lattice,
};

/// Which collider of a live map an entity is: a whole polygon, or a chunk's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Reflect)]
pub enum LiveKey {
    /// A live polygon ([`tilepoly::Colliders::Polygons`]), by its stable id.
    Polygon(u64),
    /// A chunk's colliders, by column and row.
    Chunk(u32, u32),
}

/// On each collider spawned for a [`LiveTileColliders`]: its class and key.
#[derive(Component, Clone, Debug, PartialEq, Eq, Reflect)]
pub struct LiveTileCollider {
    /// The collision class.
    pub class: String,
    /// Which polygon or chunk.
    pub key: LiveKey,
}

/// A tile map you edit while the game runs: per class a [`LiveMap`]. Each
/// frame, [`TilepolyPlugin`](crate::TilepolyPlugin) updates the maps with
/// edits and despawns and spawns only the colliders that changed (children
/// tagged [`LiveTileCollider`]); polygons no edit touched keep their entity.
///
/// For bodies that slide, keep whole polygons ([`tilepoly::Colliders::Polygons`],
/// the default): avian2d's polylines are two-sided, and a ball rolling over
/// per-chunk chains bumps where one chunk's chain ends and the next begins
/// (measured: 45 spikes over 5 chunk borders at 8 m/s, and as many with the
/// chains overlapping by a tile), which Rapier's oriented polylines do not
/// (`docs/live.md`). Chunked colliders suit ground nothing slides along.
///
/// # Examples
///
/// ```
/// use bevy::prelude::*;
/// use bevy_tilepoly::{LiveTileCollider, LiveTileColliders, TilepolyPlugin};
/// use tilepoly::{Colliders, Grid, LiveOptions};
///
/// let mut app = App::new();
/// app.add_plugins((MinimalPlugins, TransformPlugin, TilepolyPlugin));
/// let grid = Grid::from_fn(64, 4, |_, y| y == 3).unwrap();
/// let opts = LiveOptions::default().with_colliders(Colliders::ChunkChains).with_chunk_size(16);
/// let map = app.world_mut().spawn((LiveTileColliders::new(grid, &opts), Transform::default())).id();
/// app.update();
/// let count = |app: &mut App| app.world_mut().query::<&LiveTileCollider>().iter(app.world()).count();
/// assert_eq!(count(&mut app), 4); // one per chunk
/// app.world_mut().get_mut::<LiveTileColliders>(map).unwrap().set("solid", 20, 3, false).unwrap();
/// app.update();
/// assert_eq!(count(&mut app), 4); // chunk (1, 0) replaced, the others kept
/// ```
#[derive(Component, Debug)]
pub struct LiveTileColliders {
    /// World size of one tile. Default: 1 × 1.
    pub tile_size: Vec2,
    /// Tile coordinates of the grids' cell (0, 0). Default: (0, 0).
    pub origin: (i64, i64),
    classes: Vec<(String, LiveMap)>,
    spawned: BTreeMap<(usize, LiveKey), Vec<Entity>>,
    started: bool,
}

impl LiveTileColliders {
    /// One class, `solid`, of these cells.
    pub fn new(grid: tilepoly::Grid, options: &LiveOptions) -> LiveTileColliders {
        LiveTileColliders::with_classes(vec![("solid".into(), grid)], options)
    }

    /// These classes, each its own live map.
    pub fn with_classes(
        classes: Vec<(String, tilepoly::Grid)>,
        options: &LiveOptions,
    ) -> LiveTileColliders {
        LiveTileColliders {
            tile_size: Vec2::ONE,
            origin: (0, 0),
            classes: classes
                .into_iter()
                .map(|(n, g)| (n, LiveMap::new(g, options)))
                .collect(),
            spawned: BTreeMap::new(),
            started: false,
        }
    }

    /// Sets [`LiveTileColliders::tile_size`].
    pub fn with_tile_size(mut self, tile_size: Vec2) -> Self {
        self.tile_size = tile_size;
        self
    }

    /// Sets cell (x, y) of class `class` (the colliders follow next frame).
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] outside the grid; an unknown class is
    /// out of bounds of nothing, so it errs as cell (x, y) of a 0 × 0 grid.
    pub fn set(&mut self, class: &str, x: u32, y: u32, solid: bool) -> Result<(), GridError> {
        match self.live_mut(class) {
            Some(live) => live.set(x, y, solid),
            None => Err(GridError::OutOfBounds {
                x,
                y,
                width: 0,
                height: 0,
            }),
        }
    }

    /// The live map of class `name`.
    pub fn live(&self, name: &str) -> Option<&LiveMap> {
        self.classes.iter().find(|(n, _)| n == name).map(|(_, l)| l)
    }

    /// The live map of class `name`, to edit (the colliders follow next frame).
    pub fn live_mut(&mut self, name: &str) -> Option<&mut LiveMap> {
        self.classes
            .iter_mut()
            .find(|(n, _)| n == name)
            .map(|(_, l)| l)
    }

    /// The entities of one polygon's or chunk's colliders.
    pub fn entities(&self, class: &str, key: LiveKey) -> &[Entity] {
        let Some(i) = self.classes.iter().position(|(n, _)| n == class) else {
            return &[];
        };
        self.spawned.get(&(i, key)).map_or(&[], Vec::as_slice)
    }

    fn lattice(&self, live: &LiveMap) -> Lattice {
        Lattice::default()
            .for_map(self.origin, live.grid().height())
            .with_tile_size(self.tile_size.x as f64, self.tile_size.y as f64)
            .with_y_up()
    }
}

/// Each frame: for every live map with edits (or not yet spawned), update
/// it and replace the colliders that changed.
pub(crate) fn update_live(
    mut commands: Commands,
    mut maps: Query<(Entity, &mut LiveTileColliders)>,
) {
    for (entity, mut map) in &mut maps {
        let started = map.started;
        if started && !map.classes.iter().any(|(_, l)| l.has_pending()) {
            continue;
        }
        let map = &mut *map;
        map.started = true;
        for i in 0..map.classes.len() {
            let changes = if started {
                map.classes[i].1.update()
            } else {
                map.classes[i].1.snapshot()
            };
            let t = map.lattice(&map.classes[i].1);
            let class = map.classes[i].0.clone();
            let mut gone: Vec<LiveKey> = changes
                .removed
                .iter()
                .map(|id| LiveKey::Polygon(id.get()))
                .collect();
            gone.extend(
                changes
                    .chunks()
                    .map(|c| LiveKey::Chunk(c.chunk.0, c.chunk.1)),
            );
            for key in gone {
                for e in map.spawned.remove(&(i, key)).unwrap_or_default() {
                    commands.entity(e).despawn();
                }
            }
            let mut new: Vec<(LiveKey, Vec<ColliderAt>)> = Vec::new();
            for (id, p) in &changes.added {
                new.push((LiveKey::Polygon(PolygonId::get(*id)), polygon(p, &t)));
            }
            for c in changes.chunks() {
                new.push((LiveKey::Chunk(c.chunk.0, c.chunk.1), chunk(&c, &t)));
            }
            for (key, colliders) in new {
                if colliders.is_empty() {
                    continue;
                }
                let mut ids = Vec::new();
                commands.entity(entity).with_children(|parent| {
                    for c in colliders {
                        ids.push(spawn(parent, &class, key, c));
                    }
                });
                map.spawned.insert((i, key), ids);
            }
        }
        #[cfg(feature = "avian")]
        commands
            .entity(entity)
            .insert_if_new(avian2d::prelude::RigidBody::Static);
    }
}

/// A collider to spawn: its shape in world points and where.
enum ColliderAt {
    /// Polyline vertices and segments.
    Polyline(Vec<Vec2>, Vec<[u32; 2]>),
    /// A rectangle: centre and size.
    Rect(Vec2, Vec2),
    /// A convex polygon.
    Convex(Vec<Vec2>),
}

fn world(t: &Lattice, ring: &[Point]) -> Vec<Vec2> {
    t.ring_order(ring)
        .map(|p| Vec2::from_array(t.apply_f32(p)))
        .collect()
}

fn polygon(p: &Polygon, t: &Lattice) -> Vec<ColliderAt> {
    let (mut v, mut idx) = (Vec::new(), Vec::new());
    for ring in std::iter::once(&p.outer).chain(&p.holes) {
        let (start, n) = (v.len() as u32, ring.len() as u32);
        v.extend(world(t, ring));
        idx.extend((0..n).map(|k| [start + k, start + (k + 1) % n]));
    }
    vec![ColliderAt::Polyline(v, idx)]
}

fn chunk(c: &ChunkColliders<'_>, t: &Lattice) -> Vec<ColliderAt> {
    let mut out = Vec::new();
    if c.chains().len() > 0 {
        let (mut v, mut idx) = (Vec::new(), Vec::new());
        for chain in c.chains() {
            let (start, n) = (v.len() as u32, chain.points.len() as u32);
            v.extend(
                chain
                    .to_world(t)
                    .into_iter()
                    .map(|[x, y]| Vec2::new(x as f32, y as f32)),
            );
            let edges = if chain.closed { n } else { n - 1 };
            idx.extend((0..edges).map(|k| [start + k, start + (k + 1) % n]));
        }
        out.push(ColliderAt::Polyline(v, idx));
    }
    for ring in c.pieces() {
        let pts = world(t, ring);
        let n = ring.len();
        let axis = n == 4
            && (0..n).all(|k| ring[k].x == ring[(k + 1) % n].x || ring[k].y == ring[(k + 1) % n].y);
        if axis {
            let (lo, hi) = pts.iter().fold(
                (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            );
            out.push(ColliderAt::Rect(lo + (hi - lo) * 0.5, hi - lo));
        } else {
            out.push(ColliderAt::Convex(pts));
        }
    }
    out
}

#[cfg(feature = "avian")]
fn spawn(
    parent: &mut ChildSpawnerCommands<'_>,
    class: &str,
    key: LiveKey,
    c: ColliderAt,
) -> Entity {
    use avian2d::prelude::Collider;
    let tag = LiveTileCollider {
        class: class.to_string(),
        key,
    };
    let (collider, at) = match c {
        ColliderAt::Polyline(v, idx) => (Collider::polyline(v, Some(idx)), Vec2::ZERO),
        ColliderAt::Rect(centre, size) => (Collider::rectangle(size.x, size.y), centre),
        ColliderAt::Convex(pts) => match Collider::convex_polyline(pts) {
            Some(c) => (c, Vec2::ZERO),
            None => {
                bevy::log::warn!(
                    "tilepoly: class '{class}', {key:?}: a piece is not convex in f32"
                );
                return parent.spawn((tag, Transform::default())).id();
            }
        },
    };
    parent
        .spawn((tag, collider, Transform::from_translation(at.extend(0.0))))
        .id()
}

#[cfg(not(feature = "avian"))]
fn spawn(
    parent: &mut ChildSpawnerCommands<'_>,
    class: &str,
    key: LiveKey,
    _: ColliderAt,
) -> Entity {
    let tag = LiveTileCollider {
        class: class.to_string(),
        key,
    };
    parent.spawn((tag, Transform::default())).id()
}
