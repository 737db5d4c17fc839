//! Ring assembly: walk the successor links into rings, tell holes from outer
//! rings, and nest each hole in its polygon.
//!
//! Nodes are numbered in (y, x) order, so walking from each unvisited node in
//! turn meets every ring first at its smallest vertex (the canonical start) and
//! meets the rings in canonical order. At that first vertex an outer ring
//! leaves to the right and a hole leaves downward. A hole's polygon is its
//! witness's: a ring of the same solid component met earlier, whose polygon is
//! already known (found by one binary search over the ring starts per hole;
//! nothing searches or sorts edges).

use super::scan::Trace;
use crate::{Outlines, Point};

/// Marks a walked node; the low bits then hold its ring.
pub(crate) const VISITED: u32 = 1 << 31;

/// What the walk learned about the rings, beyond their points.
#[derive(Default, Debug)]
pub(crate) struct Rings {
    /// Polygon of each ring.
    pub polygon: Vec<u32>,
    /// Number of polygons.
    pub num_polygons: u32,
    /// The holes, in ring order.
    pub holes: Vec<u32>,
}

/// Walks every ring of `trace` into `out` (points, ring and polygon offsets)
/// and `rings`. The successor links are consumed: afterwards `trace.next[n]`
/// is `VISITED |` the index of n's point in `out` (the bridge stage finds
/// channel ends by it; [`ring_of`] gives the ring).
///
/// `FOUR` (4-connectivity): the sweep paired every pinch around its solid
/// cells, so a ring passing a pinch point twice would touch itself there. That
/// happens exactly when the pinch's two solid cells are one component (a hole
/// touching the outer ring or another hole), and the walk sees it: on reaching
/// the second node of a pinch whose first node is already on this ring, it
/// swaps the two nodes' successors. That splits the ring in two at the point:
/// the stretch walked since the first node becomes a ring of its own, handed
/// back unvisited so that it is met again, in canonical order, at its smallest
/// node. A stretch handed back holds no such point, so no node is walked more
/// than twice.
pub(crate) fn walk<const FOUR: bool>(
    trace: &mut Trace,
    rings: &mut Rings,
    out: &mut Outlines,
    stack: &mut Vec<u32>,
) {
    let Trace {
        len,
        pos,
        next,
        pinch,
        cands,
        ..
    } = trace;
    let len = *len;
    rings.polygon.clear();
    rings.holes.clear();
    rings.num_polygons = 0;
    // Every node is one output point: size the buffer once, fill by index.
    out.flat.points.clear();
    out.flat.points.resize(len, Point::default());
    out.flat.ring_starts.clear();
    out.flat.ring_starts.push(0);
    let mut k = 0usize;
    let mut cand = 0usize;
    for f in 0..len {
        if next[f] & VISITED != 0 {
            continue;
        }
        let start = pos[f];
        let is_outer = pos[next[f] as usize].y == start.y;
        let polygon = if is_outer {
            rings.num_polygons += 1;
            rings.num_polygons - 1
        } else {
            rings.holes.push(rings.polygon.len() as u32);
            while cands[cand].0 < f as u32 {
                cand += 1;
            }
            debug_assert_eq!(cands[cand].0, f as u32, "a hole starts at a candidate");
            let witness = cands[cand].1 as usize;
            debug_assert!(next[witness] & VISITED != 0, "the witness ring comes first");
            let slot = next[witness] & !VISITED;
            rings.polygon[ring_of(&out.flat.ring_starts, slot) as usize]
        };
        rings.polygon.push(polygon);
        k = walk_ring::<FOUR>(f, k, pos, next, pinch, stack, &mut out.flat.points);
        out.flat.ring_starts.push(k as u32);
    }
    debug_assert_eq!(k, len);
    group_by_polygon(rings, out);
}

/// Walks the ring of unvisited node `f` (its smallest) into `points` from
/// index `k`, marking each node `VISITED |` its index; returns the index
/// after the ring. `FOUR`: a second pass through a pinch point splits the
/// ring there, handing the stretch since the first pass back unvisited
/// (see [`walk`]); `stack` holds this ring's nodes meanwhile, so it is as
/// long as the longest ring, not the map (4 bytes a node on a
/// checkerboard's 33 M nodes). Also the walk of a live map's chunk chains
/// (`chunkchains.rs`).
#[inline(always)]
pub(crate) fn walk_ring<const FOUR: bool>(
    f: usize,
    mut k: usize,
    pos: &[Point],
    next: &mut [u32],
    pinch: &[u64],
    stack: &mut Vec<u32>,
    points: &mut [Point],
) -> usize {
    let ring_start = k;
    if FOUR {
        stack.clear();
    }
    let mut i = f;
    loop {
        if FOUR && pinch[i / 64] >> (i % 64) & 1 == 1 {
            // The other node of i's pinch: its neighbour at the same point.
            let partner = if pos[i + 1] == pos[i] { i + 1 } else { i - 1 } as u32;
            let np = next[partner as usize];
            if np & VISITED != 0 && (np & !VISITED) as usize >= ring_start {
                // Second pass through this point on this ring: split it here.
                let at = (np & !VISITED) as usize;
                let rest = next[i];
                let stretch = &stack[at + 1 - ring_start..];
                for w in stretch.windows(2) {
                    next[w[0] as usize] = w[1];
                }
                next[*stretch.last().expect("a stretch") as usize] = i as u32;
                next[i] = stretch[0];
                k = at + 1;
                stack.truncate(k - ring_start);
                i = rest as usize;
                if i == f {
                    break;
                }
                continue;
            }
        }
        if FOUR {
            stack.push(i as u32);
        }
        points[k] = pos[i];
        let n = next[i] as usize;
        next[i] = VISITED | k as u32;
        k += 1;
        i = n;
        if i == f {
            break;
        }
    }
    k
}

/// The ring holding point `slot`, given the ring start offsets so far.
pub(crate) fn ring_of(ring_starts: &[u32], slot: u32) -> u32 {
    (ring_starts.partition_point(|&s| s <= slot) - 1) as u32
}

/// Fills the polygon offsets of `out`: a counting sort of ring indices by
/// polygon, stable, so each polygon lists its outer ring and then its holes in
/// canonical order.
pub(crate) fn group_by_polygon(rings: &Rings, out: &mut Outlines) {
    if rings.holes.is_empty() {
        // Polygon p is ring p: no lists (see `Outlines`).
        out.polygon_starts.clear();
        out.polygon_rings.clear();
        return;
    }
    let np = rings.num_polygons as usize;
    out.polygon_starts.clear();
    out.polygon_starts.resize(np + 1, 0);
    for &p in &rings.polygon {
        out.polygon_starts[p as usize + 1] += 1;
    }
    for p in 0..np {
        out.polygon_starts[p + 1] += out.polygon_starts[p];
    }
    out.polygon_rings.clear();
    out.polygon_rings.resize(rings.polygon.len(), 0);
    // Each polygon's start serves as its cursor, so that it ends at the next
    // polygon's start; shifted back by one below. (A separate cursor array
    // was a fresh allocation per trace: 34 MB on a 4096² checkerboard.)
    let starts = &mut out.polygon_starts;
    for (r, &p) in rings.polygon.iter().enumerate() {
        let slot = &mut starts[p as usize];
        out.polygon_rings[*slot as usize] = r as u32;
        *slot += 1;
    }
    starts.copy_within(0..np, 1);
    starts[0] = 0;
}
