//! Shared by the Tiled, LDtk and PNG targets: read `data` as `format` with a
//! small cell limit and a fixed external tileset; a map that reads must have
//! grids of its declared size that trace validly.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use tilepoly::{Connectivity, OutlineOptions, Tracer};
use tilepoly_formats::{InputFormat, ReadOptions};

pub fn check(format: InputFormat, name: &str, data: &[u8]) {
    let mut resources: HashMap<PathBuf, Vec<u8>> = HashMap::new();
    resources.insert(
        PathBuf::from("tilesheet.tsx"),
        include_bytes!("../../testdata/maps/rs-tiled/assets/tilesheet.tsx").to_vec(),
    );
    let options = ReadOptions::default()
        .with_max_cells(1 << 16)
        .with_layers(["*"]);
    let Ok(loaded) = format.read(Path::new(name), data, &mut resources, &options) else {
        return;
    };
    let mut tracer = Tracer::new();
    for map in &loaded.maps {
        for class in &map.classes {
            let g = &class.grid;
            assert_eq!((g.width(), g.height()), (map.width, map.height));
            let out = tracer.outlines(g, &OutlineOptions::default().with_connectivity(Connectivity::Four));
            testkit::check_outlines(g, Connectivity::Four, &out).unwrap();
        }
    }
}
