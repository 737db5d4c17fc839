//! Triangles (constrained Delaunay, by i_triangle) and convex pieces
//! (Hertel–Mehlhorn over i_triangle's monotone triangles, longest diagonals
//! first, under a vertex cap).

use super::{turn, Pieces};
use crate::geom::FlatRings;
use crate::{Connectivity, Grid, Mode, Outlines, Point, PolygonRef};
use i_triangle::advanced::delaunay::IntDelaunay;
use i_triangle::i_overlay::i_float::int::point::IntPoint;
use i_triangle::int::triangulator::IntTriangulator;
use i_triangle::int::unchecked::IntUncheckedTriangulatable;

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

impl Triangulated {
    /// Adds a triangle of vertex indices, counterclockwise (solid on the left).
    fn push_oriented(&mut self, mut v: [u32; 3]) {
        let p = |i: u32| self.verts[i as usize];
        if turn(p(v[0]), p(v[1]), p(v[2])) < 0 {
            v.swap(1, 2);
        }
        self.tris.push(v);
    }

    /// Fills `across` from each triangle's neighbours (any order; an index
    /// past the triangles is the boundary): the edge `k` a neighbour shares
    /// is the one whose far vertex, `k + 2`, it lacks.
    fn link(&mut self, neighbors: impl Iterator<Item = [usize; 3]>) {
        for (t, nb) in neighbors.enumerate() {
            let v = self.tris[t];
            let mut across = [NONE; 3];
            for u in nb.into_iter().filter(|&u| u < self.tris.len()) {
                let w = self.tris[u];
                for k in 0..3 {
                    if !w.contains(&v[(k + 2) % 3]) {
                        across[k] = u as u32;
                    }
                }
            }
            self.across.push(across);
        }
    }
}

/// Triangulates one polygon with its holes over its own vertices:
/// constrained Delaunay if `delaunay`, else i_triangle's monotone sweep
/// (2–3× faster, `benches/pieces.rs`; [`convex`] merges its triangles anyway).
pub(crate) fn triangulate(poly: PolygonRef<'_>, out: &mut Triangulated, delaunay: bool) {
    out.verts.clear();
    out.tris.clear();
    out.across.clear();
    // A lone rectangle (most polygons of a noisy map): two triangles along
    // the diagonal from its first vertex, which is Delaunay (the four points
    // are co-circular).
    let outer = poly.outer();
    let axis = |i: usize| {
        let (a, b) = (outer[i], outer[(i + 1) % 4]);
        a.x == b.x || a.y == b.y
    };
    // (Four axis-aligned edges: a rectangle; a shaped map's quadrilaterals need not be.)
    if poly.holes().len() == 0 && outer.len() == 4 && (0..4).all(axis) {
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
    if delaunay {
        SOLVER.with(|cell| {
            let (solver, mesh) = &mut *cell.borrow_mut();
            solver.uncheck_delaunay_shape_into(&shape, mesh);
            out.verts
                .extend(mesh.points.iter().map(|p| Point::new(p.x, p.y)));
            for tri in &mesh.triangles {
                out.push_oriented(tri.vertices.map(|iv| iv.index as u32));
            }
            out.link(mesh.triangles.iter().map(|t| t.neighbors));
        });
    } else {
        let tri = shape.uncheck_triangulate();
        out.verts
            .extend(tri.points().iter().map(|p| Point::new(p.x, p.y)));
        for v in tri.triangle_indices::<u32>().chunks_exact(3) {
            out.push_oriented([v[0], v[1], v[2]]);
        }
        out.link(tri.triangle_neighbors().into_iter());
    }
}

/// i_triangle's Delaunay solver and mesh, reused across polygons and calls.
type Solver = (IntTriangulator<i32, u32>, IntDelaunay<i32>);

thread_local! {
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
pub(crate) fn triangles(outlines: &Outlines) -> Pieces {
    let mut t = Triangulated::default();
    let mut rings = FlatRings::empty();
    let mut polygons = Vec::new();
    for (p, poly) in outlines.polygons().enumerate() {
        triangulate(poly, &mut t, true);
        for tri in &t.tris {
            rings.push_ring(tri.iter().map(|&i| t.verts[i as usize]));
            polygons.push(p as u32);
        }
    }
    Pieces::from_flat(rings, polygons, Mode::Triangles, outlines.source)
}

/// [`convex`] tries Hertel–Mehlhorn on polygons of at most this many
/// vertices (with a cap of at least 4; larger ones take their fewest
/// rectangles). On the generated maps (512², every kind; `cargo run -p
/// testkit --example hm_wins`) it beat the rectangles on 35 of about 150,000
/// polygons, nearly all of at most 32 vertices (the largest had 102), while
/// trying it on every polygon cost most of the time: 2 pieces more in 13,887
/// on noise 256², none on caves, platformer or the real grids.
pub const HM_MAX_VERTICES: usize = 32;

/// Convex pieces of at most `cap` vertices (at least 3) covering each
/// polygon of `grid` (whose outlines are `outlines`) exactly, interiors disjoint.
///
/// Hertel–Mehlhorn over a triangulation (i_triangle's monotone sweep, about
/// 2–3× faster than its Delaunay one; merging makes the triangles'
/// shape moot), which never
/// fails (every triangle is already a valid piece): diagonals are removed
/// longest first while the merged piece stays convex and under the cap; a
/// vertex where a piece's boundary runs straight on is not a corner, so it
/// is neither counted nor written. On tile maps the fewest rectangles
/// ([`rects`](super::rects), 4 vertices each) are usually fewer still: with a
/// cap of at least 4, each polygon gets whichever of the two has fewer
/// pieces (the rectangles on a tie), Hertel–Mehlhorn being tried only on
/// polygons of at most [`HM_MAX_VERTICES`] vertices.
pub(crate) fn convex(grid: &Grid, outlines: &Outlines, cap: usize) -> Pieces {
    debug_assert_eq!(
        (grid.width(), grid.height()),
        (outlines.width(), outlines.height())
    );
    let cap = cap.max(3);
    // With a cap of 4 or more the rectangles compete, and Hertel–Mehlhorn
    // runs only where it has a chance.
    let limit = if cap >= 4 {
        HM_MAX_VERTICES
    } else {
        usize::MAX
    };
    let (hm, start) = merged_by_polygon(outlines, cap, limit);
    let np = outlines.num_polygons();
    let of = |p: usize| start[p]..start[p + 1];
    if cap < 4 {
        let polygons = (0..np).flat_map(|p| of(p).map(move |_| p as u32)).collect();
        return Pieces::from_flat(hm, polygons, Mode::Convex, outlines.source);
    }
    let (rects, _) = super::rects::rect_rings(grid, outlines);
    let cells = super::rects::CellPolygons::new(
        grid,
        outlines,
        outlines.connectivity() == Connectivity::Eight,
    );
    let rect_poly: Vec<usize> = rects
        .rings()
        .map(|r| cells.of(r[0].x as u32, r[0].y as u32))
        .collect();
    let mut per = vec![0usize; np];
    for &p in &rect_poly {
        per[p] += 1;
    }
    // A polygon not tried has no Hertel–Mehlhorn pieces.
    let use_rects: Vec<bool> = (0..np)
        .map(|p| of(p).is_empty() || per[p] <= of(p).len())
        .collect();
    let mut chosen = FlatRings::empty();
    let mut polygons = Vec::new();
    for p in (0..np).filter(|&p| !use_rects[p]) {
        for i in of(p) {
            chosen.push_ring(hm.ring(i).iter().copied());
            polygons.push(p as u32);
        }
    }
    for (r, &p) in rects.rings().zip(&rect_poly) {
        if use_rects[p] {
            chosen.push_ring(r.iter().copied());
            polygons.push(p as u32);
        }
    }
    Pieces::from_flat(chosen, polygons, Mode::Convex, outlines.source)
}

/// Hertel–Mehlhorn alone, on every polygon (see [`convex`]): the convex
/// pieces of maps with tile shapes, whose polygons need not be rectilinear.
pub(crate) fn hertel_mehlhorn(outlines: &Outlines, cap: usize) -> Pieces {
    let (rings, start) = merged_by_polygon(outlines, cap.max(3), usize::MAX);
    let polygons = (0..outlines.num_polygons())
        .flat_map(|p| (start[p]..start[p + 1]).map(move |_| p as u32))
        .collect();
    Pieces::from_flat(rings, polygons, Mode::Convex, outlines.source)
}

/// The Hertel–Mehlhorn pieces of every polygon of at most `limit` vertices,
/// polygon after polygon: polygon `p`'s are rings `start[p]..start[p + 1]`.
fn merged_by_polygon(outlines: &Outlines, cap: usize, limit: usize) -> (FlatRings, Vec<usize>) {
    let mut t = Triangulated::default();
    let mut rings = FlatRings::empty();
    let mut start = Vec::with_capacity(outlines.num_polygons() + 1);
    start.push(0);
    for poly in outlines.polygons() {
        if poly.rings().map(<[Point]>::len).sum::<usize>() <= limit {
            triangulate(poly, &mut t, false);
            merge(&t, cap, &mut rings);
        }
        start.push(rings.len());
    }
    (rings, start)
}

/// Hertel–Mehlhorn: merges the triangles of `t` across diagonals, longest
/// first, while the piece stays convex with at most `cap` corners. Appends the pieces, corners only.
///
/// Each piece is a cycle of slots, one per triangle corner (slot `3t + k` is
/// vertex `k` of triangle `t` and the edge leaving it), so a merge is O(1):
/// two slots leave, two links change, and the slots that left hand their
/// outgoing edges to the survivors.
fn merge(t: &Triangulated, cap: usize, out: &mut FlatRings) {
    let n = t.tris.len();
    let slots = 3 * n;
    let pts: Vec<Point> = t
        .tris
        .iter()
        .flat_map(|v| v.map(|i| t.verts[i as usize]))
        .collect();
    let vert = |s: u32| pts[s as usize];
    let mut next: Vec<u32> = (0..slots as u32)
        .map(|s| s - s % 3 + (s % 3 + 1) % 3)
        .collect();
    let mut prev: Vec<u32> = (0..slots as u32)
        .map(|s| s - s % 3 + (s % 3 + 2) % 3)
        .collect();
    // A slot that left names the slot that now holds its outgoing edge.
    let mut moved: Vec<u32> = (0..slots as u32).collect();
    let mut owner: Vec<u32> = (0..n as u32).collect();
    let mut corners: Vec<u32> = vec![3; n];
    use super::root;
    // Diagonals: (−length², slot of a → b in one triangle, slot of b → a in the other).
    let mut diagonals: Vec<(i64, u32, u32)> = Vec::with_capacity(3 * n / 2);
    for (i, (v, across)) in t.tris.iter().zip(&t.across).enumerate() {
        for k in 0..3 {
            let j = across[k];
            if j != NONE && (i as u32) < j {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                let w = t.tris[j as usize];
                let Some(kj) = (0..3).find(|&q| w[q] == b && w[(q + 1) % 3] == a) else {
                    continue;
                };
                let (pa, pb) = (t.verts[a as usize], t.verts[b as usize]);
                let len = (pa.x as i64 - pb.x as i64).pow(2) + (pa.y as i64 - pb.y as i64).pow(2);
                diagonals.push((-len, 3 * i as u32 + k as u32, 3 * j + kj as u32));
            }
        }
    }
    // Longest first, stably: ties keep the fixed order the list was built in.
    diagonals.sort_by_key(|d| d.0);
    for &(_, si, sj) in &diagonals {
        let (ti, tj) = (root(&mut owner, si / 3), root(&mut owner, sj / 3));
        if ti == tj {
            continue;
        }
        let (ap, bq) = (root(&mut moved, si), root(&mut moved, sj));
        let (bp, aq) = (next[ap as usize], next[bq as usize]);
        let (a_prev, a_next) = (prev[ap as usize], next[aq as usize]);
        let (b_prev, b_next) = (prev[bq as usize], next[bp as usize]);
        let ta = turn(vert(a_prev), vert(ap), vert(a_next));
        let tb = turn(vert(b_prev), vert(bq), vert(b_next));
        if ta < 0 || tb < 0 {
            continue;
        }
        let corner =
            |s: u32| (turn(vert(prev[s as usize]), vert(s), vert(next[s as usize])) != 0) as u32;
        let merged = corners[ti as usize] + corners[tj as usize]
            - corner(ap)
            - corner(bp)
            - corner(aq)
            - corner(bq)
            + (ta != 0) as u32
            + (tb != 0) as u32;
        if merged as usize > cap {
            continue;
        }
        // ap → a_next … b_prev → bq → b_next … → ap.
        next[ap as usize] = a_next;
        prev[a_next as usize] = ap;
        next[bq as usize] = b_next;
        prev[b_next as usize] = bq;
        moved[aq as usize] = ap;
        moved[bp as usize] = bq;
        owner[tj as usize] = ti;
        corners[ti as usize] = merged;
    }
    // Each piece from one live slot of its root triangle's cycle.
    let mut start = vec![NONE; n];
    for s in 0..slots as u32 {
        let r = root(&mut owner, s / 3) as usize;
        if start[r] == NONE && root(&mut moved, s) == s {
            start[r] = s;
        }
    }
    for &s0 in start.iter().filter(|&&s| s != NONE) {
        let mut s = s0;
        loop {
            if turn(vert(prev[s as usize]), vert(s), vert(next[s as usize])) != 0 {
                out.points.push(vert(s));
            }
            s = next[s as usize];
            if s == s0 {
                break;
            }
        }
        out.ring_starts.push(out.points.len() as u32);
    }
}

/// Constrained Delaunay triangle meshes, one per polygon of an [`Outlines`]:
/// each mesh's vertices (the polygon's outline vertices, each once) and its
/// triangles as indices into them, counterclockwise in the lattice (solid on
/// the left). The triangles are those of [`crate::Mode::Triangles`], grouped
/// by polygon with shared vertices, as engines' triangle-mesh colliders want.
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Grid, OutlineOptions};
/// // A 3 × 3 square with a hole: one polygon, 8 vertices, 8 triangles.
/// let grid = Grid::from_fn(3, 3, |x, y| (x, y) != (1, 1))?;
/// let meshes = outlines(&grid, &OutlineOptions::default()).meshes();
/// let mesh = meshes.mesh(0).unwrap();
/// assert_eq!((meshes.len(), mesh.vertices.len(), mesh.triangles.len()), (1, 8, 8));
/// assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < mesh.vertices.len()));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Meshes {
    points: Vec<Point>,
    triangles: Vec<[u32; 3]>,
    /// Mesh `i` is `points[point_starts[i]..point_starts[i + 1]]` and likewise its triangles.
    point_starts: Vec<u32>,
    triangle_starts: Vec<u32>,
}

/// One polygon's triangle mesh (see [`Meshes`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mesh<'a> {
    /// Its vertices.
    pub vertices: &'a [Point],
    /// Its triangles, as indices into [`Mesh::vertices`].
    pub triangles: &'a [[u32; 3]],
}

impl Meshes {
    /// Number of meshes (= polygons).
    pub fn len(&self) -> usize {
        self.point_starts.len().saturating_sub(1)
    }

    /// Whether there is no mesh.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Mesh `i`; `None` past the last.
    pub fn mesh(&self, i: usize) -> Option<Mesh<'_>> {
        (i < self.len()).then(|| self.mesh_at(i))
    }

    /// Mesh `i`, which exists.
    fn mesh_at(&self, i: usize) -> Mesh<'_> {
        Mesh {
            vertices: &self.points
                [self.point_starts[i] as usize..self.point_starts[i + 1] as usize],
            triangles: &self.triangles
                [self.triangle_starts[i] as usize..self.triangle_starts[i + 1] as usize],
        }
    }

    /// The meshes in polygon order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Mesh<'_>> + '_ {
        (0..self.len()).map(|i| self.mesh_at(i))
    }
}

impl Outlines {
    /// The triangle mesh of each polygon ([`Meshes`]).
    pub fn meshes(&self) -> Meshes {
        let mut t = Triangulated::default();
        let mut out = Meshes {
            point_starts: vec![0],
            triangle_starts: vec![0],
            ..Meshes::default()
        };
        for poly in self.polygons() {
            triangulate(poly, &mut t, true);
            out.points.extend_from_slice(&t.verts);
            out.triangles.extend_from_slice(&t.tris);
            out.point_starts.push(out.points.len() as u32);
            out.triangle_starts.push(out.triangles.len() as u32);
        }
        out
    }
}
