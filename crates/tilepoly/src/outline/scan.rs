//! The row sweep: lattice rows top to bottom, a word of cells at a time.
//!
//! For lattice row `y` the sweep looks at the cell rows above (`y - 1`) and below
//! (`y`). At lattice point x the four cells around it are a = (x-1, y-1),
//! b = (x, y-1), c = (x-1, y), d = (x, y). With `u = a ^ b` (a vertical edge
//! comes in from above), `v = c ^ d` (one leaves downward) and `h = a ^ c`
//! (a horizontal edge on the left), the vertices of the row are
//! `(u ^ v) | (u & v & h)`: one or three solid cells, or two diagonal ones (a
//! pinch, which makes two vertex nodes). Only those bits are visited.
//!
//! Every vertex node has one vertical and one horizontal edge. The vertical
//! one links to the node left open in `open[x]` by an earlier row; the
//! horizontal one to the node left `pending` earlier in this row. Edges are
//! oriented with the solid on their left (`docs/coordinates.md`), so each link
//! sets one successor. That replaces the classic method's edge list (four
//! edges per solid tile), edge cancelling and collinear merge (see the crate
//! docs' pipeline table): only corners ever become nodes.

use crate::grid::run_start_in;
use crate::{Grid, Point};

/// No node.
pub(crate) const NONE: u32 = u32::MAX;

/// Past this many nodes a sweep's buffers grow to the exact count of the
/// rows left rather than doubling (a count pass costs about a popcount of
/// the rows; below this it is not worth it).
const EXACT_FROM: usize = 1 << 20;

/// The sweep's output: vertex nodes in (y, x) order with their successors.
#[derive(Default, Debug)]
pub(crate) struct Trace {
    /// Number of nodes; the arrays are longer (their capacity is reused between calls).
    /// (Separate arrays measured faster than one array of nodes.)
    pub len: usize,
    /// Position of each node; nodes are numbered in sweep order, so sorted by (y, x).
    pub pos: Vec<Point>,
    /// Successor of each node along its ring (solid on the left).
    pub next: Vec<u32>,
    /// 4-connectivity: bit n is set if node n is one of the two nodes of a
    /// pinch (the other is the neighbour at the same point).
    pub pinch: Vec<u64>,
    /// Nodes of lattice row y are `row_start[y]..row_start[y + 1]`.
    pub row_start: Vec<u32>,
    /// Possible first nodes of holes, ascending, each with a witness: a node of
    /// another ring of the same solid component, reached by a ray to the left.
    pub cands: Vec<(u32, u32)>,
    open: Vec<u32>,
    zero_row: Vec<u64>,
    /// What a band sweep defers (nothing for a whole-grid sweep), and the
    /// tops a windowed walk starts rings at ([`Trace::scan_rows`]).
    pub links: BandLinks,
}

/// What a sweep of a band of lattice rows (`super::par`) cannot resolve
/// itself, because it needs the bands above: edges up into an earlier band
/// and hole witnesses there. It also lists the band's tops, where its rings
/// can start.
#[derive(Default, Debug)]
pub(crate) struct BandLinks {
    /// (x, node, up_out): node's vertical edge goes up at column x into an
    /// earlier band (to the node left open there), running up if `up_out`.
    pub dangling: Vec<(u32, u32, bool)>,
    /// (index into `cands`, column): the witness is the node left open at
    /// that column by an earlier band.
    pub deferred: Vec<(u32, u32)>,
    /// The nodes a ring can start at, ascending: corners with neither an
    /// edge up nor one on the left, and the node of each pinch that has (or,
    /// once a ring is split there, gets) the edges down and right.
    pub tops: Vec<u32>,
}

impl Trace {
    /// Sweeps `grid`. `FOUR` selects the pinch pairing of 4-connectivity: around
    /// each solid cell, which the ring walk corrects where a ring would touch
    /// itself (see `assemble::walk`); otherwise 8-connectivity (around each empty cell).
    pub fn scan<const FOUR: bool>(&mut self, grid: &Grid) {
        self.scan_rows::<FOUR, false>(grid, |_, _| {});
    }

    /// As [`Trace::scan`], calling `after(self, y)` once lattice row y is
    /// swept (not for rows skipped as equal to the one above). `TOPS`: also
    /// list in `links.tops` the nodes a ring can start at (as a band sweep
    /// does; the edges up are all linked here, so nothing dangles).
    pub fn scan_rows<const FOUR: bool, const TOPS: bool>(
        &mut self,
        grid: &Grid,
        mut after: impl FnMut(&mut Trace, u32),
    ) {
        let (w, h) = (grid.width(), grid.height());
        self.links.tops.clear();
        let wpr = grid.words_per_row();
        // Lattice points 0..=w need one more bit than the cells.
        let nwords = w as usize / 64 + 1;
        self.len = 0;
        self.row_start.clear();
        self.cands.clear();
        self.pinch.clear();
        self.open.clear();
        self.open.resize(w as usize + 1, NONE);
        let mut zero_row = std::mem::take(&mut self.zero_row);
        zero_row.clear();
        zero_row.resize(wpr, 0);

        // Where the last swept row's nodes start: its count picks the next
        // row's sweep (`table_pays`).
        let mut last_start = 0u32;
        for y in 0..=h {
            self.row_start.push(self.len as u32);
            // Two equal cell rows have no vertex between them (c = a, d = b):
            // one comparison skips the lattice row. Tried only after a row
            // without vertices, where long equal stretches are likely.
            let quiet = self.row_start.len() >= 2
                && self.row_start[self.row_start.len() - 2] == self.len as u32;
            if quiet && y < h && grid.row(y - 1) == grid.row(y) {
                continue;
            }
            // Room for the most nodes a row can make.
            let slack = 2 * (w as usize + 1);
            let room = self.len + slack;
            if self.pos.len() < room {
                let mut grow = room.max(self.pos.len() * 2);
                if grow > EXACT_FROM {
                    // Doubling would touch up to twice the memory the trace
                    // needs (`resize` writes it all): count the nodes of the
                    // rows left instead, once, and make room for exactly them.
                    let row = |r: u32| if r < h { grid.row(r) } else { &zero_row[..] };
                    let rest: usize = (y..=h)
                        .map(|r| {
                            let above = if r > 0 { row(r - 1) } else { &zero_row[..] };
                            count_row(above, row(r), nwords) as usize
                        })
                        .sum();
                    grow = self.len + rest + slack;
                }
                self.pos.resize(grow, Point::default());
                self.next.resize(grow, NONE);
            }
            if FOUR {
                // Only as far as this sweep can reach: `pos` keeps the length of
                // the largest grid ever swept, and zeroing that much again
                // would make every later small sweep as slow as it.
                let want = room.div_ceil(64) + 1;
                if self.pinch.len() < want {
                    self.pinch.resize(want, 0);
                }
            }
            let above: &[u64] = if y > 0 { grid.row(y - 1) } else { &zero_row };
            let below: &[u64] = if y < h { grid.row(y) } else { &zero_row };
            // Locals, so the hot loop keeps its pointers in registers.
            let mut cx = Ctx {
                y,
                below,
                base: 0,
                band: TOPS,
                pos: &mut self.pos[..],
                next: &mut self.next[..],
                pinch: &mut self.pinch[..],
                open: &mut self.open[..],
                cands: &mut self.cands,
                links: &mut self.links,
                len: self.len as u32,
                pending: NONE,
            };
            if table_pays(cx.len - last_start, w) {
                sweep_row::<FOUR, true>(&mut cx, above, below, nwords);
            } else {
                sweep_row::<FOUR, false>(&mut cx, above, below, nwords);
            }
            last_start = self.len as u32;
            self.len = cx.len as usize;
            after(self, y);
        }
        self.row_start.push(self.len as u32);
        self.zero_row = zero_row;
    }
}

/// One lattice row of a sweep: the vertices between the cell rows `above`
/// and `below`, a word at a time, handed to `cx` in x order. `TABLE`: most
/// corners' edges are worked out from the cell bits ([`Ctx::corner_of`])
/// rather than by a jump per cell code, for rows dense with vertices of
/// every kind ([`table_pays`]).
#[inline(always)]
pub(crate) fn sweep_row<const FOUR: bool, const TABLE: bool>(
    cx: &mut Ctx,
    above: &[u64],
    below: &[u64],
    nwords: usize,
) {
    let (mut carry_a, mut carry_c) = (0u64, 0u64);
    for k in 0..nwords {
        let ra = above.get(k).copied().unwrap_or(0);
        let rc = below.get(k).copied().unwrap_or(0);
        let (b, d) = (ra, rc);
        let a = ra << 1 | carry_a;
        let c = rc << 1 | carry_c;
        carry_a = ra >> 63;
        carry_c = rc >> 63;
        let (u, v, hl) = (a ^ b, c ^ d, a ^ c);
        let mut verts = (u ^ v) | (u & v & hl);
        while verts != 0 {
            let i = verts.trailing_zeros();
            verts &= verts - 1;
            // Bit i + 1 of a is bit i of b (a is b shifted by one), so one
            // shift gives both cells above, and one both below; but at
            // i = 63 the cell b is the top bit of b itself.
            let code = if i < 63 {
                (a >> i & 3) | (c >> i & 3) << 2
            } else {
                (a >> 63) | (b >> 63) << 1 | (c >> 63) << 2 | (d >> 63) << 3
            };
            let x = k as u32 * 64 + i;
            // Cells a = 1, b = 2, c = 4, d = 8. A node has an edge up if
            // a != b (running up if b is solid), else down; one on the left
            // if a != c (running right if c is solid), else on the right.
            if TABLE {
                match code {
                    0b1001 => cx.pinch::<FOUR, true>(x),
                    0b0110 => cx.pinch::<FOUR, false>(x),
                    0b0111 => cx.corner::<false, false, false, false, true>(x),
                    _ => cx.corner_of(x, code),
                }
                continue;
            }
            //                          UP     UP_OUT LEFT   LEFT_IN CAND
            match code {
                0b0001 => cx.corner::<true, false, true, false, false>(x),
                0b0010 => cx.corner::<true, true, false, false, false>(x),
                0b0100 => cx.corner::<false, false, true, true, false>(x),
                0b1000 => cx.corner::<false, false, false, false, false>(x),
                0b0111 => cx.corner::<false, false, false, false, true>(x),
                0b1011 => cx.corner::<false, false, true, false, false>(x),
                0b1101 => cx.corner::<true, false, false, false, false>(x),
                0b1110 => cx.corner::<true, true, true, true, false>(x),
                0b1001 => cx.pinch::<FOUR, true>(x),
                _ => cx.pinch::<FOUR, false>(x),
            }
        }
    }
}

/// Whether the next row's corners are worked out (`sweep_row`'s `TABLE`),
/// given the nodes the row before made on a `width`-cell map: on rows with
/// a node every fourth cell or more (noise has 3 in 4), the jump per cell
/// code mispredicted about once a vertex, and working them out is faster;
/// on sparser rows (caves: 1 in 6) the jump is predicted and cheaper.
/// Worked out on every row: noise 4096² 404 → 380 ms, caves 70 → 72 ms;
/// with this switch: noise 1024² 14.5 → 12.5 ms, 4096² 266 → 258 ms, caves
/// and checkerboard unchanged (alternating builds, one session each).
#[inline]
pub(crate) fn table_pays(row_nodes: u32, width: u32) -> bool {
    row_nodes as u64 * 4 >= width as u64
}

/// The number of nodes lattice row `y` makes between the cell rows `above`
/// and `below` (a pinch makes two), without making them.
pub(crate) fn count_row(above: &[u64], below: &[u64], nwords: usize) -> u32 {
    let (mut carry_a, mut carry_c) = (0u64, 0u64);
    let mut n = 0;
    for k in 0..nwords {
        let ra = above.get(k).copied().unwrap_or(0);
        let rc = below.get(k).copied().unwrap_or(0);
        let a = ra << 1 | carry_a;
        let c = rc << 1 | carry_c;
        carry_a = ra >> 63;
        carry_c = rc >> 63;
        let (u, v, hl) = (a ^ ra, c ^ rc, a ^ c);
        n += ((u ^ v) | (u & v & hl)).count_ones() + (u & v & hl).count_ones();
    }
    n
}

/// Lattice rows counted by [`sample_nodes`].
pub(crate) const SAMPLES: u32 = 32;

/// The nodes of [`SAMPLES`] lattice rows spread evenly over `grid` (as many
/// as it has, if fewer), and how many rows were counted: a cheap look at how
/// busy a grid is, to choose a path before counting every row. Nodes
/// crowded into rows between the samples go unseen.
pub(crate) fn sample_nodes(grid: &Grid) -> (u64, u32) {
    let (w, h) = (grid.width(), grid.height());
    let nwords = w as usize / 64 + 1;
    let samples = SAMPLES.min(h);
    let n = (0..samples)
        .map(|j| {
            let y = 1 + (j as u64 * h as u64 / samples as u64) as u32;
            if y >= h {
                return 0;
            }
            count_row(grid.row(y - 1), grid.row(y), nwords) as u64
        })
        .sum();
    (n, samples)
}

/// [`sample_nodes`] scaled up to the whole grid, each sampled row standing
/// for `height / samples` rows (0 for a grid without rows).
pub(crate) fn guess_nodes(grid: &Grid) -> u64 {
    let (n, samples) = sample_nodes(grid);
    if samples == 0 {
        return 0;
    }
    n * (grid.height() as u64 / samples as u64)
}

/// The sweep's state within one lattice row, borrowed from [`Trace`] or a band.
pub(crate) struct Ctx<'a> {
    pub y: u32,
    /// The cell row below this lattice row (row y), packed.
    pub below: &'a [u64],
    /// The first node of `pos`, `next` and `pinch` (a multiple of 64): node n
    /// is at n - base.
    pub base: u32,
    /// A band sweep: `open` starts empty, and what needs an earlier band
    /// goes to `links`.
    pub band: bool,
    pub pos: &'a mut [Point],
    pub next: &'a mut [u32],
    pub pinch: &'a mut [u64],
    pub open: &'a mut [u32],
    pub cands: &'a mut Vec<(u32, u32)>,
    pub links: &'a mut BandLinks,
    pub len: u32,
    /// The node whose horizontal edge is still open to the right.
    pub pending: u32,
}

impl Ctx<'_> {
    /// Links node `n` to the node left open above it at column x; the edge runs
    /// up (n → m) if `up_out` (cell b solid).
    #[inline(always)]
    fn link_up(&mut self, x: u32, n: u32, up_out: bool) {
        let m = self.open[x as usize];
        if self.band && m == NONE {
            self.links.dangling.push((x, n, up_out));
            return;
        }
        debug_assert_ne!(m, NONE);
        let (src, dst) = if up_out { (n, m) } else { (m, n) };
        self.next[(src - self.base) as usize] = dst;
    }

    /// Links node `n` to the pending node on its left; the edge runs right
    /// (pending → n) if `left_in` (cell c solid).
    #[inline(always)]
    fn link_left(&mut self, n: u32, left_in: bool) {
        let p = self.pending;
        debug_assert_ne!(p, NONE);
        let (src, dst) = if left_in { (p, n) } else { (n, p) };
        self.next[(src - self.base) as usize] = dst;
    }

    /// The witness of a possible hole starting at (x, y), where cell (x-1, y) is
    /// solid: the top node of the up-going edge on the left of that cell's run.
    /// Columns left of x are done for this row, so `open` already holds it.
    #[inline(always)]
    fn candidate(&mut self, x: u32, n: u32) {
        let col = run_start_in(self.below, x - 1, true);
        let w = self.open[col as usize];
        if self.band && w == NONE {
            self.links.deferred.push((self.cands.len() as u32, col));
        }
        debug_assert!(self.band || w != NONE);
        self.cands.push((n, w));
    }

    #[inline(always)]
    fn new_node(&mut self, x: u32) -> u32 {
        let n = self.len;
        self.pos[(n - self.base) as usize] = Point::new(x as i32, self.y as i32);
        if self.band {
            // Until linked: a band walk may reach the node before the sweep
            // links its edge down, and must see that the edge leaves.
            self.next[(n - self.base) as usize] = NONE;
        }
        self.len += 1;
        n
    }

    /// A vertex with one node: one edge up or down, one left or right.
    #[inline(always)]
    fn corner<
        const UP: bool,
        const UP_OUT: bool,
        const LEFT: bool,
        const LEFT_IN: bool,
        const CAND: bool,
    >(
        &mut self,
        x: u32,
    ) {
        let n = self.new_node(x);
        if CAND {
            self.candidate(x, n);
        }
        if UP {
            self.link_up(x, n, UP_OUT);
        }
        if LEFT {
            self.link_left(n, LEFT_IN);
        }
        if !UP {
            self.open[x as usize] = n;
        }
        if !LEFT {
            self.pending = n;
        }
        if self.band && !UP && !LEFT {
            self.links.tops.push(n);
        }
    }

    /// [`Ctx::corner`] for a corner without a hole candidate, its edges
    /// worked out from its cell `code` at run time (by the rule in
    /// [`sweep_row`]): each link is written, to the slot after n (no node
    /// yet: a sweep has room for a row's nodes past the last, and a band's
    /// share a slot past its own; that node's own links overwrite it) where
    /// the corner has no such edge, and `open` and `pending` chosen.
    #[inline(always)]
    fn corner_of(&mut self, x: u32, code: u64) {
        let n = self.new_node(x);
        let (a, b, c) = (code & 1, code >> 1 & 1, code >> 2 & 1);
        let (up, up_out, left, left_in) = (a != b, b == 1, a != c, c == 1);
        let spare = n + 1;
        let m = self.open[x as usize];
        let mut up_src = if up_out { n } else { m };
        let up_dst = if up_out { m } else { n };
        if self.band && up && m == NONE {
            self.links.dangling.push((x, n, up_out));
            up_src = spare;
        }
        let up_src = if up { up_src } else { spare };
        self.next[(up_src - self.base) as usize] = up_dst;
        let p = self.pending;
        let left_src = if left_in { p } else { n };
        let left_dst = if left_in { n } else { p };
        let left_src = if left { left_src } else { spare };
        self.next[(left_src - self.base) as usize] = left_dst;
        self.open[x as usize] = if up { m } else { n };
        self.pending = if left { p } else { n };
        if self.band && !up && !left {
            self.links.tops.push(n);
        }
    }

    /// A pinch: two diagonal solid cells, two nodes. Pairing X joins (up, left)
    /// and (down, right); pairing Y joins (up, right) and (down, left). Around
    /// the solid cells: X for a-d (`AD`), Y for b-c; around the empty ones, the other.
    #[inline(always)]
    fn pinch<const FOUR: bool, const AD: bool>(&mut self, x: u32) {
        let pair_x = AD == FOUR;
        let n1 = self.new_node(x);
        let n2 = self.new_node(x);
        let (left, right) = if pair_x { (n1, n2) } else { (n2, n1) };
        if !AD {
            self.candidate(x, right);
        }
        // a-d: the edge above runs down into n1 and the left one leaves n1 leftward;
        // b-c: the edge above leaves upward, the left one comes in.
        self.link_up(x, n1, !AD);
        self.link_left(left, !AD);
        if FOUR {
            // n1 and n2 are consecutive, so two bits of one word or of two.
            let (l1, l2) = ((n1 - self.base) as usize, (n2 - self.base) as usize);
            self.pinch[l1 / 64] |= 1 << (l1 % 64);
            self.pinch[l2 / 64] |= 1 << (l2 % 64);
        }
        self.open[x as usize] = n2;
        self.pending = right;
        if self.band {
            // With pairing X, n2 has the edges down and right. With Y (n1 up
            // and right, n2 down and left) n1 gets them if the walk swaps the
            // pair's successors to split a ring (4-connectivity). A node
            // listed that does not start a ring is walked before its turn
            // (its ring's start is smaller) and skipped.
            self.links.tops.push(if pair_x { n2 } else { n1 });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_counts_rows_spread_over_the_grid() {
        // Vertical bars from cell row 1 to 510: lattice rows 1 and 511 hold
        // their corners. The samples are rows 1 + 16j: row 1 is one (the
        // bars' top corners), the others cross the bars' straight sides,
        // which make no node, and row 511 is not one.
        let bars = Grid::from_fn(256, 512, |x, y| x % 8 < 3 && y > 0 && y < 511).unwrap();
        let (n, samples) = sample_nodes(&bars);
        assert_eq!(samples, SAMPLES);
        assert_eq!(n, count_row(bars.row(0), bars.row(1), 256 / 64 + 1) as u64);
        assert_eq!(n, 2 * 32, "the 32 bars' two top corners, in row 1 alone");
        // A checkerboard: every lattice row inside makes 2 nodes a cell.
        let checker = Grid::from_fn(128, 64, |x, y| (x + y) % 2 == 0).unwrap();
        assert_eq!(sample_nodes(&checker), (32 * 2 * 128, 32));
        // Fewer rows than samples: each lattice row inside once or more,
        // never the last (y = height) nor the first.
        let short = Grid::from_fn(64, 4, |x, y| (x + y) % 2 == 0).unwrap();
        let (n, samples) = sample_nodes(&short);
        assert_eq!(samples, 4);
        assert_eq!(n, 3 * 2 * 64, "rows 1, 2 and 3, and y = 4 skipped");
        // A solid grid: nothing inside it.
        let solid = Grid::from_fn(300, 300, |_, _| true).unwrap();
        assert_eq!(sample_nodes(&solid), (0, 32));
    }

    #[test]
    fn a_large_sweep_grows_its_buffers_to_the_exact_count() {
        // A 1024² checkerboard: in 4-connectivity each solid cell is a ring
        // of four nodes, 2 M in all, past `EXACT_FROM` halfway down.
        let grid = Grid::from_fn(1024, 1024, |x, y| (x + y) % 2 == 0).unwrap();
        let mut trace = Trace::default();
        trace.scan::<true>(&grid);
        let nodes = 4 * (1024 * 1024 / 2);
        assert_eq!(trace.len, nodes);
        assert!(trace.len > EXACT_FROM);
        // Exactly the nodes, and one row's slack that the sweep checks for.
        assert_eq!(trace.pos.len(), nodes + 2 * 1025);
        assert_eq!(trace.next.len(), trace.pos.len());
    }
}
