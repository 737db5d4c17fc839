//! Tracing on several threads ([`crate::Tracer::with_threads`]): the lattice
//! rows are cut into one band per thread, each band is swept and walked on its
//! own thread, and the bands are joined. The output is byte-identical to one
//! thread's: the same nodes, links and rings, met in the same canonical order.
//!
//! 1. A counting pass gives each lattice row's number of nodes, so the bands
//!    get about equal shares of nodes, and each band its own range of node
//!    numbers (starting at a multiple of 64, so that bands share no word of
//!    the pinch bitmap). Numbers are in (y, x) order, as in one sweep.
//! 2. Each band sweeps its rows with the real cell rows around them, so it
//!    makes exactly the nodes and links one sweep makes there, except those
//!    that need an earlier band: edges up into it (`dangling`) and hole
//!    witnesses in it (`deferred`). As it goes, it walks the rings that lie
//!    inside it, in windows while their nodes are in cache, exactly as the
//!    one-thread walk does (`window.rs`): from its tops (the only nodes a
//!    ring can start at), splitting rings at points they pass twice
//!    (4-connectivity). A walk that steps out of the band's swept nodes (an
//!    edge not linked yet) or below its top (not the ring's smallest node)
//!    puts its links back and leaves the ring to the join; so does a hole
//!    whose witness is in an earlier band. A ring inside a band is met there
//!    at its smallest node, which is a top of that band.
//! 3. Joining the bands in order resolves the links they deferred from the
//!    nodes each band leaves open at its bottom; the node graph is then the
//!    one-thread sweep's. One thread walks what is left (rings that cross a
//!    band border, and stretches split off them), merges all rings by their
//!    first node (the canonical order), gives holes their polygon through
//!    their witness (a ring earlier in that order), and copies the points
//!    into place.

use super::assemble::{group_by_polygon, ring_of, Rings, VISITED};
use super::scan::{count_row, guess_nodes, sweep_row, table_pays, BandLinks, Ctx, NONE};
use super::window::{join_walk, walk_top, Sink, View, Walked, Windows, JOINED};
use crate::{Grid, Outlines, Point};

/// Below this many cells a grid is traced on one thread: splitting costs
/// more than it saves.
pub(crate) const MIN_CELLS: u64 = 1 << 18;

/// The most bands a trace is cut into, whatever the number of threads.
const MAX_BANDS: usize = 256;

/// Nor with fewer nodes than this: as a look at a few rows guesses
/// ([`guess_nodes`]), then as a count of every row tells.
#[cfg(not(test))]
const MIN_NODES: u64 = 1 << 18;
#[cfg(test)]
const MIN_NODES: u64 = 1;

/// Nor with more nodes per cell than this (a checkerboard has 2, noise
/// 0.75, caves 0.18): there the work is mostly streaming memory, which
/// scales poorly on the project's 2-core machine (`benches/growth.rs`'s copy
/// line: 0.75–1.43×), while the bands' extra pass over the output costs; a
/// banded checkerboard measured slower than one thread, and once outlines
/// without holes kept no polygon lists, 121 against 130 ms (reused output,
/// one run each): not worth the bands' own copy of every point (268 MB
/// more on a 4096² checkerboard).
#[cfg(not(test))]
const MAX_NODES_PER_CELL: u64 = 1;
#[cfg(test)]
const MAX_NODES_PER_CELL: u64 = u64::MAX / (1 << 40);

/// One band of lattice rows and what its sweep left for the join.
/// (Aligned to its own cache lines: each band's thread pushes to its
/// vectors all the time, so their lengths should share no line with
/// another band's.)
#[derive(Default, Debug)]
#[repr(align(128))]
struct Band {
    /// Lattice rows `y0..y1`.
    y0: u32,
    y1: u32,
    /// Its nodes are `base..base + len`.
    base: u32,
    len: u32,
    links: BandLinks,
    cands: Vec<(u32, u32)>,
    /// `open` after the band's last row: the node at the top of each vertical
    /// edge still open below the band (where the band has one).
    open: Vec<u32>,
    /// First node of each of the band's lattice rows.
    row_start: Vec<u32>,
}

/// The buffers of a banded trace, kept by the tracer between calls.
#[derive(Default, Debug)]
pub(crate) struct Scratch {
    bands: Vec<Band>,
    walked: Vec<Walked>,
    counts: Vec<u32>,
    open: Vec<u32>,
    tops: Vec<u32>,
    cands: Vec<(u32, u32)>,
}

/// Runs `f` on every job, on rayon's threads with the `threads` feature
/// (else one after the other).
pub(super) fn run_all<T: Send>(jobs: Vec<T>, f: impl Fn(T) + Sync + Send) {
    #[cfg(feature = "threads")]
    {
        use rayon::prelude::*;
        jobs.into_par_iter().for_each(f);
    }
    #[cfg(not(feature = "threads"))]
    jobs.into_iter().for_each(f);
}

/// The outlines of `grid` in `threads` bands, into `out` (as
/// `Tracer::outlines_into`); `pos`, `next` and `pinch` are the tracer's
/// node arrays. Returns false (doing nothing) where one thread does better
/// or must: fewer than [`MIN_NODES`] nodes (guessed from a few rows, then
/// counted), or more than the join's marks hold (2^30).
#[allow(clippy::too_many_arguments)]
pub(crate) fn outlines<const FOUR: bool>(
    grid: &Grid,
    threads: usize,
    pos: &mut Vec<Point>,
    next: &mut Vec<u32>,
    pinch: &mut Vec<u64>,
    rings: &mut Rings,
    scratch: &mut Scratch,
    out: &mut Outlines,
) -> bool {
    let (w, h) = (grid.width(), grid.height());
    // Any number of threads is taken; more bands than this only cost.
    let threads = threads.clamp(1, MAX_BANDS);
    let nwords = w as usize / 64 + 1;
    let zero = vec![0u64; grid.words_per_row()];
    let rows = |y: u32| -> (&[u64], &[u64]) {
        let above: &[u64] = if y > 0 { grid.row(y - 1) } else { &zero };
        let below: &[u64] = if y < h { grid.row(y) } else { &zero };
        (above, below)
    };
    // Most grids too small in nodes to band (a 4096² platformer's 160,568)
    // are told so by a look at a few rows, before a count of every row
    // that would be thrown away (0.7-1.3 ms there, of a 4-6 ms trace).
    // (Not in tests, whose grids of a few nodes band on purpose, and whose
    // small ones the sample may miss.)
    if !cfg!(test) && guess_nodes(grid) < MIN_NODES {
        return false;
    }
    // 1. Nodes per lattice row (none between equal cell rows), and the bands.
    let counts = &mut scratch.counts;
    counts.clear();
    counts.extend((0..=h).map(|y| {
        if y > 0 && y < h && grid.row(y - 1) == grid.row(y) {
            return 0;
        }
        let (a, b) = rows(y);
        count_row(a, b, nwords)
    }));
    let total: u64 = counts.iter().map(|&c| c as u64).sum();
    let dense = total > w as u64 * h as u64 * MAX_NODES_PER_CELL;
    if total < MIN_NODES || dense || total + 64 * threads as u64 >= JOINED as u64 {
        return false;
    }
    let bands = &mut scratch.bands;
    bands.resize_with(threads, Band::default);
    let share = total.div_ceil(threads as u64).max(1);
    let (mut nb, mut y0, mut acc, mut base) = (0usize, 0u32, 0u64, 0u32);
    for y in 0..=h {
        acc += counts[y as usize] as u64;
        if y == h || (acc >= share && nb + 1 < threads) {
            let band = &mut bands[nb];
            (band.y0, band.y1, band.base, band.len) = (y0, y + 1, base, acc as u32);
            // At least one slot after the band's nodes in its share: a
            // pinch's partner test reads the node after the last.
            base = (base + acc as u32 + 1).next_multiple_of(64);
            (nb, y0, acc) = (nb + 1, y + 1, 0);
        }
    }
    bands.truncate(nb);
    // Every node's slots are written by the sweep; the gaps between bands
    // hold no point, so no pinch partner is found there.
    let slots = base as usize + 64;
    if pos.len() < slots + 1 {
        pos.resize(slots + 1, Point::new(-1, -1));
        next.resize(slots + 1, NONE);
    }
    for b in bands.iter() {
        pos[(b.base + b.len) as usize..(b.base + b.len + 1).next_multiple_of(64) as usize]
            .fill(Point::new(-1, -1));
    }
    pinch.clear();
    pinch.resize(slots / 64 + 2, 0);

    // 2. Sweep the bands (walking their inner rings as they go), then join
    // their links.
    // Each band's share of the node arrays: its nodes and the gap after them
    // (and of the pinch bitmap, the words of those nodes: bases are multiples of 64).
    let lens: Vec<usize> = bands
        .windows(2)
        .map(|b| (b[1].base - b[0].base) as usize)
        .chain([usize::MAX])
        .collect();
    let words: Vec<usize> = lens.iter().map(|l| l / 64).collect();
    let walked = &mut scratch.walked;
    walked.resize_with(bands.len() + 1, Walked::default);
    walked.truncate(bands.len() + 1);
    {
        let jobs: Vec<_> = bands
            .iter_mut()
            .zip(split_by(pos, &lens))
            .zip(split_by(next, &lens))
            .zip(split_by(pinch, &words))
            .zip(walked.iter_mut())
            .map(|((((band, pos), next), pinch), walked)| (band, pos, next, pinch, walked))
            .collect();
        run_all(jobs, |(band, pos, next, pinch, walked)| {
            sweep_band::<FOUR>(grid, band, pos, next, pinch, nwords, walked)
        });
    }
    let open = &mut scratch.open;
    open.clear();
    open.resize(w as usize + 1, NONE);
    for band in bands.iter_mut() {
        for &(i, col) in &band.links.deferred {
            band.cands[i as usize].1 = open[col as usize];
        }
        for &(x, n, up_out) in &band.links.dangling {
            let m = open[x as usize];
            debug_assert_ne!(m, NONE, "an edge up reaches an earlier band");
            let (src, dst) = if up_out { (n, m) } else { (m, n) };
            next[src as usize] = dst;
        }
        // Vertical edges below the band's last lattice row: where the cells
        // of its last cell row differ across a column.
        if band.y1 <= h {
            let row = grid.row(band.y1 - 1);
            let cell = |x: u32| x < w && row[(x / 64) as usize] >> (x % 64) & 1 == 1;
            for x in 0..=w {
                let left = x > 0 && cell(x - 1);
                if left != cell(x) && band.open[x as usize] != NONE {
                    open[x as usize] = band.open[x as usize];
                }
            }
        }
    }

    let bands_base: Vec<u32> = bands.iter().map(|b| b.base).collect();
    // 3. The rest, on this thread; then merge.
    let (tops, cands) = (&mut scratch.tops, &mut scratch.cands);
    tops.clear();
    cands.clear();
    for (b, w) in bands.iter().zip(walked.iter()) {
        tops.extend_from_slice(&w.left);
        cands.extend_from_slice(&b.cands);
    }
    let nb = bands.len();
    let join = &mut walked[nb];
    join.clear();
    join_walk::<FOUR>(tops, cands, pos, next, pinch, join);
    merge(walked, &bands_base, next, rings, out);
    true
}

/// Lengthens `points` to `len` (with default points). A large fresh
/// output's memory is new to the process (glibc maps every block over 32 MB
/// afresh) and touched for the first time here, at about 0.7 ms a MB on the
/// project's machines: so large ones are filled on every thread (4096²
/// noise, 100 MB: 47–62 → 28–35 ms; alternating, rotated, the whole
/// 2-thread trace 348 → 333 and 331 → 325 ms). Smaller ones measured no
/// faster that way (caves, 24 MB: 63 → 66 and 72 → 76 ms), likely memory
/// the allocator had already.
fn grow(points: &mut Vec<Point>, len: usize) {
    let more = len - points.len();
    #[cfg(feature = "threads")]
    if more >= 1 << 22 {
        use rayon::prelude::*;
        points.par_extend(rayon::iter::repeat_n(Point::default(), more));
        return;
    }
    points.resize(len, Point::default());
}

/// `all` cut into consecutive slices of these lengths (the last one takes
/// the rest).
fn split_by<'a, T>(all: &'a mut [T], lens: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(lens.len());
    let mut rest = all;
    for (b, &len) in lens.iter().enumerate() {
        let len = if b + 1 == lens.len() {
            rest.len()
        } else {
            len.min(rest.len())
        };
        let (head, tail) = rest.split_at_mut(len);
        out.push(head);
        rest = tail;
    }
    out
}

/// Sweeps the band's lattice rows into its slices (node `base + i` at `i`),
/// walking the rings that lie inside the band into `walked` as it goes, in
/// windows (`window.rs`: band k - LAG's once band k is swept, while their
/// nodes are in cache). Rings that leave the band (or whose hole's witness
/// is in an earlier band) are left to the join.
#[allow(clippy::too_many_arguments)]
fn sweep_band<const FOUR: bool>(
    grid: &Grid,
    band: &mut Band,
    pos: &mut [Point],
    next: &mut [u32],
    pinch: &mut [u64],
    nwords: usize,
    walked: &mut Walked,
) {
    let (w, h) = (grid.width(), grid.height());
    let zero = vec![0u64; grid.words_per_row()];
    band.open.clear();
    band.open.resize(w as usize + 1, NONE);
    band.links.dangling.clear();
    band.links.deferred.clear();
    band.links.tops.clear();
    band.cands.clear();
    band.row_start.clear();
    // Points are written by index: the buffer keeps its length between
    // traces (truncated to the band's points), and grows only if short.
    let mut points = std::mem::take(&mut walked.points);
    walked.clear();
    walked.ring_starts.push(0);
    if points.len() < band.len as usize {
        points.resize(band.len as usize, Point::default());
    }
    walked.points = points;
    let mut stack = std::mem::take(&mut walked.stack);
    let (mut k, mut cand) = (0usize, 0usize);
    let base = band.base;
    // Walks the band's tops `from..to` over the nodes swept so far.
    let mut walk_tops = |band: &mut Band,
                         pos: &mut [Point],
                         next: &mut [u32],
                         pinch: &[u64],
                         len: u32,
                         from: usize,
                         to: usize| {
        // A pinch's partner test reads the node after the last one (the
        // band's share has a slot past its nodes).
        pos[(len - base) as usize] = Point::new(-1, -1);
        let mut view = View {
            base,
            pos,
            next,
            pinch,
            cands: &band.cands,
        };
        let mut sink = Sink {
            points: &mut walked.points,
            ring_starts: &mut walked.ring_starts,
            start: &mut walked.start,
            witness: &mut walked.witness,
            witness_ring: &mut walked.witness_ring,
            left: &mut walked.left,
            stack: &mut stack,
        };
        for &top in &band.links.tops[from..to] {
            k = walk_top::<FOUR>(&mut view, top, len, k, &mut cand, &mut sink);
        }
    };
    let mut windows = Windows::new(base, band.y0);
    let mut len = base;
    let mut last_start = base;
    for y in band.y0..band.y1 {
        band.row_start.push(len);
        let quiet = y > band.y0 && band.row_start[band.row_start.len() - 2] == len;
        if quiet && y < h && grid.row(y - 1) == grid.row(y) {
            continue;
        }
        let above: &[u64] = if y > 0 { grid.row(y - 1) } else { &zero };
        let below: &[u64] = if y < h { grid.row(y) } else { &zero };
        let mut cx = Ctx {
            y,
            below,
            base,
            band: true,
            pos: &mut pos[..],
            next: &mut next[..],
            pinch: &mut pinch[..],
            open: &mut band.open[..],
            cands: &mut band.cands,
            links: &mut band.links,
            len,
            pending: NONE,
        };
        if table_pays(len - last_start, w) {
            sweep_row::<FOUR, true>(&mut cx, above, below, nwords);
        } else {
            sweep_row::<FOUR, false>(&mut cx, above, below, nwords);
        }
        last_start = len;
        len = cx.len;
        if let Some((from, to)) = windows.after_row(len, y, band.links.tops.len()) {
            walk_tops(band, pos, next, pinch, len, from, to);
        }
    }
    debug_assert_eq!(len - band.base, band.len, "the count pass agrees");
    let tops = band.links.tops.len();
    walk_tops(band, pos, next, pinch, len, windows.rest(), tops);
    walked.points.truncate(k);
    walked.stack = stack;
}

/// Merges the walks' rings by first node into `out`, numbering polygons in
/// that order and giving each hole its witness's polygon. Rings come in runs
/// from one walk (a band's, between the join's few): each run's points are
/// copied at once.
fn merge(
    walked: &mut [Walked],
    bases: &[u32],
    next: &[u32],
    rings: &mut Rings,
    out: &mut Outlines,
) {
    let nw = walked.len();
    rings.polygon.clear();
    rings.holes.clear();
    rings.num_polygons = 0;
    out.flat.ring_starts.clear();
    out.flat.ring_starts.push(0);
    for w in walked.iter_mut() {
        w.polygon.clear();
    }
    let mut heads = vec![0usize; nw];
    // (walk, first point, end) of each run, and the points so far.
    let mut runs: Vec<(usize, usize, usize)> = Vec::new();
    let mut at = 0usize;
    loop {
        // The walk with the smallest next ring, and how far its run goes.
        let mut best: Option<(u32, usize)> = None;
        for (s, w) in walked.iter().enumerate() {
            if let Some(&first) = w.start.get(heads[s]) {
                if best.is_none_or(|(b, _)| first < b) {
                    best = Some((first, s));
                }
            }
        }
        let Some((_, s)) = best else { break };
        let bound = walked
            .iter()
            .enumerate()
            .filter(|&(o, _)| o != s)
            .filter_map(|(o, w)| w.start.get(heads[o]).copied())
            .min()
            .unwrap_or(u32::MAX);
        let (from, to) = {
            let w = &walked[s];
            (
                heads[s],
                heads[s] + w.start[heads[s]..].partition_point(|&f| f < bound),
            )
        };
        for i in from..to {
            let (witness, local) = (walked[s].witness[i], walked[s].witness_ring[i]);
            let polygon = if witness == NONE {
                rings.num_polygons += 1;
                rings.num_polygons - 1
            } else {
                rings.holes.push(rings.polygon.len() as u32);
                // The witness's walk and ring there: found by this walk
                // itself, or looked up from the witness node.
                let (src, local) = if local != NONE {
                    (s, local as usize)
                } else {
                    let v = next[witness as usize];
                    debug_assert!(v & VISITED != 0, "the witness ring was walked");
                    let slot = v & !(VISITED | JOINED);
                    let src = if v & JOINED != 0 {
                        nw - 1
                    } else {
                        bases.partition_point(|&b| b <= witness) - 1
                    };
                    (src, ring_of(&walked[src].ring_starts, slot) as usize)
                };
                debug_assert!(src != s || local < i, "the witness ring comes first");
                walked[src].polygon[local]
            };
            rings.polygon.push(polygon);
            walked[s].polygon.push(polygon);
        }
        let w = &walked[s];
        let (a, b) = (w.ring_starts[from] as usize, w.ring_starts[to] as usize);
        let shift = at as u32 - a as u32;
        out.flat
            .ring_starts
            .extend(w.ring_starts[from + 1..=to].iter().map(|&r| r + shift));
        runs.push((s, a, b));
        at += b - a;
        heads[s] = to;
    }
    // The points, run by run, on every thread. A buffer already long enough
    // is not cleared first: every point is written.
    let points = &mut out.flat.points;
    if points.len() < at {
        grow(points, at);
    }
    points.truncate(at);
    let mut jobs = Vec::with_capacity(runs.len());
    let mut rest = &mut points[..];
    for &(s, a, b) in &runs {
        let (dst, r) = rest.split_at_mut(b - a);
        jobs.push((dst, &walked[s].points[a..b]));
        rest = r;
    }
    run_all(jobs, |(dst, src)| dst.copy_from_slice(src));
    group_by_polygon(rings, out);
}

#[cfg(test)]
mod tests {
    use crate::{Connectivity, Grid, OutlineOptions, Tracer};
    use proptest::prelude::*;

    fn banded(threads: usize) -> Tracer {
        let mut t = Tracer::new().with_threads(threads);
        t.min_cells = Some(0);
        t
    }

    /// Every band count, and one thread in windows (`window.rs`; windows of
    /// a few nodes in tests), give the plain sweep and walk's output, on
    /// grids of every kind; so does bridged output from windows (channel
    /// ends found through where the merge moved each node's point).
    fn same(grid: &Grid) {
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let opts = OutlineOptions::default().with_connectivity(conn);
            let mut plain = Tracer::new();
            let one = plain.outlines(grid, &opts);
            for threads in [2, 3, 5, 16] {
                let many = banded(threads).outlines(grid, &opts);
                assert_eq!(many, one, "{threads} bands, {conn:?}, {grid:?}");
            }
            let mut windowed = Tracer::new();
            windowed.window_cells = Some(0);
            assert_eq!(
                windowed.outlines(grid, &opts),
                one,
                "windows, {conn:?}, {grid:?}"
            );
            // Again, reusing the windowed tracer's buffers.
            assert_eq!(
                windowed.outlines(grid, &opts),
                one,
                "windows, {conn:?}, reused"
            );
            // Cut into strips at every cut after three nodes, on one thread
            // and a strip per thread (`strips.rs`); fresh, then reused.
            for threads in [1, 3] {
                let mut striped = banded(threads);
                striped.strip_sizes = Some((0, 3));
                for round in ["fresh", "reused"] {
                    let got = striped.outlines(grid, &opts);
                    assert_eq!(
                        got, one,
                        "strips, {threads} threads, {round}, {conn:?}, {grid:?}"
                    );
                    // In parts: put end to end, the same.
                    let mut parts = Vec::new();
                    assert!(striped.outlines_in_parts(grid, &opts, &mut |o| {
                        parts.push(o.clone());
                        true
                    }));
                    assert_eq!(
                        super::super::strips::joined(&parts),
                        one,
                        "strips in parts, {threads} threads, {round}, {conn:?}, {grid:?}"
                    );
                }
            }
            let bridged = plain.bridged(grid, &opts);
            assert_eq!(
                windowed.bridged(grid, &opts),
                bridged,
                "windows, {conn:?}, bridged"
            );
        }
    }

    #[test]
    fn a_large_output_is_the_same_in_bands() {
        // 4096 × 2048 noise: 6.3 M points, so the bands' output is grown
        // on every thread (`grow`); fresh and reused outputs.
        let grid = super::super::noise(4096, 2048, 0x2545_F491_4F6C_DD1D);
        let opts = OutlineOptions::default();
        let one = Tracer::new().outlines(&grid, &opts);
        assert!(one.num_vertices() >= 1 << 22, "{}", one.num_vertices());
        let mut two = banded(2);
        assert_eq!(two.outlines(&grid, &opts), one);
        let mut kept = crate::Outlines::default();
        two.outlines_into(&grid, &opts, &mut kept);
        assert_eq!(kept, one);
    }

    #[test]
    fn any_number_of_threads_is_taken() {
        let grid = Grid::from_fn(70, 40, |x, y| (x * 7 + y * 3) % 5 < 2).unwrap();
        let opts = OutlineOptions::default();
        let one = Tracer::new().outlines(&grid, &opts);
        for n in [usize::MAX, 1 << 40, 257] {
            assert_eq!(banded(n).outlines(&grid, &opts), one, "{n} threads");
        }
        assert_eq!(Tracer::new().with_threads(usize::MAX).threads(), usize::MAX);
    }

    #[test]
    fn bands_and_windows_trace_as_the_plain_walk_does() {
        for kind in testkit::MapKind::ALL {
            for size in [1, 2, 7, 64, 65, 200] {
                // (testkit's Grid is another build of this crate's.)
                let g = kind.generate(size, size.max(3) - 2, 7);
                same(&Grid::from_fn(g.width(), g.height(), |x, y| g.get(x, y)).unwrap());
            }
        }
        same(&Grid::new(0, 0).unwrap());
        same(&Grid::new(5, 0).unwrap());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]
        #[test]
        fn random_grids_trace_in_bands_and_windows_as_in_one_walk(
            (w, h, cells) in (1u32..40, 1u32..40).prop_flat_map(|(w, h)| {
                (Just(w), Just(h), proptest::collection::vec(0u8..4, (w * h) as usize))
            }),
            density in 1u8..4,
        ) {
            let bits: Vec<bool> = cells.iter().map(|&c| c < density).collect();
            same(&Grid::from_bools(w, h, &bits).unwrap());
        }
    }
}
