//! Property tests: the fast tracer against the classic reference, and every
//! invariant of docs/coordinates.md for every mode (outlines, bridged, triangles, convex,
//! rects), on random grids of both connectivities. Rectangle counts are
//! checked against the exhaustive minimum on grids of up to 36 cells.

use proptest::prelude::*;
use testkit::{check_bridged, check_outlines, reference_bridged, reference_outlines};
use tilepoly::{Connectivity, Grid, OutlineOptions, Tracer};

/// Random grids up to `max` × `max` with solid density 0.1–0.9.
fn grids(max: u32) -> impl Strategy<Value = Grid> {
    (0..=max, 0..=max, 0.1f64..0.9, any::<u64>())
        .prop_map(|(w, h, p, seed)| testkit::noise(w, h, p, seed))
}

/// `default` cases, or `PROPTEST_CASES` from the environment for a longer run.
fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok());
    ProptestConfig::with_cases(n.unwrap_or(default))
}

fn connectivity() -> impl Strategy<Value = Connectivity> {
    prop_oneof![Just(Connectivity::Four), Just(Connectivity::Eight)]
}

fn check_all(grid: &Grid, conn: Connectivity) -> Result<(), TestCaseError> {
    let opts = OutlineOptions::default().with_connectivity(conn);
    let mut tracer = Tracer::new();
    let out = tracer.outlines(grid, &opts);
    let expected = reference_outlines(grid, conn);
    prop_assert_eq!(
        out.to_polygons(),
        expected,
        "fast != reference on\n{:?}",
        grid
    );
    check_outlines(grid, conn, &out).map_err(|e| TestCaseError::fail(format!("{e}\n{grid:?}")))?;
    let bridged = tracer.bridged(grid, &opts);
    check_bridged(grid, &out, &bridged)
        .map_err(|e| TestCaseError::fail(format!("{e}\n{grid:?}")))?;
    // The piece modes, from the same outlines; all pairs on small grids.
    let small = grid.width() as u64 * grid.height() as u64 <= 400;
    testkit::check_piece_modes(grid, conn, &out, small)
        .map_err(|e| TestCaseError::fail(format!("{e}\n{grid:?}")))?;
    Ok(())
}

proptest! {
    #![proptest_config(cases(512))]

    #[test]
    fn small_grids_match_reference_and_invariants(grid in grids(12), conn in connectivity()) {
        check_all(&grid, conn)?;
        check_reference_join(&grid, conn)?;
    }
}

proptest! {
    #![proptest_config(cases(96))]

    #[test]
    fn grids_up_to_64_match_reference_and_invariants(grid in grids(64), conn in connectivity()) {
        check_all(&grid, conn)?;
    }
}

/// Wider than one machine word, so runs and vertices cross word boundaries.
#[test]
fn wide_and_tall_grids() {
    for (w, h, p, seed) in [
        (200, 9, 0.5, 1),
        (130, 40, 0.3, 2),
        (65, 65, 0.7, 3),
        (128, 3, 0.5, 4),
        (3, 300, 0.5, 5),
    ] {
        let grid = testkit::noise(w, h, p, seed);
        for conn in [Connectivity::Four, Connectivity::Eight] {
            check_all(&grid, conn).unwrap();
        }
    }
}

/// The classic join (brute force, small grids): it meets the same invariants,
/// and its rings have the fast path's first vertices and areas, ring by ring.
fn check_reference_join(grid: &Grid, conn: Connectivity) -> Result<(), TestCaseError> {
    let opts = OutlineOptions::default().with_connectivity(conn);
    let out = tilepoly::outlines(grid, &opts);
    let classic = reference_bridged(grid, conn);
    let fast = tilepoly::bridged(grid, &opts);
    prop_assert_eq!(classic.len(), fast.num_rings());
    for (c, f) in classic.iter().zip(fast.rings()) {
        prop_assert_eq!(tilepoly::signed_area2(c), tilepoly::signed_area2(f));
        prop_assert_eq!(c[0], f[0]);
    }
    testkit::check_bridged_rings(grid, &out, classic.iter().map(Vec::as_slice))
        .map_err(|e| TestCaseError::fail(format!("classic join: {e}\n{grid:?}")))?;
    Ok(())
}
