//! Arbitrary grids through `outlines` and `bridged`, both connectivities: every
//! invariant of docs/coordinates.md must hold, and small grids must match the reference.
//! Bytes: width, height (each mod 40), then the cells, one bit each.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tilepoly::{Connectivity, Grid, OutlineOptions, Tracer};

fuzz_target!(|data: &[u8]| {
    if data.len() < 2 {
        return;
    }
    let (w, h) = (data[0] as u32 % 40, data[1] as u32 % 40);
    let bits = &data[2..];
    let grid = Grid::from_fn(w, h, |x, y| {
        let i = (y * w + x) as usize;
        bits.get(i / 8).is_some_and(|b| b >> (i % 8) & 1 == 1)
    })
    .unwrap();
    let mut tracer = Tracer::new();
    for conn in [Connectivity::Four, Connectivity::Eight] {
        let opts = OutlineOptions::default().with_connectivity(conn);
        let out = tracer.outlines(&grid, &opts);
        if let Err(e) = testkit::check_outlines(&grid, conn, &out) {
            panic!("{e}\n{grid:?}");
        }
        if w * h <= 400 {
            assert_eq!(out.to_polygons(), testkit::reference_outlines(&grid, conn), "{grid:?}");
        }
        let bridged = tracer.bridged(&grid, &opts);
        if let Err(e) = testkit::check_bridged(&grid, &out, &bridged) {
            panic!("bridged: {e}\n{grid:?}");
        }
    }
});
