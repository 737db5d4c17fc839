//! Arbitrary grids through the piece modes (triangles, convex under caps 3, 4
//! and 8, rects), both connectivities: every piece invariant must hold, with
//! the all-pairs overlap test and, up to 36 cells, the exhaustive minimum
//! rectangle count. Bytes as for `trace`: width, height (each mod 24), then
//! one bit per cell.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tilepoly::{outlines, Connectivity, Grid, OutlineOptions};

fuzz_target!(|data: &[u8]| {
    if data.len() < 2 {
        return;
    }
    let (w, h) = (data[0] as u32 % 24, data[1] as u32 % 24);
    let bits = &data[2..];
    let grid = Grid::from_fn(w, h, |x, y| {
        let i = (y * w + x) as usize;
        bits.get(i / 8).is_some_and(|b| b >> (i % 8) & 1 == 1)
    })
    .unwrap();
    for conn in [Connectivity::Four, Connectivity::Eight] {
        let out = outlines(&grid, &OutlineOptions::default().with_connectivity(conn));
        if let Err(e) = testkit::check_piece_modes(&grid, conn, &out, true) {
            panic!("{e}\n{grid:?}");
        }
    }
});
