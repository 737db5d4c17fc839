//! One chunk's chains (`Colliders::ChunkChains`, `docs/live.md`, "Chunked
//! colliders"), traced straight from the chunk's cells.
//!
//! A chunk's chains are the outline of its own cells (cells past its border
//! counted empty) less the unit edges along its border that face a solid
//! cell across it: those are cuts between chunks, not outline. So the chunk
//! is swept as `outline::scan` sweeps a grid (the same rows, nodes and
//! links), its rings are walked as `outline::assemble` walks them (split
//! where a ring would touch itself, 4-connectivity) but with no polygons or
//! holes to sort out, and each ring is cut into open chains where it runs
//! along a cut. A ring with no cut is a closed chain. The chains come in
//! their rings' order (by first node: top to bottom, left to right), each
//! open chain starting where its stretch leaves a cut.
//!
//! `LiveMap` did this before with a whole [`crate::Tracer`] pass on the
//! cropped chunk (polygons grouped, holes given their polygon, an `Outlines`
//! built) and a cell lookup per border unit. This does neither (8 % fewer
//! instructions per update and 3–5 % less time on 1,000 random edits of the
//! 4096² platformer in chunks of 16; `docs/live.md`, "Measured"). The tests
//! compare the two. Every chunk's chains are then kept in an [`Arena`].

use crate::outline::assemble::{walk_ring, VISITED};
use crate::outline::scan::{sweep_row, BandLinks, Ctx, NONE};
use crate::{Grid, Point};

/// The runs of `points` that `ends` cut it into (each end from the first
/// point, as [`FlatChains`] and [`Arena`] keep them), with each end's flag.
pub(crate) fn runs<'a>(
    points: &'a [Point],
    ends: &'a [(u32, bool)],
) -> impl ExactSizeIterator<Item = (&'a [Point], bool)> + 'a {
    ends.iter().enumerate().map(move |(k, &(e, flag))| {
        let s = if k == 0 { 0 } else { ends[k - 1].0 as usize };
        (&points[s..e as usize], flag)
    })
}

/// A chunk's chains in flat buffers, reused from chunk to chunk: what an
/// update builds before it knows whether the chunk changed.
#[derive(Clone, Default, Debug, PartialEq, Eq)]
pub(crate) struct FlatChains {
    pub points: Vec<Point>,
    /// Per chain: where its points end, and whether it is closed.
    pub ends: Vec<(u32, bool)>,
}

impl FlatChains {
    pub fn clear(&mut self) {
        self.points.clear();
        self.ends.clear();
    }

    /// Ends the chain begun after the last one.
    pub fn end(&mut self, closed: bool) {
        self.ends.push((self.points.len() as u32, closed));
    }

    #[cfg(test)]
    pub fn chains(&self) -> impl ExactSizeIterator<Item = (&[Point], bool)> + '_ {
        runs(&self.points, &self.ends)
    }
}

/// Every chunk's chains in shared buffers (`LiveMap` with
/// `Colliders::ChunkChains`): a chunk's chains are a run of `ends`, their
/// points a run of `points`. A rebuilt chunk's chains are appended and its
/// old runs left behind; the buffers are compacted once what is left behind
/// is a quarter of them, into room for a third as much again as is live
/// (exactly what the next quarter left behind needs, so a map whose
/// chains keep their size never grows a buffer between compactions: each
/// growth was a copy of the whole row), and grow by an eighth at a time
/// past that. So a rebuilt
/// chunk costs no allocation of its own (it was one per chain and one per
/// chunk, each freed again at the next rebuild), and the arena holds at
/// most about a third as much again as its live chains (past a floor). `LiveMap` keeps one
/// per row of chunks, so that growing or compacting one copies a row's
/// chains (about 100 KB on a 4096² cave map in chunks of 16), not the
/// map's.
#[derive(Default, Debug)]
pub(crate) struct Arena {
    spans: Vec<Span>,
    points: Vec<Point>,
    /// Per chain: where its points end (from its chunk's first point), and
    /// whether it is closed.
    ends: Vec<(u32, bool)>,
    /// Points and ends no span refers to any more.
    dead_points: usize,
    dead_ends: usize,
}

/// Room for `more` in `v`, growing it by an eighth at least rather than
/// doubling (an arena grows at every rebuild; doubling would leave up to
/// half of it unused).
fn grow<T>(v: &mut Vec<T>, more: usize) {
    if v.capacity() - v.len() < more {
        v.reserve_exact(more.max(v.len() / 8));
    }
}

/// An [`Arena`] is compacted only once this many points are dead.
const COMPACT_FROM: usize = 256;

/// One chunk's runs in an [`Arena`].
#[derive(Clone, Copy, Default, Debug)]
struct Span {
    points: usize,
    ends: usize,
    chains: u32,
    /// Its number of points (so that comparing or replacing it reads
    /// nothing of its runs when the counts already differ).
    len: u32,
}

impl Arena {
    /// An arena of `n` chunks, none with chains.
    pub fn new(n: usize) -> Arena {
        Arena {
            spans: vec![Span::default(); n],
            ..Arena::default()
        }
    }

    /// Chunk `c`'s chains: points, closed.
    #[cfg(test)]
    pub fn chains(&self, c: usize) -> impl ExactSizeIterator<Item = (&[Point], bool)> + '_ {
        let (points, ends) = self.runs(c);
        runs(points, ends)
    }

    /// Chunk `c`'s points and its chains' ends in them (from its first
    /// point), as [`crate::ChunkColliders`] holds them.
    pub fn runs(&self, c: usize) -> (&[Point], &[(u32, bool)]) {
        let span = self.spans[c];
        (
            &self.points[span.points..span.points + span.len as usize],
            &self.ends[span.ends..span.ends + span.chains as usize],
        )
    }

    /// Whether chunk `c` has no chain.
    pub fn is_empty(&self, c: usize) -> bool {
        self.spans[c].chains == 0
    }

    /// Whether chunk `c`'s chains are exactly `flat`'s.
    pub fn same_as(&self, c: usize, flat: &FlatChains) -> bool {
        let span = self.spans[c];
        let n = span.chains as usize;
        n == flat.ends.len()
            && span.len as usize == flat.points.len()
            && self.ends[span.ends..span.ends + n] == flat.ends[..]
            && self.points[span.points..span.points + flat.points.len()] == flat.points[..]
    }

    /// Makes `flat` chunk `c`'s chains.
    pub fn set(&mut self, c: usize, flat: &FlatChains) {
        let old = self.spans[c];
        self.dead_points += old.len as usize;
        self.dead_ends += old.chains as usize;
        self.spans[c] = Span {
            points: self.points.len(),
            ends: self.ends.len(),
            chains: flat.ends.len() as u32,
            len: flat.points.len() as u32,
        };
        grow(&mut self.points, flat.points.len());
        grow(&mut self.ends, flat.ends.len());
        self.points.extend_from_slice(&flat.points);
        self.ends.extend_from_slice(&flat.ends);
        // At most a third as much again as what is live (past a floor).
        if self.dead_points > COMPACT_FROM && self.dead_points * 4 >= self.points.len() {
            self.compact();
        }
    }

    /// Drops the runs no chunk refers to, keeping the chunks' order.
    fn compact(&mut self) {
        let (p, e) = (
            self.points.len() - self.dead_points,
            self.ends.len() - self.dead_ends,
        );
        // The live runs with a third as much again: the dead reach a
        // quarter of the buffer just as it fills.
        let mut points = Vec::with_capacity(p + p / 3 + 1);
        let mut ends = Vec::with_capacity(e + e / 3 + 1);
        for span in &mut self.spans {
            let n = span.chains as usize;
            let (p, e) = (points.len(), ends.len());
            points.extend_from_slice(&self.points[span.points..span.points + span.len as usize]);
            ends.extend_from_slice(&self.ends[span.ends..span.ends + n]);
            (span.points, span.ends) = (p, e);
        }
        self.points = points;
        self.ends = ends;
        (self.dead_points, self.dead_ends) = (0, 0);
    }

    /// Frees the buffers' room past what they hold.
    pub fn shrink_to_fit(&mut self) {
        self.points.shrink_to_fit();
        self.ends.shrink_to_fit();
    }

    /// Heap bytes held, from the buffers' capacities.
    pub fn memory(&self) -> usize {
        self.spans.capacity() * std::mem::size_of::<Span>()
            + self.points.capacity() * std::mem::size_of::<Point>()
            + self.ends.capacity() * std::mem::size_of::<(u32, bool)>()
    }
}

/// The buffers of a chunk's trace, kept between chunks.
#[derive(Debug)]
pub(crate) struct Scratch {
    /// The chunk's cells, `wpr` words a row.
    rows: Vec<u64>,
    wpr: usize,
    /// Wide chunks: the chunk's cells cropped, and the rows across its top
    /// and bottom borders.
    window: Grid,
    across: [Grid; 2],
    /// The cells across the top (bottom) border, bit i for column i.
    top: Vec<u64>,
    bottom: Vec<u64>,
    /// Bit r: the cell across the left (right) border at row r is solid.
    left: Vec<u64>,
    right: Vec<u64>,
    zero_row: Vec<u64>,
    pos: Vec<Point>,
    next: Vec<u32>,
    pinch: Vec<u64>,
    open: Vec<u32>,
    cands: Vec<(u32, u32)>,
    links: BandLinks,
    /// The walk: each ring's nodes (4-connectivity), points, and ends.
    stack: Vec<u32>,
    points: Vec<Point>,
    ring_ends: Vec<u32>,
    /// A ring's pieces: (from, to, kept).
    pieces: Vec<(Point, Point, bool)>,
}

impl Default for Scratch {
    fn default() -> Self {
        let empty = || Grid::new(0, 0).expect("an empty grid");
        Scratch {
            rows: Vec::new(),
            wpr: 0,
            window: empty(),
            across: [empty(), empty()],
            top: Vec::new(),
            bottom: Vec::new(),
            left: Vec::new(),
            right: Vec::new(),
            zero_row: Vec::new(),
            pos: Vec::new(),
            next: Vec::new(),
            pinch: Vec::new(),
            open: Vec::new(),
            cands: Vec::new(),
            links: BandLinks::default(),
            stack: Vec::new(),
            points: Vec::new(),
            ring_ends: Vec::new(),
            pieces: Vec::new(),
        }
    }
}

/// Chunks up to this wide are read a row at a time with both cells across
/// their left and right borders, in one or two words.
const NARROW: u32 = 62;

/// Cells x0 - 1 ..= x0 + w of row y (`w <= NARROW`), bit 0 for x0 - 1;
/// cells past the grid's edge are empty.
fn strip(grid: &Grid, x0: u32, y: u32, w: u32) -> u64 {
    if y >= grid.height() {
        return 0;
    }
    let row = grid.row(y);
    let x = x0 as i64 - 1;
    let word = |k: i64| {
        if k < 0 {
            0
        } else {
            row.get(k as usize).copied().unwrap_or(0)
        }
    };
    let (k, shift) = (x.div_euclid(64), x.rem_euclid(64) as u32);
    let mut bits = word(k) >> shift;
    if shift != 0 {
        bits |= word(k + 1) << (64 - shift);
    }
    // w + 2 bits: all 64 at w = NARROW.
    bits & (u64::MAX >> (62 - w))
}

/// The chains of the `w × h` chunk of `grid` at (x0, y0), into `out`
/// (cleared first), in map coordinates. `four`: 4-connectivity.
pub(crate) fn chunk_chains(
    grid: &Grid,
    [x0, y0, w, h]: [u32; 4],
    four: bool,
    s: &mut Scratch,
    out: &mut FlatChains,
) {
    out.clear();
    let words = (h as usize).div_ceil(64);
    for mask in [&mut s.left, &mut s.right] {
        mask.clear();
        mask.resize(words, 0);
    }
    s.rows.clear();
    let mut any = false;
    if w <= NARROW {
        // One read per row gives the chunk's cells and those across its
        // left and right borders.
        s.wpr = 1;
        let inner = (1u64 << w) - 1;
        for r in 0..h {
            let bits = strip(grid, x0, y0 + r, w);
            let cells = bits >> 1 & inner;
            any |= cells != 0;
            s.rows.push(cells);
            if bits & (1 | 1 << (w + 1)) != 0 {
                s.left[r as usize / 64] |= (bits & 1) << (r % 64);
                s.right[r as usize / 64] |= (bits >> (w + 1) & 1) << (r % 64);
            }
        }
        if !any {
            return;
        }
        s.top.clear();
        s.bottom.clear();
        let top = y0.checked_sub(1).map_or(0, |y| strip(grid, x0, y, w));
        s.top.push(top >> 1 & inner);
        s.bottom.push(strip(grid, x0, y0 + h, w) >> 1 & inner);
    } else {
        s.window.reset(w, h);
        grid.crop_into(x0, y0, &mut s.window);
        if s.window.is_empty() {
            return;
        }
        s.wpr = s.window.words_per_row();
        s.rows.extend_from_slice(s.window.words());
        for (i, y) in [(0, y0.checked_sub(1)), (1, Some(y0 + h))] {
            s.across[i].reset(w, 1);
            if let Some(y) = y {
                grid.crop_into(x0, y, &mut s.across[i]);
            }
        }
        s.top.clear();
        s.top.extend_from_slice(s.across[0].row(0));
        s.bottom.clear();
        s.bottom.extend_from_slice(s.across[1].row(0));
        for (mask, x) in [
            (&mut s.left, x0 as i64 - 1),
            (&mut s.right, (x0 + w) as i64),
        ] {
            if x >= 0 && x < grid.width() as i64 {
                for r in 0..h {
                    if grid.get(x as u32, y0 + r) {
                        mask[r as usize / 64] |= 1 << (r % 64);
                    }
                }
            }
        }
    }
    let len = if four {
        let len = sweep::<true>(s, w, h);
        walk::<true>(s, len);
        len
    } else {
        let len = sweep::<false>(s, w, h);
        walk::<false>(s, len);
        len
    };
    debug_assert!(len > 0);
    let off = Point::new(x0 as i32, y0 as i32);
    let cuts = Cuts {
        w: w as i32,
        h: h as i32,
        top: &s.top,
        bottom: &s.bottom,
        left: &s.left,
        right: &s.right,
    };
    let mut start = 0;
    for &end in &s.ring_ends {
        let end = end as usize;
        split_ring(&s.points[start..end], &cuts, off, &mut s.pieces, out);
        start = end;
    }
}

/// The sweep of `outline::scan` over the chunk's `w × h` cells in
/// `s.rows`; returns the number of nodes. (Its own loop round `sweep_row`
/// rather than `Trace::scan` on a cropped grid: on 16 × 16 chunks the
/// latter's per-row bookkeeping made a chunked batch update 5–10 % slower,
/// measured interleaved on 2026-12-24.)
fn sweep<const FOUR: bool>(s: &mut Scratch, w: u32, h: u32) -> usize {
    let wpr = s.wpr;
    let nwords = w as usize / 64 + 1;
    s.open.clear();
    s.open.resize(w as usize + 1, NONE);
    s.cands.clear();
    s.zero_row.clear();
    s.zero_row.resize(wpr, 0);
    // A lattice row has at most two nodes per point.
    let room = 2 * (w as usize + 1);
    let mut len = 0u32;
    let mut zeroed = 0;
    for y in 0..=h {
        let row = |r: u32| &s.rows[r as usize * wpr..(r as usize + 1) * wpr];
        let above: &[u64] = if y > 0 { row(y - 1) } else { &s.zero_row };
        let below: &[u64] = if y < h { row(y) } else { &s.zero_row };
        // Two equal cell rows have no vertex between them. (Compared word by
        // word: a chunk's rows are a word or two, and `==` on slices calls memcmp.)
        if above.iter().zip(below).all(|(a, b)| a == b) {
            continue;
        }
        let want = len as usize + room;
        if s.pos.len() < want {
            s.pos.resize(want, Point::default());
            s.next.resize(want, NONE);
        }
        if FOUR {
            let words = want.div_ceil(64) + 1;
            if s.pinch.len() < words {
                s.pinch.resize(words, 0);
            }
            // Only what this chunk can reach is cleared.
            s.pinch[zeroed..words].fill(0);
            zeroed = words;
        }
        let mut cx = Ctx {
            y,
            below,
            base: 0,
            band: false,
            pos: &mut s.pos[..],
            next: &mut s.next[..],
            pinch: &mut s.pinch[..],
            open: &mut s.open[..],
            cands: &mut s.cands,
            links: &mut s.links,
            len,
            pending: NONE,
        };
        // (A chunk's rows are a few vertices each: the jump per cell code.)
        sweep_row::<FOUR, false>(&mut cx, above, below, nwords);
        len = cx.len;
    }
    len as usize
}

/// The ring walk of `outline::assemble::walk`, without holes and polygons:
/// the rings' points into `s.points`, their ends into `s.ring_ends`.
fn walk<const FOUR: bool>(s: &mut Scratch, len: usize) {
    let (pos, next, pinch, stack) = (&s.pos, &mut s.next, &s.pinch, &mut s.stack);
    s.points.clear();
    s.points.resize(len, Point::default());
    s.ring_ends.clear();
    let mut k = 0usize;
    for f in 0..len {
        if next[f] & VISITED == 0 {
            k = walk_ring::<FOUR>(f, k, pos, next, pinch, stack, &mut s.points);
            s.ring_ends.push(k as u32);
        }
    }
    debug_assert_eq!(k, len);
}

/// Which unit edges along a `w × h` chunk's border are cuts: bit i of `top`
/// (`bottom`) for the unit at column i of the top (bottom) border, bit r of
/// `left` (`right`) for the unit at row r of the left (right) one.
struct Cuts<'a> {
    w: i32,
    h: i32,
    top: &'a [u64],
    bottom: &'a [u64],
    left: &'a [u64],
    right: &'a [u64],
}

impl Cuts<'_> {
    /// The mask a ring edge from `a` to `b` (chunk coordinates) lies along,
    /// if it lies along the border.
    fn along(&self, a: Point, b: Point) -> Option<&[u64]> {
        if a.x == b.x && a.x == 0 {
            Some(self.left)
        } else if a.x == b.x && a.x == self.w {
            Some(self.right)
        } else if a.y == b.y && a.y == 0 {
            Some(self.top)
        } else if a.y == b.y && a.y == self.h {
            Some(self.bottom)
        } else {
            None
        }
    }
}

fn bit(mask: &[u64], i: i32) -> bool {
    mask[i as usize / 64] >> (i % 64) & 1 == 1
}

/// Splits a ring (chunk coordinates) into chains at its cuts, moved by `off`
/// into `out`: closed if it has none, else the stretches between cuts, each
/// starting where it leaves one (from the first cut on).
fn split_ring(
    ring: &[Point],
    cuts: &Cuts,
    off: Point,
    pieces: &mut Vec<(Point, Point, bool)>,
    out: &mut FlatChains,
) {
    let at = |p: Point| Point::new(p.x + off.x, p.y + off.y);
    pieces.clear();
    for (i, &a) in ring.iter().enumerate() {
        let b = ring.get(i + 1).copied().unwrap_or(ring[0]);
        let Some(mask) = cuts.along(a, b) else {
            pieces.push((a, b, true));
            continue;
        };
        // The units from a to b, each kept unless its cell across is solid.
        let d = Point::new((b.x - a.x).signum(), (b.y - a.y).signum());
        let len = (b.x - a.x).abs().max((b.y - a.y).abs());
        let mut from = a;
        let mut kept = None;
        for k in 0..len {
            let p = Point::new(a.x + d.x * k, a.y + d.y * k);
            // The unit's index along its border: its smaller end.
            let unit = if d.x != 0 {
                p.x.min(p.x + d.x)
            } else {
                p.y.min(p.y + d.y)
            };
            let keep = !bit(mask, unit);
            match kept {
                Some(was) if was != keep => {
                    pieces.push((from, p, was));
                    from = p;
                }
                _ => {}
            }
            kept = Some(keep);
        }
        pieces.push((from, b, kept.unwrap_or(true)));
    }
    let Some(cut) = pieces.iter().position(|p| !p.2) else {
        out.points.extend(ring.iter().map(|&p| at(p)));
        out.end(true);
        return;
    };
    let mut open = false;
    // From the piece after the first cut round to that cut.
    let (head, tail) = pieces.split_at(cut + 1);
    for &(from, to, keep) in tail.iter().chain(head) {
        if keep {
            if !open {
                out.points.push(at(from));
                open = true;
            }
            out.points.push(at(to));
        } else if open {
            out.end(false);
            open = false;
        }
    }
    if open {
        out.end(false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{outlines, Connectivity, OutlineOptions};
    use proptest::prelude::*;

    /// The chains as `LiveMap` made them before this module: the chunk's
    /// rings from a whole trace of its cropped cells, each unit edge along
    /// the border looked up in the map. Sorted, as the two list rings in
    /// different orders (the trace groups holes with their polygon).
    fn reference(
        grid: &Grid,
        [x0, y0, w, h]: [u32; 4],
        c: Connectivity,
    ) -> Vec<(Vec<Point>, bool)> {
        let window = grid.crop(x0, y0, w, h).unwrap();
        let traced = outlines(&window, &OutlineOptions::default().with_connectivity(c));
        let (x1, y1) = ((x0 + w) as i32, (y0 + h) as i32);
        let (x0, y0) = (x0 as i32, y0 as i32);
        let mut chains = Vec::new();
        for ring in traced.rings() {
            let ring: Vec<Point> = ring
                .iter()
                .map(|p| Point::new(p.x + x0, p.y + y0))
                .collect();
            // Every unit edge of the ring, and whether it is kept.
            let mut units: Vec<(Point, Point, bool)> = Vec::new();
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                let d = Point::new((b.x - a.x).signum(), (b.y - a.y).signum());
                let mut p = a;
                while p != b {
                    let q = Point::new(p.x + d.x, p.y + d.y);
                    let (mx, my) = (p.x.min(q.x) as i64, p.y.min(q.y) as i64);
                    let across = if p.x == q.x && p.x == x0 {
                        Some((mx - 1, my))
                    } else if p.x == q.x && p.x == x1 {
                        Some((mx, my))
                    } else if p.y == q.y && p.y == y0 {
                        Some((mx, my - 1))
                    } else if p.y == q.y && p.y == y1 {
                        Some((mx, my))
                    } else {
                        None
                    };
                    let kept = across.is_none_or(|(x, y)| !grid.get_i(x, y));
                    units.push((p, q, kept));
                    p = q;
                }
            }
            let Some(cut) = units.iter().position(|u| !u.2) else {
                chains.push((ring, true));
                continue;
            };
            let mut open: Option<Vec<Point>> = None;
            for k in 1..=units.len() {
                let (p, q, kept) = units[(cut + k) % units.len()];
                match (&mut open, kept) {
                    (None, true) => open = Some(vec![p, q]),
                    (Some(c), true) => c.push(q),
                    (Some(_), false) => chains.push((open.take().unwrap(), false)),
                    (None, false) => {}
                }
            }
            chains.extend(open.map(|c| (c, false)));
        }
        // Only corners: drop the points inside straight stretches.
        for (c, closed) in &mut chains {
            let n = c.len();
            let keep: Vec<Point> = (0..n)
                .filter(|&i| {
                    let (prev, next) = if *closed {
                        (c[(i + n - 1) % n], c[(i + 1) % n])
                    } else if i == 0 || i == n - 1 {
                        return true;
                    } else {
                        (c[i - 1], c[i + 1])
                    };
                    let p = c[i];
                    (p.x - prev.x) * (next.y - p.y) != (p.y - prev.y) * (next.x - p.x)
                })
                .map(|i| c[i])
                .collect();
            *c = keep;
        }
        chains.sort();
        chains
    }

    fn ours(grid: &Grid, rect: [u32; 4], c: Connectivity) -> Vec<(Vec<Point>, bool)> {
        let (mut s, mut out) = (Scratch::default(), FlatChains::default());
        // Twice through the same scratch: nothing of the first stays.
        chunk_chains(
            grid,
            [0, 0, 1, 1],
            c == Connectivity::Four,
            &mut s,
            &mut out,
        );
        chunk_chains(grid, rect, c == Connectivity::Four, &mut s, &mut out);
        let mut chains: Vec<(Vec<Point>, bool)> = out
            .chains()
            .map(|(p, closed)| (p.to_vec(), closed))
            .collect();
        chains.sort();
        chains
    }

    #[test]
    fn a_floor_across_a_chunk_is_one_open_chain_and_a_block_inside_is_closed() {
        // 8 × 4: a floor (row 3) across the whole map, a block at (3..5, 1).
        let grid = Grid::from_fn(8, 4, |x, y| y == 3 || (y == 1 && (3..5).contains(&x))).unwrap();
        let chains = ours(&grid, [2, 0, 4, 4], Connectivity::Four);
        let floor = vec![Point::new(2, 3), Point::new(6, 3)];
        let block = vec![
            Point::new(3, 1),
            Point::new(5, 1),
            Point::new(5, 2),
            Point::new(3, 2),
        ];
        // The floor's top, running right (solid below, on the left of the
        // edge in lattice coordinates with y down); its bottom is the map's
        // edge, kept; its ends face the floor's cells across the border.
        let bottom = vec![Point::new(6, 4), Point::new(2, 4)];
        let mut want = vec![(block, true), (floor, false), (bottom, false)];
        want.sort();
        assert_eq!(chains, want);
    }

    #[test]
    fn the_arena_keeps_every_chunks_last_chains_and_compacts() {
        let mut arena = Arena::new(3);
        let flat = |n: i32| {
            let mut f = FlatChains::default();
            for k in 0..n {
                f.points.extend([Point::new(k, n), Point::new(k + 1, n)]);
                f.end(k % 2 == 0);
            }
            f
        };
        let mut last = [0; 3];
        for round in 0..5000 {
            let (c, n) = (round % 3, (round % 7) as i32);
            arena.set(c, &flat(n));
            last[c] = n;
            assert!(arena.same_as(c, &flat(n)));
            // Never more than a third as much again as what is live (past
            // the first points left behind).
            let live: usize = last.iter().map(|&n| 2 * n as usize).sum();
            assert!(arena.points.len() <= (live * 4 / 3).max(live + COMPACT_FROM + 12));
        }
        for (c, &n) in last.iter().enumerate() {
            let want = flat(n);
            assert!(arena.chains(c).eq(want.chains()));
            assert_eq!(arena.is_empty(c), n == 0);
            assert!(!arena.same_as(c, &flat(n + 1)));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn chains_equal_the_clipped_rings_of_a_whole_trace(
            w in 1u32..90,
            h in 1u32..70,
            p in 0.2f64..0.8,
            seed in any::<u64>(),
            eight in any::<bool>(),
            // Narrow chunks and wide ones (past `NARROW`, cropped).
            cs in prop_oneof![1u32..20, 60u32..80],
        ) {
            let mut s = seed | 1;
            let grid = Grid::from_fn(w, h, |_, _| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s % 1000) as f64 / 1000.0 < p
            }).unwrap();
            let c = if eight { Connectivity::Eight } else { Connectivity::Four };
            for y0 in (0..h).step_by(cs as usize) {
                for x0 in (0..w).step_by(cs as usize) {
                    let rect = [x0, y0, cs.min(w - x0), cs.min(h - y0)];
                    prop_assert_eq!(ours(&grid, rect, c), reference(&grid, rect, c), "chunk {:?}", rect);
                }
            }
        }
    }
}
