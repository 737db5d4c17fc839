//! Arbitrary bytes as CSV: never a panic; a map that reads has the declared size.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tilepoly_formats::{input::read_csv, ReadOptions, SolidRule};

fuzz_target!(|data: &[u8]| {
    let options = ReadOptions::default().with_max_cells(1 << 16).with_solid(SolidRule::Values(vec![1, 7]));
    if let Ok(map) = read_csv(data, &options) {
        let grid = &map.classes[0].grid;
        assert_eq!((grid.width(), grid.height()), (map.width, map.height));
        assert!(grid.count_solid() <= map.width as u64 * map.height as u64);
    }
});
