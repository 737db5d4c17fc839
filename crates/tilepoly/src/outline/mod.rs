//! Grid → rings: the sweep ([`scan`]), pinch resolution and ring assembly ([`assemble`]).

pub(crate) mod assemble;
pub(crate) mod scan;

use crate::{Bridged, Grid, Outlines};
use assemble::Rings;
use scan::Trace;

/// Which cells form one polygon (SPEC §2).
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Connectivity, Grid, OutlineOptions};
/// // Two cells touching at a corner.
/// let grid = Grid::from_fn(2, 2, |x, y| x == y)?;
/// let four = outlines(&grid, &OutlineOptions::default());
/// let eight = outlines(&grid, &OutlineOptions::default().with_connectivity(Connectivity::Eight));
/// assert_eq!((four.num_polygons(), eight.num_polygons()), (2, 1));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Connectivity {
    /// Cells that share only a corner are separate polygons; every ring is
    /// simple and rings may touch other rings at points (what GEOS
    /// `unary_union` of the cell squares gives).
    #[default]
    Four,
    /// Cells that share a corner are one polygon; a ring may touch itself at
    /// such pinch points, never crossing or overlapping itself.
    Eight,
}

/// Options of [`outlines`] and [`bridged`].
///
/// # Examples
///
/// ```
/// use tilepoly::{Connectivity, OutlineOptions};
/// let opts = OutlineOptions::default().with_connectivity(Connectivity::Eight);
/// assert_eq!(opts.connectivity, Connectivity::Eight);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct OutlineOptions {
    /// Which cells form one polygon. Default: [`Connectivity::Four`].
    pub connectivity: Connectivity,
}

impl OutlineOptions {
    /// Sets [`OutlineOptions::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }
}

/// A reusable tracer: keeps its scratch buffers between calls, so tracing many
/// maps (or one map many times) allocates only for the output.
///
/// # Examples
///
/// ```
/// use tilepoly::{Grid, OutlineOptions, Tracer};
/// let mut tracer = Tracer::new();
/// for n in 1..4 {
///     let grid = Grid::from_fn(n, n, |_, _| true)?;
///     let out = tracer.outlines(&grid, &OutlineOptions::default());
///     assert_eq!(out.num_vertices(), 4);
/// }
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Debug, Default)]
pub struct Tracer {
    trace: Trace,
    rings: Rings,
    pub(crate) bridge: crate::bridge::Scratch,
}

impl Tracer {
    /// A tracer with empty scratch buffers.
    pub fn new() -> Tracer {
        Tracer::default()
    }

    /// As [`outlines`], reusing this tracer's buffers.
    pub fn outlines(&mut self, grid: &Grid, options: &OutlineOptions) -> Outlines {
        let mut out = Outlines::default();
        self.outlines_into(grid, options, &mut out);
        out
    }

    /// As [`outlines`], writing into `out` (its buffers are reused).
    pub fn outlines_into(&mut self, grid: &Grid, options: &OutlineOptions, out: &mut Outlines) {
        self.sweep(grid, options);
        assemble::walk::<true>(&mut self.trace, &mut self.rings, out);
    }

    /// As [`bridged`], reusing this tracer's buffers.
    pub fn bridged(&mut self, grid: &Grid, options: &OutlineOptions) -> Bridged {
        self.sweep(grid, options);
        let mut out = Bridged::default();
        crate::bridge::bridge(
            grid,
            &mut self.trace,
            &mut self.rings,
            &mut self.bridge,
            &mut out,
        );
        out
    }

    fn sweep(&mut self, grid: &Grid, options: &OutlineOptions) {
        match options.connectivity {
            Connectivity::Four => {
                self.trace.scan::<true>(grid);
                self.trace.resolve_pinches();
            }
            Connectivity::Eight => self.trace.scan::<false>(grid),
        }
    }
}

/// The exact outlines of the solid cells: polygons with holes, one vertex per
/// corner, oriented and canonically ordered (SPEC §2).
///
/// Outer rings have positive signed area, holes negative (solid on the left of
/// every edge). Each ring starts at its smallest vertex by (y, x); polygons are
/// sorted by first vertex; an island inside a hole is its own polygon.
///
/// # Complexity
///
/// One pass over the rows, a 64-bit word of cells at a time, plus constant
/// work per output vertex: O(W·H/64 + V). Working memory beyond the grid and
/// the output is O(W + V).
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Grid, OutlineOptions, Point};
/// // An L shape.
/// let grid = Grid::from_fn(2, 2, |x, y| !(x == 1 && y == 0))?;
/// let out = outlines(&grid, &OutlineOptions::default());
/// let p = |x, y| Point::new(x, y);
/// assert_eq!(out.ring(0), &[p(0, 0), p(1, 0), p(1, 1), p(2, 1), p(2, 2), p(0, 2)]);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn outlines(grid: &Grid, options: &OutlineOptions) -> Outlines {
    Tracer::new().outlines(grid, options)
}

/// The outlines with each polygon's holes joined to its outer ring by
/// zero-width channels: one closed ring per polygon (SPEC §2, "bridged").
///
/// Each channel runs from a hole vertex to a vertex of a ring already joined
/// (the outer ring or a hole above) that it can see: its inside lies in the
/// interior of the solid, so it crosses no edge and touches no ring but at its
/// ends. The ring's signed area equals the polygon's area.
///
/// # Complexity
///
/// As [`outlines`], plus, per hole, a climb up the solid above it that stops at
/// the first visible vertex (a few rows in practice).
///
/// # Examples
///
/// ```
/// use tilepoly::{bridged, outlines, Grid, OutlineOptions};
/// let grid = Grid::from_fn(5, 5, |x, y| x % 4 == 0 || y % 4 == 0 || (x, y) == (2, 2))?;
/// let opts = OutlineOptions::default();
/// // A frame with a hole holding an island: two polygons, so two rings.
/// assert_eq!(outlines(&grid, &opts).num_polygons(), 2);
/// assert_eq!(bridged(&grid, &opts).num_rings(), 2);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn bridged(grid: &Grid, options: &OutlineOptions) -> Bridged {
    Tracer::new().bridged(grid, options)
}
