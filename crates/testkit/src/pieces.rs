//! Invariants of the piece modes, and the independent counts they are checked against.

use crate::check::CheckError;
use crate::rasterize;
use crate::reference::components;
use std::collections::HashMap;
use tilepoly::{signed_area2, Connectivity, Grid, Outlines, Pieces, Point};

macro_rules! ensure {
    ($cond:expr, $($arg:tt)*) => {
        if !$cond {
            return Err(CheckError(format!($($arg)*)));
        }
    };
}

/// What kind of pieces are being checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PieceKind {
    /// Triangles: count `n + 2h − 2 − 2t` per polygon.
    Triangles,
    /// Convex pieces of at most this many vertices.
    Convex(usize),
    /// Axis-aligned rectangles.
    Rects,
}

/// `(b − a) × (c − b)`: positive for a left turn (solid on the left).
pub(crate) fn turn(a: Point, b: Point, c: Point) -> i64 {
    (b.x as i64 - a.x as i64) * (c.y as i64 - b.y as i64)
        - (b.y as i64 - a.y as i64) * (c.x as i64 - b.x as i64)
}

/// Per polygon: (vertices counting pinches twice, holes, pinch points).
pub fn polygon_counts(out: &Outlines) -> Vec<(usize, usize, usize)> {
    out.polygons()
        .map(|p| {
            let mut seen: HashMap<Point, usize> = HashMap::new();
            let mut n = 0;
            for ring in p.rings() {
                n += ring.len();
                for &q in ring {
                    *seen.entry(q).or_default() += 1;
                }
            }
            let t = seen.values().filter(|&&c| c == 2).count();
            (n, p.holes().count(), t)
        })
        .collect()
}

/// Concave vertices of all rings: lattice points with three solid cells
/// around them (a pinch point, two diagonal solid cells, is two convex
/// corners; in 8-connectivity its ring turns right there all the same).
pub fn concave_vertices(grid: &Grid, out: &Outlines) -> usize {
    out.rings()
        .flat_map(|r| r.iter())
        .filter(|p| {
            let (x, y) = (p.x as i64, p.y as i64);
            let around = [(x - 1, y - 1), (x, y - 1), (x - 1, y), (x, y)];
            around
                .iter()
                .filter(|&&(cx, cy)| grid.get_i(cx, cy))
                .count()
                == 3
        })
        .count()
}

/// Whether convex `a` and `b` (counterclockwise, solid left) have disjoint
/// interiors: some edge of one has the other entirely on its outer closed side.
pub fn interiors_disjoint(a: &[Point], b: &[Point]) -> bool {
    let separated = |p: &[Point], q: &[Point]| {
        (0..p.len()).any(|i| {
            let (s, e) = (p[i], p[(i + 1) % p.len()]);
            q.iter().all(|&v| turn(s, e, v) <= 0)
        })
    };
    separated(a, b) || separated(b, a)
}

/// Checks `pieces` of `grid` (traced with `conn`, outlines `out`): each
/// piece positive, canonical and of its kind (convex within the cap, a
/// triangle, an axis-aligned rectangle); triangles constrained Delaunay; canonical order; rasterising gives
/// exactly the solid cells; the areas sum to the solid cell count; the
/// per-polygon triangle count; and, if `pairwise`, every two pieces have
/// disjoint interiors.
///
/// # Errors
///
/// The first invariant that fails.
pub fn check_pieces(
    grid: &Grid,
    conn: Connectivity,
    out: &Outlines,
    pieces: &Pieces,
    kind: PieceKind,
    pairwise: bool,
) -> Result<(), CheckError> {
    let (w, h) = (grid.width(), grid.height());
    let mut area = 0i128;
    let mut prev: Option<(i32, i32)> = None;
    for (k, p) in pieces.pieces().enumerate() {
        let n = p.len();
        ensure!(n >= 3, "piece {k} has {n} vertices");
        let a2 = signed_area2(p);
        ensure!(a2 > 0, "piece {k} has signed area {a2}/2: {p:?}");
        area += a2;
        let min = p.iter().map(|q| q.yx()).min().unwrap();
        ensure!(
            p[0].yx() == min,
            "piece {k} does not start at its smallest vertex"
        );
        ensure!(prev.is_none_or(|q| q <= min), "piece {k} out of order");
        prev = Some(min);
        for i in 0..n {
            ensure!(
                turn(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) > 0,
                "piece {k} not strictly convex at {:?}: {p:?}",
                p[i]
            );
        }
        match kind {
            PieceKind::Triangles => ensure!(n == 3, "piece {k} is not a triangle"),
            PieceKind::Convex(cap) => ensure!(n <= cap, "piece {k} has {n} > {cap} vertices"),
            PieceKind::Rects => ensure!(
                n == 4 && (0..4).all(|i| p[i].x == p[(i + 1) % 4].x || p[i].y == p[(i + 1) % 4].y),
                "piece {k} is not an axis-aligned rectangle: {p:?}"
            ),
        }
    }
    ensure!(
        area == 2 * grid.count_solid() as i128,
        "pieces' area {}/2 != {} solid cells",
        area,
        grid.count_solid()
    );
    let wind = rasterize(w, h, pieces.pieces());
    for y in 0..h {
        for x in 0..w {
            let want = grid.get(x, y) as i32;
            ensure!(
                wind[(y * w + x) as usize] == want,
                "cell ({x}, {y}) covered {} times, solid {want}",
                wind[(y * w + x) as usize]
            );
        }
    }
    if kind == PieceKind::Triangles {
        // Constrained Delaunay: across every interior edge, the far vertex is
        // not strictly inside the circumcircle (exact, in i128).
        let mut far: HashMap<(Point, Point), Point> = HashMap::new();
        for p in pieces.pieces() {
            for k in 0..3 {
                far.insert((p[k], p[(k + 1) % 3]), p[(k + 2) % 3]);
            }
        }
        for (&(a, b), &c) in &far {
            if let Some(&d) = far.get(&(b, a)) {
                let m = |p: Point| {
                    let (x, y) = (p.x as i128 - d.x as i128, p.y as i128 - d.y as i128);
                    (x, y, x * x + y * y)
                };
                let (r0, r1, r2) = (m(a), m(b), m(c));
                let det = r0.0 * (r1.1 * r2.2 - r1.2 * r2.1) - r0.1 * (r1.0 * r2.2 - r1.2 * r2.0)
                    + r0.2 * (r1.0 * r2.1 - r1.1 * r2.0);
                ensure!(
                    det <= 0,
                    "not Delaunay: {d:?} inside the circumcircle of {a:?} {b:?} {c:?}"
                );
            }
        }
        // Group triangles by the component of the cell holding their centroid.
        let label = components(grid, conn);
        let counts = polygon_counts(out);
        // Polygon index of each component: its first cell in raster order is
        // its polygon's first vertex (polygons are sorted by that).
        let mut poly_of: HashMap<u32, usize> = HashMap::new();
        for (i, poly) in out.polygons().enumerate() {
            let q = poly.outer()[0];
            poly_of.insert(label[(q.y as u32 * w + q.x as u32) as usize], i);
        }
        let mut got = vec![0usize; counts.len()];
        for p in pieces.pieces() {
            let sx: i64 = p.iter().map(|q| q.x as i64).sum();
            let sy: i64 = p.iter().map(|q| q.y as i64).sum();
            let (cx, cy) = (sx.div_euclid(3) as u32, sy.div_euclid(3) as u32);
            let l = label[(cy * w + cx) as usize];
            got[poly_of[&l]] += 1;
        }
        for (i, (&(n, holes, t), &g)) in counts.iter().zip(&got).enumerate() {
            let want = n + 2 * holes - 2 - 2 * t;
            ensure!(
                g == want,
                "polygon {i}: {g} triangles, formula n + 2h − 2 − 2t = {want}"
            );
        }
    }
    if pairwise {
        let all: Vec<&[Point]> = pieces.pieces().collect();
        for i in 0..all.len() {
            for j in i + 1..all.len() {
                ensure!(
                    interiors_disjoint(all[i], all[j]),
                    "pieces {i} and {j} overlap: {:?} {:?}",
                    all[i],
                    all[j]
                );
            }
        }
    }
    Ok(())
}

/// The minimum number of rectangles partitioning the solid cells, by
/// exhaustive search (small grids only): the first uncovered cell in raster
/// order is some rectangle's top-left corner; try every one.
pub fn brute_min_rects(grid: &Grid) -> usize {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    fn go(grid: &Grid, w: usize, h: usize, cov: &mut [bool], best: &mut usize, used: usize) {
        if used >= *best {
            return;
        }
        let Some(i) = (0..w * h).find(|&i| !cov[i] && grid.get((i % w) as u32, (i / w) as u32))
        else {
            *best = used;
            return;
        };
        let (x0, y0) = (i % w, i / w);
        let mut xmax = w;
        for y1 in y0..h {
            if !grid.get(x0 as u32, y1 as u32) || cov[y1 * w + x0] {
                break;
            }
            let mut x1 = x0;
            while x1 < xmax && grid.get(x1 as u32, y1 as u32) && !cov[y1 * w + x1] {
                x1 += 1;
            }
            xmax = x1;
            for x2 in (x0 + 1..=xmax).rev() {
                let mark = |cov: &mut [bool], v: bool| {
                    for y in y0..=y1 {
                        for x in x0..x2 {
                            cov[y * w + x] = v;
                        }
                    }
                };
                mark(cov, true);
                go(grid, w, h, cov, best, used + 1);
                mark(cov, false);
            }
        }
    }
    let mut best = usize::MAX;
    go(grid, w, h, &mut vec![false; w * h], &mut best, 0);
    if best == usize::MAX {
        0
    } else {
        best
    }
}

/// Every piece mode of `grid` (outlines `out`, traced with `conn`) checked:
/// triangles (count formula), convex pieces under caps 3, 4 and 8 (never
/// more than the triangles), and rectangles (count `R − L − (H − t) + 1`
/// summed over polygons; on grids of at most 36 cells, equal to the
/// exhaustive minimum). `pairwise` adds the all-pairs overlap test.
///
/// # Errors
///
/// The first invariant that fails, naming the mode.
pub fn check_piece_modes(
    grid: &Grid,
    conn: Connectivity,
    out: &Outlines,
    pairwise: bool,
) -> Result<(), CheckError> {
    use tilepoly::internals::{hertel_mehlhorn, rects_with_stats};
    use tilepoly::{build, BuildOptions, Geometry, Mode};
    fn tag(mode: String) -> impl Fn(CheckError) -> CheckError {
        move |e| CheckError(format!("{mode}: {e}"))
    }
    let pieces = |mode: Mode, cap: usize| -> Result<Pieces, CheckError> {
        let opts = BuildOptions::default()
            .with_mode(mode)
            .with_connectivity(conn)
            .with_max_vertices(cap);
        match build(grid, &opts) {
            Geometry::Pieces(p) if p.mode() == mode && p.connectivity() == conn => Ok(p),
            other => Err(CheckError(format!(
                "{mode}: build gave {:?} pieces",
                other.mode()
            ))),
        }
    };
    ensure!(
        out.connectivity() == conn && (out.width(), out.height()) == (grid.width(), grid.height()),
        "the outlines were not traced from this grid with {conn:?}"
    );
    let tris = pieces(Mode::Triangles, 8)?;
    check_pieces(grid, conn, out, &tris, PieceKind::Triangles, pairwise)
        .map_err(tag("triangles".into()))?;
    for cap in [3, 4, 8] {
        let c = pieces(Mode::Convex, cap)?;
        check_pieces(grid, conn, out, &c, PieceKind::Convex(cap), pairwise)
            .map_err(tag(format!("convex cap {cap}")))?;
        let (hm, rects_n) = (
            hertel_mehlhorn(grid, conn, cap),
            pieces(Mode::Rects, 8)?.num_pieces(),
        );
        check_pieces(grid, conn, out, &hm, PieceKind::Convex(cap), pairwise)
            .map_err(tag(format!("hertel-mehlhorn cap {cap}")))?;
        // With a cap of 4 or more, never more pieces than the fewest
        // rectangles; below, exactly Hertel–Mehlhorn.
        let best = if cap >= 4 { rects_n } else { hm.num_pieces() };
        ensure!(
            c.num_pieces() <= best,
            "convex cap {cap}: {} pieces, more than {best} ({})",
            c.num_pieces(),
            if cap >= 4 {
                "rects"
            } else {
                "Hertel–Mehlhorn"
            }
        );
        ensure!(
            c.num_pieces() <= tris.num_pieces(),
            "convex cap {cap}: {} pieces, more than {} triangles",
            c.num_pieces(),
            tris.num_pieces()
        );
    }
    // Slabs: rectangles, as many as greedy row merging (the same runs merged
    // down), and floor-safe: no two share a vertical edge, so no seam ends on
    // a floor.
    let slabs = pieces(Mode::Slabs, 8)?;
    check_pieces(grid, conn, out, &slabs, PieceKind::Rects, pairwise)
        .map_err(tag("slabs".into()))?;
    ensure!(
        slabs.num_pieces() == crate::greedy_rows(grid),
        "slabs: {} pieces, greedy rows make {}",
        slabs.num_pieces(),
        crate::greedy_rows(grid)
    );
    check_floor_safe(&slabs).map_err(tag("slabs".into()))?;
    let (r, stats) = rects_with_stats(grid, conn);
    check_pieces(grid, conn, out, &r, PieceKind::Rects, pairwise).map_err(tag("rects".into()))?;
    let counts = polygon_counts(out);
    let holes: usize = counts.iter().map(|c| c.1).sum();
    let pinches: usize = counts.iter().map(|c| c.2).sum();
    let concave = concave_vertices(grid, out);
    ensure!(
        stats.concave == concave,
        "rects: {} concave vertices, counted {concave}",
        stats.concave
    );
    let formula = concave + pinches + counts.len() - stats.chosen - holes;
    ensure!(
        r.num_pieces() == formula,
        "rects: {} rectangles, formula R − L − (H − t) + 1 summed = {formula} (R {concave}, L {}, H {holes}, t {pinches}, polygons {})",
        r.num_pieces(),
        stats.chosen,
        counts.len()
    );
    if grid.width() as u64 * grid.height() as u64 <= 36 {
        let best = brute_min_rects(grid);
        ensure!(
            r.num_pieces() == best,
            "rects: {} rectangles, the minimum is {best}",
            r.num_pieces()
        );
    }
    Ok(())
}

/// Checks that no two rectangles of `pieces` share a vertical edge of
/// positive length: then every seam is horizontal, and none ends on a floor.
///
/// # Errors
///
/// The first two rectangles that do.
pub fn check_floor_safe(pieces: &Pieces) -> Result<(), CheckError> {
    // Vertical edges (x, y0, y1, left side?) of every rectangle, sorted by x then y.
    let mut edges: Vec<(i32, i32, i32, bool, usize)> = Vec::new();
    for (k, p) in pieces.pieces().enumerate() {
        let (x0, y0, x1, y1) = (p[0].x, p[0].y, p[2].x, p[2].y);
        edges.push((x0, y0, y1, true, k));
        edges.push((x1, y0, y1, false, k));
    }
    edges.sort_unstable();
    for (i, a) in edges.iter().enumerate() {
        for b in edges[i + 1..]
            .iter()
            .take_while(|b| b.0 == a.0 && b.1 < a.2)
        {
            // Same line, overlapping spans: a left side against a right side is a seam.
            ensure!(
                a.3 == b.3,
                "pieces {} and {} share a vertical edge at x = {}",
                a.4,
                b.4,
                a.0
            );
        }
    }
    Ok(())
}
