//! Large grids cut into strips at lattice rows no polygon crosses, each
//! strip traced on its own: the tracer's node arrays then hold one strip,
//! not the map (a 4096² checkerboard's 33.5 M nodes took 402 MB beside its
//! 302 MB of output).
//!
//! Lattice row y is a cut when no solid cell of row y - 1 is joined to one
//! of row y: none stands over another (4-connectivity), nor diagonally next
//! to one (8-connectivity). No polygon then has cells on both sides, so
//! every ring lies on one side, and so does the ray to the left from a
//! hole's first vertex; each strip's rings are the map's, and since every
//! ring of a strip starts (at its smallest point) on the strip's first
//! lattice row or after it and before its last, the strips' outputs put
//! end to end are the map's in canonical order, byte for byte.

use super::Tracer;
use crate::geom::FlatRings;
use crate::{Bridged, Connectivity, Grid, OutlineOptions, Outlines, Point};

/// Grids with fewer nodes than this (or cells) are traced whole.
pub(super) const MIN_NODES: u64 = 1 << 22;

/// A strip ends at the first cut after this many nodes. Its arrays (12
/// bytes a node, and 8 a point of its output) then stay near the size of
/// the shared cache.
pub(super) const STRIP_NODES: u64 = 1 << 20;

/// Buffers kept between traces.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// The lattice rows the strips end at (the last: the grid's height).
    ends: Vec<u32>,
    /// One per thread.
    workers: Vec<Worker>,
}

/// A thread's tracer, its strip (from cell row `y0`) and its output
/// (outlines, or bridged rings).
#[derive(Debug, Default)]
struct Worker {
    tracer: Tracer,
    strip: Option<Grid>,
    out: Outlines,
    bridged: Bridged,
    y0: u32,
}

/// Appends strip rings `o` to `out`, moved down `dy` rows (copying the
/// points on rayon's threads if `par`).
fn append_rings(out: &mut FlatRings, o: &FlatRings, dy: i32, par: bool) {
    let base = out.points.len() as u32;
    let moved = |p: &Point| Point::new(p.x, p.y + dy);
    #[cfg(feature = "threads")]
    if par {
        // Their memory is touched for the first time here: on every thread.
        use rayon::prelude::*;
        out.points.par_extend(o.points.par_iter().map(moved));
    } else {
        out.points.extend(o.points.iter().map(moved));
    }
    #[cfg(not(feature = "threads"))]
    {
        let _ = par;
        out.points.extend(o.points.iter().map(moved));
    }
    out.ring_starts
        .extend(o.ring_starts[1..].iter().map(|&e| base + e));
}

/// Appends bridged strip output `o`, moved down `dy` rows (as
/// [`append_rings`]).
fn append_bridged(out: &mut Bridged, o: &Bridged, dy: i32, par: bool) {
    append_rings(&mut out.flat, &o.flat, dy, par);
    out.holes += o.holes;
}

/// The strips' outputs put end to end.
#[derive(Default)]
struct Merge {
    /// Whether the polygon lists are kept (they stay empty while every
    /// polygon is one ring).
    lists: bool,
}

impl Merge {
    /// Appends strip output `o`, moved down `dy` rows (copying the points
    /// on rayon's threads if `par`).
    fn append(&mut self, out: &mut Outlines, o: &Outlines, dy: i32, par: bool) {
        let ring_base = out.flat.ring_starts.len() as u32 - 1;
        append_rings(&mut out.flat, &o.flat, dy, par);
        let strip_lists = !o.polygon_starts.is_empty();
        if strip_lists && !self.lists {
            // The polygons so far: one ring each.
            out.polygon_rings.extend(0..ring_base);
            out.polygon_starts.extend(0..=ring_base);
            self.lists = true;
        }
        let rings = o.flat.ring_starts.len() as u32 - 1;
        if self.lists {
            let at = out.polygon_rings.len() as u32;
            if strip_lists {
                out.polygon_rings
                    .extend(o.polygon_rings.iter().map(|&r| ring_base + r));
                out.polygon_starts
                    .extend(o.polygon_starts[1..].iter().map(|&e| at + e));
            } else {
                out.polygon_rings.extend(ring_base..ring_base + rings);
                out.polygon_starts.extend(at + 1..=at + rings);
            }
        }
    }
}

/// Whether lattice row `y` (strictly inside the grid) is a cut.
fn is_cut(grid: &Grid, y: u32, four: bool) -> bool {
    let (above, below) = (grid.row(y - 1), grid.row(y));
    if four {
        return above.iter().zip(below).all(|(a, b)| a & b == 0);
    }
    let mut carry = 0u64;
    for k in 0..above.len() {
        let b = below[k];
        let after = below.get(k + 1).map_or(0, |n| n << 63);
        // Cells of the row below at x - 1, x and x + 1 under cell x above.
        let near = b | b << 1 | carry | b >> 1 | after;
        carry = b >> 63;
        if above[k] & near != 0 {
            return false;
        }
    }
    true
}

/// The strips of `grid`: where each ends, into `ends`, with the total
/// number of nodes; no strips (`ends` empty) where the grid is small or
/// none would end before the last row.
fn plan(grid: &Grid, four: bool, sizes: (u64, u64), ends: &mut Vec<u32>) -> u64 {
    let (min_nodes, strip_nodes) = sizes;
    ends.clear();
    let (w, h) = (grid.width(), grid.height());
    if (w as u64 * h as u64) < min_nodes {
        return 0;
    }
    let nwords = w as usize / 64 + 1;
    // A first guess from a few rows spread over the grid, so that grids far
    // from the size (caves, a solid map) cost no count of every row.
    if super::scan::guess_nodes(grid) < min_nodes / 2 {
        return 0;
    }
    let zero = vec![0u64; grid.words_per_row()];
    let row = |y: i64| {
        if y >= 0 && y < h as i64 {
            grid.row(y as u32)
        } else {
            &zero[..]
        }
    };
    let (mut total, mut since) = (0u64, 0u64);
    for y in 0..=h {
        let (above, below) = (row(y as i64 - 1), row(y as i64));
        // Two equal rows have no corner between them.
        let n = if above == below {
            0
        } else {
            super::scan::count_row(above, below, nwords) as u64
        };
        total += n;
        since += n;
        if since >= strip_nodes && y > 0 && y < h && is_cut(grid, y, four) {
            ends.push(y);
            since = 0;
        }
    }
    if ends.is_empty() || total < min_nodes {
        ends.clear();
        return 0;
    }
    ends.push(h);
    total
}

impl Tracer {
    /// Traces `grid` strip by strip into `out` where it has strips that
    /// pay ([`plan`]); returns whether it did.
    pub(super) fn strips(
        &mut self,
        grid: &Grid,
        options: &OutlineOptions,
        out: &mut Outlines,
    ) -> bool {
        let Some(mut s) = self.plan_strips(grid, options) else {
            return false;
        };
        let total = s.total;
        // Every node is one output point (4- and 8-connectivity alike).
        clear(out, total as usize);
        let mut merge = Merge::default();
        self.trace_strips(grid, options, &mut s, false, |workers, par| {
            for wk in workers {
                merge.append(out, &wk.out, wk.y0 as i32, par);
            }
            true
        });
        debug_assert_eq!(out.flat.points.len() as u64, total, "the count is exact");
        self.strips = s.scratch;
        true
    }

    /// [`Tracer::bridged_into`] strip by strip where `grid` has strips
    /// that pay: each strip's polygons are the map's, so are its holes'
    /// channels (a hole's channel runs up to a ring of its own polygon),
    /// and the strips' bridged rings put end to end are the map's, in
    /// order. Returns whether it did (`out.source` unset).
    pub(crate) fn bridged_strips(
        &mut self,
        grid: &Grid,
        options: &OutlineOptions,
        out: &mut Bridged,
    ) -> bool {
        let Some(mut s) = self.plan_strips(grid, options) else {
            return false;
        };
        out.flat.points.clear();
        // The outlines' count, and room for a channel (two more points) per
        // 16 of them: past that, the buffer doubles once.
        let total = s.total as usize;
        out.flat.points.reserve(total + total / 8);
        out.flat.ring_starts.clear();
        out.flat.ring_starts.push(0);
        out.holes = 0;
        self.trace_strips(grid, options, &mut s, true, |workers, par| {
            for wk in workers {
                append_bridged(out, &wk.bridged, wk.y0 as i32, par);
            }
            true
        });
        self.strips = s.scratch;
        true
    }

    /// Traces `grid` strip by strip where it has strips that pay, handing
    /// `part` the strips of each batch (as many as threads run) put end to
    /// end in `buf`, moved into place (`part` may take it: the next part
    /// then starts from an empty one); stops where `part` says so (returns
    /// false). Returns `None` where the grid has no strips (nothing traced),
    /// else whether every part was taken.
    pub(super) fn strips_in_parts(
        &mut self,
        grid: &Grid,
        options: &OutlineOptions,
        buf: &mut Outlines,
        part: &mut dyn FnMut(&mut Outlines) -> bool,
    ) -> Option<bool> {
        let mut s = self.plan_strips(grid, options)?;
        let source = crate::geom::Source::of(grid, options.connectivity);
        let taken = self.trace_strips(grid, options, &mut s, false, |workers, par| {
            let size = workers.iter().map(|wk| wk.out.flat.points.len()).sum();
            clear(buf, size);
            buf.source = source;
            let mut merge = Merge::default();
            for wk in workers {
                merge.append(buf, &wk.out, wk.y0 as i32, par);
            }
            part(buf)
        });
        self.strips = s.scratch;
        Some(taken)
    }

    /// The strips of `grid` where it has some that pay ([`plan`]), with
    /// the strips' scratch taken out of this tracer (put it back).
    fn plan_strips(&mut self, grid: &Grid, options: &OutlineOptions) -> Option<Planned> {
        let four = options.connectivity == Connectivity::Four;
        #[cfg(test)]
        let sizes = self.strip_sizes.unwrap_or((MIN_NODES, STRIP_NODES));
        #[cfg(not(test))]
        let sizes = (MIN_NODES, STRIP_NODES);
        // Small grids (a live map's chunks, traced often) leave at once.
        if (grid.width() as u64 * grid.height() as u64) < sizes.0 {
            return None;
        }
        let mut scratch = std::mem::take(&mut self.strips);
        let total = plan(grid, four, sizes, &mut scratch.ends);
        if scratch.ends.is_empty() {
            self.strips = scratch;
            return None;
        }
        Some(Planned { scratch, total })
    }

    /// Traces the planned strips a batch at a time, one per thread (each
    /// on a tracer of its own; their bridged rings too if `bridged`),
    /// handing each batch's workers in order to `batch` (with whether to
    /// copy on every thread); stops where it returns false, and returns
    /// whether it never did. No more at a time than threads run them: each
    /// batch's tracers hold their strips.
    fn trace_strips(
        &self,
        grid: &Grid,
        options: &OutlineOptions,
        s: &mut Planned,
        bridged: bool,
        mut batch: impl FnMut(&[Worker], bool) -> bool,
    ) -> bool {
        let s = &mut s.scratch;
        let w = grid.width();
        #[cfg(feature = "threads")]
        let pool = rayon::current_num_threads();
        #[cfg(not(feature = "threads"))]
        let pool = 1;
        let threads = self.threads.clamp(1, pool).min(s.ends.len());
        while s.workers.len() < threads {
            s.workers.push(Worker::default());
        }
        let mut y0 = 0;
        for ends in s.ends.chunks(threads) {
            let mut jobs = Vec::with_capacity(ends.len());
            for (wk, &y1) in s.workers.iter_mut().zip(ends) {
                jobs.push((wk, y0, y1));
                y0 = y1;
            }
            let trace = |(wk, y0, y1): (&mut Worker, u32, u32)| {
                let strip = match &mut wk.strip {
                    Some(g) if g.width() == w && g.height() == y1 - y0 => g,
                    slot => slot.insert(Grid::new(w, y1 - y0).expect("a strip of a grid")),
                };
                grid.crop_into(0, y0, strip);
                if bridged {
                    wk.tracer.bridged_whole(strip, options, &mut wk.bridged);
                } else {
                    wk.tracer.outlines_whole(strip, options, &mut wk.out);
                }
                wk.y0 = y0;
            };
            if threads > 1 {
                super::par::run_all(jobs, trace);
            } else {
                jobs.into_iter().for_each(trace);
            }
            if !batch(&s.workers[..ends.len()], threads > 1) {
                return false;
            }
        }
        true
    }
}

/// A plan's strips: the scratch that holds them (taken out of the tracer),
/// and the number of nodes in the grid.
struct Planned {
    scratch: Scratch,
    total: u64,
}

/// Empties `out`'s rings and polygons, with room for `points` points.
fn clear(out: &mut Outlines, points: usize) {
    let (pts, starts) = (&mut out.flat.points, &mut out.flat.ring_starts);
    pts.clear();
    pts.reserve_exact(points);
    starts.clear();
    starts.push(0);
    out.polygon_rings.clear();
    out.polygon_starts.clear();
}

/// Parts put end to end (as they come, not moved), for tests.
#[cfg(test)]
pub(super) fn joined(parts: &[Outlines]) -> Outlines {
    let mut out = Outlines::default();
    clear(&mut out, 0);
    let mut merge = Merge::default();
    for p in parts {
        out.source = p.source;
        merge.append(&mut out, p, 0, false);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Outlines without strips.
    fn whole(grid: &Grid, opts: &OutlineOptions) -> Outlines {
        let mut t = Tracer::new();
        t.strip_sizes = Some((u64::MAX, 0));
        t.outlines(grid, opts)
    }

    #[test]
    fn large_grids_in_strips_trace_as_whole_ones() {
        // At the real sizes: a 2048² checkerboard (8.4 M nodes: 2^20 a
        // strip), platforms, and noise, which has no cut (traced whole).
        let checker = Grid::from_fn(2048, 2048, |x, y| (x + y) % 2 == 0).unwrap();
        // Runs of three cells in rows between empty ones, and in a band of
        // rows in the middle, holed blocks of 3×3 (so strips with holes and
        // without).
        let platforms = Grid::from_fn(4096, 2560, |x, y| {
            let (bx, by) = (x % 4, y % 4);
            if (1200..2000).contains(&y) {
                bx < 3 && by < 3 && !(bx == 1 && by == 1)
            } else {
                bx < 3 && y % 2 == 0
            }
        })
        .unwrap();
        let noise = super::super::noise(2048, 2048, 0x9E37_79B9_7F4A_7C15);
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let opts = OutlineOptions::default().with_connectivity(conn);
            for (name, grid) in [
                ("checker", &checker),
                ("platforms", &platforms),
                ("noise", &noise),
            ] {
                let mut s = Vec::new();
                let four = conn == Connectivity::Four;
                let total = plan(grid, four, (MIN_NODES, STRIP_NODES), &mut s);
                let striped = total > 0;
                // The checkerboard has cuts at 4-connectivity only; the
                // platforms at both; the noise at neither.
                let expected = match name {
                    "checker" => conn == Connectivity::Four,
                    "platforms" => true,
                    _ => false,
                };
                assert_eq!(striped, expected, "{name} {conn:?}");
                let mut t = Tracer::new();
                let out = t.outlines(grid, &opts);
                assert_eq!(out, whole(grid, &opts), "{name} {conn:?}");
                if striped {
                    // The output was sized by the plan's count: exactly.
                    assert_eq!(total, out.num_vertices() as u64, "{name} {conn:?}");
                }
                assert_eq!(t.outlines(grid, &opts), out, "{name} {conn:?}, reused");
                // Bridged rings strip by strip: the whole grid's, on one
                // thread or two, the holed blocks' channels within their
                // strips.
                let mut b = Tracer::new();
                b.strip_sizes = Some((u64::MAX, 0));
                let one = b.bridged(grid, &opts);
                assert_eq!(t.bridged(grid, &opts), one, "{name} {conn:?}, bridged");
                let mut two = Tracer::new().with_threads(2);
                assert_eq!(
                    two.bridged(grid, &opts),
                    one,
                    "{name} {conn:?}, bridged, 2 threads"
                );
                if name == "platforms" {
                    assert!(one.num_holes() > 0, "{name}: holes joined");
                }
            }
        }
    }

    #[test]
    fn small_strips_bridge_as_the_whole_grid() {
        // Holed blocks of 3×3 in bars of rows, with a cut between bars:
        // strips of a bar or two, each with holes to join.
        let grid = Grid::from_fn(60, 40, |x, y| {
            let (bx, by) = (x % 4, y % 5);
            by < 3 && bx < 3 && !(bx == 1 && by == 1) || by == 3 && x % 9 == 0
        })
        .unwrap();
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let opts = OutlineOptions::default().with_connectivity(conn);
            let mut whole = Tracer::new();
            whole.strip_sizes = Some((u64::MAX, 0));
            let one = whole.bridged(&grid, &opts);
            assert!(one.num_holes() > 20, "{conn:?}: {} holes", one.num_holes());
            for threads in [1, 2, 3] {
                let mut t = Tracer::new().with_threads(threads);
                t.strip_sizes = Some((0, 40));
                let mut s = Vec::new();
                assert!(plan(&grid, conn == Connectivity::Four, (0, 40), &mut s) > 0);
                assert!(s.len() > 3, "{conn:?}: {} strips", s.len());
                let mut out = Bridged::default();
                t.bridged_into(&grid, &opts, &mut out);
                assert_eq!(out, one, "{conn:?}, {threads} threads");
                // Reused, the output buffer holds only the new trace.
                t.bridged_into(&grid, &opts, &mut out);
                assert_eq!(out, one, "{conn:?}, {threads} threads, reused");
            }
        }
    }

    #[test]
    fn parts_are_strip_batches_and_stop_when_asked() {
        // Bars of two rows with an empty row between: a cut every third row.
        let grid = Grid::from_fn(50, 30, |x, y| y % 3 != 2 && x % 7 != 3).unwrap();
        let opts = OutlineOptions::default();
        let one = whole(&grid, &opts);
        for threads in [1, 2] {
            let mut t = Tracer::new().with_threads(threads);
            // A cut after every 40 nodes or more: strips of a bar or two.
            t.strip_sizes = Some((0, 40));
            let mut parts = Vec::new();
            assert!(t.outlines_in_parts(&grid, &opts, &mut |o| {
                parts.push(o.clone());
                true
            }));
            assert!(parts.len() > 3, "{threads} threads: {} parts", parts.len());
            assert!(parts.iter().all(|p| p.source == one.source));
            // Every part's points are in the grid's rows, in order.
            let firsts: Vec<i32> = parts.iter().map(|p| p.points()[0].y).collect();
            assert!(firsts.windows(2).all(|w| w[0] < w[1]), "{firsts:?}");
            assert_eq!(joined(&parts), one, "{threads} threads");
            // Taking the buffer leaves the next part whole.
            let mut taken = Vec::new();
            assert!(t.outlines_in_parts(&grid, &opts, &mut |o| {
                taken.push(std::mem::take(o));
                true
            }));
            assert_eq!(taken, parts, "{threads} threads, buffers taken");
            let mut seen = 0;
            assert!(!t.outlines_in_parts(&grid, &opts, &mut |_| {
                seen += 1;
                seen < 2
            }));
            assert_eq!(seen, 2, "{threads} threads: stopped at the second part");
        }
        // A grid without strips: one part, the whole.
        let mut parts = Vec::new();
        assert!(Tracer::new().outlines_in_parts(&grid, &opts, &mut |o| {
            parts.push(o.clone());
            true
        }));
        assert_eq!(parts, [one]);
    }

    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        /// Random grids with empty rows here and there (cuts), cut into
        /// strips of a few nodes: outlines and bridged rings as the whole
        /// grid's, on one thread or two.
        #[test]
        fn random_grids_in_small_strips_trace_and_bridge_as_whole_ones(
            (w, h, cells) in (1u32..30, 1u32..30).prop_flat_map(|(w, h)| {
                (Just(w), Just(h), proptest::collection::vec(0u8..8, (w * h) as usize))
            }),
            gaps in proptest::collection::vec(any::<bool>(), 30),
            strip in 0u64..80,
            eight in any::<bool>(),
            threads in 1usize..3,
        ) {
            // Solid about 5 in 8 of the cells, rows of gaps left empty.
            let grid = Grid::from_fn(w, h, |x, y| {
                !gaps[y as usize] && cells[(y * w + x) as usize] < 5
            }).unwrap();
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            let opts = OutlineOptions::default().with_connectivity(conn);
            let mut plain = Tracer::new();
            plain.strip_sizes = Some((u64::MAX, 0));
            let mut t = Tracer::new().with_threads(threads);
            t.strip_sizes = Some((0, strip));
            prop_assert_eq!(t.outlines(&grid, &opts), plain.outlines(&grid, &opts));
            prop_assert_eq!(t.bridged(&grid, &opts), plain.bridged(&grid, &opts));
        }
    }

    #[test]
    fn cuts_are_rows_no_solid_cell_joins_across() {
        // Rows: a cell, a cell below-right of it, then one under that.
        let grid = Grid::from_fn(130, 3, |x, y| {
            (y, x) == (0, 63) || (y, x) == (1, 64) || (y, x) == (2, 64)
        })
        .unwrap();
        // Between rows 0 and 1 the cells touch diagonally only (across a
        // word boundary); between rows 1 and 2 one stands over the other.
        assert!(is_cut(&grid, 1, true));
        assert!(!is_cut(&grid, 1, false));
        assert!(!is_cut(&grid, 2, true));
        assert!(!is_cut(&grid, 2, false));
        let mirrored =
            Grid::from_fn(130, 2, |x, y| (y, x) == (0, 64) || (y, x) == (1, 63)).unwrap();
        assert!(is_cut(&mirrored, 1, true));
        assert!(!is_cut(&mirrored, 1, false));
    }
}
