//! Rapier colliders kept in step with a [`LiveMap`]: only what an update
//! changed is removed and inserted (`docs/live.md`).

use crate::{Error, RapierOptions, World};
use rapier2d::geometry::{ColliderBuilder, ColliderHandle};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::shape::PolylineFlags;
use rapier2d::pipeline::PhysicsWorld;
use rapier2d::prelude::SharedShape;
use std::collections::BTreeMap;
use tilepoly::{Changes, ChunkColliders, LiveMap, Polygon, PolygonId, Transform};

/// The colliders of one live polygon: one polyline of its outer ring and
/// holes (oriented unless [`RapierOptions::shape`] is
/// [`ColliderShape::Polylines`](crate::ColliderShape::Polylines)).
///
/// # Errors
///
/// [`Error::NotFinite`] if the transform overflows `f32`.
pub fn polygon_collider(
    polygon: &Polygon,
    transform: &Transform,
    options: &RapierOptions,
) -> Result<ColliderBuilder, Error> {
    let rings = std::iter::once(&polygon.outer)
        .chain(&polygon.holes)
        .map(Vec::as_slice);
    let c = World(*transform).polyline(0, rings, flags(options))?;
    Ok(finish(c, options))
}

/// The colliders of one chunk ([`tilepoly::Colliders::ChunkChains`]: one polyline of
/// all its chains, open ones left open; [`tilepoly::Colliders::ChunkPieces`]: one
/// cuboid per rect or slab, one convex polygon per convex piece or
/// triangle, or one compound of them with [`RapierOptions::compound`]).
/// An empty chunk has none.
///
/// # Errors
///
/// [`Error::NotFinite`] if the transform overflows `f32`, [`Error::Convex`]
/// if Rapier refuses a piece.
pub fn chunk_colliders(
    chunk: &ChunkColliders<'_>,
    transform: &Transform,
    options: &RapierOptions,
) -> Result<Vec<ColliderBuilder>, Error> {
    let world = World(*transform);
    let mut out = Vec::new();
    if chunk.chains().len() > 0 {
        let mut vertices: Vec<Vector> = Vec::new();
        let mut indices = Vec::new();
        for chain in chunk.chains() {
            let start = vertices.len() as u32;
            let n = chain.points.len() as u32;
            let mut pts: Vec<Vector> = chain
                .points
                .iter()
                .map(|&p| {
                    let [x, y] = world.0.apply_f32(p);
                    Vector::new(x, y)
                })
                .collect();
            if pts.iter().any(|v| !v.is_finite()) {
                return Err(Error::NotFinite { shape: 0 });
            }
            // Solid on the left in the lattice; mirrored worlds flip it.
            if world.flips() {
                pts.reverse();
            }
            vertices.extend(pts);
            let edges = if chain.closed { n } else { n - 1 };
            indices.extend((0..edges).map(|k| [start + k, start + (k + 1) % n]));
        }
        out.push(ColliderBuilder::polyline_with_flags(
            vertices,
            Some(indices),
            flags(options),
        ));
    }
    if chunk.pieces().len() > 0 {
        let mut pieces: Vec<(Pose, SharedShape)> = Vec::new();
        for (i, ring) in chunk.pieces().enumerate() {
            // Rectangles become cuboids, anything else a convex polygon.
            let n = ring.len();
            let rect = n == 4
                && (0..n).all(|k| {
                    let (a, b) = (ring[k], ring[(k + 1) % n]);
                    a.x == b.x || a.y == b.y
                });
            let shape = if rect {
                crate::ColliderShape::Rects
            } else {
                crate::ColliderShape::Convex
            };
            pieces.push(world.piece(i, ring, shape)?);
        }
        if options.compound {
            out.push(ColliderBuilder::compound(pieces));
        } else {
            out.extend(
                pieces
                    .into_iter()
                    .map(|(pose, s)| ColliderBuilder::new(s).position(pose)),
            );
        }
    }
    Ok(out.into_iter().map(|c| finish(c, options)).collect())
}

fn flags(options: &RapierOptions) -> PolylineFlags {
    if options.shape == crate::ColliderShape::Polylines {
        PolylineFlags::empty()
    } else {
        PolylineFlags::ORIENTED
    }
}

fn finish(c: ColliderBuilder, options: &RapierOptions) -> ColliderBuilder {
    c.friction(options.friction)
        .restitution(options.restitution)
}

/// A [`LiveMap`]'s colliders in a Rapier [`PhysicsWorld`], rebuilt only
/// where an update changed something.
///
/// # Examples
///
/// ```
/// use rapier2d::prelude::*;
/// use tilepoly::{Colliders, Grid, LiveMap, LiveOptions, Transform};
/// use tilepoly_rapier::{LiveColliders, RapierOptions};
///
/// let grid = Grid::from_fn(64, 4, |_, y| y == 3)?;
/// let opts = LiveOptions::default().with_colliders(Colliders::ChunkChains).with_chunk_size(16);
/// let mut live = LiveMap::new(grid, &opts);
/// let mut world = PhysicsWorld::default();
/// let t = Transform::for_grid(live.grid()).with_y_up();
/// let mut colliders = LiveColliders::new(&live, &t, &RapierOptions::default(), &mut world)?;
/// assert_eq!(world.colliders.len(), 4); // one per chunk
/// live.set(20, 3, false)?; // dig through the floor in the second chunk
/// colliders.apply(&live.update(), &mut world)?;
/// assert_eq!(world.colliders.len(), 4); // that chunk's collider replaced
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct LiveColliders {
    transform: Transform,
    options: RapierOptions,
    polygons: BTreeMap<PolygonId, ColliderHandle>,
    chunks: BTreeMap<(u32, u32), Vec<ColliderHandle>>,
}

impl LiveColliders {
    /// Inserts `live`'s colliders (as of its last update) into `world`, in
    /// world units by `transform` (its extent, or the map's own).
    ///
    /// # Errors
    ///
    /// As [`polygon_collider`] and [`chunk_colliders`]; nothing is inserted then.
    pub fn new(
        live: &LiveMap,
        transform: &Transform,
        options: &RapierOptions,
        world: &mut PhysicsWorld,
    ) -> Result<LiveColliders, Error> {
        let transform = transform.or_extent((0, 0), live.grid().height());
        let mut out = LiveColliders {
            transform,
            options: *options,
            polygons: BTreeMap::new(),
            chunks: BTreeMap::new(),
        };
        out.apply(&live.snapshot(), world)?;
        Ok(out)
    }

    /// Applies one update's changes: removes the colliders of removed
    /// polygons and rebuilt chunks, inserts the new ones.
    ///
    /// # Errors
    ///
    /// As [`polygon_collider`] and [`chunk_colliders`]; nothing changes then.
    pub fn apply(&mut self, changes: &Changes, world: &mut PhysicsWorld) -> Result<(), Error> {
        // Build everything first, so an error leaves the world as it was.
        let added: Vec<(PolygonId, ColliderBuilder)> = changes
            .added
            .iter()
            .map(|(id, p)| Ok((*id, polygon_collider(p, &self.transform, &self.options)?)))
            .collect::<Result<_, Error>>()?;
        let chunks: Vec<((u32, u32), Vec<ColliderBuilder>)> = changes
            .chunks()
            .map(|c| {
                Ok((
                    c.chunk,
                    chunk_colliders(&c, &self.transform, &self.options)?,
                ))
            })
            .collect::<Result<_, Error>>()?;
        let w = world;
        let mut remove = |h: ColliderHandle| {
            w.colliders
                .remove(h, &mut w.islands, &mut w.bodies, &mut w.soft_bodies, true);
        };
        for id in &changes.removed {
            if let Some(h) = self.polygons.remove(id) {
                remove(h);
            }
        }
        for (key, _) in &chunks {
            for h in self.chunks.remove(key).unwrap_or_default() {
                remove(h);
            }
        }
        for (id, c) in added {
            self.polygons.insert(id, w.colliders.insert(c));
        }
        for (key, cs) in chunks {
            if !cs.is_empty() {
                let handles = cs.into_iter().map(|c| w.colliders.insert(c)).collect();
                self.chunks.insert(key, handles);
            }
        }
        Ok(())
    }

    /// The collider of live polygon `id`.
    pub fn polygon(&self, id: PolygonId) -> Option<ColliderHandle> {
        self.polygons.get(&id).copied()
    }

    /// The colliders of chunk (column, row).
    pub fn chunk(&self, chunk: (u32, u32)) -> &[ColliderHandle] {
        self.chunks.get(&chunk).map_or(&[], Vec::as_slice)
    }
}
