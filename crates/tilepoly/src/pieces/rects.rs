//! The fewest axis-aligned rectangles: the minimum rectangle partition of
//! each rectilinear polygon with holes.
//!
//! A partition into rectangles must resolve every concave (reflex) vertex
//! with a cut. A chord (a segment inside the polygon joining two concave
//! vertices on one horizontal or vertical line) resolves two at once; the
//! most pairwise non-crossing chords is a maximum independent set of the
//! bipartite graph of horizontal against vertical chords, edges where they
//! cross or touch, found as the complement of a minimum vertex cover (König's
//! theorem) from a maximum matching (Hopcroft–Karp). Cut along those chords,
//! then cut from every concave vertex still unresolved along its vertical
//! ray, up to the boundary or a chosen horizontal chord. The pieces are then
//! rectangles, and per polygon there are `R − L − (H − t) + 1` of them (`R`
//! concave vertices, `L` chords chosen, `H` holes, `t` pinch points), which
//! is the minimum (Lipski et al. 1979; Ohtsuki 1982).
//!
//! A pinch point (two diagonal solid cells of a polygon, the other two
//! empty) is two convex corners: no ray passes it, so no chord ends there.
//!
//! Rays and walls live on the cell grid, as bit rows, so the work is linear
//! in the cells plus the chords' lengths and the matching.

use crate::{geom::FlatRings, Grid, Mode, Outlines, Point};
use std::collections::HashMap;

use super::Pieces;

/// What [`rects`] found, for checking the count formula.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RectStats {
    /// Concave vertices (`R`).
    pub concave: usize,
    /// Horizontal and vertical chords between concave vertices.
    pub chords: usize,
    /// Chords chosen: the most that pairwise neither cross nor touch (`L`).
    pub chosen: usize,
    /// Rectangles made.
    pub rectangles: usize,
}

struct Reflex {
    p: Point,
    /// Direction of its horizontal ray (±1) and vertical ray (±1, y down).
    hx: i32,
    vy: i32,
}

struct Chord {
    /// Fixed coordinate (y for horizontal, x for vertical), and the span.
    at: i32,
    lo: i32,
    hi: i32,
    ends: [u32; 2],
}

/// Bit rows: `rows × (bits per row)`, one word-aligned row per line.
struct Bits {
    words: usize,
    bits: Vec<u64>,
}

impl Bits {
    fn new(rows: usize, width: usize) -> Bits {
        let words = width.div_ceil(64).max(1);
        Bits {
            words,
            bits: vec![0; rows * words],
        }
    }
    fn get(&self, r: usize, c: usize) -> bool {
        self.bits[r * self.words + c / 64] >> (c % 64) & 1 == 1
    }
    fn set(&mut self, r: usize, c: usize) {
        self.bits[r * self.words + c / 64] |= 1 << (c % 64);
    }
    /// Sets bits `c0..c1` of row `r`.
    fn set_range(&mut self, r: usize, c0: usize, c1: usize) {
        if c0 >= c1 {
            return;
        }
        let row = &mut self.bits[r * self.words..(r + 1) * self.words];
        let (k0, k1) = (c0 / 64, (c1 - 1) / 64);
        let lo = u64::MAX << (c0 % 64);
        let hi = u64::MAX >> (63 - (c1 - 1) % 64);
        if k0 == k1 {
            row[k0] |= lo & hi;
        } else {
            row[k0] |= lo;
            row[k0 + 1..k1].iter_mut().for_each(|w| *w = u64::MAX);
            row[k1] |= hi;
        }
    }
    fn row(&self, r: usize) -> &[u64] {
        &self.bits[r * self.words..(r + 1) * self.words]
    }
}

/// The first `i` in `from..limit` where `a` and `b` are not both set, else `limit`.
fn first_gap(a: &[u64], b: &[u64], from: usize, limit: usize) -> usize {
    if from >= limit {
        return limit;
    }
    let mut k = from / 64;
    let mut gap = !(a[k] & b[k]) & (u64::MAX << (from % 64));
    loop {
        if gap != 0 {
            return (k * 64 + gap.trailing_zeros() as usize).min(limit);
        }
        k += 1;
        if k * 64 >= limit || k >= a.len() {
            return limit;
        }
        gap = !(a[k] & b[k]);
    }
}

/// The last `i` below `pos` where `a` and `b` are not both set.
fn last_gap(a: &[u64], b: &[u64], pos: usize) -> Option<usize> {
    if pos == 0 {
        return None;
    }
    let mut k = (pos - 1) / 64;
    let mut gap = !(a[k] & b[k]) & (u64::MAX >> (63 - (pos - 1) % 64));
    loop {
        if gap != 0 {
            return Some(k * 64 + 63 - gap.leading_zeros() as usize);
        }
        if k == 0 {
            return None;
        }
        k -= 1;
        gap = !(a[k] & b[k]);
    }
}

/// The first set bit of `a` in `from..to`.
fn first_set(a: &[u64], from: usize, to: usize) -> Option<usize> {
    (from..to).find(|&i| a[i / 64] >> (i % 64) & 1 == 1)
}

/// The last set bit of `a` in `from..to`.
fn last_set(a: &[u64], from: usize, to: usize) -> Option<usize> {
    (from..to).rev().find(|&i| a[i / 64] >> (i % 64) & 1 == 1)
}

/// The fewest axis-aligned rectangles covering exactly the solid cells of
/// `grid`, interiors disjoint, with `outlines` the outlines of `grid` (any
/// connectivity: rectangles never join cells that touch only at a corner).
/// Each rectangle is the ring (x0, y0), (x1, y0), (x1, y1), (x0, y1).
pub(crate) fn rects(grid: &Grid, outlines: &Outlines) -> (Pieces, RectStats) {
    let (rings, stats) = rect_rings(grid, outlines);
    // Raster order of top-left corners is already the canonical order.
    (
        Pieces::from_flat(rings, Vec::new(), Mode::Rects, outlines.source),
        stats,
    )
}

/// The rectangles of [`rects`], in raster order of their top-left corners.
pub(crate) fn rect_rings(grid: &Grid, outlines: &Outlines) -> (FlatRings, RectStats) {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let solid = |x: i64, y: i64| grid.get_i(x, y);

    // Concave vertices and their rays.
    let mut reflex: Vec<Reflex> = Vec::new();
    for ring in outlines.rings() {
        let n = ring.len();
        for i in 0..n {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let (din, dout) = ((b.x - a.x, b.y - a.y), (c.x - b.x, c.y - b.y));
            // A pinch point (two diagonal solid cells) is two convex corners,
            // though an 8-connected ring turns right there.
            let pinch = || {
                let (px, py) = (b.x as i64, b.y as i64);
                solid(px - 1, py - 1) == solid(px, py)
                    && solid(px, py - 1) == solid(px - 1, py)
                    && solid(px, py) != solid(px - 1, py)
            };
            if super::turn(a, b, c) < 0 && !pinch() {
                // Rays into the interior: the incoming edge extended, and the
                // outgoing edge extended backwards.
                let (sx, sy) = (din.0.signum(), din.1.signum());
                let (tx, ty) = (-dout.0.signum(), -dout.1.signum());
                let (hx, vy) = if sx != 0 { (sx, ty) } else { (tx, sy) };
                reflex.push(Reflex { p: b, hx, vy });
            }
        }
    }
    let index: HashMap<(i32, i32), u32, super::Fast> = reflex
        .iter()
        .enumerate()
        .map(|(i, r)| ((r.p.x, r.p.y), i as u32))
        .collect();

    // Columns as bit rows, so vertical rays scan words as horizontal ones do
    // (only needed if there is a concave vertex to cast rays from).
    let mut columns = Bits::new(if reflex.is_empty() { 0 } else { w }, h);
    for y in (0..h).filter(|_| !reflex.is_empty()) {
        for (k, &word) in grid.row(y as u32).iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let x = k * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                columns.set(x, y);
            }
        }
    }
    // How far a ray runs inside: along line y from x rightwards (the segment
    // [c, c + 1] is inside while cells (c, y − 1) and (c, y) are solid), or
    // along column x from y downwards (cells (x − 1, r) and (x, r)).
    let run_right = |x: usize, y: usize| {
        if y == 0 || y >= h {
            x
        } else {
            first_gap(grid.row(y as u32 - 1), grid.row(y as u32), x, w)
        }
    };
    let run_down = |x: usize, y: usize| {
        if x == 0 || x >= w {
            y
        } else {
            first_gap(columns.row(x - 1), columns.row(x), y, h)
        }
    };

    // Chords, each found from its left (top) end: the ray stops at a
    // concave vertex whose own ray points back.
    let partner = |end: (i64, i64), back: fn(&Reflex) -> bool| {
        index
            .get(&(end.0 as i32, end.1 as i32))
            .copied()
            .filter(|&j| back(&reflex[j as usize]))
    };
    let mut hchords: Vec<Chord> = Vec::new();
    let mut vchords: Vec<Chord> = Vec::new();
    for (i, r) in reflex.iter().enumerate() {
        let (x, y) = (r.p.x as i64, r.p.y as i64);
        let chord = |at: i64, lo: i64, hi: i64, j: u32| Chord {
            at: at as i32,
            lo: lo as i32,
            hi: hi as i32,
            ends: [i as u32, j],
        };
        if r.hx > 0 {
            let e = run_right(x as usize, y as usize) as i64;
            if let Some(j) = partner((e, y), |q| q.hx < 0).filter(|_| e > x) {
                hchords.push(chord(y, x, e, j));
            }
        }
        if r.vy > 0 {
            let e = run_down(x as usize, y as usize) as i64;
            if let Some(j) = partner((x, e), |q| q.vy < 0).filter(|_| e > y) {
                vchords.push(chord(x, y, e, j));
            }
        }
    }

    // The crossing graph: horizontal chords on each line are disjoint, so a
    // vertical chord meets at most one per line it spans.
    hchords.sort_unstable_by_key(|c| (c.at as u32 as u64) << 32 | c.lo as u32 as u64);
    // Horizontal chords by line: those on line y are hchords[line[y]..line[y + 1]].
    let mut line = vec![0u32; h + 2];
    for c in &hchords {
        line[c.at as usize + 1] += 1;
    }
    for y in 0..=h {
        line[y + 1] += line[y];
    }
    let mut adj_start = vec![0u32; hchords.len() + 1];
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for (v, vc) in vchords.iter().enumerate() {
        for y in vc.lo..=vc.hi {
            let on = &hchords[line[y as usize] as usize..line[y as usize + 1] as usize];
            if on.is_empty() {
                continue;
            }
            let k = on.partition_point(|c| c.lo <= vc.at);
            if k > 0 && vc.at <= on[k - 1].hi {
                edges.push((line[y as usize] + k as u32 - 1, v as u32));
            }
        }
    }
    for &(hi, _) in &edges {
        adj_start[hi as usize + 1] += 1;
    }
    for i in 0..hchords.len() {
        adj_start[i + 1] += adj_start[i];
    }
    let mut adj = vec![0u32; edges.len()];
    let mut fill = adj_start.clone();
    for &(hi, v) in &edges {
        adj[fill[hi as usize] as usize] = v;
        fill[hi as usize] += 1;
    }
    let (keep_h, keep_v) = max_independent_set(hchords.len(), vchords.len(), &adj_start, &adj);

    // Walls between cells: `vwall` bit (x, y) between cells x−1 and x of row
    // y (by column); `hwall` bit (y, x) between cells (x, y−1) and (x, y);
    // `hpoint` bit (x, y) for lattice points on chosen horizontal chords.
    let mut vwall = Bits::new(w + 1, h);
    let mut hwall = Bits::new(h + 1, w);
    let mut hpoint = Bits::new(w + 1, h + 1);
    let mut resolved = vec![false; reflex.len()];
    for (c, _) in hchords.iter().zip(&keep_h).filter(|(_, &k)| k) {
        hwall.set_range(c.at as usize, c.lo as usize, c.hi as usize);
        for x in c.lo..=c.hi {
            hpoint.set(x as usize, c.at as usize);
        }
        resolved[c.ends[0] as usize] = true;
        resolved[c.ends[1] as usize] = true;
    }
    for (c, _) in vchords.iter().zip(&keep_v).filter(|(_, &k)| k) {
        vwall.set_range(c.at as usize, c.lo as usize, c.hi as usize);
        resolved[c.ends[0] as usize] = true;
        resolved[c.ends[1] as usize] = true;
    }
    // Every concave vertex still unresolved: one vertical cut, up to the
    // boundary or the first chosen horizontal chord.
    for (r, _) in reflex.iter().zip(&resolved).filter(|(_, &done)| !done) {
        let (x, y) = (r.p.x as usize, r.p.y as usize);
        if x == 0 || x >= w {
            continue;
        }
        let (left, right) = (columns.row(x - 1), columns.row(x));
        if r.vy > 0 {
            let end = first_gap(left, right, y, h);
            let end = first_set(hpoint.row(x), y + 1, end + 1).unwrap_or(end);
            vwall.set_range(x, y, end);
        } else {
            let end = last_gap(left, right, y).map_or(0, |g| g + 1);
            let end = last_set(hpoint.row(x), end, y).unwrap_or(end);
            vwall.set_range(x, end, y);
        }
    }

    // The faces are rectangles: each uncovered solid cell met in raster
    // order is a top-left corner.
    let mut covered = Bits::new(h, w);
    let mut rings = FlatRings::empty();
    for y in 0..h {
        for k in 0..grid.row(y as u32).len() {
            loop {
                let free = grid.row(y as u32)[k] & !covered.row(y)[k];
                if free == 0 {
                    break;
                }
                let x = k * 64 + free.trailing_zeros() as usize;
                let mut x1 = x + 1;
                while x1 < w && grid.get(x1 as u32, y as u32) && !vwall.get(x1, y) {
                    x1 += 1;
                }
                let mut y1 = y + 1;
                while y1 < h && grid.get(x as u32, y1 as u32) && !hwall.get(y1, x) {
                    y1 += 1;
                }
                for yy in y..y1 {
                    covered.set_range(yy, x, x1);
                }
                let (a, b) = ((x as i32, y as i32), (x1 as i32, y1 as i32));
                rings.push_ring([
                    Point::new(a.0, a.1),
                    Point::new(b.0, a.1),
                    Point::new(b.0, b.1),
                    Point::new(a.0, b.1),
                ]);
            }
        }
    }
    let stats = RectStats {
        concave: reflex.len(),
        chords: hchords.len() + vchords.len(),
        chosen: keep_h.iter().chain(&keep_v).filter(|&&k| k).count(),
        rectangles: rings.len(),
    };
    (rings, stats)
}

/// Which polygon each cell belongs to: the solid runs of each row, joined
/// with the runs they touch in the row above (sharing an edge, or with
/// 8-connectivity a corner), each component named by its polygon (its
/// first cell is its polygon's first vertex, and polygons are sorted by that).
pub(crate) struct CellPolygons {
    /// Runs `[x0, x1)` row after row; row `y` is `runs[row[y]..row[y + 1]]`.
    runs: Vec<(u32, u32)>,
    row: Vec<usize>,
    polygon: Vec<u32>,
}

impl CellPolygons {
    pub(crate) fn new(grid: &Grid, outlines: &Outlines, eight: bool) -> CellPolygons {
        let h = grid.height();
        let mut runs = Vec::new();
        let mut row = Vec::with_capacity(h as usize + 1);
        for y in 0..h {
            row.push(runs.len());
            runs.extend(grid.runs(y));
        }
        row.push(runs.len());
        let mut parent: Vec<u32> = (0..runs.len() as u32).collect();
        let find = super::root;
        let touch = eight as u32;
        for y in 1..h as usize {
            let (mut i, mut j) = (row[y - 1], row[y]);
            while i < row[y] && j < row[y + 1] {
                let (a, b) = (runs[i], runs[j]);
                if a.0 < b.1 + touch && b.0 < a.1 + touch {
                    let (ra, rb) = (find(&mut parent, i as u32), find(&mut parent, j as u32));
                    if ra != rb {
                        parent[ra.max(rb) as usize] = ra.min(rb);
                    }
                }
                if a.1 < b.1 {
                    i += 1;
                } else {
                    j += 1;
                }
            }
        }
        let mut cp = CellPolygons {
            polygon: vec![u32::MAX; runs.len()],
            runs,
            row,
        };
        for (p, poly) in outlines.polygons().enumerate() {
            let q = poly.outer()[0];
            if let Some(r) = cp.run_of(q.x as u32, q.y as u32) {
                let root = find(&mut parent, r as u32);
                cp.polygon[root as usize] = p as u32;
            }
        }
        for r in 0..cp.runs.len() {
            let root = find(&mut parent, r as u32);
            cp.polygon[r] = cp.polygon[root as usize];
        }
        cp
    }

    fn run_of(&self, x: u32, y: u32) -> Option<usize> {
        let rs = &self.runs[self.row[y as usize]..self.row[y as usize + 1]];
        let k = rs.partition_point(|r| r.1 <= x);
        (k < rs.len() && rs[k].0 <= x).then_some(self.row[y as usize] + k)
    }

    /// Every run `(y, x0, x1)` with its polygon, row after row.
    pub(crate) fn runs(&self) -> impl Iterator<Item = (u32, u32, u32, usize)> + '_ {
        (0..self.row.len().saturating_sub(1)).flat_map(move |y| {
            (self.row[y]..self.row[y + 1]).map(move |r| {
                (
                    y as u32,
                    self.runs[r].0,
                    self.runs[r].1,
                    self.polygon[r] as usize,
                )
            })
        })
    }

    /// The polygon of solid cell (x, y).
    pub(crate) fn of(&self, x: u32, y: u32) -> usize {
        self.run_of(x, y)
            .map_or(usize::MAX, |r| self.polygon[r] as usize)
    }
}

/// A maximum independent set of the bipartite graph with `nl` left and `nr`
/// right vertices (left `u`'s neighbours are `adj[start[u]..start[u + 1]]`):
/// Hopcroft–Karp, then König's theorem. Returns membership per side.
fn max_independent_set(nl: usize, nr: usize, start: &[u32], adj: &[u32]) -> (Vec<bool>, Vec<bool>) {
    const NONE: u32 = u32::MAX;
    let mut match_l = vec![NONE; nl];
    let mut match_r = vec![NONE; nr];
    let mut dist = vec![0u32; nl];
    let neighbours = |u: usize| &adj[start[u] as usize..start[u + 1] as usize];
    loop {
        // BFS from free left vertices, layering by alternating paths.
        let mut queue: Vec<u32> = Vec::new();
        for u in 0..nl {
            if match_l[u] == NONE {
                dist[u] = 0;
                queue.push(u as u32);
            } else {
                dist[u] = u32::MAX;
            }
        }
        let mut found = false;
        let mut head = 0;
        while head < queue.len() {
            let u = queue[head] as usize;
            head += 1;
            for &v in neighbours(u) {
                let m = match_r[v as usize];
                if m == NONE {
                    found = true;
                } else if dist[m as usize] == u32::MAX {
                    dist[m as usize] = dist[u] + 1;
                    queue.push(m);
                }
            }
        }
        if !found {
            break;
        }
        // DFS along the layers, iteratively (paths can be long).
        let mut next = vec![0u32; nl]; // next neighbour to try, per left vertex
        for root in 0..nl {
            if match_l[root] != NONE {
                continue;
            }
            let mut stack: Vec<u32> = vec![root as u32];
            while let Some(&u) = stack.last() {
                let u = u as usize;
                let ns = neighbours(u);
                if next[u] as usize == ns.len() {
                    dist[u] = u32::MAX; // dead end
                    stack.pop();
                    continue;
                }
                let v = ns[next[u] as usize] as usize;
                next[u] += 1;
                let m = match_r[v];
                if m == NONE {
                    // Augment along the stack.
                    let mut v = v as u32;
                    for &x in stack.iter().rev() {
                        let prev = match_l[x as usize];
                        match_l[x as usize] = v;
                        match_r[v as usize] = x;
                        v = prev;
                    }
                    break;
                } else if dist[m as usize] == dist[u] + 1 {
                    stack.push(m);
                }
            }
        }
    }
    // König: Z = reachable from free left vertices by alternating paths.
    let mut zl = vec![false; nl];
    let mut zr = vec![false; nr];
    let mut stack: Vec<u32> = (0..nl as u32)
        .filter(|&u| match_l[u as usize] == NONE)
        .collect();
    for &u in &stack {
        zl[u as usize] = true;
    }
    while let Some(u) = stack.pop() {
        for &v in neighbours(u as usize) {
            if !zr[v as usize] {
                zr[v as usize] = true;
                let m = match_r[v as usize];
                if m != NONE && !zl[m as usize] {
                    zl[m as usize] = true;
                    stack.push(m);
                }
            }
        }
    }
    // Minimum vertex cover: (L \ Z) ∪ (R ∩ Z); its complement is independent.
    (zl, zr.into_iter().map(|z| !z).collect())
}
