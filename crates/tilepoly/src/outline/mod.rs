//! Grid → rings: the sweep ([`scan`]), pinch resolution and ring assembly ([`assemble`]).

pub(crate) mod assemble;
mod par;
pub(crate) mod scan;
mod strips;
mod window;

use crate::geom::Source;
use crate::{Bridged, Grid, Outlines};
use assemble::Rings;
use scan::Trace;

/// Which cells form one polygon (`docs/coordinates.md`).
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
    stack: Vec<u32>,
    pub(crate) bridge: crate::bridge::Scratch,
    /// The cell-by-cell union of shapes (`shaped_outlines`).
    pub(crate) shapes: crate::cellunion::Scratch,
    /// The one-sweep trace of shaped maps (`shaped_outlines`, 4-connectivity).
    pub(crate) sweep: crate::shapesweep::Scratch,
    /// The last shaped map's cleaned palette (`shaped_outlines`).
    pub(crate) palette: crate::shapes::PaletteCache,
    /// Threads for [`Tracer::outlines`]; 0 and 1 are one.
    threads: usize,
    par: par::Scratch,
    window: window::Scratch,
    strips: strips::Scratch,
    /// Tests trace small grids in bands too (default: [`par::MIN_CELLS`]).
    #[cfg(test)]
    pub(crate) min_cells: Option<u64>,
    /// Tests trace grids of at least this many cells in windows, dense or
    /// not (default: where [`window::pays`]).
    #[cfg(test)]
    pub(crate) window_cells: Option<u64>,
    /// Tests cut grids into strips of other sizes: (the fewest nodes a
    /// grid is cut at, the fewest a strip holds).
    #[cfg(test)]
    pub(crate) strip_sizes: Option<(u64, u64)>,
}

impl Tracer {
    /// A tracer with empty scratch buffers.
    pub fn new() -> Tracer {
        Tracer::default()
    }

    /// Traces [`Tracer::outlines`] (and the modes built on outlines) on
    /// `threads` threads; 0 means every core
    /// ([`std::thread::available_parallelism`]). The output is byte-identical
    /// whatever the number (any number is taken; a trace is cut into at most
    /// 256 bands). Default: 1 (a library does not start threads unless asked). Grids under 2^18 cells are always traced on one
    /// thread, and without the `threads` feature (default on) the bands run
    /// one after the other. A large grid cut into strips at rows no polygon
    /// crosses (a checkerboard's) is traced a strip per thread, outlines
    /// and bridged rings alike; bridged output of other grids is traced on
    /// one thread.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly::{Grid, OutlineOptions, Tracer};
    /// let grid = Grid::from_fn(1000, 1000, |x, y| (x / 3 + y / 5) % 2 == 0)?;
    /// let opts = OutlineOptions::default();
    /// let one = Tracer::new().outlines(&grid, &opts);
    /// let two = Tracer::new().with_threads(2).outlines(&grid, &opts);
    /// assert_eq!(one, two);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn with_threads(mut self, threads: usize) -> Tracer {
        self.threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        self
    }

    /// The number of threads [`Tracer::outlines`] uses on large grids.
    pub fn threads(&self) -> usize {
        self.threads.max(1)
    }

    /// As [`outlines`], reusing this tracer's buffers.
    pub fn outlines(&mut self, grid: &Grid, options: &OutlineOptions) -> Outlines {
        let mut out = Outlines::default();
        self.outlines_into(grid, options, &mut out);
        out
    }

    /// As [`outlines`], writing into `out` (its buffers are reused).
    pub fn outlines_into(&mut self, grid: &Grid, options: &OutlineOptions, out: &mut Outlines) {
        out.source = Source::of(grid, options.connectivity);
        // Large grids with rows no polygon crosses: strip by strip (`strips.rs`).
        if !self.strips(grid, options, out) {
            self.outlines_whole(grid, options, out);
        }
    }

    /// [`Tracer::outlines_into`] handing the output to `part` in parts
    /// (strip batches on large grids with strips, else one part: the whole);
    /// `part` may take the buffer it is given. Stops where `part` returns
    /// false; returns whether it never did.
    pub(crate) fn outlines_in_parts(
        &mut self,
        grid: &Grid,
        options: &OutlineOptions,
        part: &mut dyn FnMut(&mut Outlines) -> bool,
    ) -> bool {
        let mut buf = Outlines::default();
        if let Some(taken) = self.strips_in_parts(grid, options, &mut buf, part) {
            return taken;
        }
        buf.source = Source::of(grid, options.connectivity);
        self.outlines_whole(grid, options, &mut buf);
        part(&mut buf)
    }

    /// [`Tracer::outlines_into`] without strips (its `out.source` unset).
    fn outlines_whole(&mut self, grid: &Grid, options: &OutlineOptions, out: &mut Outlines) {
        #[cfg(test)]
        let min_cells = self.min_cells.unwrap_or(par::MIN_CELLS);
        #[cfg(not(test))]
        let min_cells = par::MIN_CELLS;
        // A band per thread only on several threads: run one after another
        // on one thread they measured slower than the plain sweep and walk
        // (one thread walks large grids in windows instead, below).
        if self.threads > 1 && grid.width() as u64 * grid.height() as u64 >= min_cells {
            let t = &mut self.trace;
            let (pos, next, pinch) = (&mut t.pos, &mut t.next, &mut t.pinch);
            let (rings, s, n) = (&mut self.rings, &mut self.par, self.threads);
            let done = match options.connectivity {
                Connectivity::Four => {
                    par::outlines::<true>(grid, n, pos, next, pinch, rings, s, out)
                }
                Connectivity::Eight => {
                    par::outlines::<false>(grid, n, pos, next, pinch, rings, s, out)
                }
            };
            if done {
                return;
            }
        }
        if !self.windowed(grid, options, out) {
            self.sweep(grid, options);
            self.walk(options, out);
        }
    }

    /// Large grids on one thread: sweeps and walks the rings in windows as
    /// the sweep goes (`window.rs`) into `out`, where that measured faster
    /// than the plain sweep and walk; returns whether it did.
    fn windowed(&mut self, grid: &Grid, options: &OutlineOptions, out: &mut Outlines) -> bool {
        #[cfg(test)]
        let windows = match self.window_cells {
            Some(min) => grid.width() as u64 * grid.height() as u64 >= min,
            None => window::pays(grid),
        };
        #[cfg(not(test))]
        let windows = window::pays(grid);
        let (t, r, s) = (&mut self.trace, &mut self.rings, &mut self.window);
        windows
            && match options.connectivity {
                Connectivity::Four => window::outlines::<true>(grid, t, r, s, out),
                Connectivity::Eight => window::outlines::<false>(grid, t, r, s, out),
            }
    }

    /// Walks the swept rings (see [`assemble::walk`]).
    pub(crate) fn walk(&mut self, options: &OutlineOptions, out: &mut Outlines) {
        self.window.used = false;
        let (t, r, st) = (&mut self.trace, &mut self.rings, &mut self.stack);
        match options.connectivity {
            Connectivity::Four => assemble::walk::<true>(t, r, out, st),
            Connectivity::Eight => assemble::walk::<false>(t, r, out, st),
        }
    }

    /// As [`bridged`], reusing this tracer's buffers.
    pub fn bridged(&mut self, grid: &Grid, options: &OutlineOptions) -> Bridged {
        let mut out = Bridged::default();
        self.bridged_into(grid, options, &mut out);
        out
    }

    /// As [`bridged`], writing into `out` (its buffers are reused).
    pub fn bridged_into(&mut self, grid: &Grid, options: &OutlineOptions, out: &mut Bridged) {
        // Large grids with rows no polygon crosses: strip by strip, as
        // outlines are (`strips.rs`).
        if !self.bridged_strips(grid, options, out) {
            self.bridged_whole(grid, options, out);
        }
        out.source = Source::of(grid, options.connectivity);
    }

    /// [`Tracer::bridged_into`] without strips (its `out.source` unset).
    pub(crate) fn bridged_whole(
        &mut self,
        grid: &Grid,
        options: &OutlineOptions,
        out: &mut Bridged,
    ) {
        let mut o = std::mem::take(&mut self.bridge.outlines);
        // The outlines, walked in windows where that pays (as
        // `outlines_into` on one thread); the bridge stage reads the nodes
        // and where each one's point went.
        if !self.windowed(grid, options, &mut o) {
            self.sweep(grid, options);
            self.walk(options, &mut o);
        }
        if !crate::bridge::bridge(grid, self, &o, out) {
            // No holes: the outlines are the bridged rings, taken whole (the
            // buffers swapped, not copied; the outlines are walked afresh
            // into the other next time).
            std::mem::swap(&mut o.flat, &mut out.flat);
            out.holes = 0;
        }
        self.bridge.outlines = o;
    }

    fn sweep(&mut self, grid: &Grid, options: &OutlineOptions) {
        match options.connectivity {
            Connectivity::Four => self.trace.scan::<true>(grid),
            Connectivity::Eight => self.trace.scan::<false>(grid),
        }
    }

    /// The swept (and walked) nodes, the rings, where each node's point
    /// went, and the bridge stage's scratch.
    pub(crate) fn parts(&mut self) -> (&Trace, &Rings, Slots<'_>, &mut crate::bridge::Scratch) {
        let window = self.window.used.then_some(&self.window);
        let slots = Slots {
            next: &self.trace.next,
            window,
        };
        (&self.trace, &self.rings, slots, &mut self.bridge)
    }
}

/// A `w × h` grid of cells solid with p = 1/2, from xorshift64 seeded
/// with `seed` (for tests at sizes testkit's maps do not come in).
#[cfg(test)]
pub(crate) fn noise(w: u32, h: u32, seed: u64) -> Grid {
    let mut rng = seed;
    Grid::from_fn(w, h, |_, _| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng & 1 == 1
    })
    .unwrap()
}

/// Where each node's point went in the outlines of the tracer's last walk.
pub(crate) struct Slots<'a> {
    next: &'a [u32],
    /// Set if that walk was in windows.
    window: Option<&'a window::Scratch>,
}

impl Slots<'_> {
    /// The index in `out` (the last walk's outlines) of node n's point.
    pub(crate) fn point_of(&self, out: &Outlines, n: usize) -> u32 {
        match self.window {
            Some(w) => window::point_of(w, self.next, out, n),
            // After the plain walk a node's link holds where its point went.
            None => self.next[n] & !assemble::VISITED,
        }
    }
}

/// The exact outlines of the solid cells: polygons with holes, one vertex per
/// corner, oriented and canonically ordered (`docs/coordinates.md`).
///
/// Outer rings have positive signed area, holes negative (solid on the left of
/// every edge). Each ring starts at its smallest vertex by (y, x); polygons are
/// sorted by first vertex; an island inside a hole is its own polygon.
///
/// # Complexity
///
/// One pass over the rows, a 64-bit word of cells at a time, plus constant
/// work per output vertex: O(W·H/64 + V). Working memory beyond the grid and
/// the output is O(W + H + V) (open edges per column, node starts per row, nodes).
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Grid, OutlineOptions, Point};
/// // An L shape.
/// let grid = Grid::from_fn(2, 2, |x, y| !(x == 1 && y == 0))?;
/// let out = outlines(&grid, &OutlineOptions::default());
/// let p = |x, y| Point::new(x, y);
/// assert_eq!(out.ring(0), Some(&[p(0, 0), p(1, 0), p(1, 1), p(2, 1), p(2, 2), p(0, 2)][..]));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn outlines(grid: &Grid, options: &OutlineOptions) -> Outlines {
    Tracer::new().outlines(grid, options)
}

/// The outlines with each polygon's holes joined to its outer ring by
/// zero-width channels: one closed ring per polygon (`docs/modes.md`, "bridged").
///
/// Each channel runs from a hole vertex to a vertex of a ring already joined
/// (the outer ring or a hole above) that it can see: its inside lies in the
/// interior of the solid, so it crosses no edge and touches no ring but at its
/// ends. The ring's signed area equals the polygon's area.
///
/// # Complexity
///
/// As [`outlines`], plus, per hole, a climb up the solid stacks on both sides of it that stops at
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Point;

    /// A grid from a picture: `#` solid; blank lines and indentation ignored.
    fn grid(picture: &str) -> Grid {
        let rows: Vec<&str> = picture
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        let w = rows.first().map_or(0, |r| r.len()) as u32;
        Grid::from_fn(w, rows.len() as u32, |x, y| {
            rows[y as usize].as_bytes()[x as usize] == b'#'
        })
        .unwrap()
    }

    fn rings(out: &Outlines) -> Vec<Vec<(i32, i32)>> {
        out.rings()
            .map(|r| r.iter().map(|p| (p.x, p.y)).collect())
            .collect()
    }

    fn trace(picture: &str, conn: Connectivity) -> Outlines {
        outlines(
            &grid(picture),
            &OutlineOptions::default().with_connectivity(conn),
        )
    }

    const FOUR: Connectivity = Connectivity::Four;
    const EIGHT: Connectivity = Connectivity::Eight;

    #[test]
    fn polygons_without_holes_keep_no_lists_and_say_the_same() {
        // Three polygons, no hole: polygon p is ring p, and no list is kept.
        let out = trace("#.#\n...\n##.", FOUR);
        assert!(out.polygon_starts.is_empty() && out.polygon_rings.is_empty());
        assert_eq!(
            (out.num_polygons(), out.num_rings(), out.num_holes()),
            (3, 3, 0)
        );
        for (p, poly) in out.polygons().enumerate() {
            assert_eq!(poly.outer(), out.ring(p).unwrap());
            assert_eq!((poly.holes().len(), poly.rings().len()), (0, 1));
        }
        assert!(out.polygon(3).is_none());
        // One hole: the lists are kept, and the polygon has both rings.
        let out = trace("###\n#.#\n###\n...\n#..", FOUR);
        assert_eq!(out.polygon_starts, [0, 2, 3]);
        assert_eq!(
            (out.num_polygons(), out.num_rings(), out.num_holes()),
            (2, 3, 1)
        );
        let poly = out.polygon(0).unwrap();
        let rings: Vec<&[Point]> = poly.rings().collect();
        assert_eq!(rings, [out.ring(0).unwrap(), out.ring(1).unwrap()]);
        assert_eq!(poly.holes().next(), out.ring(1));
        // Reused buffers go from one form to the other and back.
        let mut t = Tracer::new();
        let mut o = Outlines::default();
        for picture in ["#.#", "###\n#.#\n###", "#.#"] {
            t.outlines_into(&grid(picture), &OutlineOptions::default(), &mut o);
            assert_eq!(o, trace(picture, FOUR), "{picture}");
        }
    }

    #[test]
    fn single_cell() {
        let out = trace("#", FOUR);
        assert_eq!(rings(&out), [vec![(0, 0), (1, 0), (1, 1), (0, 1)]]);
        assert_eq!((out.num_polygons(), out.num_holes()), (1, 0));
    }

    #[test]
    fn empty_and_all_solid() {
        assert_eq!(trace("", FOUR).num_rings(), 0);
        assert_eq!(trace("...\n...", FOUR).num_rings(), 0);
        let out = trace("###\n###", EIGHT);
        assert_eq!(rings(&out), [vec![(0, 0), (3, 0), (3, 2), (0, 2)]]);
        let zero_width = outlines(&Grid::new(0, 5).unwrap(), &OutlineOptions::default());
        assert_eq!(zero_width.num_rings(), 0);
    }

    #[test]
    fn diagonal_pinch_four_is_two_polygons() {
        let out = trace("#.\n.#", FOUR);
        assert_eq!(
            rings(&out),
            [
                vec![(0, 0), (1, 0), (1, 1), (0, 1)],
                vec![(1, 1), (2, 1), (2, 2), (1, 2)]
            ]
        );
        assert_eq!(out.num_polygons(), 2);
        let other = trace(".#\n#.", FOUR);
        assert_eq!(
            rings(&other),
            [
                vec![(1, 0), (2, 0), (2, 1), (1, 1)],
                vec![(0, 1), (1, 1), (1, 2), (0, 2)]
            ]
        );
    }

    #[test]
    fn diagonal_pinch_eight_is_one_ring_touching_itself() {
        let out = trace("#.\n.#", EIGHT);
        assert_eq!(
            rings(&out),
            [vec![
                (0, 0),
                (1, 0),
                (1, 1),
                (2, 1),
                (2, 2),
                (1, 2),
                (1, 1),
                (0, 1)
            ]]
        );
        let other = trace(".#\n#.", EIGHT);
        assert_eq!(
            rings(&other),
            [vec![
                (1, 0),
                (2, 0),
                (2, 1),
                (1, 1),
                (1, 2),
                (0, 2),
                (0, 1),
                (1, 1)
            ]]
        );
    }

    #[test]
    fn checkerboard() {
        let pic = "#.#\n.#.\n#.#";
        let four = trace(pic, FOUR);
        assert_eq!((four.num_polygons(), four.num_vertices()), (5, 20));
        let eight = trace(pic, EIGHT);
        assert_eq!(
            (
                eight.num_polygons(),
                eight.num_holes(),
                eight.num_vertices()
            ),
            (1, 0, 20)
        );
    }

    #[test]
    fn hole_touching_the_outer_ring_at_a_corner() {
        let pic = "
            ###
            #.#
            ##.
        ";
        for conn in [FOUR, EIGHT] {
            let out = trace(pic, conn);
            let poly = out.polygon(0).unwrap();
            assert_eq!(out.num_polygons(), 1);
            let outer: Vec<(i32, i32)> = poly.outer().iter().map(|p| (p.x, p.y)).collect();
            assert_eq!(outer, [(0, 0), (3, 0), (3, 2), (2, 2), (2, 3), (0, 3)]);
            let hole: Vec<(i32, i32)> = poly
                .holes()
                .next()
                .unwrap()
                .iter()
                .map(|p| (p.x, p.y))
                .collect();
            assert_eq!(hole, [(1, 1), (1, 2), (2, 2), (2, 1)]);
        }
    }

    #[test]
    fn two_holes_touching_at_a_corner() {
        let pic = "
            ####
            #.##
            ##.#
            ####
        ";
        for conn in [FOUR, EIGHT] {
            let out = trace(pic, conn);
            assert_eq!((out.num_polygons(), out.num_holes()), (1, 2), "{conn:?}");
            let holes: Vec<Vec<Point>> = out
                .polygon(0)
                .unwrap()
                .holes()
                .map(<[Point]>::to_vec)
                .collect();
            assert_eq!(holes[0][0], Point::new(1, 1));
            assert_eq!(holes[1][0], Point::new(2, 2));
        }
    }

    #[test]
    fn islands_in_holes_in_islands() {
        let pic = "
            ###########
            #.........#
            #.#######.#
            #.#.....#.#
            #.#.###.#.#
            #.#.#.#.#.#
            #.#.###.#.#
            #.#.....#.#
            #.#######.#
            #.........#
            ###########
        ";
        for conn in [FOUR, EIGHT] {
            let out = trace(pic, conn);
            assert_eq!(out.num_polygons(), 3);
            for (p, first) in out.polygons().zip([(0, 0), (2, 2), (4, 4)]) {
                assert_eq!(p.holes().count(), 1);
                assert_eq!((p.outer()[0].x, p.outer()[0].y), first);
            }
            let b = bridged(
                &grid(pic),
                &OutlineOptions::default().with_connectivity(conn),
            );
            assert_eq!(b.num_rings(), 3);
        }
    }

    #[test]
    fn spiral() {
        let pic = "
            #########
            #.......#
            #.#####.#
            #.#...#.#
            #.#.#.#.#
            #.#.###.#
            #.#.....#
            #.#######
            #........
        ";
        let out = trace(pic, FOUR);
        assert_eq!((out.num_polygons(), out.num_holes()), (1, 0));
        assert_eq!(
            out.polygon(0).unwrap().area(),
            grid(pic).count_solid() as i64
        );
    }

    #[test]
    fn comb() {
        let pic = "
            #########
            #.#.#.#.#
            #.#.#.#.#
        ";
        let out = trace(pic, FOUR);
        assert_eq!((out.num_polygons(), out.num_vertices()), (1, 20));
    }

    #[test]
    fn lines_one_cell_thick() {
        let row = trace("#####", FOUR);
        assert_eq!(rings(&row), [vec![(0, 0), (5, 0), (5, 1), (0, 1)]]);
        let column = trace("#\n#\n#\n#", FOUR);
        assert_eq!(rings(&column), [vec![(0, 0), (1, 0), (1, 4), (0, 4)]]);
        let dashes = trace("#.#.#", FOUR);
        assert_eq!(dashes.num_polygons(), 3);
    }

    #[test]
    fn shapes_on_the_map_border() {
        let pic = "
            #..#
            ....
            #..#
        ";
        let out = trace(pic, FOUR);
        let firsts: Vec<(i32, i32)> = out
            .polygons()
            .map(|p| (p.outer()[0].x, p.outer()[0].y))
            .collect();
        assert_eq!(firsts, [(0, 0), (3, 0), (0, 2), (3, 2)]);
        // A frame on the border encloses a hole; the empty border corner does not.
        let frame = trace("###\n#.#\n###", FOUR);
        assert_eq!(frame.num_holes(), 1);
    }

    #[test]
    fn reused_tracer_gives_the_same_output() {
        let mut tracer = Tracer::new();
        let big = grid("##.#\n#..#\n####");
        let first = tracer.outlines(&big, &OutlineOptions::default());
        let _ = tracer.bridged(&grid("#"), &OutlineOptions::default());
        assert_eq!(tracer.outlines(&big, &OutlineOptions::default()), first);
    }
}
