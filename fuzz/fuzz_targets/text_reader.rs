//! Arbitrary bytes as a text grid: never a panic; a grid that reads back
//! prints back to the same cells, and traces with valid outlines.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tilepoly_formats::{input::read_text, ReadOptions};

fuzz_target!(|data: &[u8]| {
    let options = ReadOptions::default().with_max_cells(1 << 16);
    if let Ok(map) = read_text(data, &options) {
        let grid = &map.classes[0].grid;
        let again = read_text(testkit::picture(grid).as_bytes(), &options).unwrap();
        assert_eq!(&again.classes[0].grid, grid);
        let out = tilepoly::outlines(grid, &tilepoly::OutlineOptions::default());
        testkit::check_outlines(grid, tilepoly::Connectivity::Four, &out).unwrap();
    }
});
