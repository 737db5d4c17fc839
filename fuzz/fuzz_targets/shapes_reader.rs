//! Arbitrary bytes as a Tiled map (XML if the first byte is even, else
//! JSON, from the second byte on), read with tile collision shapes and every
//! object layer as collision: never a panic; the outlines are i_overlay's
//! union of it all, ring for ring (however they were made: one sweep,
//! splice or general union); every class that has shapes builds in every
//! mode, and every mode covers the outlines' area exactly (docs/shapes.md).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use tilepoly::{
    build_shaped, shaped_outlines, signed_area2, BuildOptions, Connectivity, Geometry, Mode,
    OutlineOptions,
};
use tilepoly_formats::{InputFormat, ReadOptions};

fuzz_target!(|data: &[u8]| {
    let Some((&first, data)) = data.split_first() else {
        return;
    };
    // The Tiled reader tells XML from JSON by the file's extension.
    let name = if first % 2 == 0 { "map.tmx" } else { "map.tmj" };
    let mut resources: HashMap<PathBuf, Vec<u8>> = HashMap::new();
    resources.insert(
        PathBuf::from("tilesheet.tsx"),
        include_bytes!("../../testdata/maps/rs-tiled/assets/tilesheet.tsx").to_vec(),
    );
    let options = ReadOptions::default()
        .with_max_cells(1 << 12)
        .with_layers(["*"])
        .with_objects(["*"])
        .with_classes(["solid=shapes".parse().unwrap()]);
    let Ok(loaded) = InputFormat::Tiled.read(Path::new(name), data, &mut resources, &options)
    else {
        return;
    };
    for map in &loaded.maps {
        for class in &map.classes {
            let Ok(shaped) = class.to_shaped() else {
                continue;
            };
            let conn = if first & 2 == 0 {
                Connectivity::Four
            } else {
                Connectivity::Eight
            };
            let oopts = OutlineOptions::default().with_connectivity(conn);
            assert_eq!(
                shaped_outlines(&shaped, &oopts),
                tilepoly::internals::shaped_outlines_general(&shaped, &oopts),
                "the outlines are not the general union's"
            );
            let opts = BuildOptions::default().with_connectivity(conn);
            let outlines = build_shaped(&shaped, &opts);
            let mut area = 0i128;
            for poly in outlines.shapes() {
                let mut rings = poly.rings();
                let outer = rings.next().expect("a polygon has an outer ring");
                assert!(signed_area2(outer) > 0, "an outer ring winds the other way");
                area += signed_area2(outer);
                for hole in rings {
                    assert!(signed_area2(hole) < 0, "a hole winds the other way");
                    area += signed_area2(hole);
                }
            }
            for mode in [
                Mode::Bridged,
                Mode::Triangles,
                Mode::Convex,
                Mode::Rects,
                Mode::Slabs,
            ] {
                let g = build_shaped(&shaped, &opts.with_mode(mode));
                let got: i128 = g.rings().map(signed_area2).sum();
                assert_eq!(got, area, "{mode:?} covers another area than the outlines");
                if let Geometry::Pieces(p) = &g {
                    assert!(
                        p.pieces().all(|r| signed_area2(r) > 0),
                        "{mode:?}: a piece winds the other way"
                    );
                }
            }
        }
    }
});
