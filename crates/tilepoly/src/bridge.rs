//! Holes → one ring per polygon, joined by zero-width channels.
//!
//! The seed joins each hole to the nearest point of its enclosing ring and
//! checks the tile at the channel's midpoint; that lets channels cross other
//! rings and treats islands as holes. Here each hole is joined in ring order
//! (by first vertex), from a vertex `q` on its top row, to a vertex `v` that
//! `q` provably sees and that lies strictly above the hole's top row, so on a
//! ring joined before it (the outer ring or a hole above): the joins form a
//! tree and every polygon ends as one ring.
//!
//! Visibility comes from the grid itself. Above `q` stands a stack of solid
//! rows over the same columns (a solid rectangle with `q` on its bottom edge);
//! every point of the rectangle's side and top is seen from `q` through the
//! rectangle's interior, and one of them is a vertex. Of those, `v` is the
//! first in angle from the horizontal (earcut's minimum-angle choice), found by
//! climbing the stack row by row.
//!
//! Splicing follows earcut's `splitPolygon`: `v` and `q` are duplicated and the
//! two rings are cut open and joined along the channel. Where a point already
//! has several nodes (a pinch, or earlier channels), the channel goes to the
//! node whose angular sector holds its direction.

use crate::outline::scan::{Trace, NONE};
use crate::{Bridged, Grid, OutlineOptions, Outlines, Point, Tracer};
use std::cmp::Ordering;

/// Scratch buffers of the bridge stage, kept by [`crate::Tracer`].
#[derive(Default, Debug)]
pub(crate) struct Scratch {
    /// Positions of the sweep's nodes, then of the copies made by splices.
    pos: Vec<Point>,
    succ: Vec<u32>,
    prev: Vec<u32>,
    dup: Vec<u32>,
    outlines: Outlines,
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

impl Scratch {
    fn copy_node(&mut self, n: u32) -> u32 {
        let c = self.pos.len() as u32;
        self.pos.push(self.pos[n as usize]);
        self.succ.push(NONE);
        self.prev.push(NONE);
        self.dup.push(self.dup[n as usize]);
        self.dup[n as usize] = c;
        c
    }

    /// Whether direction `d` from node `n` lies strictly inside n's interior
    /// wedge (counterclockwise from its outgoing edge to its incoming one).
    fn in_wedge(&self, n: u32, d: (i64, i64)) -> bool {
        let at = self.pos[n as usize];
        let out = sub(self.pos[self.succ[n as usize] as usize], at);
        let back = sub(self.pos[self.prev[n as usize] as usize], at);
        let same_as_out = cross(out, d) == 0 && out.0 * d.0 + out.1 * d.1 > 0;
        !same_as_out && ccw_cmp(out, d, back) == Ordering::Less
    }

    /// The node at point `v` (original or copy) whose sector holds direction `d`:
    /// of the nodes whose wedge holds `d`, the one whose outgoing edge comes last
    /// before `d` counterclockwise.
    fn pick(&self, trace: &Trace, v: Point, d: (i64, i64)) -> u32 {
        let row = &self.pos
            [trace.row_start[v.y as usize] as usize..trace.row_start[v.y as usize + 1] as usize];
        let i = row.partition_point(|p| p.x < v.x);
        debug_assert!(row.get(i) == Some(&v), "the target is a vertex");
        let first = trace.row_start[v.y as usize] + i as u32;
        let mut best = NONE;
        let mut best_out = (0, 0);
        for orig in first..first + 2 {
            if orig as usize >= trace.len || self.pos[orig as usize] != v {
                break;
            }
            let mut n = orig;
            while n != NONE {
                if self.in_wedge(n, d) {
                    let out = sub(self.pos[self.succ[n as usize] as usize], v);
                    if best == NONE || ccw_cmp(d, best_out, out) == Ordering::Less {
                        best = n;
                        best_out = out;
                    }
                }
                n = self.dup[n as usize];
            }
        }
        debug_assert_ne!(best, NONE, "the channel leaves v into the solid");
        best
    }

    /// Joins the ring through `a` to the ring through `b` along the segment a–b:
    /// … a → b … (b's ring) … b' → a' → (a's old successor) …
    fn splice(&mut self, a: u32, b: u32) {
        let a2 = self.copy_node(a);
        let b2 = self.copy_node(b);
        let an = self.succ[a as usize];
        let bp = self.prev[b as usize];
        self.succ[a as usize] = b;
        self.prev[b as usize] = a;
        self.succ[a2 as usize] = an;
        self.prev[an as usize] = a2;
        self.succ[b2 as usize] = a2;
        self.prev[a2 as usize] = b2;
        self.succ[bp as usize] = b2;
        self.prev[b2 as usize] = bp;
    }
}

/// Bridges the swept nodes of `tracer` (from `grid`) into `out`.
pub(crate) fn bridge(
    grid: &Grid,
    tracer: &mut Tracer,
    options: &OutlineOptions,
    out: &mut Bridged,
) {
    {
        let (trace, _, _, s) = tracer.parts();
        s.succ.clear();
        s.succ.extend_from_slice(&trace.next[..trace.len]);
        s.pos.clear();
        s.pos.extend_from_slice(&trace.pos[..trace.len]);
    }
    let mut scratch = std::mem::take(&mut tracer.parts().3.outlines);
    tracer.walk::<false>(options, &mut scratch);
    let (trace, rings, swaps, s) = tracer.parts();
    s.outlines = scratch;
    // The walk split rings at pinches by swapping successors: do the same here.
    for &(a, b) in swaps {
        s.succ.swap(a as usize, b as usize);
    }
    let n = s.succ.len();
    s.prev.clear();
    s.prev.resize(n, NONE);
    for (i, &nx) in s.succ.iter().enumerate() {
        s.prev[nx as usize] = i as u32;
    }
    s.dup.clear();
    s.dup.resize(n, NONE);

    let mut outer_first = Vec::with_capacity(rings.num_polygons as usize);
    for r in 0..rings.first.len() {
        let f = rings.first[r];
        if rings.polygon[r] as usize == outer_first.len() {
            outer_first.push(f);
            continue;
        }
        // A hole: f is its smallest vertex, with the hole's cell below right.
        let h = s.pos[f as usize];
        let (q, v) = match code(grid, h.x as i64, h.y as i64) {
            0b0111 => (f, up_left(grid, h, true)),
            c => {
                // A pinch (solid above right and below left): start from the
                // right end of the hole's top edge instead.
                debug_assert_eq!(c, 0b0110);
                let p = s.prev[f as usize];
                let pp = s.pos[p as usize];
                match code(grid, pp.x as i64, pp.y as i64) {
                    0b1011 => (p, up_right(grid, pp)),
                    c => {
                        debug_assert_eq!(c, 0b1001);
                        (p, up_left(grid, pp, false))
                    }
                }
            }
        };
        let qp = s.pos[q as usize];
        let a = s.pick(trace, v, sub(qp, v));
        s.splice(a, q);
    }

    out.flat.points.clear();
    out.flat.ring_starts.clear();
    out.flat.ring_starts.push(0);
    out.flat.points.reserve(s.succ.len());
    for &f in &outer_first {
        let mut i = f;
        loop {
            out.flat.points.push(s.pos[i as usize]);
            i = s.succ[i as usize];
            if i == f {
                break;
            }
        }
        out.flat.ring_starts.push(out.flat.points.len() as u32);
    }
}
