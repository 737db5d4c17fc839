//! Triangles (constrained Delaunay, by i_triangle) and convex pieces (Hertel–Mehlhorn
//! over those triangles, longest diagonals first, under a vertex cap).

use super::Pieces;
use crate::{Connectivity, Grid, Outlines, Point, PolygonRef};
use i_triangle::advanced::delaunay::IntDelaunay;
use i_triangle::i_overlay::i_float::int::point::IntPoint;
use i_triangle::int::triangulator::IntTriangulator;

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
    // The rings as they are: outer counterclockwise, holes clockwise in the
    // standard orientation (solid on the left), which is what i_triangle's
    // unchecked path expects; outline rings never cross.
    let shape: Vec<Vec<IntPoint<i32>>> = poly
        .rings()
        .map(|r| r.iter().map(|p| IntPoint::new(p.x, p.y)).collect())
        .collect();
    SOLVER.with(|cell| {
        let (solver, mesh) = &mut *cell.borrow_mut();
        solver.uncheck_delaunay_shape_into(&shape, mesh);
        out.verts
            .extend(mesh.points.iter().map(|p| Point::new(p.x, p.y)));
        for tri in &mesh.triangles {
            let mut v = tri.vertices.map(|iv| iv.index as u32);
            let (a, b, c) = (
                out.verts[v[0] as usize],
                out.verts[v[1] as usize],
                out.verts[v[2] as usize],
            );
            if turn(a, b, c) < 0 {
                v.swap(1, 2);
            }
            out.tris.push(v);
        }
        // Neighbours: the triangle across each edge (v[k], v[k+1]).
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let v = out.tris[t];
            let mut across = [NONE; 3];
            for &nb in &tri.neighbors {
                if nb >= mesh.triangles.len() {
                    continue;
                }
                let w = out.tris[nb];
                for k in 0..3 {
                    let (a, b) = (v[k], v[(k + 1) % 3]);
                    if w.contains(&a) && w.contains(&b) {
                        across[k] = nb as u32;
                    }
                }
            }
            out.across.push(across);
        }
    });
}

type Solver = (IntTriangulator<i32, u32>, IntDelaunay<i32>);

thread_local! {
    /// i_triangle's buffers, reused across polygons and calls.
    static SOLVER: std::cell::RefCell<Solver> = std::cell::RefCell::new((
        IntTriangulator::default(),
        IntDelaunay { triangles: Vec::new(), points: Vec::new() },
    ));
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
    /// The connectivity the outlines were traced with. Default: 4.
    pub connectivity: Connectivity,
}

impl Default for ConvexOptions {
    fn default() -> Self {
        ConvexOptions {
            max_vertices: 8,
            connectivity: Connectivity::Four,
        }
    }
}

impl ConvexOptions {
    /// Sets [`ConvexOptions::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }

    /// Sets [`ConvexOptions::max_vertices`] (values below 3 count as 3).
    pub fn with_max_vertices(mut self, n: usize) -> Self {
        self.max_vertices = n.max(3);
        self
    }
}

/// Convex pieces of at most `max_vertices` vertices covering each polygon
/// of `grid` (whose outlines are `outlines`) exactly, interiors disjoint.
///
/// Hertel–Mehlhorn over the constrained Delaunay triangles, which never
/// fails (every triangle is already a valid piece): diagonals are removed
/// longest first while the merged piece stays convex and under the cap; a
/// vertex where a piece's boundary runs straight on is not a corner, so it
/// is neither counted nor written. On tile maps the fewest rectangles
/// ([`rects`](super::rects), 4 vertices each) are often fewer still: with a
/// cap of at least 4, each polygon gets whichever of the two has fewer
/// pieces (the rectangles on a tie). [`ConvexOptions::connectivity`] must
/// be the one the outlines were traced with.
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, pieces::{convex, ConvexOptions}, Grid, OutlineOptions};
/// // A plus sign: 12 vertices, concave, so more than one piece.
/// let grid = Grid::from_fn(3, 3, |x, y| x == 1 || y == 1)?;
/// let out = outlines(&grid, &OutlineOptions::default());
/// assert_eq!(convex(&grid, &out, &ConvexOptions::default()).num_pieces(), 3);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn convex(grid: &Grid, outlines: &Outlines, options: &ConvexOptions) -> Pieces {
    let cap = options.max_vertices.max(3);
    // Per polygon: its Hertel–Mehlhorn pieces, and (cap ≥ 4) its rectangles.
    let mut hm: Vec<Vec<Vec<Point>>> = Vec::with_capacity(outlines.num_polygons());
    let mut t = Triangulated::default();
    for poly in outlines.polygons() {
        triangulate(poly, &mut t);
        let mut pieces = Vec::new();
        merge(&t, cap, true, &mut pieces);
        hm.push(pieces);
    }
    if cap >= 4 {
        let (rects, _) = super::rects::rect_rings(grid, outlines);
        let cells = super::rects::CellPolygons::new(
            grid,
            outlines,
            options.connectivity == Connectivity::Eight,
        );
        let mut by_polygon: Vec<Vec<Vec<Point>>> = vec![Vec::new(); outlines.num_polygons()];
        for r in rects {
            let p = cells.of(r[0].x as u32, r[0].y as u32);
            by_polygon[p].push(r);
        }
        for (h, r) in hm.iter_mut().zip(by_polygon) {
            if r.len() <= h.len() {
                *h = r;
            }
        }
    }
    Pieces::from_rings(hm.into_iter().flatten().collect())
}

/// Hertel–Mehlhorn over the constrained Delaunay triangles alone (see [`convex`]).
pub fn hertel_mehlhorn(outlines: &Outlines, options: &ConvexOptions) -> Pieces {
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
