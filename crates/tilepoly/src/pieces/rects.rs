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

use crate::{Grid, Outlines, Point};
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
        for c in c0..c1 {
            self.set(r, c);
        }
    }
}

/// The fewest axis-aligned rectangles covering exactly the solid cells of
/// `grid`, interiors disjoint, with `outlines` the outlines of `grid` (any
/// connectivity: rectangles never join cells that touch only at a corner).
/// Each rectangle is the ring (x0, y0), (x1, y0), (x1, y1), (x0, y1).
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, pieces::rects, Grid, OutlineOptions};
/// // An L: one concave vertex, no chord, so two rectangles.
/// let grid = Grid::from_fn(2, 2, |x, y| x == 0 || y == 1)?;
/// let (pieces, stats) = rects(&grid, &outlines(&grid, &OutlineOptions::default()));
/// assert_eq!((pieces.num_pieces(), stats.concave), (2, 1));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn rects(grid: &Grid, outlines: &Outlines) -> (Pieces, RectStats) {
    let (rings, stats) = rect_rings(grid, outlines);
    // Raster order of top-left corners is already the canonical order.
    (Pieces::from_rings(rings), stats)
}

/// The rectangles of [`rects`], in raster order of their top-left corners.
pub(crate) fn rect_rings(grid: &Grid, outlines: &Outlines) -> (Vec<Vec<Point>>, RectStats) {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let solid = |x: i64, y: i64| grid.get_i(x, y);

    // Concave vertices and their rays.
    let mut reflex: Vec<Reflex> = Vec::new();
    for ring in outlines.rings() {
        let n = ring.len();
        for i in 0..n {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let (din, dout) = ((b.x - a.x, b.y - a.y), (c.x - b.x, c.y - b.y));
            let cross = din.0 as i64 * dout.1 as i64 - din.1 as i64 * dout.0 as i64;
            // A pinch point (two diagonal solid cells) is two convex corners,
            // though an 8-connected ring turns right there.
            let (px, py) = (b.x as i64, b.y as i64);
            let pinch = solid(px - 1, py - 1) == solid(px, py)
                && solid(px, py - 1) == solid(px - 1, py)
                && solid(px, py) != solid(px - 1, py);
            if cross < 0 && !pinch {
                // Rays into the interior: the incoming edge extended, and the
                // outgoing edge extended backwards.
                let (sx, sy) = (din.0.signum(), din.1.signum());
                let (tx, ty) = (-dout.0.signum(), -dout.1.signum());
                let (hx, vy) = if sx != 0 { (sx, ty) } else { (tx, sy) };
                reflex.push(Reflex { p: b, hx, vy });
            }
        }
    }
    let index: HashMap<(i32, i32), u32> = reflex
        .iter()
        .enumerate()
        .map(|(i, r)| ((r.p.x, r.p.y), i as u32))
        .collect();

    // Interior tests for unit segments on lattice lines.
    let h_interior = |x: i64, y: i64| solid(x, y - 1) && solid(x, y); // segment [x, x+1] on line y
    let v_interior = |x: i64, y: i64| solid(x - 1, y) && solid(x, y); // segment [y, y+1] on column x

    // Chords, each found from its left (top) end.
    let mut hchords: Vec<Chord> = Vec::new();
    let mut vchords: Vec<Chord> = Vec::new();
    for (i, r) in reflex.iter().enumerate() {
        let (x, y) = (r.p.x as i64, r.p.y as i64);
        if r.hx > 0 {
            let mut e = x;
            while h_interior(e, y) {
                e += 1;
            }
            if let Some(&j) = index.get(&(e as i32, y as i32)) {
                if reflex[j as usize].hx < 0 && e > x {
                    hchords.push(Chord {
                        at: y as i32,
                        lo: x as i32,
                        hi: e as i32,
                        ends: [i as u32, j],
                    });
                }
            }
        }
        if r.vy > 0 {
            let mut e = y;
            while v_interior(x, e) {
                e += 1;
            }
            if let Some(&j) = index.get(&(x as i32, e as i32)) {
                if reflex[j as usize].vy < 0 && e > y {
                    vchords.push(Chord {
                        at: x as i32,
                        lo: y as i32,
                        hi: e as i32,
                        ends: [i as u32, j],
                    });
                }
            }
        }
    }

    // The crossing graph: horizontal chords on each line are disjoint, so a
    // vertical chord meets at most one per line it spans.
    hchords.sort_unstable_by_key(|c| (c.at, c.lo));
    let mut adj_start = vec![0u32; hchords.len() + 1];
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for (v, vc) in vchords.iter().enumerate() {
        for y in vc.lo..=vc.hi {
            let k = hchords.partition_point(|c| (c.at, c.lo) <= (y, vc.at));
            if k > 0 {
                let c = &hchords[k - 1];
                if c.at == y && c.lo <= vc.at && vc.at <= c.hi {
                    edges.push((k as u32 - 1, v as u32));
                }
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

    // Walls between cells: `vwall` bit (y, x) between cells x−1 and x of row
    // y; `hwall` bit (y, x) between cells (x, y−1) and (x, y); `hpoint` the
    // lattice points covered by chosen horizontal chords.
    let mut vwall = Bits::new(h, w + 1);
    let mut hwall = Bits::new(h + 1, w);
    let mut hpoint = Bits::new(h + 1, w + 1);
    let mut resolved = vec![false; reflex.len()];
    let mut chosen = 0;
    for (c, _) in hchords.iter().zip(&keep_h).filter(|(_, &k)| k) {
        hwall.set_range(c.at as usize, c.lo as usize, c.hi as usize);
        for x in c.lo..=c.hi {
            hpoint.set(c.at as usize, x as usize);
        }
        resolved[c.ends[0] as usize] = true;
        resolved[c.ends[1] as usize] = true;
        chosen += 1;
    }
    for (c, _) in vchords.iter().zip(&keep_v).filter(|(_, &k)| k) {
        for y in c.lo..c.hi {
            vwall.set(y as usize, c.at as usize);
        }
        resolved[c.ends[0] as usize] = true;
        resolved[c.ends[1] as usize] = true;
        chosen += 1;
    }
    // Every concave vertex still unresolved: one vertical cut.
    for (r, _) in reflex.iter().zip(&resolved).filter(|(_, &done)| !done) {
        let (x, mut y) = (r.p.x as i64, r.p.y as i64);
        loop {
            // Going down the segment [y, y+1], going up [y−1, y].
            let seg = if r.vy > 0 { y } else { y - 1 };
            if !v_interior(x, seg) {
                break;
            }
            vwall.set(seg as usize, x as usize);
            y += r.vy as i64;
            if hpoint.get(y as usize, x as usize) {
                break;
            }
        }
    }

    // The faces are rectangles: each uncovered solid cell met in raster
    // order is a top-left corner.
    let mut covered = Bits::new(h, w);
    let mut rings = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if covered.get(y, x) || !grid.get(x as u32, y as u32) {
                continue;
            }
            let mut x1 = x + 1;
            while x1 < w && grid.get(x1 as u32, y as u32) && !vwall.get(y, x1) {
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
            rings.push(vec![
                Point::new(a.0, a.1),
                Point::new(b.0, a.1),
                Point::new(b.0, b.1),
                Point::new(a.0, b.1),
            ]);
        }
    }
    let stats = RectStats {
        concave: reflex.len(),
        chords: hchords.len() + vchords.len(),
        chosen,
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
        let (w, h) = (grid.width(), grid.height());
        let mut runs = Vec::new();
        let mut row = Vec::with_capacity(h as usize + 1);
        for y in 0..h {
            row.push(runs.len());
            let bits = grid.row(y);
            let mut x = 0u32;
            while x < w {
                // Next solid cell at or after x, then the next empty one.
                let find = |from: u32, solid: bool| -> u32 {
                    let mut k = (from / 64) as usize;
                    let flip = if solid { 0 } else { u64::MAX };
                    let mut word = (bits[k] ^ flip) & (u64::MAX << (from % 64));
                    loop {
                        if word != 0 {
                            return (k as u32 * 64 + word.trailing_zeros()).min(w);
                        }
                        k += 1;
                        if k == bits.len() {
                            return w;
                        }
                        word = bits[k] ^ flip;
                    }
                };
                let x0 = find(x, true);
                if x0 >= w {
                    break;
                }
                let x1 = find(x0, false);
                runs.push((x0, x1));
                x = x1;
            }
        }
        row.push(runs.len());
        let mut parent: Vec<u32> = (0..runs.len() as u32).collect();
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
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
