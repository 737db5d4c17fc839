//! Arbitrary bytes as tmx: never a panic; a map that reads is consistent and traces validly.
#![no_main]

mod map_readers;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| map_readers::check(tilepoly_formats::InputFormat::Tiled, "map.tmx", data));
