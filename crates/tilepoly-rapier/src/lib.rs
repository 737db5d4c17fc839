//! Rapier 2D colliders from tile maps, by [tilepoly](tilepoly): exact
//! geometry, in world units, y up, wound the way Rapier wants, snag-free by
//! default.
//!
//! [`grid_colliders`] takes a [`Grid`] (one world unit per tile, y up, the
//! grid's bottom edge at y = 0: row r spans y = H − r − 1 … H − r);
//! [`colliders`] takes a [`Geometry`] you built and the [`Transform`] to
//! world units. Both give [`ColliderBuilder`]s to insert into a
//! [`ColliderSet`](rapier2d::geometry::ColliderSet), one per polygon or
//! piece (or one compound, [`RapierOptions::compound`]).
//!
//! Which shape ([`ColliderShape`]), measured in rapier 0.36 (60 Hz, friction
//! 0; `examples/scenes.rs` prints the table, `tests/physics.rs` asserts the
//! default and floor-safe rows):
//!
//! | shape | ball, capsule, box sliding 80 m over a floor | box pushed over 4 steps down |
//! |---|---|---|
//! | [`OrientedPolylines`](ColliderShape::OrientedPolylines) (default) | 0 bumps | passes, 0 bumps |
//! | [`FloorSafeRects`](ColliderShape::FloorSafeRects) | 0 bumps | passes, 0 bumps |
//! | [`Trimesh`](ColliderShape::Trimesh) | 0 bumps | passes, 26 bumps (landing after each step) |
//! | [`Polylines`](ColliderShape::Polylines), [`Rects`](ColliderShape::Rects), [`Convex`](ColliderShape::Convex) | 0 bumps | passes, 0 bumps |
//! | one cuboid per tile (what this crate replaces) | about 155 bumps and 39 m lost (ball, capsule); the box stops | stuck at the first seam |
//!
//! `Rects` and `Convex` have seams that can end on a floor; rapier 0.36 did
//! not bump on them in these scenes, but nothing promises that, and
//! `FloorSafeRects` has no such seams at all.
//!
//! # Examples
//!
//! ```
//! use rapier2d::prelude::*;
//! use tilepoly::Grid;
//! use tilepoly_rapier::{grid_colliders, RapierOptions};
//!
//! // A floor 10 tiles wide with a wall at each end.
//! let grid = Grid::from_fn(10, 3, |x, y| y == 2 || x == 0 || x == 9)?;
//! let mut set = ColliderSet::new();
//! for collider in grid_colliders(&grid, &RapierOptions::default())? {
//!     set.insert(collider);
//! }
//! assert_eq!(set.len(), 1); // one polygon, one oriented polyline
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod live;

pub use live::{chunk_colliders, polygon_collider, LiveColliders};

use rapier2d::geometry::{ColliderBuilder, SharedShape, TriMeshBuilderError};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::shape::PolylineFlags;
use tilepoly::{build, BuildOptions, Connectivity, Geometry, Grid, Mode, Point, Transform};

/// Which colliders to make.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ColliderShape {
    /// One one-sided polyline per polygon: its outer ring and holes as closed
    /// loops, solid on the left (parry's `PolylineFlags::ORIENTED`), so
    /// contacts push only out of the solid. No seams anywhere: nothing snags.
    #[default]
    OrientedPolylines,
    /// One triangle mesh per polygon (constrained Delaunay, shared vertices).
    Trimesh,
    /// As [`ColliderShape::OrientedPolylines`], two-sided: contacts may push
    /// from either side of an edge.
    Polylines,
    /// The fewest axis-aligned rectangles, one cuboid each. Seams between
    /// them can end on a floor (see the crate docs' table).
    Rects,
    /// Convex pieces of at most [`RapierOptions::max_vertices`] corners, one
    /// convex polygon each. Seams can reach a floor, as with `Rects`.
    Convex,
    /// Floor-safe rectangles ([`Mode::Slabs`]): no seam ends on a floor, so
    /// nothing bumps there; closed shapes for engines that want them.
    FloorSafeRects,
}

impl ColliderShape {
    /// The geometry mode it is made from.
    pub fn mode(self) -> Mode {
        match self {
            ColliderShape::OrientedPolylines
            | ColliderShape::Polylines
            | ColliderShape::Trimesh => Mode::Outlines,
            ColliderShape::Rects => Mode::Rects,
            ColliderShape::Convex => Mode::Convex,
            ColliderShape::FloorSafeRects => Mode::Slabs,
        }
    }

    /// Whether colliders of this shape can be made from geometry of `mode`.
    fn accepts(self, mode: Mode) -> bool {
        match self {
            ColliderShape::OrientedPolylines | ColliderShape::Polylines => {
                matches!(mode, Mode::Outlines | Mode::Bridged)
            }
            ColliderShape::Convex => matches!(mode, Mode::Convex | Mode::Triangles),
            shape => mode == shape.mode(),
        }
    }
}

/// Options of [`colliders`] and [`grid_colliders`].
///
/// # Examples
///
/// ```
/// use tilepoly_rapier::{ColliderShape, RapierOptions};
/// let opts = RapierOptions::default()
///     .with_shape(ColliderShape::FloorSafeRects)
///     .with_friction(0.0)
///     .with_compound(true);
/// assert_eq!(opts.shape, ColliderShape::FloorSafeRects);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct RapierOptions {
    /// Which colliders. Default: [`ColliderShape::OrientedPolylines`].
    pub shape: ColliderShape,
    /// Friction of every collider. Default: 0.5 (Rapier's).
    pub friction: f32,
    /// Restitution of every collider. Default: 0.
    pub restitution: f32,
    /// [`grid_colliders`]: which cells form one polygon. Default: 4.
    pub connectivity: Connectivity,
    /// [`ColliderShape::Convex`] from a grid: the most corners a piece may
    /// have (at least 3). Default: 8.
    pub max_vertices: usize,
    /// Piece shapes (rects, convex, floor-safe rects): one compound collider
    /// holding every piece, instead of one collider per piece. Default: false.
    pub compound: bool,
}

impl Default for RapierOptions {
    fn default() -> Self {
        RapierOptions {
            shape: ColliderShape::OrientedPolylines,
            friction: 0.5,
            restitution: 0.0,
            connectivity: Connectivity::Four,
            max_vertices: 8,
            compound: false,
        }
    }
}

impl RapierOptions {
    /// Sets [`RapierOptions::shape`].
    pub fn with_shape(mut self, shape: ColliderShape) -> Self {
        self.shape = shape;
        self
    }

    /// Sets [`RapierOptions::friction`].
    pub fn with_friction(mut self, friction: f32) -> Self {
        self.friction = friction;
        self
    }

    /// Sets [`RapierOptions::restitution`].
    pub fn with_restitution(mut self, restitution: f32) -> Self {
        self.restitution = restitution;
        self
    }

    /// Sets [`RapierOptions::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }

    /// Sets [`RapierOptions::max_vertices`].
    pub fn with_max_vertices(mut self, max_vertices: usize) -> Self {
        self.max_vertices = max_vertices;
        self
    }

    /// Sets [`RapierOptions::compound`].
    pub fn with_compound(mut self, compound: bool) -> Self {
        self.compound = compound;
        self
    }

    /// What [`grid_colliders`] builds.
    fn build_options(&self) -> BuildOptions {
        BuildOptions::default()
            .with_mode(self.shape.mode())
            .with_connectivity(self.connectivity)
            .with_max_vertices(self.max_vertices)
    }
}

/// Why colliders could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The geometry's mode does not give that shape (e.g. rects asked of outlines).
    #[error("{shape:?} colliders are made from {} geometry, not {mode}", shape.mode())]
    ShapeMismatch {
        /// The shape asked for.
        shape: ColliderShape,
        /// The geometry's mode.
        mode: Mode,
    },
    /// Rapier refused a polygon's triangle mesh.
    #[error("polygon {polygon}: rapier refused its triangle mesh: {source}")]
    Trimesh {
        /// The polygon, in the geometry's order.
        polygon: usize,
        /// Rapier's reason.
        #[source]
        source: TriMeshBuilderError,
    },
    /// Rapier refused a convex piece (degenerate in `f32`, e.g. under a
    /// transform that squashes it).
    #[error("piece {piece}: rapier refused it as a convex polygon ({vertices} vertices)")]
    Convex {
        /// The piece, in the geometry's order.
        piece: usize,
        /// Its vertex count.
        vertices: usize,
    },
    /// A world coordinate is not finite (the transform overflows `f32`).
    #[error("shape {shape}: a world coordinate is not finite in f32 (check the transform)")]
    NotFinite {
        /// The polygon or piece.
        shape: usize,
    },
}

/// Colliders for the solid cells of `grid`: one world unit per tile, y up,
/// the grid's bottom edge at y = 0 (row r spans y = H − r − 1 … H − r).
///
/// # Errors
///
/// As [`colliders`].
pub fn grid_colliders(grid: &Grid, options: &RapierOptions) -> Result<Vec<ColliderBuilder>, Error> {
    let geometry = build(grid, &options.build_options());
    colliders(&geometry, &Transform::for_grid(grid).with_y_up(), options)
}

/// Colliders for `geometry` in world units by `transform`, of
/// `options.shape`: polylines from outlines (or bridged rings), triangle
/// meshes from outlines, cuboids from rects or slabs, convex polygons from
/// convex pieces or triangles. Whatever the transform (y up or down,
/// reversed), every ring is wound so the solid is on its left in the world,
/// as Rapier's one-sided polylines and convex polygons want.
///
/// # Errors
///
/// [`Error::ShapeMismatch`] if `options.shape` is not made from
/// `geometry.mode()`; [`Error::NotFinite`] if the transform overflows `f32`;
/// [`Error::Trimesh`] or [`Error::Convex`] if Rapier refuses a shape.
///
/// # Examples
///
/// ```
/// use tilepoly::{build, BuildOptions, Grid, Mode, Transform};
/// use tilepoly_rapier::{colliders, ColliderShape, RapierOptions};
///
/// let grid = Grid::from_fn(4, 2, |x, y| y == 1 || x == 0)?;
/// let slabs = build(&grid, &BuildOptions::default().with_mode(Mode::Slabs));
/// let pixels = Transform::for_grid(&grid).with_tile_size(16.0, 16.0).with_y_up();
/// let opts = RapierOptions::default().with_shape(ColliderShape::FloorSafeRects);
/// assert_eq!(colliders(&slabs, &pixels, &opts)?.len(), 2);
/// // Rects asked of outlines: a typed error, not a panic.
/// let outlines = build(&grid, &BuildOptions::default());
/// assert!(colliders(&outlines, &pixels, &opts.with_shape(ColliderShape::Rects)).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn colliders(
    geometry: &Geometry,
    transform: &Transform,
    options: &RapierOptions,
) -> Result<Vec<ColliderBuilder>, Error> {
    let (shape, mode) = (options.shape, geometry.mode());
    if !shape.accepts(mode) {
        return Err(Error::ShapeMismatch { shape, mode });
    }
    let t = transform.or_extent((0, 0), geometry.size().1);
    let world = World(t);
    let out = match shape {
        ColliderShape::OrientedPolylines | ColliderShape::Polylines => {
            let flags = if shape == ColliderShape::OrientedPolylines {
                PolylineFlags::ORIENTED
            } else {
                PolylineFlags::empty()
            };
            geometry
                .shapes()
                .enumerate()
                .map(|(i, s)| world.polyline(i, s.rings(), flags))
                .collect::<Result<_, _>>()?
        }
        ColliderShape::Trimesh => {
            let Geometry::Outlines(outlines) = geometry else {
                unreachable!("accepts() lets only outlines through")
            };
            outlines
                .meshes()
                .iter()
                .enumerate()
                .map(|(i, m)| world.trimesh(i, m.vertices, m.triangles))
                .collect::<Result<_, _>>()?
        }
        ColliderShape::Rects | ColliderShape::FloorSafeRects | ColliderShape::Convex => {
            let pieces: Vec<(Pose, SharedShape)> = geometry
                .rings()
                .enumerate()
                .map(|(i, ring)| world.piece(i, ring, shape))
                .collect::<Result<_, _>>()?;
            if options.compound {
                if pieces.is_empty() {
                    Vec::new()
                } else {
                    vec![ColliderBuilder::compound(pieces)]
                }
            } else {
                pieces
                    .into_iter()
                    .map(|(pose, s)| ColliderBuilder::new(s).position(pose))
                    .collect()
            }
        }
    };
    Ok(out
        .into_iter()
        .map(|c| {
            c.friction(options.friction)
                .restitution(options.restitution)
        })
        .collect())
}

/// Lattice → world in `f32`, with the winding Rapier wants.
struct World(Transform);

impl World {
    /// A ring in world units, wound with the solid on its left in the world
    /// (counterclockwise outer rings), whatever the transform's mirroring.
    fn ring(&self, shape: usize, ring: &[Point]) -> Result<Vec<Vector>, Error> {
        let mut out: Vec<Vector> = self
            .0
            .ring_order(ring)
            .map(|p| {
                let [x, y] = self.0.apply_f32(p);
                Vector::new(x, y)
            })
            .collect();
        if out.iter().any(|v| !v.is_finite()) {
            return Err(Error::NotFinite { shape });
        }
        // The lattice ring has the solid on its left; a transform that mirrors
        // once more than it reverses (a negative tile size, `reverse`) flips it.
        if self.mirrors() {
            out.reverse();
        }
        Ok(out)
    }

    /// Whether lattice → world mirrors the plane (y up, or a negative tile size).
    fn flips(&self) -> bool {
        let t = &self.0;
        (t.y_up != (t.tile_height < 0.0)) != (t.tile_width < 0.0)
    }

    /// Whether rings come out of [`Transform::ring_order`] with the solid on
    /// their right in the world: the plane is mirrored, or the ring reversed, not both.
    fn mirrors(&self) -> bool {
        self.flips() != self.0.reverses()
    }

    /// One polyline of closed loops: the outer ring and the holes.
    fn polyline<'a>(
        &self,
        i: usize,
        rings: impl Iterator<Item = &'a [Point]>,
        flags: PolylineFlags,
    ) -> Result<ColliderBuilder, Error> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        for ring in rings {
            let start = vertices.len() as u32;
            let n = ring.len() as u32;
            vertices.extend(self.ring(i, ring)?);
            indices.extend((0..n).map(|k| [start + k, start + (k + 1) % n]));
        }
        Ok(ColliderBuilder::polyline_with_flags(
            vertices,
            Some(indices),
            flags,
        ))
    }

    /// One triangle mesh, its triangles wound like its rings.
    fn trimesh(
        &self,
        polygon: usize,
        vertices: &[Point],
        triangles: &[[u32; 3]],
    ) -> Result<ColliderBuilder, Error> {
        let mut world = Vec::with_capacity(vertices.len());
        for &p in vertices {
            let [x, y] = self.0.apply_f32(p);
            if !(x.is_finite() && y.is_finite()) {
                return Err(Error::NotFinite { shape: polygon });
            }
            world.push(Vector::new(x, y));
        }
        // Counterclockwise in the lattice; the world may mirror them.
        let flip = self.flips();
        let indices = triangles
            .iter()
            .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
            .collect();
        ColliderBuilder::trimesh(world, indices)
            .map_err(|source| Error::Trimesh { polygon, source })
    }

    /// A piece as a cuboid (rects, slabs) or a convex polygon, with its pose.
    fn piece(
        &self,
        i: usize,
        ring: &[Point],
        shape: ColliderShape,
    ) -> Result<(Pose, SharedShape), Error> {
        let points = self.ring(i, ring)?;
        if shape != ColliderShape::Convex {
            let (lo, hi) = points.iter().fold(
                (
                    Vector::splat(f32::INFINITY),
                    Vector::splat(f32::NEG_INFINITY),
                ),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            );
            let half = (hi - lo) * 0.5;
            return Ok((
                Pose::from_translation(lo + half),
                SharedShape::cuboid(half.x, half.y),
            ));
        }
        let vertices = points.len();
        SharedShape::convex_polyline(points)
            .map(|s| (Pose::IDENTITY, s))
            .ok_or(Error::Convex { piece: i, vertices })
    }
}

/// One map's colliders: per collision class, its name and colliders.
#[cfg(feature = "formats")]
pub type MapColliders = Vec<(String, Vec<ColliderBuilder>)>;

/// Why [`load_colliders`] failed.
#[cfg(feature = "formats")]
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The map could not be read.
    #[error(transparent)]
    Read(#[from] tilepoly_formats::ReadError),
    /// Its colliders could not be made.
    #[error(transparent)]
    Colliders(#[from] Error),
}

#[cfg(feature = "formats")]
/// Colliders for every class of every map of a file (Tiled, LDtk, PNG, …),
/// in the map's pixels, y up: per map, per class, its name and colliders.
///
/// # Errors
///
/// [`LoadError::Read`] from the reader, [`LoadError::Colliders`] from [`colliders`].
pub fn load_colliders(
    path: impl AsRef<std::path::Path>,
    read: &tilepoly_formats::ReadOptions,
    options: &RapierOptions,
) -> Result<Vec<MapColliders>, LoadError> {
    let loaded = tilepoly_formats::load(path, read)?;
    let mut maps = Vec::new();
    for map in &loaded.maps {
        let transform = map.transform().with_y_up();
        let mut classes = Vec::new();
        for class in &map.classes {
            let geometry = build(&class.grid, &options.build_options());
            classes.push((
                class.name.clone(),
                colliders(&geometry, &transform, options)?,
            ));
        }
        maps.push(classes);
    }
    Ok(maps)
}
