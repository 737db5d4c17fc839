//! Holes → one ring per polygon, joined by zero-width channels.
//!
//! The classic join takes each hole to the nearest point of its enclosing ring
//! and checks the tile at the channel's midpoint; that lets channels cross
//! other rings and treats islands as holes. Here each hole is joined from a vertex
//! `q` on its top row to a vertex `v` that `q` provably sees and that lies
//! strictly above the hole's top row, so on a ring of the same polygon met
//! before it (the outer ring or a hole above): the joins form a tree rooted at
//! the outer ring.
//!
//! Visibility comes from the grid itself. Above `q` stands a stack of solid
//! rows over the same columns (a solid rectangle with `q` on its bottom edge);
//! every point of the rectangle's side and top is seen from `q` through the
//! rectangle's interior, and one of them is a vertex. Of those, `v` is the
//! first in angle from the horizontal (earcut's minimum-angle choice), found by
//! climbing the stack row by row. The stacks on both sides of `q` (up-left and
//! up-right) are climbed in step, so the cost is that of the shorter climb.
//!
//! The rings come from [`crate::outlines`]' own walk, contiguous in one buffer.
//! Each channel is an attachment (the index of `v` in its ring, the hole, the
//! index of `q`); where `v` occurs twice (a pinch), the occurrence whose
//! angular sector holds the channel is taken. Attachments at one vertex are
//! ordered clockwise from its incoming edge, so the joined ring never crosses
//! itself. The ring of a polygon is what a depth-first walk over the
//! attachment tree would copy from the outline buffer; it is written ring by
//! ring in the buffer's order instead, each at the place the walk would
//! reach it (from the sizes of the holes' subtrees, bottom-up).

use crate::outline::assemble::ring_of;
use crate::{Bridged, Grid, Outlines, Point, Tracer};
use std::cmp::Ordering;

/// Scratch buffers of the bridge stage, kept by [`crate::Tracer`].
#[derive(Default, Debug)]
pub(crate) struct Scratch {
    pub(crate) outlines: Outlines,
    attach: Vec<Attach>,
    items: Vec<Item>,
    /// Per ring, the points of its block: its own (a hole's first twice)
    /// and those of the holes joined to it, with their channels.
    size: Vec<u32>,
    /// Per ring, where its block goes in the output.
    place: Vec<u32>,
    /// Per hole, where it is entered and from where: its channel's `q`
    /// and `dir`.
    entry: Vec<(u32, (i32, i32))>,

    /// The channels' other buffer while they are sorted.
    sorted: Vec<Attach>,
    /// The holes and the rings channels leave from, in order.
    parts: Vec<Part>,
}

/// A channel: from point `at` (an index into the outline buffer) of the ring
/// that receives it to the `q` of ring `hole`, in direction `dir` (q − v).
/// `out` is the direction of the edge leaving `at`. (Directions in 32
/// bits, as points are: 32 bytes a channel, sorted and read in steps 2 and
/// 3, against 48 with 64-bit ones.)
#[derive(Clone, Copy, Debug)]
struct Attach {
    at: u32,
    hole: u32,
    /// The index of the hole's `q`.
    q: u32,
    dir: (i32, i32),
    out: (i32, i32),
    /// The size of the hole's block in the joined ring (step 3).
    size: u32,
}

impl Attach {
    fn dir(&self) -> (i64, i64) {
        (self.dir.0 as i64, self.dir.1 as i64)
    }

    fn out(&self) -> (i64, i64) {
        (self.out.0 as i64, self.out.1 as i64)
    }
}

/// A ring that takes part in a joined ring: a hole, or a ring channels
/// leave from (`attach[lo..hi]`, empty for a hole that none leaves).
#[derive(Clone, Copy, Debug)]
struct Part {
    ring: u32,
    lo: u32,
    hi: u32,
    hole: bool,
}

/// One step of writing a joined ring.
#[derive(Clone, Copy, Debug)]
enum Item {
    /// Copy points `a..b` of the outline buffer.
    Run(u32, u32),
    /// Write the hole of attachment i (entered and left at its `q`).
    Hole(u32),
}

/// Cell code around lattice point (x, y): bit 0 = (x-1, y-1), 1 = (x, y-1), 2 = (x-1, y), 3 = (x, y).
fn code(grid: &Grid, x: i64, y: i64) -> u8 {
    // The two cells of row `cy` at columns x-1 and x, as bits 0 and 1.
    let pair = |cy: i64| -> u8 {
        if cy < 0 || cy >= grid.height() as i64 {
            return 0;
        }
        let row = grid.row(cy as u32);
        let bit = |cx: i64| {
            cx >= 0 && cx < grid.width() as i64 && row[cx as usize / 64] >> (cx % 64) & 1 == 1
        };
        bit(x - 1) as u8 | (bit(x) as u8) << 1
    };
    pair(y - 1) | pair(y) << 2
}

/// Whether lattice point (x, y) is a vertex: not uniform, not on a straight edge.
fn is_vertex(grid: &Grid, x: i64, y: i64) -> bool {
    !matches!(
        code(grid, x, y),
        0b0000 | 0b1111 | 0b0011 | 0b1100 | 0b0101 | 0b1010
    )
}

fn pt(x: u32, y: u32) -> Point {
    Point::new(x as i32, y as i32)
}

/// A climb up the solid stack beside a hole vertex `q`, one row per step,
/// looking for the first vertex by angle from the horizontal ray on the stack's
/// side and top. Every point there is seen from `q` through the stack's
/// interior, and one of them is a vertex: the climb always ends.
///
/// - `Left`: the stack above and left of `q` (cell (qx-1, qy-1) solid), over
///   columns `edge..qx`; its side is the lattice line `edge`. With `bottom`,
///   the cells left of `q` below it are solid too, so the stack's bottom-left
///   corner (edge, qy) counts.
/// - `Right`: mirrored, above and right of `q` (cell (qx, qy-1) solid), over
///   columns `qx..=edge`; its side is the line `edge + 1`. No bottom row.
struct Climb {
    right: bool,
    q: Point,
    edge: u32,
    /// The next row of the stack to look at (its top line is lattice row `j`).
    j: u32,
    bottom: bool,
}

impl Climb {
    fn left(grid: &Grid, q: Point, bottom: bool) -> Climb {
        let (qx, qy) = (q.x as u32, q.y as u32);
        let mut edge = grid.run_start(qy - 1, qx - 1);
        if bottom {
            edge = edge.max(grid.run_start(qy, qx - 1));
        }
        Climb {
            right: false,
            q,
            edge,
            j: qy - 1,
            bottom,
        }
    }

    fn right(grid: &Grid, q: Point) -> Climb {
        let (qx, qy) = (q.x as u32, q.y as u32);
        let edge = grid.run_end(qy - 1, qx);
        Climb {
            right: true,
            q,
            edge,
            j: qy - 1,
            bottom: false,
        }
    }

    /// Looks at one more row; the vertex, if this row holds the first one.
    fn step(&mut self, grid: &Grid) -> Option<Point> {
        let (qx, qy) = (self.q.x as u32, self.q.y as u32);
        let side = if self.right { self.edge + 1 } else { self.edge };
        if self.bottom {
            self.bottom = false;
            if is_vertex(grid, side as i64, qy as i64) {
                return Some(pt(side, qy));
            }
        }
        let j = self.j;
        if is_vertex(grid, side as i64, j as i64) {
            return Some(pt(side, j));
        }
        let (lo, hi) = if self.right {
            (qx, self.edge)
        } else {
            (self.edge, qx - 1)
        };
        if j == 0 || !grid.all_solid(j - 1, lo, hi) {
            // The stack's top is lattice row j; the cells above it change
            // somewhere over the stack: the first change from the side is a vertex.
            if j > 0 {
                if self.right {
                    let t = grid.run_start(j - 1, self.edge);
                    if t > qx {
                        return Some(pt(t, j));
                    }
                } else {
                    let t = grid.run_end(j - 1, self.edge) + 1;
                    if t < qx {
                        return Some(pt(t, j));
                    }
                }
            }
            unreachable!("a solid stack's side or top always holds a vertex");
        }
        self.j -= 1;
        None
    }
}

/// The first vertex found by climbing the given stacks in step (one row each
/// in turn, the first listed winning a tie): the cost is that of the shortest climb.
fn climb(grid: &Grid, first: Climb, second: Option<Climb>) -> Point {
    let (mut first, mut second) = (first, second);
    loop {
        if let Some(v) = first.step(grid) {
            return v;
        }
        if let Some(v) = second.as_mut().and_then(|c| c.step(grid)) {
            return v;
        }
    }
}

fn sub(p: Point, q: Point) -> (i64, i64) {
    (p.x as i64 - q.x as i64, p.y as i64 - q.y as i64)
}

fn cross(u: (i64, i64), v: (i64, i64)) -> i64 {
    u.0 * v.1 - u.1 * v.0
}

/// Compares the counterclockwise angles from `base` to `u` and to `v` (in [0, 2π)). Exact.
fn ccw_cmp(base: (i64, i64), u: (i64, i64), v: (i64, i64)) -> Ordering {
    let half = |w: (i64, i64)| {
        let c = cross(base, w);
        !(c > 0 || (c == 0 && base.0 * w.0 + base.1 * w.1 > 0))
    };
    half(u).cmp(&half(v)).then_with(|| 0.cmp(&cross(u, v)))
}

/// Whether direction `d` lies strictly inside the interior wedge of a vertex
/// whose outgoing edge points along `out` and incoming edge comes from `back`
/// (counterclockwise from `out` to `back`).
fn in_wedge(out: (i64, i64), back: (i64, i64), d: (i64, i64)) -> bool {
    let same_as_out = cross(out, d) == 0 && out.0 * d.0 + out.1 * d.1 > 0;
    !same_as_out && ccw_cmp(out, d, back) == Ordering::Less
}

/// The first node of `pos[range]` (one lattice row, sorted by x) at x or
/// right of it: one interpolation guess, then a gallop from it to either
/// side and a bisection of the last step. The rows' nodes are about evenly
/// spread, so the answer is a few nodes from the guess, in its cache line
/// or the next: bisecting the whole row missed the cache at each of its
/// dozen steps (57 % of the bridge stage on 4096² noise, perf).
fn find_x(pos: &[Point], range: std::ops::Range<usize>, x: i32) -> usize {
    let (lo, hi) = (range.start, range.end);
    if lo == hi || x <= pos[lo].x {
        return lo;
    }
    let (xl, xh) = (pos[lo].x, pos[hi - 1].x);
    if x > xh {
        return hi;
    }
    // Now pos[lo].x < x <= pos[hi - 1].x: the answer is in lo + 1..hi.
    let g = lo + ((x - xl) as i64 * (hi - 1 - lo) as i64 / (xh - xl) as i64) as usize;
    let mut step = 1;
    if pos[g].x < x {
        // Right of g: pos[a - 1].x < x all along.
        let mut a = g + 1;
        loop {
            let b = (g + step).min(hi - 1);
            if pos[b].x >= x {
                return a + pos[a..b].partition_point(|p| p.x < x);
            }
            a = b + 1;
            step *= 2;
        }
    }
    // At g or left of it: pos[b].x >= x all along.
    let mut b = g;
    loop {
        let a = g.saturating_sub(step).max(lo);
        if pos[a].x < x {
            return a + 1 + pos[a + 1..b].partition_point(|p| p.x < x);
        }
        b = a;
        step *= 2;
    }
}

/// Reads, a cache line at a time in order, the nodes of `trace` (their
/// points and links) in each row where at least [`DENSE`] of `targets` lie
/// and that comes after row `*done` (which then moves to it: a row is read
/// once, the holes coming in row order). The batch's channel ends,
/// found one by one after, then hit the cache: those reads, a few lines
/// apart along rows of thousands of nodes, each missed it and waited
/// (4096² noise, per-step timers: finding the nodes 23-25 ms and reading
/// their links 19-21, against 16-21 and 3 after a read of the rows in
/// order, which the hardware's prefetcher keeps ahead of). Rows with fewer
/// are left, so that maps with few holes do not read whole rows for one
/// end each (4096² caves, 6,167 holes: 0.2-0.4 ms more with the reads).
/// Only a hint: what it reads is thrown away.
fn touch(
    trace: &crate::outline::scan::Trace,
    targets: impl Iterator<Item = Point>,
    done: &mut i64,
) {
    // Per row met (a batch's ends lie in a few rows): its count.
    let mut rows = [(0i32, 0u32); BATCH];
    let mut n = 0;
    for v in targets {
        match rows[..n].iter_mut().find(|r| r.0 == v.y) {
            Some(r) => r.1 += 1,
            None if n < BATCH => {
                rows[n] = (v.y, 1);
                n += 1;
            }
            None => {}
        }
    }
    rows[..n].sort_unstable();
    let mut acc = 0u32;
    for &(y, count) in &rows[..n] {
        if count < DENSE || y as i64 <= *done {
            continue;
        }
        *done = y as i64;
        let (a, b) = (
            trace.row_start[y as usize] as usize,
            trace.row_start[y as usize + 1] as usize,
        );
        for p in trace.pos[a..b].iter().step_by(8) {
            acc ^= p.x as u32;
        }
        for &l in trace.next[a..b].iter().step_by(16) {
            acc ^= l;
        }
    }
    std::hint::black_box(acc);
}

/// Channel ends in one row of a batch from which [`touch`] reads the row.
const DENSE: u32 = 4;

/// The direction of the edge leaving a vertex of one node, from its cell code
/// (bits a, b, c, d as in [`code`]): up if b is solid above, down if c is solid
/// below, left if a is, right if d is, among the edges it has.
fn out_arm(code: u8) -> (i64, i64) {
    let (a, b, c, d) = (code & 1 != 0, code & 2 != 0, code & 4 != 0, code & 8 != 0);
    if a != b && b {
        (0, -1)
    } else if c != d && c {
        (0, 1)
    } else if a != c && a {
        (-1, 0)
    } else {
        debug_assert!(b != d && d);
        (1, 0)
    }
}

/// The neighbours of point `j` on the ring `start..end` of `pts`, as directions.
fn arms(pts: &[Point], start: u32, end: u32, j: u32) -> ((i64, i64), (i64, i64)) {
    let prev = if j == start { end - 1 } else { j - 1 };
    let next = if j + 1 == end { start } else { j + 1 };
    let at = pts[j as usize];
    (sub(pts[next as usize], at), sub(pts[prev as usize], at))
}

/// Holes whose channels are found a step at a time over all of them (`bridge`).
const BATCH: usize = 32;

/// Bridges the swept nodes of `tracer` (from `grid`) into `out`; returns
/// false (`out`'s rings untouched) where `o` has no holes: its rings are
/// then the bridged ones.
pub(crate) fn bridge(grid: &Grid, tracer: &mut Tracer, o: &Outlines, out: &mut Bridged) -> bool {
    let (trace, rings, slots, s) = tracer.parts();
    if rings.holes.is_empty() {
        // No holes (a checkerboard's strips): the outlines as they are,
        // which the caller takes (`Tracer::bridged_whole`).
        return false;
    }
    let slot = |n: usize| slots.point_of(o, n);
    let pts = &o.flat.points[..];
    let starts = &o.flat.ring_starts[..];
    let nr = starts.len() - 1;
    let ring_of = |j: u32| ring_of(starts, j);

    // 1. One channel per hole, a batch of holes at a time, each step over
    // the whole batch before the next: the loads of one step (a hole's
    // first point, the node at its channel's end, where that node's point
    // went: each a cache miss on a large map, about one per hole per step)
    // do not wait for one another, and their misses overlap.
    s.attach.clear();
    let mut touched = -1;
    for batch in rings.holes.chunks(BATCH) {
        // h is the hole's smallest vertex, with the hole's cell below right.
        let mut ends = [(0u32, 0u32, Point::default()); BATCH];
        for (e, &r) in ends.iter_mut().zip(batch) {
            let (start, end) = (starts[r as usize], starts[r as usize + 1]);
            *e = (start, end, pts[start as usize]);
        }
        // The climbs: each channel's q (an index in the buffer) and v.
        let mut qv = [(0u32, Point::default(), Point::default()); BATCH];
        for (c, &(start, end, h)) in qv.iter_mut().zip(&ends[..batch.len()]) {
            let (q, first, second) = match code(grid, h.x as i64, h.y as i64) {
                // Three solid cells: both stacks above h are solid at their foot.
                0b0111 => (
                    start,
                    Climb::left(grid, h, true),
                    Some(Climb::right(grid, h)),
                ),
                c => {
                    // A pinch (solid above right and below left): start from the
                    // right end of the hole's top edge, its last vertex, instead.
                    debug_assert_eq!(c, 0b0110);
                    let qp = pts[end as usize - 1];
                    match code(grid, qp.x as i64, qp.y as i64) {
                        0b1011 => (
                            end - 1,
                            Climb::left(grid, qp, false),
                            Some(Climb::right(grid, qp)),
                        ),
                        c => {
                            debug_assert_eq!(c, 0b1001);
                            (end - 1, Climb::left(grid, qp, false), None)
                        }
                    }
                }
            };
            let v = climb(grid, first, second);
            *c = (q, pts[q as usize], v);
        }
        // The node at each v (the first of two at a pinch).
        touch(trace, qv[..batch.len()].iter().map(|c| c.2), &mut touched);
        let mut nodes = [0usize; BATCH];
        for (n, &(_, _, v)) in nodes.iter_mut().zip(&qv[..batch.len()]) {
            let row =
                trace.row_start[v.y as usize] as usize..trace.row_start[v.y as usize + 1] as usize;
            *n = find_x(&trace.pos, row, v.x);
            debug_assert_eq!(trace.pos[*n], v, "the target is a vertex");
        }
        // Where that node's point went.
        let mut slots_at = [0u32; BATCH];
        for (j, &n) in slots_at.iter_mut().zip(&nodes[..batch.len()]) {
            *j = slot(n);
        }
        for (k, &r) in batch.iter().enumerate() {
            let ((q, qp, v), first) = (qv[k], nodes[k]);
            let d = sub(qp, v);
            let code_v = code(grid, v.x as i64, v.y as i64);
            let best = if code_v != 0b0110 && code_v != 0b1001 {
                // One node, whose wedge holds every direction into the solid.
                Some((slots_at[k], out_arm(code_v)))
            } else {
                // A pinch: of its two nodes whose wedge holds d, the one whose
                // outgoing edge comes last before d counterclockwise.
                let mut best: Option<(u32, (i64, i64))> = None;
                for n in [first, first + 1] {
                    let j = if n == first { slots_at[k] } else { slot(n) };
                    let rn = ring_of(j) as usize;
                    let (out_d, back) = arms(pts, starts[rn], starts[rn + 1], j);
                    if in_wedge(out_d, back, d)
                        && best.is_none_or(|(_, bo)| ccw_cmp(d, bo, out_d) == Ordering::Less)
                    {
                        best = Some((j, out_d));
                    }
                }
                best
            };
            let (at, out) = best.expect("the channel leaves v into the solid");
            // Differences of two points of the grid: within 32 bits.
            s.attach.push(Attach {
                at,
                hole: r,
                q,
                dir: (d.0 as i32, d.1 as i32),
                out: (out.0 as i32, out.1 as i32),
                size: 0,
            });
        }
    }

    // 2. Order the channels by vertex, and at a vertex clockwise from its
    // incoming edge (by decreasing angle from its outgoing edge).
    sort_channels(&mut s.attach, &mut s.sorted);

    // 3. Write. Each ring's block (its points, and for a ring of a polygon
    // with holes the blocks of the holes joined to it, each where its
    // channel leaves) has a size known bottom-up, a hole's ring coming after
    // the ring its channel leaves from, and a place known top-down; then
    // every ring is written at its place in the outline buffer's order. The
    // reads run through the buffer once and the writes of different holes
    // do not wait for one another: a walk down each polygon's join tree,
    // reading every hole's points where it was reached, missed the cache at
    // each hole (write 75-80 of a 155 ms bridge stage on 4096² noise). Only
    // the rings that take part are visited one by one (the holes and the
    // rings channels leave from, `Part`); the rings between them are copied
    // a run at a time.
    let holes = &rings.holes[..];
    s.parts.clear();
    let (na, mut a, mut h, mut r) = (s.attach.len(), 0, 0, 0);
    loop {
        // The next ring a channel leaves from (r on: channels in order).
        if a < na {
            while starts[r + 1] <= s.attach[a].at {
                r += 1;
            }
        } else {
            r = nr;
        }
        let e = r.min(holes.get(h).map_or(nr, |&x| x as usize));
        if e == nr {
            break;
        }
        let lo = a;
        while a < na && s.attach[a].at < starts[e + 1] {
            a += 1;
        }
        let hole = holes.get(h).is_some_and(|&x| x as usize == e);
        h += hole as usize;
        s.parts.push(Part {
            ring: e as u32,
            lo: lo as u32,
            hi: a as u32,
            hole,
        });
        r = e + 1;
    }
    // Sizes, from the last ring back. Every entry of `size`, `place` and
    // `entry` read below is written before: kept from the last call as
    // they are, grown only.
    grow(&mut s.size, nr, 0);
    for pt in s.parts.iter().rev() {
        let r = pt.ring as usize;
        // A hole's block is its ring from its q round to q again.
        let mut n = starts[r + 1] - starts[r] + pt.hole as u32;
        for a in &mut s.attach[pt.lo as usize..pt.hi as usize] {
            debug_assert!(a.hole as usize > r, "a hole comes after its channel's ring");
            // The hole, and the vertex again after it (kept with the channel
            // for the write, which reads the channels in order).
            a.size = s.size[a.hole as usize];
            n += a.size + 1;
        }
        s.size[r] = n;
    }
    grow(&mut s.place, nr, 0);
    grow(&mut s.entry, nr, (0, (0, 0)));
    out.holes = na;
    // Two points more a channel: the hole's q and the channel's vertex, again.
    let total = pts.len() + 2 * na;
    // Every point and ring end is written below: the buffers of an earlier
    // call are cut to length, not cleared and refilled.
    grow(&mut out.flat.points, total, Point::default());
    out.flat.points.truncate(total);
    grow(&mut out.flat.ring_starts, nr - holes.len() + 1, 0);
    out.flat.ring_starts.truncate(nr - holes.len() + 1);
    out.flat.ring_starts[0] = 0;
    let dst = &mut out.flat.points[..];
    let ends = &mut out.flat.ring_starts[..];
    // The next ring to write, the next ring end, and where the next ring
    // not a hole goes.
    let (mut r, mut k, mut cursor) = (0usize, 0usize, 0usize);
    // Rings `r..e` of polygons without holes, at once.
    let plain = |r: usize,
                 e: usize,
                 k: &mut usize,
                 cursor: &mut usize,
                 dst: &mut [Point],
                 ends: &mut [u32]| {
        let (from, to) = (starts[r] as usize, starts[e] as usize);
        dst[*cursor..*cursor + to - from].copy_from_slice(&pts[from..to]);
        // Moved by the holes taken out before and the channels put in.
        let shift = (*cursor as u32).wrapping_sub(from as u32);
        for (o, &st) in ends[*k + 1..*k + 1 + e - r]
            .iter_mut()
            .zip(&starts[r + 1..=e])
        {
            *o = st.wrapping_add(shift);
        }
        *k += e - r;
        *cursor += to - from;
    };
    for i in 0..s.parts.len() {
        let pt = s.parts[i];
        let e = pt.ring as usize;
        if r < e {
            plain(r, e, &mut k, &mut cursor, dst, ends);
        }
        r = e + 1;
        let (start, end) = (starts[e] as usize, starts[e + 1] as usize);
        if pt.hole && pt.lo == pt.hi {
            // A hole no channel leaves (most): from q round to q again.
            let q = s.entry[e].0 as usize;
            let at = s.place[e] as usize;
            let n = end - q;
            dst[at..at + n].copy_from_slice(&pts[q..end]);
            dst[at + n..at + n + q - start].copy_from_slice(&pts[start..q]);
            dst[at + end - start] = pts[q];
            continue;
        }
        s.items.clear();
        let (lo, hi) = (pt.lo as usize, pt.hi as usize);
        let mut at = if pt.hole {
            let (q, d) = s.entry[e];
            ring_items(
                s,
                e,
                lo..hi,
                q,
                Some((-d.0 as i64, -d.1 as i64)),
                pts,
                starts,
            );
            s.place[e] as usize
        } else {
            ring_items(s, e, lo..hi, starts[e], None, pts, starts);
            let at = cursor;
            cursor += s.size[e] as usize;
            k += 1;
            ends[k] = cursor as u32;
            at
        };
        let first = at;
        for j in 0..s.items.len() {
            match s.items[j] {
                Item::Run(a, b) if b == a + 1 => {
                    dst[at] = pts[a as usize];
                    at += 1;
                }
                Item::Run(a, b) => {
                    let n = (b - a) as usize;
                    dst[at..at + n].copy_from_slice(&pts[a as usize..b as usize]);
                    at += n;
                }
                Item::Hole(c) => {
                    let c = s.attach[c as usize];
                    let joined = c.hole as usize;
                    s.place[joined] = at as u32;
                    s.entry[joined] = (c.q, c.dir);
                    at += c.size as usize;
                }
            }
        }
        debug_assert_eq!(at - first, s.size[e] as usize, "a ring fills its block");
    }
    if r < nr {
        plain(r, nr, &mut k, &mut cursor, dst, ends);
    }
    debug_assert_eq!(
        (k, cursor),
        (ends.len() - 1, total),
        "every ring and point written"
    );
    true
}

/// Makes `v` at least `n` long, keeping what it holds.
fn grow<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    if v.len() < n {
        v.resize(n, fill);
    }
}

/// Orders channels by their vertex `at`, and at one vertex clockwise from
/// its incoming edge (by decreasing angle from its outgoing edge): by `at`
/// a digit of 11 bits at a time (a stable counting sort per digit, as many
/// as the largest `at` has), then each run at one vertex (a few channels)
/// by angle. A comparison sort of all of them took 15-17 ms of a 4096²
/// noise map's 155 ms bridge stage (292,680 channels).
fn sort_channels(attach: &mut Vec<Attach>, other: &mut Vec<Attach>) {
    const BITS: u32 = 11;
    const MASK: u32 = (1 << BITS) - 1;
    let max = attach.iter().map(|a| a.at).max().unwrap_or(0);
    let passes = (32 - max.leading_zeros()).div_ceil(BITS) as usize;
    // Every digit's counts in one read of the channels.
    let mut counts = vec![[0u32; 1 << BITS]; passes];
    for a in attach.iter() {
        for (d, c) in counts.iter_mut().enumerate() {
            c[(a.at >> (BITS * d as u32) & MASK) as usize] += 1;
        }
    }
    if passes > 0 {
        // Every slot is written by each pass (kept as it is where long enough).
        grow(other, attach.len(), attach[0]);
        other.truncate(attach.len());
    }
    for (d, c) in counts.iter_mut().enumerate() {
        let mut sum = 0;
        for n in c.iter_mut() {
            let k = *n;
            *n = sum;
            sum += k;
        }
        for a in attach.iter() {
            let slot = &mut c[(a.at >> (BITS * d as u32) & MASK) as usize];
            other[*slot as usize] = *a;
            *slot += 1;
        }
        std::mem::swap(attach, other);
    }
    let mut i = 0;
    while i < attach.len() {
        let at = attach[i].at;
        let mut j = i + 1;
        while j < attach.len() && attach[j].at == at {
            j += 1;
        }
        if j - i > 1 {
            attach[i..j].sort_unstable_by(|x, y| ccw_cmp(x.out(), y.dir(), x.dir()));
        }
        i = j;
    }
}

/// Appends what to write for ring `r` to `s.items`: its points from its entry
/// `q` round to `q` again (from its first vertex to its last for the outer
/// ring, `pd` none), with each channel's hole written where it attaches.
#[allow(clippy::too_many_arguments)]
fn ring_items(
    s: &mut Scratch,
    r: usize,
    channels: std::ops::Range<usize>,
    q: u32,
    pd: Option<(i64, i64)>,
    pts: &[Point],
    starts: &[u32],
) {
    let (start, end) = (starts[r], starts[r + 1]);
    let (lo, hi) = (channels.start, channels.end);
    // At a vertex with channels: the vertex, then per channel the hole and
    // the vertex again.
    let visit = |items: &mut Vec<Item>, cursor: &mut u32, i: usize, at: u32| {
        if *cursor <= at {
            items.push(Item::Run(*cursor, at + 1));
            *cursor = at + 1;
        }
        items.push(Item::Hole(i as u32));
        items.push(Item::Run(at, at + 1));
    };
    let Some(pd) = pd else {
        let mut cursor = start;
        for i in lo..hi {
            visit(&mut s.items, &mut cursor, i, s.attach[i].at);
        }
        if cursor < end {
            s.items.push(Item::Run(cursor, end));
        }
        return;
    };
    // A hole is entered and left at q, by the channel from its parent
    // (direction `pd` from q). The channels at q after that one (clockwise)
    // are taken on entry, those before it on the way out.
    let (out_d, _) = arms(pts, start, end, q);
    let split = lo + s.attach[lo..hi].partition_point(|c| c.at < q);
    let split_end = lo + s.attach[lo..hi].partition_point(|c| c.at <= q);
    let before = |c: &Attach| ccw_cmp(out_d, c.dir(), pd) == Ordering::Greater;
    s.items.push(Item::Run(q, q + 1));
    for i in split..split_end {
        if !before(&s.attach[i]) {
            s.items.push(Item::Hole(i as u32));
            s.items.push(Item::Run(q, q + 1));
        }
    }
    // Round the ring from q + 1, wrapping at its end, back to q.
    let mut cursor = q + 1;
    for i in split_end..hi {
        visit(&mut s.items, &mut cursor, i, s.attach[i].at);
    }
    if cursor < end {
        s.items.push(Item::Run(cursor, end));
    }
    cursor = start;
    for i in lo..split {
        visit(&mut s.items, &mut cursor, i, s.attach[i].at);
    }
    if cursor < q {
        s.items.push(Item::Run(cursor, q));
    }
    s.items.push(Item::Run(q, q + 1));
    for i in split..split_end {
        if before(&s.attach[i]) {
            s.items.push(Item::Hole(i as u32));
            s.items.push(Item::Run(q, q + 1));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Connectivity, OutlineOptions};
    use proptest::prelude::*;

    #[test]
    fn a_tracer_and_output_reused_across_maps_give_each_map_its_own_rings() {
        // Noise has holes joined to holes and to the outer ring, pinches
        // and several channels at one vertex; then a smaller map (the
        // buffers kept longer than needed), one without holes (the outlines
        // taken as they are) and the first again.
        let big = crate::outline::noise(120, 90, 7);
        let small = crate::outline::noise(40, 30, 3);
        let bars = Grid::from_fn(50, 20, |x, y| x % 3 != 0 && y % 4 != 0).unwrap();
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let opts = OutlineOptions::default().with_connectivity(conn);
            let mut t = Tracer::new();
            let mut out = Bridged::default();
            for (name, g) in [
                ("big", &big),
                ("small", &small),
                ("bars", &bars),
                ("big", &big),
            ] {
                t.bridged_into(g, &opts, &mut out);
                let fresh = Tracer::new().bridged(g, &opts);
                assert_eq!(out, fresh, "{name}, {conn:?}");
                if name != "bars" {
                    assert!(out.num_holes() > 10, "{name}: {} holes", out.num_holes());
                }
            }
        }
    }

    proptest! {
        /// The gallop finds what a bisection of the whole range finds, on
        /// rows of any spread, with pinches (two nodes at one x).
        #[test]
        fn find_x_is_the_first_node_at_or_right_of_x(
            mut xs in proptest::collection::vec(0i32..300, 0..200),
            before in 0usize..5,
            x in -5i32..310,
        ) {
            xs.sort_unstable();
            // Nodes of other rows around the range, out of order on purpose.
            let mut pos: Vec<Point> = (0..before).map(|i| Point::new(1000 - i as i32, 0)).collect();
            pos.extend(xs.iter().map(|&x| Point::new(x, 1)));
            pos.push(Point::new(-7, 2));
            let range = before..before + xs.len();
            let want = before + pos[range.clone()].partition_point(|p| p.x < x);
            prop_assert_eq!(find_x(&pos, range, x), want);
        }
    }
}
