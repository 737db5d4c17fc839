//! Ring assembly: walk the successor links into rings, tell holes from outer
//! rings, and nest each hole in its polygon.
//!
//! Nodes are numbered in (y, x) order, so walking from each unvisited node in
//! turn meets every ring first at its smallest vertex (the canonical start) and
//! meets the rings in canonical order. At that first vertex an outer ring
//! leaves to the right and a hole leaves downward. A hole's polygon is its
//! witness's: a ring of the same solid component met earlier, whose polygon is
//! already known. No search, no sort.

use super::scan::Trace;
use crate::{Outlines, Point};

const VISITED: u32 = 1 << 31;

/// What the walk learned about the rings, beyond their points.
#[derive(Default, Debug)]
pub(crate) struct Rings {
    /// First (smallest) node of each ring, in canonical ring order.
    pub first: Vec<u32>,
    /// Polygon of each ring.
    pub polygon: Vec<u32>,
    /// Number of polygons.
    pub num_polygons: u32,
}

/// Walks every ring of `trace`. With `EMIT`, appends the points to `out`
/// (points and ring offsets); without, only `rings` is filled. The successor
/// links are consumed: afterwards `trace.nodes[n].next` holds n's ring index.
pub(crate) fn walk<const EMIT: bool>(trace: &mut Trace, rings: &mut Rings, out: &mut Outlines) {
    let Trace {
        len, nodes, cands, ..
    } = trace;
    let len = *len;
    rings.first.clear();
    rings.polygon.clear();
    rings.num_polygons = 0;
    if EMIT {
        // Every node is one output point: size the buffer once, fill by index.
        out.points.clear();
        out.points.resize(len, Point::default());
        out.ring_starts.clear();
        out.ring_starts.push(0);
    }
    let mut k = 0usize;
    let mut cand = 0usize;
    for f in 0..len {
        if nodes[f].next & VISITED != 0 {
            continue;
        }
        let ring = rings.first.len() as u32;
        rings.first.push(f as u32);
        let start = nodes[f].pos;
        let is_outer = nodes[nodes[f].next as usize].pos.y == start.y;
        let polygon = if is_outer {
            rings.num_polygons += 1;
            rings.num_polygons - 1
        } else {
            while cands[cand].0 < f as u32 {
                cand += 1;
            }
            debug_assert_eq!(cands[cand].0, f as u32, "a hole starts at a candidate");
            let witness = cands[cand].1 as usize;
            debug_assert!(
                nodes[witness].next & VISITED != 0,
                "the witness ring comes first"
            );
            rings.polygon[(nodes[witness].next & !VISITED) as usize]
        };
        rings.polygon.push(polygon);
        let mut i = f;
        loop {
            let node = &mut nodes[i];
            if EMIT {
                out.points[k] = node.pos;
                k += 1;
            }
            let n = node.next as usize;
            node.next = VISITED | ring;
            i = n;
            if i == f {
                break;
            }
        }
        if EMIT {
            out.ring_starts.push(k as u32);
        }
    }
    debug_assert!(!EMIT || k == len);
    if EMIT {
        group_by_polygon(rings, out);
    }
}

/// Fills the polygon offsets of `out`: a counting sort of ring indices by
/// polygon, stable, so each polygon lists its outer ring and then its holes in
/// canonical order.
fn group_by_polygon(rings: &Rings, out: &mut Outlines) {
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
    let mut fill: Vec<u32> = out.polygon_starts[..np].to_vec();
    for (r, &p) in rings.polygon.iter().enumerate() {
        let slot = &mut fill[p as usize];
        out.polygon_rings[*slot as usize] = r as u32;
        *slot += 1;
    }
}
