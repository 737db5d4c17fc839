//! Piece modes: the solid area as convex pieces, all starting from the same
//! [`Outlines`](crate::Outlines): [`rects`] (the fewest axis-aligned
//! rectangles), [`slabs`] (floor-safe rectangles: runs merged down),
//! [`triangles`] (constrained Delaunay) and [`convex`] (triangles merged into
//! convex pieces under a vertex cap).
//!
//! Every piece is a ring like an outer ring: solid on its left (positive
//! signed area), starting at its smallest vertex by (y, x); pieces are sorted
//! by that vertex. Pieces cover the solid cells exactly, with disjoint interiors.
//!
//! The functions here take the grid and the outlines traced from it; only
//! [`crate::build`] calls them, so the two always agree.

pub(crate) mod rects;
mod slabs;
pub(crate) mod triangulate;

pub(crate) use rects::rects;
pub(crate) use slabs::slabs;
pub(crate) use triangulate::{convex, hertel_mehlhorn, triangles};
pub use triangulate::{Mesh, Meshes};

use crate::geom::{FlatRings, Source};
use crate::{Mode, Point};

/// Pieces in one point buffer with offsets: triangles, convex pieces or
/// rectangles, made by [`crate::build`] (see [`Mode`]).
///
/// Every piece is a ring like an outer ring: solid on its left (positive
/// signed area), starting at its smallest vertex by (y, x); pieces are sorted
/// by that vertex. Pieces cover the solid cells exactly, with disjoint interiors.
///
/// # Examples
///
/// ```
/// use tilepoly::{build, BuildOptions, Geometry, Grid, Mode};
/// let grid = Grid::from_fn(2, 2, |x, y| x == 0 || y == 1)?; // an L
/// let Geometry::Pieces(rects) = build(&grid, &BuildOptions::default().with_mode(Mode::Rects)) else {
///     unreachable!("a piece mode gives pieces")
/// };
/// assert_eq!((rects.mode(), rects.num_pieces()), (Mode::Rects, 2));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pieces {
    pub(crate) flat: FlatRings,
    /// One of the piece modes.
    pub(crate) mode: Mode,
    pub(crate) source: Source,
    /// Triangles and convex pieces: per piece, the polygon (index in the
    /// outlines) it was cut from; empty for rects and slabs.
    pub(crate) polygons: Vec<u32>,
}

crate::geom::source_accessors!(Pieces, "they were cut");

impl Pieces {
    /// The piece mode that made them: [`Mode::Triangles`], [`Mode::Convex`], [`Mode::Rects`] or [`Mode::Slabs`].
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Number of pieces.
    pub fn num_pieces(&self) -> usize {
        self.flat.len()
    }

    /// Total number of vertices over all pieces.
    pub fn num_vertices(&self) -> usize {
        self.flat.points.len()
    }

    /// The polygon (its index in the outlines of the same grid and
    /// connectivity) that triangle or convex piece `i` was cut from; `None`
    /// for rects and slabs (a rect covers exactly its bounding box's cells;
    /// on a shaped map, the convex pieces of polygons with shapes do name
    /// theirs, see [`crate::build_shaped`]) and past the last piece.
    pub fn polygon_of(&self, i: usize) -> Option<usize> {
        // u32::MAX: a rectangle among the convex pieces of a shaped map.
        self.polygons
            .get(i)
            .filter(|&&p| p != u32::MAX)
            .map(|&p| p as usize)
    }

    /// Piece `i`; `None` past the last piece.
    pub fn piece(&self, i: usize) -> Option<&[Point]> {
        (i < self.flat.len()).then(|| self.flat.ring(i))
    }

    /// The pieces in order.
    pub fn pieces(&self) -> impl ExactSizeIterator<Item = &[Point]> + '_ {
        self.flat.rings()
    }

    /// All vertices, piece after piece.
    pub fn points(&self) -> &[Point] {
        &self.flat.points
    }

    /// Builds pieces from rings in `flat` (and, if not empty, the polygon
    /// each came from): each rotated to start at its smallest vertex by
    /// (y, x), then sorted by that vertex (ties by the following vertices).
    pub(crate) fn from_flat(
        mut flat: FlatRings,
        polygons: Vec<u32>,
        mode: Mode,
        source: Source,
    ) -> Pieces {
        let n = flat.len();
        for i in 0..n {
            let (a, b) = (
                flat.ring_starts[i] as usize,
                flat.ring_starts[i + 1] as usize,
            );
            let r = &mut flat.points[a..b];
            if let Some(k) = (0..r.len()).min_by_key(|&j| r[j].yx()) {
                r.rotate_left(k);
            }
        }
        let ring = |i: usize| flat.ring(i);
        // By first vertex (the sign bit flipped: shape points may be
        // negative), ties by the whole ring.
        let key = |i: usize| {
            let p = flat.points[flat.ring_starts[i] as usize];
            ((p.y as u32 ^ 1 << 31) as u64) << 32 | (p.x as u32 ^ 1 << 31) as u64
        };
        let mut order: Vec<(u64, u32)> = (0..n).map(|i| (key(i), i as u32)).collect();
        if !order.windows(2).all(|w| w[0].0 < w[1].0) {
            order.sort_unstable_by(|a, b| {
                a.0.cmp(&b.0).then_with(|| {
                    ring(a.1 as usize)
                        .iter()
                        .map(|p| p.yx())
                        .cmp(ring(b.1 as usize).iter().map(|p| p.yx()))
                })
            });
        }
        let mut out = FlatRings::empty();
        out.points.reserve(flat.points.len());
        for &(_, i) in &order {
            out.push_ring(ring(i as usize).iter().copied());
        }
        let polygons = if polygons.is_empty() {
            polygons
        } else {
            order.iter().map(|&(_, i)| polygons[i as usize]).collect()
        };
        Pieces {
            flat: out,
            mode,
            source,
            polygons,
        }
    }
}

/// `(b − a) × (c − b)`, exactly: positive where a ring turns left (towards
/// the solid, a convex corner), negative where it turns right.
pub(crate) fn turn(a: Point, b: Point, c: Point) -> i64 {
    (b.x as i64 - a.x as i64) * (c.y as i64 - b.y as i64)
        - (b.y as i64 - a.y as i64) * (c.x as i64 - b.x as i64)
}

/// Union-find: the representative of `x` in `parent`, halving the path.
pub(crate) fn root(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// A fast hash for small integer keys (Fx-style multiply and rotate).
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl std::hash::Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u32(&mut self, n: u32) {
        self.write_u64(n as u64);
    }
    fn write_i32(&mut self, n: i32) {
        self.write_u64(n as u32 as u64);
    }
    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

pub(crate) type Fast = std::hash::BuildHasherDefault<FastHasher>;
