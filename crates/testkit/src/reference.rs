//! The classic method, plainly: the oracle for the fast tracer.
//!
//! 1. Four clockwise (on screen; positive in docs/coordinates.md terms) unit edges per solid tile.
//! 2. Cancel every edge whose reverse exists (shared by two solid tiles).
//! 3. Walk the remaining unit edges into loops. A point with two outgoing edges
//!    is a pinch (two diagonal solid tiles); the rule there:
//!    - 8-connectivity: turn onto the *other* tile's edge, so the two tiles stay
//!      one polygon (the loop hugs the empty tiles);
//!    - 4-connectivity: stay on the *same* tile's edge (the loop hugs the solid
//!      tile), unless the two tiles belong to one 4-connected component, in which
//!      case turn (the point is where a hole touches the outer ring or another
//!      hole, and each ring stays simple).
//! 4. Merge collinear edges: drop every point between two edges in one direction.
//! 5. Classify each loop by orientation: positive area is an outer ring,
//!    negative a hole (never "inside another loop", which gets islands in holes wrong).
//! 6. Give each hole to the polygon of the component its tiles belong to.
//! 7. Canonical order: each ring from its smallest (y, x) point, holes and
//!    polygons sorted by first point.
//! 8. ([`reference_bridged`]) Join each polygon's holes by zero-width channels,
//!    each hole by its shortest valid channel, found by brute force.

use std::collections::{BTreeMap, BTreeSet, HashSet};
use tilepoly::{signed_area2, Connectivity, Grid, Point, Polygon};

/// Component labels of the solid cells (row-major, `u32::MAX` for empty), by flood fill.
pub fn components(grid: &Grid, conn: Connectivity) -> Vec<u32> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let mut label = vec![u32::MAX; (w * h) as usize];
    let mut next = 0;
    let mut stack = Vec::new();
    let steps: &[(i64, i64)] = match conn {
        Connectivity::Four => &[(1, 0), (-1, 0), (0, 1), (0, -1)],
        _ => &[
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ],
    };
    for y in 0..h {
        for x in 0..w {
            if !grid.get_i(x, y) || label[(y * w + x) as usize] != u32::MAX {
                continue;
            }
            label[(y * w + x) as usize] = next;
            stack.push((x, y));
            while let Some((cx, cy)) = stack.pop() {
                for &(dx, dy) in steps {
                    let (nx, ny) = (cx + dx, cy + dy);
                    if grid.get_i(nx, ny) && label[(ny * w + nx) as usize] == u32::MAX {
                        label[(ny * w + nx) as usize] = next;
                        stack.push((nx, ny));
                    }
                }
            }
            next += 1;
        }
    }
    label
}

type Edge = (Point, Point);

/// The tile on the left of a unit edge (the solid one).
fn left_cell(e: Edge) -> (i64, i64) {
    let (dx, dy) = ((e.1.x - e.0.x) as i64, (e.1.y - e.0.y) as i64);
    // Twice the tile centre: edge midpoint plus half the left normal (-dy, dx).
    let cx2 = (e.0.x + e.1.x) as i64 - dy;
    let cy2 = (e.0.y + e.1.y) as i64 + dx;
    ((cx2 - 1) / 2, (cy2 - 1) / 2)
}

/// The polygons of `grid` by the classic method (see the module docs).
pub fn reference_outlines(grid: &Grid, conn: Connectivity) -> Vec<Polygon> {
    let p = |x: u32, y: u32| Point::new(x as i32, y as i32);
    // 1. Four edges per solid tile.
    let mut edges: Vec<Edge> = Vec::new();
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if grid.get(x, y) {
                edges.push((p(x, y), p(x + 1, y)));
                edges.push((p(x + 1, y), p(x + 1, y + 1)));
                edges.push((p(x + 1, y + 1), p(x, y + 1)));
                edges.push((p(x, y + 1), p(x, y)));
            }
        }
    }
    // 2. Cancel shared edges.
    let all: HashSet<Edge> = edges.iter().copied().collect();
    let boundary: BTreeSet<Edge> = edges
        .into_iter()
        .filter(|&(a, b)| !all.contains(&(b, a)))
        .collect();
    let mut outgoing: BTreeMap<Point, Vec<Point>> = BTreeMap::new();
    for &(a, b) in &boundary {
        outgoing.entry(a).or_default().push(b);
    }
    let labels = components(grid, conn);
    let label_of = |(x, y): (i64, i64)| labels[(y * grid.width() as i64 + x) as usize];

    // 3. Walk loops.
    let mut used: HashSet<Edge> = HashSet::new();
    let mut loops: Vec<(Vec<Point>, u32)> = Vec::new();
    for &start in &boundary {
        if used.contains(&start) {
            continue;
        }
        let mut ring = Vec::new();
        let mut e = start;
        loop {
            used.insert(e);
            ring.push(e.0);
            let outs = &outgoing[&e.1];
            let next = if outs.len() == 1 {
                (e.1, outs[0])
            } else {
                assert_eq!(outs.len(), 2, "at most two edges leave a lattice point");
                let tile = left_cell(e);
                let (same, other): (Vec<Edge>, Vec<Edge>) = outs
                    .iter()
                    .map(|&b| (e.1, b))
                    .partition(|&o| left_cell(o) == tile);
                let other_tile = left_cell(other[0]);
                let stay = match conn {
                    Connectivity::Eight => false,
                    _ => label_of(tile) != label_of(other_tile),
                };
                if stay {
                    same[0]
                } else {
                    other[0]
                }
            };
            e = next;
            if e == start {
                break;
            }
        }
        loops.push((ring, label_of(left_cell(start))));
    }

    // 4. Merge collinear edges.
    for (ring, _) in &mut loops {
        let n = ring.len();
        let keep: Vec<Point> = (0..n)
            .filter(|&i| {
                let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
                (b.x - a.x) as i64 * (c.y - b.y) as i64 != (b.y - a.y) as i64 * (c.x - b.x) as i64
            })
            .map(|i| ring[i])
            .collect();
        *ring = keep;
    }

    // 5–6. Classify and group by component.
    let mut by_label: BTreeMap<u32, Polygon> = BTreeMap::new();
    for (ring, label) in loops {
        let ring = canonical_ring(ring);
        let poly = by_label.entry(label).or_default();
        if signed_area2(&ring) > 0 {
            assert!(poly.outer.is_empty(), "one outer ring per component");
            poly.outer = ring;
        } else {
            poly.holes.push(ring);
        }
    }
    // 7. Canonical order.
    let mut polys: Vec<Polygon> = by_label.into_values().collect();
    for poly in &mut polys {
        poly.holes.sort_by_key(|h| h[0].yx());
    }
    polys.sort_by_key(|p| p.outer[0].yx());
    polys
}

/// The ring rotated to start at its smallest (y, x) point.
fn canonical_ring(mut ring: Vec<Point>) -> Vec<Point> {
    let i = (0..ring.len()).min_by_key(|&i| ring[i].yx()).unwrap();
    ring.rotate_left(i);
    ring
}

/// Step 8, the classic method's last: join each polygon's holes to one ring by
/// zero-width channels, plainly and slowly (for small grids). Holes are taken
/// in order of their first vertex; each is joined by the shortest channel
/// from one of its vertices to a vertex of the ring built so far that lies in
/// the solid and meets no edge of any ring, nor any earlier channel, except
/// at its two ends. It is spliced in at the occurrence of its end whose
/// angular sector holds it. Returns one ring per polygon, in polygon order.
pub fn reference_bridged(grid: &Grid, conn: Connectivity) -> Vec<Vec<Point>> {
    let polys = reference_outlines(grid, conn);
    let edges: Vec<(Point, Point)> = polys
        .iter()
        .flat_map(|p| std::iter::once(&p.outer).chain(&p.holes))
        .flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()])))
        .collect();
    let mut channels: Vec<(Point, Point)> = Vec::new();
    let inside = |p: Point, q: Point| {
        let cell = |m2: i64| if m2 % 2 != 0 { (m2 - 1) / 2 } else { m2 / 2 };
        grid.get_i(cell((p.x + q.x) as i64), cell((p.y + q.y) as i64))
    };
    let mut out = Vec::new();
    for poly in &polys {
        let mut ring = poly.outer.clone();
        for hole in &poly.holes {
            let mut best: Option<(i64, Point, Point)> = None;
            for &h in hole {
                for &v in &ring {
                    if h == v {
                        continue; // A hole touching the ring there: no channel.
                    }
                    let d2 = ((h.x - v.x) as i64).pow(2) + ((h.y - v.y) as i64).pow(2);
                    if best.is_some_and(|(b, bh, bv)| (b, bh.yx(), bv.yx()) <= (d2, h.yx(), v.yx()))
                    {
                        continue;
                    }
                    let ok = inside(h, v)
                        && edges
                            .iter()
                            .all(|&(a, b)| crate::check::meet_only_at(h, v, a, b, &[h, v]))
                        && channels.iter().all(|&(a, b)| {
                            let shared: Vec<Point> =
                                [h, v].into_iter().filter(|t| *t == a || *t == b).collect();
                            crate::check::meet_only_at(h, v, a, b, &shared)
                        });
                    if ok {
                        best = Some((d2, h, v));
                    }
                }
            }
            let (_, h, v) = best.expect("every hole sees a vertex of the ring built so far");
            channels.push((h, v));
            let iv = occurrence(&ring, v, h);
            let ih = occurrence(hole, h, v);
            let mut joined = ring[..=iv].to_vec();
            joined.extend((0..hole.len()).map(|k| hole[(ih + k) % hole.len()]));
            joined.push(h);
            joined.push(v);
            joined.extend_from_slice(&ring[iv + 1..]);
            ring = joined;
        }
        out.push(ring);
    }
    out
}

/// The index in `ring` of the occurrence of `v` whose sector holds the
/// direction towards `to`: of the occurrences whose interior wedge
/// (counterclockwise from the outgoing edge to the incoming one) holds it, the
/// one whose outgoing edge comes last before it counterclockwise.
fn occurrence(ring: &[Point], v: Point, to: Point) -> usize {
    let n = ring.len();
    let dir = |a: Point, b: Point| ((b.x - a.x) as i64, (b.y - a.y) as i64);
    let cross = |u: (i64, i64), w: (i64, i64)| u.0 * w.1 - u.1 * w.0;
    // Orders directions by counterclockwise angle from `base`, exactly:
    // first the half-turn [0, π), then [π, 2π), each by the cross product.
    let ccw_less = |base: (i64, i64), u: (i64, i64), w: (i64, i64)| {
        let half = |t: (i64, i64)| {
            let c = cross(base, t);
            !(c > 0 || (c == 0 && base.0 * t.0 + base.1 * t.1 > 0))
        };
        (half(u), 0) < (half(w), 0) || (half(u) == half(w) && cross(u, w) > 0)
    };
    let d = dir(v, to);
    let mut best: Option<(usize, (i64, i64))> = None;
    for i in (0..n).filter(|&i| ring[i] == v) {
        let out = dir(v, ring[(i + 1) % n]);
        let back = dir(v, ring[(i + n - 1) % n]);
        let along_out = cross(out, d) == 0 && out.0 * d.0 + out.1 * d.1 > 0;
        if !along_out && ccw_less(out, d, back) && best.is_none_or(|(_, bo)| ccw_less(d, bo, out)) {
            best = Some((i, out));
        }
    }
    best.map(|(i, _)| i)
        .expect("the channel leaves v into the solid")
}
