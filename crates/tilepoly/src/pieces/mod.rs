//! Piece modes: the solid area as convex pieces, all starting from the same
//! [`Outlines`]: [`rects`] (the fewest axis-aligned rectangles), and, with
//! the `triangulate` feature, [`triangles`] (constrained Delaunay) and
//! [`convex`] (triangles merged into convex pieces under a vertex cap).
//!
//! Every piece is a ring like an outer ring: solid on its left (positive
//! signed area), starting at its smallest vertex by (y, x); pieces are sorted
//! by that vertex. Pieces cover the solid cells exactly, with disjoint interiors.

mod rects;
#[cfg(feature = "triangulate")]
mod triangulate;

pub use rects::{rects, RectStats};
#[cfg(feature = "triangulate")]
pub use triangulate::{convex, hertel_mehlhorn, triangles, ConvexOptions};

use crate::{geom::FlatRings, Point};

/// Pieces in one point buffer with offsets (see the module docs).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Pieces {
    pub(crate) flat: FlatRings,
}

impl Pieces {
    /// Number of pieces.
    pub fn num_pieces(&self) -> usize {
        self.flat.ring_starts.len().saturating_sub(1)
    }

    /// Total number of vertices over all pieces.
    pub fn num_vertices(&self) -> usize {
        self.flat.points.len()
    }

    /// Piece `i`.
    pub fn piece(&self, i: usize) -> &[Point] {
        let s = &self.flat.ring_starts;
        &self.flat.points[s[i] as usize..s[i + 1] as usize]
    }

    /// The pieces in order.
    pub fn pieces(&self) -> impl ExactSizeIterator<Item = &[Point]> + '_ {
        (0..self.num_pieces()).map(|i| self.piece(i))
    }

    /// All vertices, piece after piece.
    pub fn points(&self) -> &[Point] {
        &self.flat.points
    }

    /// Builds pieces from rings: each rotated to start at its smallest vertex
    /// by (y, x), then sorted by that vertex (ties by the following vertices).
    pub(crate) fn from_rings(mut rings: Vec<Vec<Point>>) -> Pieces {
        for r in &mut rings {
            if let Some(k) = (0..r.len()).min_by_key(|&i| r[i].yx()) {
                r.rotate_left(k);
            }
        }
        rings.sort_unstable_by(|a, b| a.iter().map(|p| p.yx()).cmp(b.iter().map(|p| p.yx())));
        let mut flat = FlatRings {
            points: Vec::with_capacity(rings.iter().map(Vec::len).sum()),
            ring_starts: Vec::with_capacity(rings.len() + 1),
        };
        flat.ring_starts.push(0);
        for r in rings {
            flat.points.extend_from_slice(&r);
            flat.ring_starts.push(flat.points.len() as u32);
        }
        Pieces { flat }
    }
}
