//! Tile shapes (slopes, half tiles) unioned with full tiles: picture tests,
//! flips, and a property test against an independent point-sampling check
//! (docs/shapes.md).

use proptest::prelude::*;
use tilepoly::{
    build_shaped, shaped_outlines, signed_area2, BuildOptions, BuiltinShape, Connectivity, Corner,
    Geometry, Grid, Mode, OutlineOptions, Outlines, Point, ShapedGrid, TileShape, SUBTILE,
};

const U: i64 = SUBTILE as i64;

/// A shaped map from a picture: `#` full, `.` empty, other characters the
/// shapes of `legend`.
fn map(picture: &str, legend: &[(char, BuiltinShape)]) -> ShapedGrid {
    let rows: Vec<&str> = picture
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let (w, h) = (rows[0].len() as u32, rows.len() as u32);
    let mut m = ShapedGrid::new(Grid::new(w, h).unwrap()).unwrap();
    for (y, row) in rows.iter().enumerate() {
        for (x, c) in row.chars().enumerate() {
            let shape = match c {
                '#' => Some(BuiltinShape::Full),
                '.' => None,
                c => Some(legend.iter().find(|l| l.0 == c).expect("in the legend").1),
            };
            if let Some(s) = shape {
                m.add(x as u32, y as u32, &s.shape()).unwrap();
            }
        }
    }
    m
}

/// The rings in half tiles, as (x, y) pairs; every point must be on that lattice.
fn halves(out: &Outlines) -> Vec<Vec<(i64, i64)>> {
    assert_eq!(out.unit(), SUBTILE as u32);
    let h = U / 2;
    out.rings()
        .map(|r| {
            r.iter()
                .map(|p| {
                    assert!(
                        p.x as i64 % h == 0 && p.y as i64 % h == 0,
                        "{p:?} on the half lattice"
                    );
                    (p.x as i64 / h, p.y as i64 / h)
                })
                .collect()
        })
        .collect()
}

use BuiltinShape as B;
use Corner::*;

fn four() -> OutlineOptions {
    OutlineOptions::default()
}

#[test]
fn a_45_degree_hill_is_one_polygon_with_two_diagonals() {
    // /\ on a floor: slope up to the right, then down to the right.
    let m = map(
        "
        .ab.
        ####",
        &[
            ('a', B::Slope45(BottomRight)),
            ('b', B::Slope45(BottomLeft)),
        ],
    );
    let out = shaped_outlines(&m, &four());
    assert_eq!(out.num_polygons(), 1);
    // In half tiles: the peak (4, 0), down the right slope, along the floor, up the left one.
    assert_eq!(
        halves(&out),
        [vec![(4, 0), (6, 2), (8, 2), (8, 4), (0, 4), (0, 2), (2, 2)]]
    );
}

#[test]
fn a_22_degree_slope_pair_meets_full_tiles_without_a_vertex_between_them() {
    // low then high, rising right, then a full tile: one straight slope of 1:2.
    let m = map(
        "
        .lh#
        ####",
        &[
            ('l', B::Slope22Low(BottomRight)),
            ('h', B::Slope22High(BottomRight)),
        ],
    );
    let out = shaped_outlines(&m, &four());
    // The two halves' hypotenuses are collinear: no vertex where they meet.
    assert_eq!(
        halves(&out),
        [vec![(6, 0), (8, 0), (8, 4), (0, 4), (0, 2), (2, 2)]]
    );
}

#[test]
fn ceiling_slopes_and_half_tiles() {
    let m = map(
        "
        ####
        c..d
        t..b",
        &[
            ('c', B::Slope45(TopLeft)),
            ('d', B::Slope45(TopRight)),
            ('t', B::HalfTop),
            ('b', B::HalfBottom),
        ],
    );
    let out = shaped_outlines(&m, &four());
    // The ceiling with its two slopes; the half-top tile touches the
    // left slope's tip at a point only: a polygon of its own (OGC).
    let rings = halves(&out);
    assert_eq!(rings.len(), 3, "{rings:?}");
    assert_eq!(rings[0], [(0, 0), (8, 0), (8, 4), (6, 2), (2, 2), (0, 4)]);
    assert_eq!(rings[1], [(0, 4), (2, 4), (2, 5), (0, 5)]);
    assert_eq!(rings[2], [(6, 5), (8, 5), (8, 6), (6, 6)]);
}

#[test]
fn a_slope_inside_a_hole_is_an_island_and_a_slope_on_its_rim_changes_the_hole() {
    let m = map(
        "
        #####
        #...#
        #.s.#
        #..r#
        #####",
        &[
            ('s', B::Slope45(BottomRight)),
            ('r', B::Slope45(BottomRight)),
        ],
    );
    let out = shaped_outlines(&m, &four());
    assert_eq!(out.num_polygons(), 2, "the frame and the island");
    let frame = out.polygon(0).unwrap();
    assert_eq!(frame.holes().count(), 1);
    // The hole lost the triangle of `r` in its bottom-right corner.
    let hole: Vec<(i64, i64)> = frame
        .holes()
        .next()
        .unwrap()
        .iter()
        .map(|p| (p.x as i64 * 2 / U, p.y as i64 * 2 / U))
        .collect();
    assert_eq!(hole, [(2, 2), (2, 8), (6, 8), (8, 6), (8, 2)]);
    assert_eq!(
        out.polygon(1).unwrap().area(),
        U * U / 2,
        "the island is half a tile"
    );
}

#[test]
fn two_holes_from_one_point_where_the_first_one_is_witnessed_by_the_second() {
    // Both holes start at (2, 1); the ray to the left from the first one's
    // first vertex meets the second hole first, a ring met after it: the
    // sweep finds its polygon by following the witnesses after the rings.
    let m = map(
        "
        .###
        #lr#
        .###",
        &[('l', B::Slope22Low(TopLeft)), ('r', B::Slope45(BottomLeft))],
    );
    let out = shaped_outlines(&m, &four());
    let general = tilepoly::internals::shaped_outlines_general(&m, &four());
    assert_eq!(out, general);
    assert_eq!(same_three_ways(&m, Connectivity::Four, &general), Ok(()));
    assert_eq!(out.num_polygons(), 1);
    let halves = |r: &[Point]| -> Vec<(i64, i64)> {
        r.iter()
            .map(|p| (p.x as i64 * 2 / U, p.y as i64 * 2 / U))
            .collect()
    };
    let frame = out.polygon(0).unwrap();
    let holes: Vec<Vec<(i64, i64)>> = frame.holes().map(halves).collect();
    assert_eq!(
        holes,
        [
            vec![(4, 2), (2, 3), (2, 4), (4, 4)],
            vec![(4, 2), (6, 4), (6, 2)],
        ]
    );
}

#[test]
fn shapes_touching_at_a_point_are_separate_polygons_in_either_connectivity() {
    let m = map(
        "
        a.
        .b",
        &[('a', B::Slope45(BottomRight)), ('b', B::Slope45(TopLeft))],
    );
    for conn in [Connectivity::Four, Connectivity::Eight] {
        let out = shaped_outlines(&m, &four().with_connectivity(conn));
        assert_eq!(
            halves(&out),
            [vec![(2, 0), (2, 2), (0, 2)], vec![(2, 2), (4, 2), (2, 4)]]
        );
    }
}

#[test]
fn flips_follow_tiled() {
    // Horizontal mirrors x, vertical mirrors y, diagonal swaps x and y first.
    let br = B::Slope45(BottomRight).shape();
    assert_eq!(
        br.flipped(true, false, false),
        B::Slope45(BottomLeft).shape()
    );
    assert_eq!(br.flipped(false, true, false), B::Slope45(TopRight).shape());
    assert_eq!(br.flipped(true, true, false), B::Slope45(TopLeft).shape());
    // 90° clockwise is diagonal + horizontal: bottom-right goes to bottom-left.
    assert_eq!(
        br.flipped(true, false, true),
        B::Slope45(BottomLeft).shape()
    );
    assert_eq!(
        B::HalfTop.shape().flipped(true, false, true),
        B::HalfRight.shape()
    );
    assert_eq!(
        B::HalfTop.shape().flipped(false, false, true),
        B::HalfLeft.shape()
    );
    let low = B::Slope22Low(BottomRight).shape();
    assert_eq!(
        low.flipped(true, false, false),
        B::Slope22Low(BottomLeft).shape()
    );
    assert_eq!(
        low.flipped(true, true, false),
        B::Slope22Low(TopLeft).shape()
    );
    // Every shape under every flip: same area, inside its tile, and flipping
    // twice the same way gives it back.
    for b in B::ALL {
        let s = b.shape();
        for f in 0..8 {
            let (h, v, d) = (f & 1 != 0, f & 2 != 0, f & 4 != 0);
            let t = s.flipped(h, v, d);
            assert_eq!(t.area2(), s.area2(), "{b} flipped {f}");
            assert!(t
                .rings()
                .iter()
                .flatten()
                .all(|p| (0..=SUBTILE).contains(&p.x) && (0..=SUBTILE).contains(&p.y)));
            if !d {
                assert_eq!(t.flipped(h, v, false), s, "{b} flipped {f} twice");
            }
        }
        assert_eq!(b.name().parse::<BuiltinShape>(), Ok(b));
    }
}

#[test]
fn no_shape_is_exactly_the_plain_trace() {
    let grid = testkit::grid("##.\n.##\n");
    let m = ShapedGrid::new(grid.clone()).unwrap();
    let out = shaped_outlines(&m, &four());
    assert_eq!(out, tilepoly::outlines(&grid, &four()));
    assert_eq!(out.unit(), 1);
    // A full shape is a full cell.
    let mut m = ShapedGrid::new(Grid::new(3, 2).unwrap()).unwrap();
    for (x, y) in [(0, 0), (1, 0), (1, 1), (2, 1)] {
        m.add(x, y, &TileShape::full()).unwrap();
    }
    assert_eq!(
        shaped_outlines(&m, &four()),
        tilepoly::outlines(&grid, &four())
    );
}

#[test]
fn a_shaped_map_too_large_or_a_shape_too_far_is_refused() {
    assert!(ShapedGrid::new(Grid::new(16_001, 1).unwrap()).is_err());
    let far = Point::new(65 * SUBTILE, 0);
    assert!(TileShape::new(vec![vec![Point::new(0, 0), far, Point::new(0, 1)]]).is_err());
    let mut m = ShapedGrid::new(Grid::new(2, 2).unwrap()).unwrap();
    assert!(m.add(2, 0, &TileShape::full()).is_err());
    assert!("slope".parse::<BuiltinShape>().is_err());
}

// ---- the independent check -------------------------------------------------

/// Where `(px, py) / den` lies against one ring set (non-zero winding over
/// rings on the sub-tile lattice): `Some(inside)`, or `None` on an edge.
fn locate(rings: &[Vec<Point>], px: i128, py: i128, den: i128) -> Option<bool> {
    let mut wind = 0i32;
    for r in rings {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            let (ax, ay, bx, by) = (
                a.x as i128 * den,
                a.y as i128 * den,
                b.x as i128 * den,
                b.y as i128 * den,
            );
            let cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
            let within =
                px >= ax.min(bx) && px <= ax.max(bx) && py >= ay.min(by) && py <= ay.max(by);
            if cross == 0 && within {
                return None;
            }
            if ay <= py && by > py && cross > 0 {
                wind += 1;
            } else if by <= py && ay > py && cross < 0 {
                wind -= 1;
            }
        }
    }
    Some(wind != 0)
}

/// The shapes of a random map: one of the built-ins (or nothing) per cell.
fn random_map(w: u32, h: u32, cells: &[u8]) -> (ShapedGrid, Vec<Option<TileShape>>) {
    let mut m = ShapedGrid::new(Grid::new(w, h).unwrap()).unwrap();
    let mut shapes = Vec::new();
    for (i, &c) in cells.iter().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        // Half the cells empty, a quarter full, a quarter shaped.
        let s = match c % 8 {
            0..=3 => None,
            4 | 5 => Some(TileShape::full()),
            _ => Some(B::ALL[(c as usize / 8) % B::ALL.len()].shape()),
        };
        if let Some(s) = &s {
            m.add(x, y, s).unwrap();
        }
        shapes.push(s);
    }
    (m, shapes)
}

/// Checks `out` against the shapes cell by cell: the area is the sum of the
/// cells' shapes' areas (they do not overlap), and 8 × 8 sample points per
/// cell are solid in the output exactly where they are in their cell's shape.
/// Then the contract: outer rings positive, holes negative, no repeated or
/// collinear vertices, rings from their smallest vertex, canonical order.
fn check(w: u32, shapes: &[Option<TileShape>], out: &Outlines) -> Result<(), String> {
    let want: i128 = shapes.iter().flatten().map(TileShape::area2).sum();
    let got: i128 = out.rings().map(signed_area2).sum();
    if got != want {
        return Err(format!("area: {got} vs {want} (doubled)"));
    }
    let all: Vec<Vec<Point>> = out.rings().map(<[Point]>::to_vec).collect();
    let den = 16i128;
    for (i, s) in shapes.iter().enumerate() {
        let (cx, cy) = ((i as u32 % w) as i128, (i as u32 / w) as i128);
        for sy in 0..8 {
            for sx in 0..8 {
                let (fx, fy) = (
                    (2 * sx + 1) as i128 * U as i128,
                    (2 * sy + 1) as i128 * U as i128,
                );
                let local = match s {
                    None => Some(false),
                    Some(s) => locate(s.rings(), fx, fy, den),
                };
                let (px, py) = (cx * U as i128 * den + fx, cy * U as i128 * den + fy);
                let (Some(a), Some(b)) = (local, locate(&all, px, py, den)) else {
                    continue;
                };
                if a != b {
                    return Err(format!(
                        "cell ({cx}, {cy}) sample ({sx}, {sy}): shape {a}, output {b}"
                    ));
                }
            }
        }
    }
    let mut last = None;
    for (p, poly) in out.polygons().enumerate() {
        let occurs = |q: Point| poly.rings().flatten().filter(|&&v| v == q).count();
        for (k, r) in poly.rings().enumerate() {
            let a = signed_area2(r);
            if (k == 0) != (a > 0) {
                return Err(format!("polygon {p} ring {k}: area {a}"));
            }
            let n = r.len();
            for j in 0..n {
                let (a, b, c) = (r[j], r[(j + 1) % n], r[(j + 2) % n]);
                let cross = (b.x as i64 - a.x as i64) * (c.y as i64 - b.y as i64)
                    - (b.y as i64 - a.y as i64) * (c.x as i64 - b.x as i64);
                // Straight through only where rings of the polygon touch.
                if a == b || (cross == 0 && occurs(b) < 2) {
                    return Err(format!(
                        "polygon {p} ring {k}: {a:?} {b:?} {c:?} repeated or collinear"
                    ));
                }
            }
            if r.iter().any(|q| q.yx() < r[0].yx()) {
                return Err(format!(
                    "polygon {p} ring {k} does not start at its smallest vertex"
                ));
            }
        }
        let first = poly.outer()[0].yx();
        if last.is_some_and(|l| l > first) {
            return Err(format!("polygon {p} out of order"));
        }
        last = Some(first);
    }
    Ok(())
}

/// Pieces cover the same sample points as the outlines: each solid sample
/// strictly inside exactly one piece, each empty one in none.
fn check_pieces(
    w: u32,
    shapes: &[Option<TileShape>],
    g: &Geometry,
    cap: usize,
) -> Result<(), String> {
    let Geometry::Pieces(p) = g else {
        return Err("not pieces".into());
    };
    // On the sub-tile lattice whatever the geometry's own.
    let k = U as i32 / g.unit() as i32;
    let pieces: Vec<Vec<Point>> = p
        .pieces()
        .map(|r| r.iter().map(|q| Point::new(q.x * k, q.y * k)).collect())
        .collect();
    let want: i128 = shapes.iter().flatten().map(TileShape::area2).sum();
    let got: i128 = pieces.iter().map(|r| signed_area2(r)).sum();
    if got != want {
        return Err(format!("{}: area {got} vs {want}", p.mode()));
    }
    for piece in &pieces {
        let n = piece.len();
        if n < 3 || (p.mode() == Mode::Convex && n > cap) {
            return Err(format!("{}: a piece of {n} vertices", p.mode()));
        }
        for j in 0..n {
            let (a, b, c) = (piece[j], piece[(j + 1) % n], piece[(j + 2) % n]);
            let cross = (b.x as i64 - a.x as i64) * (c.y as i64 - b.y as i64)
                - (b.y as i64 - a.y as i64) * (c.x as i64 - b.x as i64);
            if cross < 0 {
                return Err(format!("{}: piece {piece:?} not convex", p.mode()));
            }
        }
    }
    let den = 16i128;
    for (i, s) in shapes.iter().enumerate() {
        let (cx, cy) = ((i as u32 % w) as i128, (i as u32 / w) as i128);
        for sy in 0..4 {
            for sx in 0..4 {
                let (fx, fy) = (
                    (4 * sx + 1) as i128 * U as i128,
                    (4 * sy + 3) as i128 * U as i128,
                );
                let local = match s {
                    None => Some(false),
                    Some(s) => locate(s.rings(), fx, fy, den),
                };
                let Some(solid) = local else { continue };
                let (px, py) = (cx * U as i128 * den + fx, cy * U as i128 * den + fy);
                let mut inside = 0;
                let mut edge = false;
                for piece in &pieces {
                    match locate(std::slice::from_ref(piece), px, py, den) {
                        Some(true) => inside += 1,
                        None => edge = true,
                        _ => {}
                    }
                }
                if !edge && inside != solid as i32 {
                    return Err(format!(
                        "{}: cell ({cx}, {cy}) sample in {inside} pieces, solid {solid}",
                        p.mode()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Every piece mode through [`check_pieces`], and bridged: one ring per
/// polygon of `out`, with its area, from its first vertex.
fn check_modes(
    w: u32,
    shapes: &[Option<TileShape>],
    m: &ShapedGrid,
    conn: Connectivity,
    out: &Outlines,
) -> Result<(), String> {
    let opts = BuildOptions::default().with_connectivity(conn);
    // Outlines mode takes the direct path; the piece modes' union (which
    // labels the polygons) must give the same rings.
    match build_shaped(m, &opts) {
        Geometry::Outlines(o) if o == *out => {}
        _ => return Err("outlines mode: not the rings of shaped_outlines".into()),
    }
    let labelled = tilepoly::internals::shaped_union(m, conn);
    if labelled != *out {
        return Err("the piece modes' union: not the rings of shaped_outlines".into());
    }
    for mode in [Mode::Triangles, Mode::Convex, Mode::Rects, Mode::Slabs] {
        check_pieces(
            w,
            shapes,
            &build_shaped(m, &opts.with_mode(mode)),
            opts.max_vertices,
        )?;
    }
    let Geometry::Bridged(b) = build_shaped(m, &opts.with_mode(Mode::Bridged)) else {
        return Err("bridged: not bridged rings".into());
    };
    if b.num_rings() != out.num_polygons() {
        return Err(format!(
            "bridged: {} rings for {} polygons",
            b.num_rings(),
            out.num_polygons()
        ));
    }
    for (ring, poly) in b.rings().zip(out.polygons()) {
        let want: i128 = poly.rings().map(signed_area2).sum();
        if signed_area2(ring) != want || ring[0] != poly.outer()[0] {
            return Err(format!(
                "bridged: ring from {:?} of area {} for polygon from {:?} of area {want}",
                ring[0],
                signed_area2(ring),
                poly.outer()[0]
            ));
        }
    }
    Ok(())
}

/// The one sweep (4-connectivity: it must take every such map, none left
/// to the splice) and the splice of the full cells' outlines both give
/// `general`, i_overlay's union.
fn same_three_ways(m: &ShapedGrid, conn: Connectivity, general: &Outlines) -> Result<(), String> {
    let spliced = tilepoly::internals::shaped_outlines_spliced(
        &mut tilepoly::Tracer::new(),
        m,
        &four().with_connectivity(conn),
    );
    if &spliced != general {
        return Err("the splice differs from the general union".into());
    }
    if conn == Connectivity::Four && m.num_shaped() > 0 {
        match tilepoly::internals::shaped_outlines_swept(m) {
            None => {
                return Err("the sweep left a map of cell-contained shapes to the splice".into())
            }
            Some(swept) if &swept != general => {
                return Err(format!("the sweep differs: {swept:?}\nagainst {general:?}"))
            }
            Some(_) => {}
        }
        if tilepoly::internals::shaped_outlines_swept_afresh(m).as_ref() != Some(general) {
            return Err("the sweep without its remembered plans differs".into());
        }
    }
    Ok(())
}

thread_local! {
    static REUSED: std::cell::RefCell<tilepoly::Tracer> = std::cell::RefCell::new(tilepoly::Tracer::new());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_shapes_union_exactly(w in 1u32..13, h in 1u32..13, seed in proptest::collection::vec(any::<u8>(), 169), eight in any::<bool>()) {
        let cells: Vec<u8> = seed.iter().copied().cycle().take((w * h) as usize).collect();
        let (m, shapes) = random_map(w, h, &cells);
        let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
        let out = shaped_outlines(&m, &four().with_connectivity(conn));
        if m.num_shaped() > 0 {
            prop_assert_eq!(check(w, &shapes, &out), Ok(()));
        }
        // A tracer kept from case to case (whose sweep keeps its plans
        // while the palette stays the same) gives what a fresh one gives,
        // by the sweep where a fresh one takes it.
        let reused = REUSED.with(|t| t.borrow_mut().shaped_outlines(&m, &four().with_connectivity(conn)));
        prop_assert_eq!(&reused, &out);
        if !eight && m.num_shaped() > 0 {
            let swept = REUSED.with(|t| tilepoly::internals::shaped_outlines_swept_by(&mut t.borrow_mut(), &m));
            prop_assert_eq!(swept.as_ref(), Some(&out));
        }
        // Cell by cell and through i_overlay over everything: the same rings.
        let general = tilepoly::internals::shaped_outlines_general(&m, &four().with_connectivity(conn));
        prop_assert_eq!(&out, &general);
        prop_assert_eq!(same_three_ways(&m, conn, &general), Ok(()));
        prop_assert_eq!(check_modes(w, &shapes, &m, conn, &out), Ok(()));
    }
}

#[test]
fn a_quadrilateral_that_is_not_a_rectangle_is_triangulated_inside_itself() {
    // A 45° slope beside the low half of a 1:2 slope: four vertices, one reflex.
    let m = map(
        "ab",
        &[
            ('a', B::Slope45(BottomRight)),
            ('b', B::Slope22Low(BottomLeft)),
        ],
    );
    let shapes = vec![
        Some(B::Slope45(BottomRight).shape()),
        Some(B::Slope22Low(BottomLeft).shape()),
    ];
    assert_eq!(shaped_outlines(&m, &four()).ring(0).unwrap().len(), 4);
    for mode in [Mode::Triangles, Mode::Convex] {
        let g = build_shaped(&m, &BuildOptions::default().with_mode(mode));
        assert_eq!(check_pieces(2, &shapes, &g, 8), Ok(()));
    }
}

#[test]
fn bridged_keeps_the_pinches_of_8_connected_whole_cells() {
    // A diamond of four cells around a hole (one ring through four pinches),
    // and a slope elsewhere so that the map is shaped.
    let m = map(
        "
        s....
        ..#..
        .#.#.
        ..#..",
        &[('s', B::Slope45(BottomLeft))],
    );
    let opts = BuildOptions::default()
        .with_connectivity(Connectivity::Eight)
        .with_mode(Mode::Bridged);
    let Geometry::Bridged(b) = build_shaped(&m, &opts) else {
        unreachable!()
    };
    assert_eq!(b.num_rings(), 2);
    let ring = b.ring(1).unwrap();
    assert_eq!(signed_area2(ring), 2 * 4 * (U as i128) * (U as i128));
}

#[test]
fn every_shape_meets_a_full_tile_on_each_side_and_every_other_shape() {
    // A shape and a full tile beside it are one polygon exactly when the
    // shape lies along their shared side for some length, else two; the
    // area is always the sum. The same for two shapes side by side.
    let u = SUBTILE;
    // How much of side `s` (0 left, 1 right, 2 top, 3 bottom) a shape covers.
    let along = |t: &TileShape, s: usize| -> i64 {
        let mut len = 0;
        for r in t.rings() {
            for i in 0..r.len() {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                let on = match s {
                    0 => a.x == 0 && b.x == 0,
                    1 => a.x == u && b.x == u,
                    2 => a.y == 0 && b.y == 0,
                    _ => a.y == u && b.y == u,
                };
                if on {
                    len += ((b.x - a.x).abs() + (b.y - a.y).abs()) as i64;
                }
            }
        }
        len
    };
    let partial: Vec<BuiltinShape> = BuiltinShape::ALL
        .into_iter()
        .filter(|b| *b != B::Full)
        .collect();
    // (neighbour offset, the shape's side facing it, the neighbour's side facing back)
    let beside = [
        ((-1i32, 0i32), 0usize, 1usize),
        ((1, 0), 1, 0),
        ((0, -1), 2, 3),
        ((0, 1), 3, 2),
    ];
    for &a in &partial {
        let sa = a.shape();
        for &((dx, dy), side, back) in &beside {
            for other in std::iter::once(B::Full).chain(partial.iter().copied()) {
                let so = other.shape();
                let mut m = ShapedGrid::new(Grid::new(3, 3).unwrap()).unwrap();
                m.add(1, 1, &sa).unwrap();
                m.add((1 + dx) as u32, (1 + dy) as u32, &so).unwrap();
                for conn in [Connectivity::Four, Connectivity::Eight] {
                    let out = shaped_outlines(&m, &four().with_connectivity(conn));
                    let area: i128 = out.rings().map(signed_area2).sum();
                    assert_eq!(area, sa.area2() + so.area2(), "{a} beside {other}");
                    // They share a stretch of side where both cover it.
                    let lo_a = along(&sa, side);
                    let lo_b = along(&so, back);
                    let overlap = shared(&sa, side, &so, back);
                    let want = if lo_a > 0 && lo_b > 0 && overlap > 0 {
                        1
                    } else {
                        2
                    };
                    assert_eq!(
                        out.num_polygons(),
                        want,
                        "{a} at ({dx}, {dy}) of {other}, {conn:?}"
                    );
                }
            }
        }
    }
}

/// The length of side `s` of shape `a` that side `t` of shape `b` also covers.
fn shared(a: &TileShape, s: usize, b: &TileShape, t: usize) -> i64 {
    let u = SUBTILE;
    let spans = |sh: &TileShape, s: usize| -> Vec<(i32, i32)> {
        let mut v = Vec::new();
        for r in sh.rings() {
            for i in 0..r.len() {
                let (p, q) = (r[i], r[(i + 1) % r.len()]);
                let span = match s {
                    0 if p.x == 0 && q.x == 0 => Some((p.y, q.y)),
                    1 if p.x == u && q.x == u => Some((p.y, q.y)),
                    2 if p.y == 0 && q.y == 0 => Some((p.x, q.x)),
                    3 if p.y == u && q.y == u => Some((p.x, q.x)),
                    _ => None,
                };
                if let Some((m, n)) = span {
                    v.push((m.min(n), m.max(n)));
                }
            }
        }
        v
    };
    let mut len = 0i64;
    for (a0, a1) in spans(a, s) {
        for (b0, b1) in spans(b, t) {
            len += (a1.min(b1) - a0.max(b0)).max(0) as i64;
        }
    }
    len
}

/// A map of random triangles (one or two per cell), each within its own
/// cell, with corners on a quarter-tile grid (so they touch cell sides and
/// corners, and each other, at points and along stretches), a quarter of
/// the cells full; two in a cell only with `pairs`.
fn random_triangles(
    w: u32,
    h: u32,
    cells: &[u8],
    pairs: bool,
) -> (ShapedGrid, Vec<Option<TileShape>>) {
    let mut m = ShapedGrid::new(Grid::new(w, h).unwrap()).unwrap();
    let mut shapes = Vec::new();
    let q = SUBTILE / 4;
    for (i, c) in cells.chunks(7).enumerate().take((w * h) as usize) {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let pt = |b: u8| Point::new((b % 5) as i32 * q, (b / 5 % 5) as i32 * q);
        let tri = |c: &[u8]| {
            let (a, b, d) = (pt(c[0]), pt(c[1]), pt(c[2]));
            let cross =
                (b.x - a.x) as i64 * (d.y - a.y) as i64 - (b.y - a.y) as i64 * (d.x - a.x) as i64;
            (cross != 0).then(|| vec![a, b, d])
        };
        let s = match c[0] % 4 {
            0 => None,
            1 => Some(TileShape::full()),
            // One triangle, or two (overlapping, touching or apart: a tile
            // with two collision objects).
            k => {
                let rings: Vec<Vec<Point>> =
                    [tri(&c[1..4]), tri(&c[4..7]).filter(|_| pairs && k == 3)]
                        .into_iter()
                        .flatten()
                        .collect();
                (!rings.is_empty()).then(|| TileShape::new(rings).unwrap())
            }
        };
        if let Some(s) = &s {
            m.add(x, y, s).unwrap();
        }
        shapes.push(s);
    }
    (m, shapes)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Shapes other than the built-ins (a Tiled tile's collision polygon):
    /// vertices in the middle of a cell's side, touching a full cell's side
    /// at a point, meeting a neighbour's shape at a point; the same rings as
    /// the i_overlay union, and every mode through the checks.
    #[test]
    fn random_triangles_union_exactly(w in 1u32..11, h in 1u32..11, seed in proptest::collection::vec(any::<u8>(), 700), eight in any::<bool>(), pairs in any::<bool>()) {
        let (m, shapes) = random_triangles(w, h, &seed, pairs);
        let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
        let out = shaped_outlines(&m, &four().with_connectivity(conn));
        let general = tilepoly::internals::shaped_outlines_general(&m, &four().with_connectivity(conn));
        prop_assert_eq!(&out, &general);
        prop_assert_eq!(same_three_ways(&m, conn, &general), Ok(()));
        // (The area checks sum the rings: only without overlapping pairs.)
        if m.num_shaped() == 0 || shapes.iter().flatten().any(|s| s.rings().len() > 1) {
            return Ok(());
        }
        prop_assert_eq!(check(w, &shapes, &out), Ok(()));
        prop_assert_eq!(check_modes(w, &shapes, &m, conn, &out), Ok(()));
    }
}

#[test]
fn a_tracer_reused_across_shaped_maps_of_other_sizes_traces_each_as_a_fresh_one() {
    // Its union keeps its buffers between traces: a large map, a small one,
    // a map without shapes, the large one again, in both connectivities.
    let cells = |n: usize, seed: u8| -> Vec<u8> {
        (0..n)
            .map(|i| (i as u8).wrapping_mul(37).wrapping_add(seed) ^ (i / 7) as u8)
            .collect()
    };
    let (large, _) = random_map(40, 30, &cells(1200, 3));
    let (small, _) = random_map(5, 9, &cells(45, 11));
    let plain = ShapedGrid::new(testkit::grid("##.\n.##\n")).unwrap();
    // A slope on a block's outer ring, and a hole no shape meets (the union
    // keeps such rings whole, in a buffer of their own).
    let holed = map(
        "
        .....a
        ######
        ##..##
        ##..##
        ######
        ",
        &[('a', B::Slope45(BottomRight))],
    );
    assert!(large.num_shaped() > 0 && small.num_shaped() > 0);
    for conn in [Connectivity::Four, Connectivity::Eight] {
        let opts = four().with_connectivity(conn);
        let mut tracer = tilepoly::Tracer::new();
        for m in [&large, &holed, &small, &plain, &large, &holed, &small] {
            assert_eq!(tracer.shaped_outlines(m, &opts), shaped_outlines(m, &opts));
        }
    }
}
