//! Holes → one ring per polygon, joined by zero-width channels.
//!
//! The seed joins each hole to the nearest point of its enclosing ring and
//! checks the tile at the channel's midpoint; that lets channels cross other
//! rings and treats islands as holes. Here each hole is joined from a vertex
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
//! climbing the stack row by row.
//!
//! The rings come from [`crate::outlines`]' own walk, contiguous in one buffer.
//! Each channel is an attachment (the index of `v` in its ring, the hole, the
//! index of `q`); where `v` occurs twice (a pinch), the occurrence whose
//! angular sector holds the channel is taken. Attachments at one vertex are
//! ordered clockwise from its incoming edge, so the joined ring never crosses
//! itself. The ring of a polygon is then written by a depth-first walk over
//! the attachment tree that copies runs of the outline buffer.

use crate::outline::assemble::{ring_of, VISITED};
use crate::{Bridged, Grid, OutlineOptions, Outlines, Point, Tracer};
use std::cmp::Ordering;

/// Scratch buffers of the bridge stage, kept by [`crate::Tracer`].
#[derive(Default, Debug)]
pub(crate) struct Scratch {
    outlines: Outlines,
    attach: Vec<Attach>,
    /// Attachments of ring r: `attach[ring_attach[r]..ring_attach[r + 1]]`.
    ring_attach: Vec<u32>,
    items: Vec<Item>,
    /// What to write for ring r: `items[ring_items[r]..ring_items[r + 1]]`.
    ring_items: Vec<u32>,
    /// Per hole, in ring order: the index of its `q`, and the direction from
    /// `q` back to its `v`.
    holes: Vec<(u32, (i64, i64))>,
    stack: Vec<(u32, u32)>,
}

/// A channel: from point `at` (an index into the outline buffer) of the ring
/// that receives it to the `q` of ring `hole`, in direction `dir` (q − v).
/// `out` is the direction of the edge leaving `at`.
#[derive(Clone, Copy, Debug)]
struct Attach {
    at: u32,
    hole: u32,
    dir: (i64, i64),
    out: (i64, i64),
}

/// One step of writing a joined ring.
#[derive(Clone, Copy, Debug)]
enum Item {
    /// Copy points `a..b` of the outline buffer.
    Run(u32, u32),
    /// Write hole ring `r` (entered and left at its `q`).
    Hole(u32),
}

/// Cell code around lattice point (x, y): bit 0 = (x-1, y-1), 1 = (x, y-1), 2 = (x-1, y), 3 = (x, y).
fn code(grid: &Grid, x: i64, y: i64) -> u8 {
    grid.get_i(x - 1, y - 1) as u8
        | (grid.get_i(x, y - 1) as u8) << 1
        | (grid.get_i(x - 1, y) as u8) << 2
        | (grid.get_i(x, y) as u8) << 3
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

/// The first vertex, by angle from the leftward ray, on the side and top of the
/// solid stack above and left of `q` (cell (qx-1, qy-1) is solid). With
/// `bottom`, the stack starts at row qy (cells left of q below it are solid too),
/// so the point at the stack's bottom-left corner counts.
fn up_left(grid: &Grid, q: Point, bottom: bool) -> Point {
    let (qx, qy) = (q.x as u32, q.y as u32);
    let mut m = grid.run_start(qy - 1, qx - 1);
    if bottom {
        m = m.max(grid.run_start(qy, qx - 1));
        if is_vertex(grid, m as i64, qy as i64) {
            return pt(m, qy);
        }
    }
    let mut j = qy - 1;
    loop {
        if is_vertex(grid, m as i64, j as i64) {
            return pt(m, j);
        }
        if j == 0 || !grid.all_solid(j - 1, m, qx - 1) {
            // The stack's top is lattice row j; the cells above it change somewhere in m..qx.
            if j > 0 {
                let t = grid.run_end(j - 1, m) + 1;
                if t < qx {
                    return pt(t, j);
                }
            }
            unreachable!("a solid stack's side or top always holds a vertex");
        }
        j -= 1;
    }
}

/// As [`up_left`], mirrored: the stack above and right of `q` (cell (qx, qy-1)
/// is solid), first vertex by angle from the rightward ray; no bottom row.
fn up_right(grid: &Grid, q: Point) -> Point {
    let (qx, qy) = (q.x as u32, q.y as u32);
    let r = grid.run_end(qy - 1, qx);
    let mut j = qy - 1;
    loop {
        if is_vertex(grid, r as i64 + 1, j as i64) {
            return pt(r + 1, j);
        }
        if j == 0 || !grid.all_solid(j - 1, qx, r) {
            if j > 0 {
                let t = grid.run_start(j - 1, r);
                if t > qx {
                    return pt(t, j);
                }
            }
            unreachable!("a solid stack's side or top always holds a vertex");
        }
        j -= 1;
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
/// right of it: a few interpolation steps, then bisection.
fn find_x(pos: &[Point], range: std::ops::Range<usize>, x: i32) -> usize {
    let (mut lo, mut hi) = (range.start, range.end);
    for _ in 0..4 {
        if hi - lo <= 16 {
            break;
        }
        let (xl, xh) = (pos[lo].x, pos[hi - 1].x);
        if x <= xl {
            return lo;
        }
        if x > xh {
            return hi;
        }
        let guess = lo + ((x - xl) as i64 * (hi - 1 - lo) as i64 / (xh - xl) as i64) as usize;
        if pos[guess].x < x {
            lo = guess + 1;
        } else {
            hi = guess + 1;
        }
    }
    lo + pos[lo..hi].partition_point(|p| p.x < x)
}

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

/// Bridges the swept nodes of `tracer` (from `grid`) into `out`.
pub(crate) fn bridge(grid: &Grid, tracer: &mut Tracer, options: &OutlineOptions, out: &mut Bridged) {
    let mut o = std::mem::take(&mut tracer.parts().2.outlines);
    tracer.walk(options, &mut o);
    let (trace, rings, s) = tracer.parts();
    let pts = &o.flat.points[..];
    let starts = &o.flat.ring_starts[..];
    let nr = starts.len() - 1;
    let ring_of = |j: u32| ring_of(starts, j);

    // 1. One channel per hole.
    s.attach.clear();
    s.holes.clear();
    for r in 0..nr {
        let (start, end) = (starts[r], starts[r + 1]);
        let h = pts[start as usize];
        if pts[start as usize + 1].y == h.y {
            continue; // An outer ring leaves its first vertex to the right.
        }
        // A hole: h is its smallest vertex, with the hole's cell below right.
        let (q, v) = match code(grid, h.x as i64, h.y as i64) {
            0b0111 => (start, up_left(grid, h, true)),
            c => {
                // A pinch (solid above right and below left): start from the
                // right end of the hole's top edge, its last vertex, instead.
                debug_assert_eq!(c, 0b0110);
                let qp = pts[end as usize - 1];
                match code(grid, qp.x as i64, qp.y as i64) {
                    0b1011 => (end - 1, up_right(grid, qp)),
                    c => {
                        debug_assert_eq!(c, 0b1001);
                        (end - 1, up_left(grid, qp, false))
                    }
                }
            }
        };
        let qp = pts[q as usize];
        let d = sub(qp, v);
        s.holes.push((q, sub(v, qp)));
        // The occurrence of v whose sector holds d: of the nodes at v whose
        // wedge holds d, the one whose outgoing edge comes last before d
        // counterclockwise.
        let row = trace.row_start[v.y as usize] as usize..trace.row_start[v.y as usize + 1] as usize;
        let first = find_x(&trace.pos, row, v.x);
        debug_assert_eq!(trace.pos[first], v, "the target is a vertex");
        // After the walk a node's link holds where its point went.
        let slot = |n: usize| trace.next[n] & !VISITED;
        let code_v = code(grid, v.x as i64, v.y as i64);
        let best = if code_v != 0b0110 && code_v != 0b1001 {
            // One node, whose wedge holds every direction into the solid.
            Some((slot(first), out_arm(code_v)))
        } else {
            // A pinch: of its two nodes whose wedge holds d, the one whose
            // outgoing edge comes last before d counterclockwise.
            let mut best: Option<(u32, (i64, i64))> = None;
            for n in [first, first + 1] {
                let j = slot(n);
                let rn = ring_of(j) as usize;
                let (out_d, back) = arms(pts, starts[rn], starts[rn + 1], j);
                if in_wedge(out_d, back, d) && best.is_none_or(|(_, bo)| ccw_cmp(d, bo, out_d) == Ordering::Less) {
                    best = Some((j, out_d));
                }
            }
            best
        };
        let (at, out) = best.expect("the channel leaves v into the solid");
        s.attach.push(Attach { at, hole: r as u32, dir: d, out });
    }

    // 2. Order the channels by vertex, and at a vertex clockwise from its
    // incoming edge (by decreasing angle from its outgoing edge).
    s.attach.sort_unstable_by(|x, y| x.at.cmp(&y.at).then_with(|| ccw_cmp(x.out, y.dir, x.dir)));
    s.ring_attach.clear();
    let mut a = 0;
    for &st in starts {
        while a < s.attach.len() && s.attach[a].at < st {
            a += 1;
        }
        s.ring_attach.push(a as u32);
    }

    // 3. What to write for each ring of a polygon with holes (a polygon
    // without holes is its outer ring as it is).
    s.items.clear();
    s.ring_items.clear();
    let mut hole = 0;
    for r in 0..nr {
        s.ring_items.push(s.items.len() as u32);
        let (start, end) = (starts[r], starts[r + 1]);
        let is_hole = pts[start as usize + 1].y != pts[start as usize].y;
        let (q, pd) = if is_hole {
            hole += 1;
            s.holes[hole - 1]
        } else {
            let p = rings.polygon[r] as usize;
            if o.polygon_starts[p + 1] - o.polygon_starts[p] == 1 {
                continue;
            }
            (start, (0, 0))
        };
        let atts = &s.attach[s.ring_attach[r] as usize..s.ring_attach[r + 1] as usize];
        // At a vertex with channels: the vertex, then per channel the hole
        // and the vertex again.
        let visit = |items: &mut Vec<Item>, cursor: &mut u32, c: &Attach| {
            if *cursor <= c.at {
                items.push(Item::Run(*cursor, c.at + 1));
                *cursor = c.at + 1;
            }
            items.push(Item::Hole(c.hole));
            items.push(Item::Run(c.at, c.at + 1));
        };
        if !is_hole {
            // From the first vertex to the last.
            let mut cursor = start;
            for c in atts {
                visit(&mut s.items, &mut cursor, c);
            }
            if cursor < end {
                s.items.push(Item::Run(cursor, end));
            }
            continue;
        }
        // A hole is entered and left at q, by the channel from its parent. The
        // channels at q after that one (clockwise) are taken on entry, those
        // before it on the way out.
        let (out_d, _) = arms(pts, start, end, q);
        let at_q = atts.iter().filter(|c| c.at == q);
        let (before, after): (Vec<&Attach>, Vec<&Attach>) =
            at_q.partition(|c| ccw_cmp(out_d, c.dir, pd) == Ordering::Greater);
        s.items.push(Item::Run(q, q + 1));
        for c in after {
            s.items.push(Item::Hole(c.hole));
            s.items.push(Item::Run(q, q + 1));
        }
        // Round the ring from q + 1, wrapping at its end, back to q.
        let mut cursor = q + 1;
        let split = atts.partition_point(|c| c.at <= q);
        for c in &atts[split..] {
            visit(&mut s.items, &mut cursor, c);
        }
        if cursor < end {
            s.items.push(Item::Run(cursor, end));
        }
        cursor = start;
        for c in atts[..split].iter().filter(|c| c.at != q) {
            visit(&mut s.items, &mut cursor, c);
        }
        if cursor < q {
            s.items.push(Item::Run(cursor, q));
        }
        s.items.push(Item::Run(q, q + 1));
        for c in before {
            s.items.push(Item::Hole(c.hole));
            s.items.push(Item::Run(q, q + 1));
        }
    }
    s.ring_items.push(s.items.len() as u32);

    // 4. Write each polygon's ring: depth first over the attachment tree.
    out.flat.points.clear();
    out.flat.points.reserve(pts.len() + 2 * s.attach.len());
    out.flat.ring_starts.clear();
    out.flat.ring_starts.push(0);
    // Hole-free polygons whose rings lie next to each other in the outline
    // buffer are copied as one run: `run` is the range not yet copied.
    let mut run = (0u32, 0u32);
    for p in 0..o.num_polygons() {
        let root = o.polygon_rings[o.polygon_starts[p] as usize] as usize;
        if o.polygon_starts[p + 1] - o.polygon_starts[p] == 1 {
            if run.1 != starts[root] {
                out.flat.points.extend_from_slice(&pts[run.0 as usize..run.1 as usize]);
                run = (starts[root], starts[root]);
            }
            run.1 = starts[root + 1];
            let written = out.flat.points.len() as u32 + (run.1 - run.0);
            out.flat.ring_starts.push(written);
            continue;
        }
        out.flat.points.extend_from_slice(&pts[run.0 as usize..run.1 as usize]);
        run = (0, 0);
        s.stack.clear();
        s.stack.push((s.ring_items[root], s.ring_items[root + 1]));
        while let Some(top) = s.stack.last_mut() {
            if top.0 == top.1 {
                s.stack.pop();
                continue;
            }
            let item = s.items[top.0 as usize];
            top.0 += 1;
            match item {
                Item::Run(a, b) => out.flat.points.extend_from_slice(&pts[a as usize..b as usize]),
                Item::Hole(c) => {
                    let c = c as usize;
                    s.stack.push((s.ring_items[c], s.ring_items[c + 1]));
                }
            }
        }
        out.flat.ring_starts.push(out.flat.points.len() as u32);
    }
    out.flat.points.extend_from_slice(&pts[run.0 as usize..run.1 as usize]);
    tracer.parts().2.outlines = o;
}
