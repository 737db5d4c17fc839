//! The invariants of docs/coordinates.md and docs/modes.md, checked exactly on any output.

use crate::reference::components;
use std::collections::HashMap;
use std::fmt;
use tilepoly::{signed_area2, Bridged, Connectivity, Grid, Outlines, Point};

/// An invariant that does not hold, with what was seen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CheckError(pub String);

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CheckError {}

macro_rules! ensure {
    ($cond:expr, $($arg:tt)*) => {
        if !$cond {
            return Err(CheckError(format!($($arg)*)));
        }
    };
}

/// Cell code around lattice point (x, y): bit 0 = NW, 1 = NE, 2 = SW, 3 = SE.
fn code(grid: &Grid, x: i64, y: i64) -> u8 {
    grid.get_i(x - 1, y - 1) as u8
        | (grid.get_i(x, y - 1) as u8) << 1
        | (grid.get_i(x - 1, y) as u8) << 2
        | (grid.get_i(x, y) as u8) << 3
}

fn is_pinch(grid: &Grid, p: Point) -> bool {
    matches!(code(grid, p.x as i64, p.y as i64), 0b1001 | 0b0110)
}

/// The vertex count of docs/coordinates.md: each lattice point with one or three solid cells
/// around it counts once, each with two diagonal solid cells twice.
pub fn corner_vertex_count(grid: &Grid) -> usize {
    let mut n = 0;
    for y in 0..=grid.height() as i64 {
        for x in 0..=grid.width() as i64 {
            n += match code(grid, x, y) {
                0b1001 | 0b0110 => 2,
                c if c.count_ones() % 2 == 1 => 1,
                _ => 0,
            };
        }
    }
    n
}

/// Winding number of `rings` at every cell centre (row-major, `w × h`).
/// Exact for any edges, axis-aligned or not: a cell centre (x + ½, y + ½) is
/// tested against each edge's crossing of the line y + ½ in rational arithmetic.
pub fn rasterize<'a>(w: u32, h: u32, rings: impl IntoIterator<Item = &'a [Point]>) -> Vec<i32> {
    let (wu, hu) = (w as usize, h as usize);
    let mut diff = vec![0i32; (wu + 1) * hu];
    for ring in rings {
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            if p.y == q.y {
                continue;
            }
            let (px, py, qx, qy) = (p.x as i64, p.y as i64, q.x as i64, q.y as i64);
            let dy = qy - py;
            let s = if dy > 0 { -1 } else { 1 };
            for y in py.min(qy)..py.max(qy) {
                if y < 0 || y >= h as i64 {
                    continue;
                }
                // X − ½ = num / den at Y = y + ½.
                let (mut num, mut den) =
                    (2 * px * dy + (2 * y + 1 - 2 * py) * (qx - px) - dy, 2 * dy);
                if den < 0 {
                    num = -num;
                    den = -den;
                }
                let first = (num.div_euclid(den) + 1).clamp(0, w as i64) as usize;
                diff[y as usize * (wu + 1) + first] += s;
            }
        }
    }
    let mut out = vec![0i32; wu * hu];
    for y in 0..hu {
        let mut acc = 0;
        for x in 0..wu {
            acc += diff[y * (wu + 1) + x];
            out[y * wu + x] = acc;
        }
    }
    out
}

/// Checks every invariant of an [`Outlines`] of `grid` (docs/coordinates.md): exact cover,
/// one component per polygon, orientation, corners only, the vertex-count
/// formula, simplicity (4) or pinch-only self-touching (8), canonical order.
///
/// # Errors
///
/// The first invariant that fails.
pub fn check_outlines(grid: &Grid, conn: Connectivity, out: &Outlines) -> Result<(), CheckError> {
    let (w, h) = (grid.width(), grid.height());
    ensure!(
        out.num_vertices() == corner_vertex_count(grid),
        "vertex count {} != corner formula {}",
        out.num_vertices(),
        corner_vertex_count(grid)
    );
    for (r, ring) in out.rings().enumerate() {
        let n = ring.len();
        ensure!(n >= 4, "ring {r} has {n} vertices");
        let min = ring.iter().map(|p| p.yx()).min().unwrap();
        ensure!(
            ring[0].yx() == min,
            "ring {r} does not start at its smallest vertex"
        );
        for i in 0..n {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            ensure!(a != b, "ring {r} repeats {b:?}");
            ensure!(
                a.x == b.x || a.y == b.y,
                "ring {r}: edge {a:?}–{b:?} not axis-aligned"
            );
            ensure!(
                (a.x == b.x) != (b.x == c.x),
                "ring {r}: {a:?} {b:?} {c:?} collinear"
            );
        }
        let mut seen: HashMap<Point, usize> = HashMap::new();
        for &p in ring {
            *seen.entry(p).or_default() += 1;
        }
        for (p, k) in seen {
            match conn {
                Connectivity::Four => ensure!(k == 1, "ring {r} touches itself at {p:?}"),
                _ => ensure!(
                    k == 1 || (k == 2 && is_pinch(grid, p)),
                    "ring {r} repeats {p:?}"
                ),
            }
        }
        if r > 0 {
            ensure!(
                out.rings()
                    .nth(r - 1)
                    .is_some_and(|q| q[0].yx() < ring[0].yx()),
                "rings out of order at {r}"
            );
        }
    }
    let labels = components(grid, conn);
    let mut seen_labels = std::collections::HashSet::new();
    let mut last_first = None;
    for (p, poly) in out.polygons().enumerate() {
        ensure!(
            signed_area2(poly.outer()) > 0,
            "polygon {p}: outer ring not positive"
        );
        let mut prev = None;
        for hole in poly.holes() {
            ensure!(signed_area2(hole) < 0, "polygon {p}: hole not negative");
            ensure!(prev < Some(hole[0].yx()), "polygon {p}: holes out of order");
            prev = Some(hole[0].yx());
        }
        let first = poly.outer()[0].yx();
        ensure!(last_first < Some(first), "polygons out of order at {p}");
        last_first = Some(first);
        // The polygon covers exactly one component.
        let cover = rasterize(w, h, poly.rings());
        let mut label = None;
        let mut count = 0usize;
        for (i, &wn) in cover.iter().enumerate() {
            ensure!(wn == 0 || wn == 1, "polygon {p}: winding {wn} at cell {i}");
            if wn == 1 {
                count += 1;
                ensure!(labels[i] != u32::MAX, "polygon {p} covers empty cell {i}");
                ensure!(
                    label.is_none() || label == Some(labels[i]),
                    "polygon {p} spans components"
                );
                label = Some(labels[i]);
            }
        }
        let label = label.ok_or_else(|| CheckError(format!("polygon {p} is empty")))?;
        ensure!(seen_labels.insert(label), "two polygons for one component");
        ensure!(
            count == labels.iter().filter(|&&l| l == label).count(),
            "polygon {p} misses cells of its component"
        );
        ensure!(
            poly.area() == count as i64,
            "polygon {p}: area != cell count"
        );
    }
    let all = rasterize(w, h, out.rings());
    for y in 0..h {
        for x in 0..w {
            let wn = all[(y * w + x) as usize];
            ensure!(wn == grid.get(x, y) as i32, "cell ({x}, {y}): winding {wn}");
        }
    }
    Ok(())
}

fn orient(a: Point, b: Point, c: Point) -> i64 {
    (b.x - a.x) as i64 * (c.y - a.y) as i64 - (b.y - a.y) as i64 * (c.x - a.x) as i64
}

fn on_segment(a: Point, b: Point, p: Point) -> bool {
    orient(a, b, p) == 0
        && p.x >= a.x.min(b.x)
        && p.x <= a.x.max(b.x)
        && p.y >= a.y.min(b.y)
        && p.y <= a.y.max(b.y)
}

/// Whether segments p–q and r–s meet only at points in `allowed`.
pub(crate) fn meet_only_at(p: Point, q: Point, r: Point, s: Point, allowed: &[Point]) -> bool {
    let (d1, d2, d3, d4) = (
        orient(r, s, p),
        orient(r, s, q),
        orient(p, q, r),
        orient(p, q, s),
    );
    if ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)) {
        return false;
    }
    if d1 == 0 && d2 == 0 {
        // Collinear: the overlap, along the dominant axis.
        let key = |t: Point| if p.x != q.x { t.x } else { t.y };
        let (lo, hi) = (
            key(p).min(key(q)).max(key(r).min(key(s))),
            key(p).max(key(q)).min(key(r).max(key(s))),
        );
        if lo > hi {
            return true;
        }
        if lo < hi {
            return false;
        }
        let pt = [p, q, r, s].into_iter().find(|&t| key(t) == lo).unwrap();
        return allowed.contains(&pt);
    }
    let touching = [(p, q, r), (p, q, s), (r, s, p), (r, s, q)];
    touching
        .iter()
        .all(|&(a, b, t)| !on_segment(a, b, t) || allowed.contains(&t))
}

/// Checks a [`Bridged`] against the [`Outlines`] of the same grid and options:
/// one ring per polygon from the same first vertex, equal area, the same edges
/// once the channels are taken out, one channel per hole, and every channel
/// inside the solid, touching no edge and no other channel except at its ends.
///
/// # Errors
///
/// The first invariant that fails.
pub fn check_bridged(
    grid: &Grid,
    outlines: &Outlines,
    bridged: &Bridged,
) -> Result<(), CheckError> {
    ensure!(
        bridged.num_holes() == outlines.num_holes(),
        "{} holes joined of {}",
        bridged.num_holes(),
        outlines.num_holes()
    );
    check_bridged_rings(grid, outlines, bridged.rings())
}

/// [`check_bridged`] for rings given as slices (one per polygon, in polygon order).
///
/// # Errors
///
/// The first invariant that fails.
pub fn check_bridged_rings<'a>(
    grid: &Grid,
    outlines: &Outlines,
    rings: impl IntoIterator<Item = &'a [Point]>,
) -> Result<(), CheckError> {
    let rings: Vec<&[Point]> = rings.into_iter().collect();
    ensure!(
        rings.len() == outlines.num_polygons(),
        "{} bridged rings for {} polygons",
        rings.len(),
        outlines.num_polygons()
    );
    let all_edges: Vec<(Point, Point)> = outlines
        .rings()
        .flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()])))
        .collect();
    let mut channels: Vec<(Point, Point)> = Vec::new();
    for (i, poly) in outlines.polygons().enumerate() {
        let ring = rings[i];
        ensure!(
            ring[0] == poly.outer()[0],
            "ring {i} starts at {:?}",
            ring[0]
        );
        ensure!(
            signed_area2(ring) == 2 * poly.area() as i128,
            "ring {i}: area differs from its polygon"
        );
        let mut count: HashMap<(Point, Point), i64> = HashMap::new();
        for k in 0..ring.len() {
            let e = (ring[k], ring[(k + 1) % ring.len()]);
            ensure!(e.0 != e.1, "ring {i} repeats {:?}", e.0);
            *count.entry(e).or_default() += 1;
        }
        let mut hole_channels = 0;
        for (&(a, b), &k) in &count.clone() {
            if let Some(&back) = count.get(&(b, a)) {
                ensure!(
                    k == 1 && back == 1,
                    "ring {i}: channel {a:?}–{b:?} used {k}/{back} times"
                );
                if (a.yx()) < (b.yx()) {
                    channels.push((a, b));
                    hole_channels += 1;
                }
            }
        }
        ensure!(
            hole_channels == poly.holes().count(),
            "ring {i}: {hole_channels} channels for {} holes",
            poly.holes().count()
        );
        let mut rest: HashMap<(Point, Point), i64> = count
            .into_iter()
            .filter(|&((a, b), _)| !channels.contains(&(a, b)) && !channels.contains(&(b, a)))
            .collect();
        for r in poly.rings() {
            for k in 0..r.len() {
                let e = (r[k], r[(k + 1) % r.len()]);
                let slot = rest.entry(e).or_default();
                *slot -= 1;
            }
        }
        ensure!(
            rest.values().all(|&v| v == 0),
            "ring {i}: edges differ from the polygon's"
        );
    }
    for (c, &(p, q)) in channels.iter().enumerate() {
        // Inside the solid: a point of its interior lies in (or between) solid cells.
        let (mx, my) = ((p.x + q.x) as i64, (p.y + q.y) as i64);
        let cell = |m2: i64| if m2 % 2 != 0 { (m2 - 1) / 2 } else { m2 / 2 };
        ensure!(
            grid.get_i(cell(mx), cell(my)),
            "channel {p:?}–{q:?} runs outside the solid"
        );
        for &(r, s) in &all_edges {
            ensure!(
                meet_only_at(p, q, r, s, &[p, q]),
                "channel {p:?}–{q:?} meets edge {r:?}–{s:?}"
            );
        }
        for &(r, s) in &channels[c + 1..] {
            let shared: Vec<Point> = [p, q].into_iter().filter(|t| *t == r || *t == s).collect();
            ensure!(
                meet_only_at(p, q, r, s, &shared),
                "channels {p:?}–{q:?} and {r:?}–{s:?} meet"
            );
        }
    }
    Ok(())
}
