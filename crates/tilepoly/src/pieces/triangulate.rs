//! Triangles (constrained Delaunay, by spade) and convex pieces (Hertel–Mehlhorn
//! over those triangles, longest diagonals first, under a vertex cap).

use super::Pieces;
use crate::{Outlines, Point, PolygonRef};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
use std::collections::HashMap;

const NONE: u32 = u32::MAX;

/// One polygon's triangulation: its distinct vertices, triangles (indices,
/// counterclockwise in the standard orientation, i.e. solid on the left),
/// and for each triangle edge `k` (from vertex `k` to `k + 1`) the triangle
/// across it, or `NONE` on the boundary.
#[derive(Default)]
pub(crate) struct Triangulated {
    pub verts: Vec<Point>,
    pub tris: Vec<[u32; 3]>,
    pub across: Vec<[u32; 3]>,
}

/// `(b − a) × (c − b)`, exactly.
fn turn(a: Point, b: Point, c: Point) -> i64 {
    (b.x as i64 - a.x as i64) * (c.y as i64 - b.y as i64)
        - (b.y as i64 - a.y as i64) * (c.x as i64 - b.x as i64)
}

/// Triangulates one polygon with its holes over its own vertices.
pub(crate) fn triangulate(poly: PolygonRef<'_>, out: &mut Triangulated) {
    out.verts.clear();
    out.tris.clear();
    out.across.clear();
    // A lone rectangle (most polygons of a noisy map): two triangles along
    // the diagonal from its first vertex, which is Delaunay (the four points
    // are co-circular).
    let outer = poly.outer();
    if poly.holes().len() == 0 && outer.len() == 4 {
        out.verts.extend_from_slice(outer);
        out.tris.extend([[0, 1, 2], [0, 2, 3]]);
        out.across.extend([[NONE, NONE, 1], [0, NONE, NONE]]);
        return;
    }
    // Distinct vertices (a pinch point is one vertex of two rings, or twice
    // in one ring) and the boundary edges as constraints.
    let mut index: HashMap<Point, u32> = HashMap::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    for ring in poly.rings() {
        let first = edges.len();
        for &p in ring {
            let next = out.verts.len() as u32;
            let i = *index.entry(p).or_insert_with(|| {
                out.verts.push(p);
                next
            });
            edges.push([i as usize, 0]);
        }
        let n = edges.len() - first;
        for k in 0..n {
            edges[first + k][1] = edges[first + (k + 1) % n][0];
        }
    }
    let vertices: Vec<Point2<f64>> = out
        .verts
        .iter()
        .map(|p| Point2::new(p.x as f64, p.y as f64))
        .collect();
    // Lattice coordinates are exact in f64 and spade's predicates are exact;
    // outline edges never cross or overlap, so this cannot fail.
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(vertices, edges)
        .expect("outline rings never cross");
    // spade keeps vertex order when there are no duplicates.
    debug_assert_eq!(cdt.num_vertices(), out.verts.len());

    // Inside or outside, face by face: start at the hull, flip across constraints.
    let nf = cdt.num_all_faces();
    let mut inside = vec![u8::MAX; nf];
    let mut stack = Vec::new();
    for e in cdt.convex_hull() {
        let f = e.rev().face();
        if let Some(inner) = f.as_inner() {
            let i = inner.fix().index();
            if inside[i] == u8::MAX {
                inside[i] = cdt.is_constraint_edge(e.as_undirected().fix()) as u8;
                stack.push(inner.fix());
            }
        }
    }
    while let Some(fh) = stack.pop() {
        let f = cdt.face(fh);
        let mine = inside[fh.index()];
        for e in f.adjacent_edges() {
            if let Some(g) = e.rev().face().as_inner() {
                let gi = g.fix().index();
                if inside[gi] == u8::MAX {
                    let flip = cdt.is_constraint_edge(e.as_undirected().fix()) as u8;
                    inside[gi] = mine ^ flip;
                    stack.push(g.fix());
                }
            }
        }
    }
    let mut tri_of = vec![NONE; nf];
    for f in cdt.inner_faces() {
        let i = f.fix().index();
        if inside[i] == 1 {
            tri_of[i] = out.tris.len() as u32;
            let v = f.vertices().map(|v| v.fix().index() as u32);
            out.tris.push(v);
        }
    }
    for f in cdt.inner_faces() {
        let i = f.fix().index();
        if tri_of[i] == NONE {
            continue;
        }
        let v = out.tris[tri_of[i] as usize];
        let mut across = [NONE; 3];
        for e in f.adjacent_edges() {
            let from = e.from().fix().index() as u32;
            let k = v.iter().position(|&x| x == from).expect("edge of the face");
            if !cdt.is_constraint_edge(e.as_undirected().fix()) {
                if let Some(g) = e.rev().face().as_inner() {
                    across[k] = tri_of[g.fix().index()];
                }
            }
        }
        out.across.push(across);
    }
}

/// A constrained Delaunay triangulation of each polygon with its holes, over
/// the outlines' own vertices (no point added): no zero-area triangle,
/// interiors disjoint, union exactly the polygon. Per polygon there are
/// `n + 2h − 2 − 2t` triangles (`n` vertices counting a pinch point twice,
/// `h` holes, `t` pinch points).
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, pieces::triangles, Grid, OutlineOptions};
/// // A 3 × 3 square with a hole: 8 vertices, 1 hole, so 8 triangles.
/// let grid = Grid::from_fn(3, 3, |x, y| (x, y) != (1, 1))?;
/// assert_eq!(triangles(&outlines(&grid, &OutlineOptions::default())).num_pieces(), 8);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn triangles(outlines: &Outlines) -> Pieces {
    let mut t = Triangulated::default();
    let mut rings = Vec::new();
    for poly in outlines.polygons() {
        triangulate(poly, &mut t);
        for tri in &t.tris {
            rings.push(tri.iter().map(|&i| t.verts[i as usize]).collect());
        }
    }
    Pieces::from_rings(rings)
}

/// Options of [`convex`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct ConvexOptions {
    /// The most vertices a piece may have (Box2D: 8). At least 3.
    pub max_vertices: usize,
}

impl Default for ConvexOptions {
    fn default() -> Self {
        ConvexOptions { max_vertices: 8 }
    }
}

impl ConvexOptions {
    /// Sets [`ConvexOptions::max_vertices`] (values below 3 count as 3).
    pub fn with_max_vertices(mut self, n: usize) -> Self {
        self.max_vertices = n.max(3);
        self
    }
}

/// Convex pieces of at most `max_vertices` vertices covering each polygon
/// exactly, interiors disjoint. Hertel–Mehlhorn over the constrained
/// Delaunay triangles, which never fails (every triangle is already a valid
/// piece): diagonals are removed longest first while the merged piece stays
/// convex and under the cap; a vertex where a piece's boundary runs straight
/// on is not a corner, so it is neither counted nor written.
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, pieces::{convex, ConvexOptions}, Grid, OutlineOptions};
/// // A plus sign: 12 vertices, concave, so more than one piece.
/// let grid = Grid::from_fn(3, 3, |x, y| x == 1 || y == 1)?;
/// let pieces = convex(&outlines(&grid, &OutlineOptions::default()), &ConvexOptions::default());
/// assert_eq!(pieces.num_pieces(), 3);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn convex(outlines: &Outlines, options: &ConvexOptions) -> Pieces {
    let cap = options.max_vertices.max(3);
    let mut t = Triangulated::default();
    let mut rings = Vec::new();
    for poly in outlines.polygons() {
        triangulate(poly, &mut t);
        merge(&t, cap, true, &mut rings);
    }
    Pieces::from_rings(rings)
}

/// Hertel–Mehlhorn: merges the triangles of `t` across diagonals, longest
/// first if `longest_first` (else in triangle order), while the piece stays
/// convex with at most `cap` corners. Appends the pieces, corners only.
pub(crate) fn merge(t: &Triangulated, cap: usize, longest_first: bool, out: &mut Vec<Vec<Point>>) {
    let n = t.tris.len();
    let mut piece: Vec<Vec<u32>> = t.tris.iter().map(|v| v.to_vec()).collect();
    let mut owner: Vec<u32> = (0..n as u32).collect();
    // Union-find over triangles: find(t) = the piece holding t.
    fn find(owner: &mut [u32], mut x: u32) -> u32 {
        while owner[x as usize] != x {
            owner[x as usize] = owner[owner[x as usize] as usize];
            x = owner[x as usize];
        }
        x
    }
    let mut diagonals: Vec<(i64, u32, u32, u32, u32)> = Vec::new();
    for (i, (v, across)) in t.tris.iter().zip(&t.across).enumerate() {
        for k in 0..3 {
            let j = across[k];
            if j != NONE && (i as u32) < j {
                let (a, b) = (t.verts[v[k] as usize], t.verts[v[(k + 1) % 3] as usize]);
                let len = (a.x as i64 - b.x as i64).pow(2) + (a.y as i64 - b.y as i64).pow(2);
                diagonals.push((-len, v[k], v[(k + 1) % 3], i as u32, j));
            }
        }
    }
    if longest_first {
        diagonals.sort_unstable();
    }
    let p = |i: u32| t.verts[i as usize];
    let corners = |ring: &[u32]| {
        let m = ring.len();
        (0..m)
            .filter(|&i| turn(p(ring[(i + m - 1) % m]), p(ring[i]), p(ring[(i + 1) % m])) != 0)
            .count()
    };
    for &(_, a, b, ti, tj) in &diagonals {
        let (pi, pj) = (find(&mut owner, ti), find(&mut owner, tj));
        if pi == pj {
            continue;
        }
        // pi runs a → b, pj runs b → a. Rotate pi to start at a (so [a, b, …])
        // and pj to start at b ([b, a, …]); the union is [a, pj[2..], b, pi[2..]].
        let (pa, pb) = (&piece[pi as usize], &piece[pj as usize]);
        let (Some(ia), Some(ib)) = (
            (0..pa.len()).find(|&k| pa[k] == a && pa[(k + 1) % pa.len()] == b),
            (0..pb.len()).find(|&k| pb[k] == b && pb[(k + 1) % pb.len()] == a),
        ) else {
            continue;
        };
        let ra: Vec<u32> = (0..pa.len()).map(|k| pa[(ia + k) % pa.len()]).collect();
        let rb: Vec<u32> = (0..pb.len()).map(|k| pb[(ib + k) % pb.len()]).collect();
        // Convex at a: previous ra.last(), next rb[2]; at b: previous rb.last(), next ra[2].
        if turn(p(*ra.last().unwrap()), p(a), p(rb[2])) < 0
            || turn(p(*rb.last().unwrap()), p(b), p(ra[2])) < 0
        {
            continue;
        }
        let mut merged = Vec::with_capacity(ra.len() + rb.len() - 2);
        merged.push(a);
        merged.extend_from_slice(&rb[2..]);
        merged.push(b);
        merged.extend_from_slice(&ra[2..]);
        if corners(&merged) > cap {
            continue;
        }
        owner[pj as usize] = pi;
        piece[pi as usize] = merged;
        piece[pj as usize] = Vec::new();
    }
    for ti in 0..n as u32 {
        if find(&mut owner, ti) == ti {
            let ring = &piece[ti as usize];
            let m = ring.len();
            out.push(
                (0..m)
                    .filter(|&i| {
                        turn(p(ring[(i + m - 1) % m]), p(ring[i]), p(ring[(i + 1) % m])) != 0
                    })
                    .map(|i| p(ring[i]))
                    .collect(),
            );
        }
    }
}
