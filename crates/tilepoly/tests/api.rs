//! Every public entry point of the core, called with mismatched and extreme
//! arguments: none may panic, and what `build` returns must agree with what
//! it was asked for (mode, connectivity, grid size) and cover exactly the
//! solid cells.

use proptest::prelude::*;
use tilepoly::{
    bridged, build, outlines, signed_area2, BuildOptions, Connectivity, Geometry, Grid, Mode,
    OutlineOptions, Point, Polygon, Tracer, Transform,
};

fn grid_strategy() -> impl Strategy<Value = Grid> {
    (0u32..20, 0u32..20, 0.0f64..1.0, any::<u64>()).prop_map(|(w, h, density, seed)| {
        let mut state = seed | 1;
        Grid::from_fn(w, h, |_, _| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 1000) as f64 / 1000.0 < density
        })
        .expect("small grid")
    })
}

fn mode_strategy() -> impl Strategy<Value = Mode> {
    prop::sample::select(Mode::ALL.to_vec())
}

fn connectivity_strategy() -> impl Strategy<Value = Connectivity> {
    prop::sample::select(vec![Connectivity::Four, Connectivity::Eight])
}

/// Vertex caps a caller might pass, sensible or not.
fn cap_strategy() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(1),
        Just(2),
        Just(3),
        Just(4),
        Just(8),
        Just(usize::MAX),
        0usize..64
    ]
}

/// Floats a caller might put into a transform, finite or not.
fn float_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-1.0),
        Just(1e308),
        Just(-1e308),
        Just(f64::INFINITY),
        Just(f64::NAN),
        Just(f64::MIN_POSITIVE),
        -1e6f64..1e6
    ]
}

fn transform_strategy() -> impl Strategy<Value = Transform> {
    (
        (float_strategy(), float_strategy()),
        (float_strategy(), float_strategy()),
        any::<bool>(),
        any::<bool>(),
        prop::option::of((
            prop_oneof![Just(i64::MIN), Just(i64::MAX), -100i64..100],
            prop_oneof![Just(i64::MIN), Just(i64::MAX), -100i64..100],
            prop_oneof![Just(u32::MAX), 0u32..100],
        )),
    )
        .prop_map(|((tw, th), (ox, oy), y_up, reverse, extent)| {
            let mut t = Transform::default()
                .with_tile_size(tw, th)
                .with_origin(ox, oy)
                .with_reverse(reverse);
            if y_up {
                t = t.with_y_up();
            }
            if let Some((x, y, h)) = extent {
                t = t.for_map((x, y), h);
            }
            t
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn build_agrees_with_its_options_and_covers_the_solid(
        grid in grid_strategy(),
        mode in mode_strategy(),
        connectivity in connectivity_strategy(),
        cap in cap_strategy(),
    ) {
        let opts = BuildOptions::default()
            .with_mode(mode)
            .with_connectivity(connectivity)
            .with_max_vertices(cap);
        let g = build(&grid, &opts);
        prop_assert_eq!(g.mode(), mode);
        prop_assert_eq!(g.connectivity(), connectivity);
        prop_assert_eq!(g.size(), (grid.width(), grid.height()));
        // Signed areas add up to the solid cells in every mode (holes negative).
        let area2: i128 = g.rings().map(signed_area2).sum();
        prop_assert_eq!(area2, 2 * grid.count_solid() as i128);
        let (shapes, _, vertices) = g.counts();
        prop_assert_eq!(g.shapes().count(), shapes);
        prop_assert_eq!(g.points().len(), vertices);
        if mode == Mode::Convex {
            let cap = cap.max(3);
            prop_assert!(g.rings().all(|r| r.len() <= cap));
        }
        // A reused tracer gives the same geometry.
        let mut tracer = Tracer::new();
        let _ = tracer.build(&Grid::from_fn(3, 3, |x, y| x == y).unwrap(), &opts);
        prop_assert_eq!(tracer.build(&grid, &opts), g);
    }

    #[test]
    fn world_conversion_never_panics(
        grid in grid_strategy(),
        mode in mode_strategy(),
        t in transform_strategy(),
        x in any::<i32>(),
        y in any::<i32>(),
    ) {
        let g = build(&grid, &BuildOptions::default().with_mode(mode));
        let world = g.to_world(&t);
        prop_assert_eq!(world.len(), g.rings().count());
        for (ring, lattice) in world.iter().zip(g.rings()) {
            prop_assert_eq!(ring.len(), lattice.len());
        }
        let p = Point::new(x, y);
        let _ = (t.apply(p), t.apply_f32(p), t.ring_order(&[p, p]).count());
        match t.apply_int(p) {
            Some([wx, wy]) => {
                prop_assert!(t.is_integral());
                let [fx, fy] = t.apply(p);
                prop_assert_eq!((wx as f64, wy as f64), (fx, fy));
            }
            None => prop_assert!(!t.is_integral()),
        }
    }

    #[test]
    fn accessors_out_of_range_are_none(
        grid in grid_strategy(),
        connectivity in connectivity_strategy(),
        i in prop_oneof![Just(usize::MAX), 0usize..64],
        x in any::<u32>(),
        y in any::<u32>(),
        xi in any::<i64>(),
        yi in any::<i64>(),
    ) {
        let opts = OutlineOptions::default().with_connectivity(connectivity);
        let o = outlines(&grid, &opts);
        prop_assert_eq!(o.ring(i).is_some(), i < o.num_rings());
        prop_assert_eq!(o.polygon(i).is_some(), i < o.num_polygons());
        let b = bridged(&grid, &opts);
        prop_assert_eq!(b.ring(i).is_some(), i < b.num_rings());
        let Geometry::Pieces(p) = build(&grid, &BuildOptions::default().with_mode(Mode::Rects)) else {
            panic!("rects are pieces");
        };
        prop_assert_eq!(p.piece(i).is_some(), i < p.num_pieces());
        let inside = x < grid.width() && y < grid.height();
        let mut g = grid.clone();
        prop_assert_eq!(g.set(x, y, true).is_ok(), inside);
        if inside {
            prop_assert!(g.get(x, y));
        } else {
            prop_assert_eq!(&g, &grid);
            prop_assert!(!g.get(x, y));
        }
        let _ = grid.get_i(xi, yi);
    }

    #[test]
    fn constructors_refuse_what_they_cannot_hold(
        w in prop_oneof![Just(u32::MAX), Just(1u32 << 24), Just((1u32 << 24) + 1), 0u32..8],
        h in prop_oneof![Just(u32::MAX), Just(1u32 << 24), Just((1u32 << 24) + 1), 0u32..8],
        len in 0usize..80,
    ) {
        let fits = Grid::check_size(w as u64, h as u64).is_ok();
        prop_assert_eq!(Grid::new(w, h).is_ok(), fits);
        let cells = vec![1u8; len];
        let bools = vec![true; len];
        let exact = fits && len as u64 == w as u64 * h as u64;
        prop_assert_eq!(Grid::from_bytes(w, h, &cells).is_ok(), exact);
        prop_assert_eq!(Grid::from_bools(w, h, &bools).is_ok(), exact);
    }

    #[test]
    fn areas_and_parsing_take_any_input(
        points in prop::collection::vec((any::<i32>(), any::<i32>()), 0..8),
        name in ".{0,12}",
    ) {
        let ring: Vec<Point> = points.into_iter().map(Point::from).collect();
        let _ = signed_area2(&ring);
        let poly = Polygon { outer: ring.clone(), holes: vec![ring] };
        let _ = poly.area();
        match name.parse::<Mode>() {
            Ok(m) => prop_assert!(m.name().eq_ignore_ascii_case(name.trim())),
            Err(e) => prop_assert!(e.to_string().contains("is not a mode")),
        }
    }
}

#[test]
fn extreme_points_have_exact_areas() {
    let big = i32::MAX;
    let ring = [
        Point::new(-big, -big),
        Point::new(big, -big),
        Point::new(big, big),
        Point::new(-big, big),
    ];
    let side = 2 * big as i128;
    assert_eq!(signed_area2(&ring), 2 * side * side);
}

#[test]
fn convex_on_eight_connected_grids_does_not_panic() {
    // The case that panicked when convex was given 8-connected outlines with
    // options saying 4: now build traces both with the same connectivity.
    let grid = Grid::from_fn(8, 8, |x, y| (x + y) % 2 == 0 || x == 3).unwrap();
    for cap in [3, 4, 8] {
        let opts = BuildOptions::default()
            .with_mode(Mode::Convex)
            .with_connectivity(Connectivity::Eight)
            .with_max_vertices(cap);
        let g = build(&grid, &opts);
        let area2: i128 = g.rings().map(signed_area2).sum();
        assert_eq!(area2, 2 * grid.count_solid() as i128);
        assert!(g.rings().all(|r| r.len() <= cap));
    }
}

#[test]
fn slabs_are_floor_safe_where_the_fewest_rectangles_are_not() {
    // A floor with a flat top and a stepped underside: the fewest rectangles
    // cut it vertically, and those seams reach the floor; slabs do not.
    let grid = Grid::from_fn(12, 3, |x, y| {
        y == 0 || (y == 1 && x < 8) || (y == 2 && x < 4)
    })
    .unwrap();
    let pieces = |mode| match build(&grid, &BuildOptions::default().with_mode(mode)) {
        Geometry::Pieces(p) => p,
        _ => unreachable!("a piece mode"),
    };
    assert!(testkit::check_floor_safe(&pieces(Mode::Slabs)).is_ok());
    assert!(testkit::check_floor_safe(&pieces(Mode::Rects)).is_err());
    assert_eq!(pieces(Mode::Slabs).num_pieces(), 3);
}

#[test]
fn triangles_and_convex_pieces_name_the_polygon_they_were_cut_from() {
    use tilepoly::{build, BuildOptions, Geometry, LiveMap, LiveOptions, Mode};
    for kind in testkit::MapKind::ALL {
        let grid = kind.generate(64, 48, 4);
        for c in [Connectivity::Four, Connectivity::Eight] {
            // A fresh live map's ids are the outlines' polygon indices.
            let live = LiveMap::new(grid.clone(), &LiveOptions::default().with_connectivity(c));
            for (mode, cap) in [(Mode::Triangles, 8), (Mode::Convex, 8), (Mode::Convex, 3)] {
                let opts = BuildOptions::default()
                    .with_mode(mode)
                    .with_connectivity(c)
                    .with_max_vertices(cap);
                let Geometry::Pieces(pieces) = build(&grid, &opts) else {
                    unreachable!()
                };
                for (i, piece) in pieces.pieces().enumerate() {
                    // The cell holding the mean of its corners, a point inside it.
                    let n = piece.len() as i64;
                    let x = piece.iter().map(|p| p.x as i64).sum::<i64>() / n;
                    let y = piece.iter().map(|p| p.y as i64).sum::<i64>() / n;
                    let want = live
                        .polygon_at(x as u32, y as u32)
                        .map(|id| id.get() as usize);
                    assert_eq!(
                        pieces.polygon_of(i),
                        want,
                        "{kind:?} {c:?} {mode} piece {i}"
                    );
                }
                assert_eq!(pieces.polygon_of(pieces.num_pieces()), None);
            }
            let Geometry::Pieces(rects) =
                build(&grid, &BuildOptions::default().with_mode(Mode::Rects))
            else {
                unreachable!()
            };
            assert_eq!(rects.polygon_of(0), None);
        }
    }
}
