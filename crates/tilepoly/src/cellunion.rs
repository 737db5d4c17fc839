//! The union of full cells and cell-contained shapes without a general
//! boolean operation (the contract: `docs/shapes.md`, "The union").
//!
//! When every partial shape lies within its own cell's closed square (all
//! built-in shapes do, and most Tiled tile collision objects), shapes of
//! different cells, and a shape and a full cell, never overlap: their
//! interiors are disjoint and they can meet only along cell sides. So the
//! union's boundary is the edges of the touched traced polygons and of the
//! shapes, less the parts of cell sides where two of them meet with opposite
//! directions — a one-dimensional cancellation on each side, exact in
//! integers, done per shaped cell against what lies across each of its sides.
//! A traced ring is cut only where a shaped cell lies along it, at pinches
//! and at a shaped cell's corners (where rings can meet); its stretches in
//! between are kept whole (chains). The pieces are linked into rings (at a
//! point with several ways on, the first clockwise from the way in, so solid
//! that meets at a point stays apart), a ring that passes a point twice is
//! split there (a hole meeting its outer ring at a point), positive rings are
//! outer rings and each hole goes to the smallest outer ring around it. Each
//! distinct shape is first cleaned once by i_overlay (its own rings unioned),
//! so the result is what the general path (i_overlay over everything) gives
//! (`tests/shapes.rs` compares the two, ring for ring).

use crate::geom::Point;
use crate::Outlines;
use std::collections::HashMap;

/// One polygon: outer ring, then holes.
pub(crate) type Poly = Vec<Vec<Point>>;

/// A piece of boundary to link: its points in order (two for an edge, more
/// for a chain of a traced ring between two cell sides that changed).
type Item = Vec<Point>;

/// The union of the touched polygons of `full` (on the unit lattice) and
/// the shapes `cells` places (each `(x, y, rings)`, sorted by (y, x), rings
/// relative to the cell's top-left corner on the sub-tile lattice, within
/// its closed square, already cleaned; no cell of them is full), as polygons
/// on the sub-tile lattice (`unit` points per tile).
///
/// Only what meets a shaped cell along a side is relinked: a traced ring is
/// cut where a side of a shaped cell runs along it, its stretches between
/// those cuts kept whole (chains); a polygon no shaped cell meets along a
/// side is kept as it is. So the work is about the traced vertices copied
/// once plus the shapes and the sides around them.
pub(crate) fn union(
    grid: &crate::Grid,
    full: &Outlines,
    touched: &[bool],
    cells: &[(u32, u32, &[Vec<Point>])],
    unit: i32,
) -> Vec<Poly> {
    let (w, h) = (full.width(), full.height());
    let mut shaped = crate::Grid::new(w, h).expect("the traced grid's size");
    for &(x, y, _) in cells {
        let _ = shaped.set(x, y, true);
    }
    let k = unit.trailing_zeros();
    let up = |p: Point| Point::new(p.x << k, p.y << k);
    let is_shaped = |x: i64, y: i64| {
        x >= 0 && y >= 0 && x < w as i64 && y < h as i64 && shaped.get(x as u32, y as u32)
    };
    // A pinch: two diagonal full cells, the other two not. Traced rings meet
    // there (two rings with 4-connectivity, one ring twice with 8), paired
    // by the tracer's rule; chains are cut there so that the linking pairs
    // them as everywhere else (solid that meets at a point apart).
    let full_at = |x: i64, y: i64| {
        x >= 0 && y >= 0 && x < w as i64 && y < h as i64 && grid.get(x as u32, y as u32)
    };
    let is_pinch = |p: Point| {
        let (x, y) = (p.x as i64, p.y as i64);
        let (a, b, c, d) = (
            full_at(x - 1, y - 1),
            full_at(x, y - 1),
            full_at(x - 1, y),
            full_at(x, y),
        );
        (a && d && !b && !c) || (b && c && !a && !d)
    };
    let mut out: Vec<Poly> = Vec::new();
    let mut items: Vec<Item> = Vec::new();
    let mut fixed: Vec<Vec<Point>> = Vec::new();
    for (p, poly) in full.polygons().enumerate() {
        if !touched[p] {
            continue;
        }
        // Per ring: its stretches between the unit sides a shaped cell lies on.
        let mut ring_chains: Vec<Option<Vec<Item>>> = Vec::new();
        let mut any = false;
        for ring in poly.rings() {
            let chains = cut(ring, &is_shaped, &is_pinch);
            any |= chains.is_some();
            ring_chains.push(chains);
        }
        if !any {
            out.push(
                poly.rings()
                    .map(|r| r.iter().map(|&q| up(q)).collect())
                    .collect(),
            );
            continue;
        }
        for (ring, chains) in poly.rings().zip(ring_chains) {
            match chains {
                // A ring no shaped cell runs along: kept whole.
                None => fixed.push(ring.iter().map(|&q| up(q)).collect()),
                Some(chains) => {
                    items.extend(chains.into_iter().map(|c| c.into_iter().map(up).collect()))
                }
            }
        }
    }
    side_edges(cells, unit, &shaped, grid, &mut items);
    let (rings, multi) = link(&items);
    let mut new_rings = Vec::with_capacity(rings.len());
    for r in rings {
        split(r, &multi, &mut new_rings);
    }
    for poly in assign(new_rings.into_iter().chain(fixed).collect()) {
        // Straight points stay only where two of its rings touch.
        let mut count: HashMap<Point, u32> = HashMap::new();
        for &q in poly.iter().flatten().filter(|q| multi.contains_key(q)) {
            *count.entry(q).or_default() += 1;
        }
        count.retain(|_, c| *c > 1);
        out.push(
            poly.into_iter()
                .map(|r| crate::shapes::corners(r, |p| count.contains_key(&p)))
                .collect(),
        );
    }
    out
}

/// A traced ring (unit lattice) cut at every unit side of a shaped cell it
/// runs along: the stretches between, in ring order, each from a cut to the
/// next (`None` if it runs along none). Its edges run along cell sides with
/// the solid on their left, so the cell on their right is the one to look at.
fn cut(
    ring: &[Point],
    is_shaped: &impl Fn(i64, i64) -> bool,
    is_pinch: &impl Fn(Point) -> bool,
) -> Option<Vec<Vec<Point>>> {
    let n = ring.len();
    // Pieces in ring order: (from, to, local).
    let mut pieces: Vec<(Point, Point, bool)> = Vec::new();
    let mut any = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let (dx, dy) = ((b.x - a.x).signum(), (b.y - a.y).signum());
        let len = (b.x - a.x).abs().max((b.y - a.y).abs());
        // The cell on the right of the unit step from (x, y) in direction (dx, dy).
        let right = |x: i32, y: i32| -> (i64, i64) {
            match (dx, dy) {
                (1, 0) => (x as i64, y as i64 - 1),
                (-1, 0) => (x as i64 - 1, y as i64),
                (0, 1) => (x as i64, y as i64),
                _ => (x as i64 - 1, y as i64 - 1),
            }
        };
        let mut from = a;
        let mut t = 0;
        while t < len {
            let (x, y) = (a.x + dx * t, a.y + dy * t);
            let (cx, cy) = right(x, y);
            if is_shaped(cx, cy) {
                any = true;
                let here = Point::new(x, y);
                if here != from {
                    pieces.push((from, here, false));
                }
                let next = Point::new(x + dx, y + dy);
                pieces.push((here, next, true));
                from = next;
            }
            t += 1;
        }
        if from != b {
            pieces.push((from, b, false));
        }
    }
    // A chain also breaks at a corner of a shaped cell: a shape may touch
    // the ring there, and the linking must see that point.
    let corner = |p: Point| {
        let (x, y) = (p.x as i64, p.y as i64);
        is_shaped(x - 1, y - 1) || is_shaped(x, y - 1) || is_shaped(x - 1, y) || is_shaped(x, y)
    };
    let pinch = |p: Point| corner(p) || is_pinch(p);
    if !any && !ring.iter().any(|&p| pinch(p)) {
        return None;
    }
    // Start just after a local piece or at a pinch, so that every chain is whole.
    let m = pieces.len();
    let s = match pieces.iter().position(|p| p.2) {
        Some(i) => i + 1,
        None => pieces.iter().position(|p| pinch(p.0)).expect("a pinch"),
    };
    let mut chains = Vec::new();
    let mut cur: Vec<Point> = Vec::new();
    for j in 0..m {
        let (a, b, local) = pieces[(s + j) % m];
        if local {
            if cur.len() >= 2 {
                chains.push(std::mem::take(&mut cur));
            }
            cur.clear();
        } else {
            if cur.is_empty() {
                cur.push(a);
            }
            cur.push(b);
            if pinch(b) {
                chains.push(std::mem::take(&mut cur));
            }
        }
    }
    if cur.len() >= 2 {
        chains.push(cur);
    }
    Some(chains)
}

/// The shapes' edges, their sides cancelled against what lies across: a full
/// cell (whose traced side `cut` took out), another shape (each shared side
/// once), or nothing. Appended to `items` as two-point items.
fn side_edges(
    cells: &[(u32, u32, &[Vec<Point>])],
    unit: i32,
    shaped: &crate::Grid,
    grid_full: &crate::Grid,
    items: &mut Vec<Item>,
) {
    let u = unit;
    let (w, h) = (shaped.width() as i64, shaped.height() as i64);
    // A shape's edges on side `s` of its cell (0 left, 1 right, 2 top, 3
    // bottom) as (lo, hi, sign) along the side (+1 toward +x or +y).
    let sides_of = |rings: &[Vec<Point>]| {
        let mut sides: [Vec<(i32, i32, i32)>; 4] = Default::default();
        let mut free = Vec::new();
        for r in rings {
            let n = r.len();
            for i in 0..n {
                let (a, b) = (r[i], r[(i + 1) % n]);
                let side = if a.x == b.x && (a.x == 0 || a.x == u) {
                    Some(((a.x == u) as usize, a.y, b.y))
                } else if a.y == b.y && (a.y == 0 || a.y == u) {
                    Some((2 + (a.y == u) as usize, a.x, b.x))
                } else {
                    None
                };
                match side {
                    Some((s, p, q)) if p < q => sides[s].push((p, q, 1)),
                    Some((s, p, q)) => sides[s].push((q, p, -1)),
                    None => free.push((a, b)),
                }
            }
        }
        (sides, free)
    };
    // Each cell's sides once: a shaped neighbour's are read from here.
    let split: Vec<_> = cells.iter().map(|c| sides_of(c.2)).collect();
    let find = |x: i64, y: i64| -> Option<usize> {
        if x < 0 || y < 0 || x >= w || y >= h || !shaped.get(x as u32, y as u32) {
            return None;
        }
        cells
            .binary_search_by(|c| (c.1, c.0).cmp(&(y as u32, x as u32)))
            .ok()
    };
    for (&(x, y, _), (sides, free)) in cells.iter().zip(&split) {
        let o = Point::new(
            (x as i32) << unit.trailing_zeros(),
            (y as i32) << unit.trailing_zeros(),
        );
        for &(a, b) in free {
            items.push(vec![
                Point::new(o.x + a.x, o.y + a.y),
                Point::new(o.x + b.x, o.y + b.y),
            ]);
        }
        let (xi, yi) = (x as i64, y as i64);
        // The neighbour across each side, and its side there.
        let across = [
            (xi - 1, yi, 1usize),
            (xi + 1, yi, 0),
            (xi, yi - 1, 3),
            (xi, yi + 1, 2),
        ];
        for (s, &(nx, ny, their)) in across.iter().enumerate() {
            let mut ev: Vec<(i32, i32)> = Vec::new();
            for &(lo, hi, sg) in &sides[s] {
                ev.push((lo, sg));
                ev.push((hi, -sg));
            }
            let inside = nx >= 0 && ny >= 0 && nx < w && ny < h;
            if inside && grid_full.get(nx as u32, ny as u32) {
                // The full cell's side runs the other way along the whole side.
                let sg = sides_sign_of_full(s);
                ev.push((0, sg));
                ev.push((u, -sg));
            } else if let Some(n) = find(nx, ny) {
                if s == 0 || s == 2 {
                    continue; // the neighbour's right or bottom side: done there
                }
                for &(lo, hi, sg) in &split[n].0[their] {
                    ev.push((lo, sg));
                    ev.push((hi, -sg));
                }
            }
            ev.sort_unstable();
            let mut net = 0;
            let mut i = 0;
            while i < ev.len() {
                let at = ev[i].0;
                while i < ev.len() && ev[i].0 == at {
                    net += ev[i].1;
                    i += 1;
                }
                if net != 0 && i < ev.len() {
                    let next = ev[i].0;
                    let pt = |v: i32| match s {
                        0 => Point::new(o.x, o.y + v),
                        1 => Point::new(o.x + u, o.y + v),
                        2 => Point::new(o.x + v, o.y),
                        _ => Point::new(o.x + v, o.y + u),
                    };
                    let (p, q) = if net > 0 {
                        (pt(at), pt(next))
                    } else {
                        (pt(next), pt(at))
                    };
                    items.push(vec![p, q]);
                }
            }
        }
    }
}

/// The sign, along side `s` of a cell (0 left, 1 right, 2 top, 3 bottom;
/// +1 toward +y for left and right, +x for top and bottom), of the traced
/// edge of a full cell across that side: solid on its left.
fn sides_sign_of_full(s: usize) -> i32 {
    match s {
        // Full cell on the left: its right side runs down (+y).
        0 => 1,
        // Full cell on the right: its left side runs up.
        1 => -1,
        // Full cell above: its bottom side runs toward −x.
        2 => -1,
        // Full cell below: its top side runs toward +x.
        _ => 1,
    }
}

/// Orders directions `a` and `b` by their clockwise angle from `r` in (0, 2π].
pub(crate) fn cw_cmp(r: (i64, i64), a: (i64, i64), b: (i64, i64)) -> std::cmp::Ordering {
    let cross =
        |p: (i64, i64), q: (i64, i64)| p.0 as i128 * q.1 as i128 - p.1 as i128 * q.0 as i128;
    let dot = |p: (i64, i64), q: (i64, i64)| p.0 as i128 * q.0 as i128 + p.1 as i128 * q.1 as i128;
    let bucket = |d| match cross(r, d).signum() {
        -1 => 0,
        1 => 2,
        _ if dot(r, d) < 0 => 1,
        _ => 3,
    };
    let (ba, bb) = (bucket(a), bucket(b));
    ba.cmp(&bb).then_with(|| {
        if ba == 0 || ba == 2 {
            cross(a, b).signum().cmp(&0)
        } else {
            std::cmp::Ordering::Equal
        }
    })
}

/// The items linked into rings (each once; at a point with several ways on,
/// the first clockwise from the way in), and the points with several ways
/// out (the only ones where rings can meet).
fn link(items: &[Item]) -> (Vec<Vec<Point>>, HashMap<Point, ()>) {
    let first = |i: u32| items[i as usize][0];
    // (y, x) packed in one word, order kept: the sign bits flipped.
    let key = |p: Point| ((p.y as u32 ^ 1 << 31) as u64) << 32 | (p.x as u32 ^ 1 << 31) as u64;
    let mut sorted: Vec<(u64, u64, u32)> = items
        .iter()
        .enumerate()
        .map(|(i, it)| (key(it[0]), key(it[1]), i as u32))
        .collect();
    sorted.sort_unstable();
    let order: Vec<u32> = sorted.iter().map(|t| t.2).collect();
    let keys: Vec<u64> = sorted.iter().map(|t| t.0).collect();
    drop(sorted);
    let start_of = |p: Point| keys.partition_point(|&k| k < key(p));
    let mut multi: HashMap<Point, ()> = HashMap::new();
    for w in order.windows(2) {
        if first(w[0]) == first(w[1]) {
            multi.insert(first(w[0]), ());
        }
    }
    let dir = |a: Point, b: Point| ((b.x - a.x) as i64, (b.y - a.y) as i64);
    let mut used = vec![false; items.len()];
    let mut rings = Vec::new();
    for &start in &order {
        if used[start as usize] {
            continue;
        }
        let mut ring: Vec<Point> = Vec::new();
        let mut e = start as usize;
        loop {
            used[e] = true;
            let it = &items[e];
            ring.extend_from_slice(&it[..it.len() - 1]);
            let (u, v) = (it[it.len() - 2], it[it.len() - 1]);
            let back = dir(v, u);
            let s = start_of(v);
            let mut best: Option<usize> = None;
            // Every way on counts, used or not: the rule pairs each way in
            // with one way out (solid and empty wedges alternate around a
            // point), so the ring closes where it picks its first item.
            let kv = key(v);
            let run = keys[s..].iter().take_while(|&&k| k == kv).count();
            for &j in &order[s..s + run] {
                let j = j as usize;
                best = match best {
                    Some(b) if !cw_cmp(back, dir(v, items[j][1]), dir(v, items[b][1])).is_lt() => {
                        Some(b)
                    }
                    _ => Some(j),
                };
            }
            match best {
                Some(j) if j == start as usize => break,
                Some(j) if !used[j] => e = j,
                _ => {
                    debug_assert!(
                        false,
                        "a boundary's pieces pair up at every point: at {v:?}"
                    );
                    break;
                }
            }
        }
        rings.push(ring);
    }
    (rings, multi)
}

/// `ring` cut where it passes a point twice: each loop its own ring. Only
/// points of `multi` (several ways out) can repeat.
fn split(ring: Vec<Point>, multi: &HashMap<Point, ()>, out: &mut Vec<Vec<Point>>) {
    let mut twice: HashMap<Point, ()> = HashMap::new();
    for p in ring.iter().filter(|p| multi.contains_key(p)) {
        twice.insert(*p, ());
    }
    if twice.is_empty() {
        out.push(ring);
        return;
    }
    let mut stack: Vec<Point> = Vec::with_capacity(ring.len());
    let mut at: HashMap<Point, usize> = HashMap::new();
    for p in ring {
        let watched = twice.contains_key(&p);
        if let Some(&i) = at.get(&p).filter(|_| watched) {
            let lp: Vec<Point> = stack.drain(i..).collect();
            for q in &lp {
                at.remove(q);
            }
            out.push(lp);
        }
        if watched {
            at.insert(p, stack.len());
        }
        stack.push(p);
    }
    if !stack.is_empty() {
        out.push(stack);
    }
}

/// Rings into polygons: positive rings are outer rings, each hole (negative)
/// goes to the outer ring of least area around it.
fn assign(rings: Vec<Vec<Point>>) -> Vec<Poly> {
    let (mut outers, mut holes) = (Vec::new(), Vec::new());
    for r in rings {
        let a = crate::signed_area2(&r);
        match a.signum() {
            1 => outers.push((a, r)),
            -1 => holes.push(r),
            _ => {}
        }
    }
    let boxes: Vec<(Point, Point)> = outers.iter().map(|(_, r)| bounds(r)).collect();
    // Outer rings by the buckets (64 × 64 lattice-aligned squares of
    // `BUCKET` units) their boxes cover; a hole asks the bucket of its first vertex.
    const BUCKET: i64 = 1 << 22;
    let key = |p: Point| {
        (
            (p.x as i64).div_euclid(BUCKET),
            (p.y as i64).div_euclid(BUCKET),
        )
    };
    let mut buckets: HashMap<(i64, i64), Vec<u32>> = HashMap::new();
    for (i, &(lo, hi)) in boxes.iter().enumerate() {
        let ((x0, y0), (x1, y1)) = (key(lo), key(hi));
        for by in y0..=y1 {
            for bx in x0..=x1 {
                buckets.entry((bx, by)).or_default().push(i as u32);
            }
        }
    }
    let mut index: Vec<Option<Rows>> = (0..outers.len()).map(|_| None).collect();
    let mut owner: Vec<Vec<Vec<Point>>> = vec![Vec::new(); outers.len()];
    for h in holes {
        let (lo, hi) = bounds(&h);
        let mut best: Option<(i128, usize)> = None;
        for &i in buckets.get(&key(h[0])).map_or(&[][..], Vec::as_slice) {
            let i = i as usize;
            let (olo, ohi) = boxes[i];
            let a = outers[i].0;
            if olo.x > lo.x || olo.y > lo.y || ohi.x < hi.x || ohi.y < hi.y {
                continue;
            }
            if best.is_some_and(|(ba, _)| ba <= a) {
                continue;
            }
            let rows = index[i].get_or_insert_with(|| Rows::new(&outers[i].1));
            if rows.contains_ring(&outers[i].1, &h) {
                best = Some((a, i));
            }
        }
        if let Some((_, i)) = best {
            owner[i].push(h);
        } else {
            debug_assert!(false, "every hole lies in an outer ring");
        }
    }
    outers
        .into_iter()
        .zip(owner)
        .map(|((_, r), hs)| {
            let mut poly = Vec::with_capacity(1 + hs.len());
            poly.push(r);
            poly.extend(hs);
            poly
        })
        .collect()
}

fn bounds(r: &[Point]) -> (Point, Point) {
    r.iter().fold((r[0], r[0]), |(lo, hi), p| {
        (
            Point::new(lo.x.min(p.x), lo.y.min(p.y)),
            Point::new(hi.x.max(p.x), hi.y.max(p.y)),
        )
    })
}

/// A ring's edges bucketed by the band of y they span, for point tests
/// that look only at the edges a horizontal line can cross.
struct Rows {
    y0: i64,
    band: i64,
    buckets: Vec<Vec<u32>>,
}

impl Rows {
    fn new(r: &[Point]) -> Rows {
        let (lo, hi) = bounds(r);
        let span = (hi.y as i64 - lo.y as i64).max(1);
        let nb = (r.len() / 8).clamp(1, 4096) as i64;
        let band = (span + nb - 1) / nb;
        let mut buckets = vec![Vec::new(); nb as usize + 1];
        let n = r.len();
        for i in 0..n {
            let (a, b) = (r[i], r[(i + 1) % n]);
            let (y0, y1) = (a.y.min(b.y) as i64, a.y.max(b.y) as i64);
            let (b0, b1) = ((y0 - lo.y as i64) / band, (y1 - lo.y as i64) / band);
            for bk in b0..=b1 {
                buckets[bk as usize].push(i as u32);
            }
        }
        Rows {
            y0: lo.y as i64,
            band,
            buckets,
        }
    }

    /// Where `(px, py) / 2` lies against `ring`: `Some(inside)`, `None` on it.
    fn locate(&self, ring: &[Point], px: i64, py: i64) -> Option<bool> {
        let bk = ((py / 2 - self.y0).max(0) / self.band) as usize;
        let Some(list) = self.buckets.get(bk) else {
            return Some(false);
        };
        let n = ring.len();
        let mut wind = 0;
        for &i in list {
            let (a, b) = (ring[i as usize], ring[(i as usize + 1) % n]);
            let (ax, ay, bx, by) = (
                2 * a.x as i64,
                2 * a.y as i64,
                2 * b.x as i64,
                2 * b.y as i64,
            );
            let cross =
                (bx - ax) as i128 * (py - ay) as i128 - (by - ay) as i128 * (px - ax) as i128;
            if cross == 0
                && px >= ax.min(bx)
                && px <= ax.max(bx)
                && py >= ay.min(by)
                && py <= ay.max(by)
            {
                return None;
            }
            if ay <= py && by > py && cross > 0 {
                wind += 1;
            } else if by <= py && ay > py && cross < 0 {
                wind -= 1;
            }
        }
        Some(wind != 0)
    }

    /// Whether `hole` (which crosses no ring) lies inside `ring`: the first
    /// midpoint of its edges that is not on `ring` says.
    fn contains_ring(&self, ring: &[Point], hole: &[Point]) -> bool {
        let n = hole.len();
        for i in 0..n {
            let (a, b) = (hole[i], hole[(i + 1) % n]);
            let (px, py) = (a.x as i64 + b.x as i64, a.y as i64 + b.y as i64);
            if let Some(inside) = self.locate(ring, px, py) {
                return inside;
            }
        }
        false
    }
}
