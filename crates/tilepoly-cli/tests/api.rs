//! The library's three steps (`load`, `build`, `to_world`) against the
//! binary, on real Tiled and LDtk maps, in every mode and both
//! connectivities: the same shapes, the same coordinates.

mod common;

use common::*;
use serde_json::Value;
use tilepoly::{build, BuildOptions, Connectivity, Mode, Transform};
use tilepoly_formats::{load, ReadOptions};

/// A map, the CLI arguments that choose its layers and classes, and the same as `ReadOptions`.
struct Case {
    file: &'static str,
    args: &'static [&'static str],
    options: fn() -> ReadOptions,
}

/// Tuxemon town's collision: layer World, tiles with `collides`.
fn tuxemon() -> ReadOptions {
    ReadOptions::default()
        .with_layers(["World"])
        .with_solid("property:collides".parse().unwrap())
}

const TUXEMON: &[&str] = &["--layer", "World", "--solid", "property:collides"];

const CASES: &[Case] = &[
    Case {
        file: "phaser3-tilemap-blog-posts/post-1/assets/tilemaps/tuxemon-town.tmx",
        args: TUXEMON,
        options: tuxemon,
    },
    Case {
        // The JSON twin, read as `.json` by content.
        file: "phaser3-tilemap-blog-posts/post-1/assets/tilemaps/tuxemon-town.json",
        args: TUXEMON,
        options: tuxemon,
    },
    Case {
        // Infinite, chunks at negative coordinates: the origin must carry through.
        file: "rs-tiled/assets/tiled_base64_zlib_infinite.tmx",
        args: &["--layer", "*"],
        options: || ReadOptions::default().with_layers(["*"]),
    },
    Case {
        file: "ldtk-samples/Typical_2D_platformer_example.ldtk",
        args: &["--class", "ground=1,3", "--class", "ladder=2"],
        options: || {
            ReadOptions::default()
                .with_classes(["ground=1,3".parse().unwrap(), "ladder=2".parse().unwrap()])
        },
    },
];

/// The rings of one class of one map of the CLI's JSON, as the library's
/// `rings()` orders them (outlines: each outer ring then its holes).
fn cli_rings(class: &Value) -> Vec<Vec<[f64; 2]>> {
    let ring = |r: &Value| -> Vec<[f64; 2]> {
        r.as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect()
    };
    if let Some(polygons) = class["polygons"].as_array() {
        return polygons
            .iter()
            .flat_map(|p| {
                std::iter::once(ring(&p["outer"]))
                    .chain(p["holes"].as_array().unwrap().iter().map(ring))
            })
            .collect();
    }
    let key = if class["rings"].is_array() {
        "rings"
    } else {
        "pieces"
    };
    class[key].as_array().unwrap().iter().map(ring).collect()
}

#[test]
fn load_build_to_world_match_the_cli() {
    for case in CASES {
        let file = maps(case.file);
        let loaded = load(&file, &(case.options)()).unwrap();
        for mode in Mode::ALL {
            for (conn, flag) in [(Connectivity::Four, "4"), (Connectivity::Eight, "8")] {
                let mut args = vec![path(&file), "--mode", mode.name(), "--connectivity", flag];
                args.extend_from_slice(case.args);
                let doc = json(&run(&args));
                let opts = BuildOptions::default()
                    .with_mode(mode)
                    .with_connectivity(conn);
                let cli_maps = doc["maps"].as_array().unwrap();
                assert_eq!(cli_maps.len(), loaded.maps.len(), "{}", case.file);
                for (map, cli_map) in loaded.maps.iter().zip(cli_maps) {
                    assert_eq!(cli_map["name"], map.name.as_str());
                    let cli_classes = cli_map["classes"].as_array().unwrap();
                    assert_eq!(cli_classes.len(), map.classes.len());
                    for (class, cli_class) in map.classes.iter().zip(cli_classes) {
                        let geometry = build(&class.grid, &opts);
                        assert_eq!(geometry.mode(), mode);
                        // The CLI writes tiles, origin included: the map's transform at 1 unit per tile.
                        let tiles = map.transform().with_tile_size(1.0, 1.0);
                        let world = geometry.to_world(&tiles);
                        let what = format!("{} {} {mode} {flag}", case.file, class.name);
                        assert_eq!(world, cli_rings(cli_class), "{what}");
                        // In the map's pixels, y up: the same area, solid on the left.
                        let (tw, th) = map.tile_pixels.unwrap_or((1, 1));
                        let pixels = geometry.to_world(&map.transform().with_y_up());
                        let area2: f64 = pixels.iter().map(|r| shoelace2(r)).sum();
                        let cells = class.grid.count_solid() as f64;
                        assert_eq!(area2, 2.0 * cells * tw as f64 * th as f64, "{what}");
                    }
                }
            }
        }
    }
}

#[test]
fn the_readme_three_statements() {
    let file = maps("tiled-examples/perspective_walls.tmx");
    let map = load(&file, &ReadOptions::default()).unwrap().maps.remove(0);
    let convex = build(
        &map.classes[0].grid,
        &BuildOptions::default().with_mode(Mode::Convex),
    );
    let world = convex.to_world(&map.transform().with_y_up());
    let doc = json(&run(&[
        path(&file),
        "--mode",
        "convex",
        "--tile-size",
        "31",
        "--y-up",
    ]));
    assert_eq!(world, cli_rings(&doc["maps"][0]["classes"][0]));
    assert!(world.iter().all(|r| shoelace2(r) > 0.0 && r.len() <= 8));
    // Without an extent of its own, to_world flips within the geometry's grid.
    let own = convex.to_world(&Transform::default().with_tile_size(31.0, 31.0).with_y_up());
    assert_eq!(own, world);
}

/// Twice the signed area of a world ring.
fn shoelace2(r: &[[f64; 2]]) -> f64 {
    (0..r.len())
        .map(|i| {
            let (p, q) = (r[i], r[(i + 1) % r.len()]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum()
}
