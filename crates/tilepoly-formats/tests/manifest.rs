//! The manifest test: every in-scope target of `testdata/maps/manifest.json`
//! (real maps nobody here wrote), read with that target's layers and rule,
//! gives exactly the grid in `testdata/maps/grids/` (cells and origin), and
//! tracing it meets the outline invariants in both connectivities.

use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use tilepoly::{Connectivity, Grid, OutlineOptions, Tracer};
use tilepoly_formats::{FsResources, InputFormat, Map, ReadOptions, SolidRule};

fn maps_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/maps")
}

fn manifest() -> Value {
    let text = std::fs::read_to_string(maps_dir().join("manifest.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The rule of a manifest target.
fn rule(r: &Value) -> SolidRule {
    match r["kind"].as_str().unwrap() {
        "any_nonempty" => SolidRule::Any,
        "tile_property" => SolidRule::Property {
            name: r["name"].as_str().unwrap().to_string(),
            value: Some(match &r["value"] {
                Value::String(s) => s.clone(),
                v => v.to_string(),
            }),
        },
        "tile_ids" => SolidRule::Gids(
            r["gids"]
                .as_array()
                .unwrap()
                .iter()
                .map(|g| g.as_u64().unwrap() as u32)
                .collect(),
        ),
        "tile_objects" => SolidRule::Shapes,
        "intgrid" => SolidRule::Values(
            r["values"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_i64().unwrap())
                .collect(),
        ),
        other => panic!("unknown rule kind {other}"),
    }
}

fn format(f: &str) -> InputFormat {
    match f {
        "tmx" => InputFormat::Tiled,
        "tiled-json" => InputFormat::TiledJson,
        "ldtk" => InputFormat::Ldtk,
        other => panic!("unknown format {other}"),
    }
}

fn expected_grid(rel: &str) -> Grid {
    let text = std::fs::read_to_string(maps_dir().join(rel)).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
    let w = rows.first().map_or(0, |r| r.len()) as u32;
    Grid::from_fn(w, rows.len() as u32, |x, y| {
        rows[y as usize].as_bytes()[x as usize] == b'#'
    })
    .unwrap()
}

/// Reads one target: its map with its layers, rule and (LDtk) level.
fn read_target(file: &str, fmt: InputFormat, target: &Value) -> Map {
    let layers: Vec<String> = match &target["layers"] {
        Value::String(s) => vec![s.clone()],
        Value::Array(a) => a.iter().map(|l| l.as_str().unwrap().to_string()).collect(),
        _ => panic!("layers"),
    };
    let id = target["id"].as_str().unwrap();
    // LDtk target ids are `project/Level` or `project/Level.Layer`.
    let level = (fmt == InputFormat::Ldtk).then(|| {
        let last = id.rsplit('/').next().unwrap();
        last.split('.').next().unwrap().to_string()
    });
    let options = ReadOptions::default()
        .with_solid(rule(&target["rule"]))
        .with_layers(layers)
        .with_level(level);
    let path = maps_dir().join(file);
    let bytes = std::fs::read(&path).unwrap();
    let mut loaded = fmt
        .read(&path, &bytes, &mut FsResources, &options)
        .unwrap_or_else(|e| panic!("{id}: {e}"));
    assert_eq!(loaded.maps.len(), 1, "{id}: one level");
    loaded.maps.remove(0)
}

#[test]
fn every_in_scope_target_gives_its_grid() {
    let m = manifest();
    let mut targets = 0;
    let mut by_id: HashMap<String, Grid> = HashMap::new();
    let mut tracer = Tracer::new();
    for map in m["maps"].as_array().unwrap() {
        if !map["in_scope"].as_bool().unwrap() {
            continue;
        }
        let file = map["file"].as_str().unwrap();
        let fmt = format(map["format"].as_str().unwrap());
        for target in map["targets"].as_array().unwrap() {
            let id = target["id"].as_str().unwrap();
            let got = read_target(file, fmt, target);
            let want = expected_grid(target["grid"].as_str().unwrap());
            let origin = (
                target["origin"][0].as_i64().unwrap(),
                target["origin"][1].as_i64().unwrap(),
            );
            assert_eq!(got.origin, origin, "{id}: origin");
            assert_eq!(got.classes.len(), 1);
            let grid = &got.classes[0].grid;
            assert_eq!(
                testkit::picture(grid),
                testkit::picture(&want),
                "{id}: cells differ"
            );
            assert_eq!(
                grid.count_solid(),
                target["solid_cells"].as_u64().unwrap(),
                "{id}"
            );
            for conn in [Connectivity::Four, Connectivity::Eight] {
                let out = tracer.outlines(grid, &OutlineOptions::default().with_connectivity(conn));
                testkit::check_outlines(grid, conn, &out)
                    .unwrap_or_else(|e| panic!("{id} ({conn:?}): {e:?}"));
            }
            by_id.insert(id.to_string(), grid.clone());
            targets += 1;
        }
    }
    assert!(targets >= 100, "only {targets} targets");
    // The same map as .tmx and as Tiled JSON gives the same grid.
    for (tmx, json) in [
        (
            "phaser3-tilemap-blog-posts/tuxemon-town.World",
            "phaser3-tilemap-blog-posts/tuxemon-town-json.World",
        ),
        (
            "phaser3-tilemap-blog-posts/platformer.Ground",
            "phaser3-tilemap-blog-posts/platformer-json.Ground",
        ),
    ] {
        assert_eq!(by_id[tmx], by_id[json], "{tmx} against {json}");
        assert!(by_id[tmx].count_solid() > 0);
    }
    // Every encoding of the same rs-tiled map gives the same grid.
    let csv = &by_id["rs-tiled/tiled_csv"];
    for enc in [
        "tiled_base64",
        "tiled_base64_external",
        "tiled_base64_gzip",
        "tiled_base64_zlib",
        "tiled_base64_zstandard",
    ] {
        assert_eq!(&by_id[&format!("rs-tiled/{enc}")], csv, "{enc}");
    }
}

#[test]
fn out_of_scope_maps_are_refused_clearly() {
    let m = manifest();
    let mut refused = 0;
    for map in m["maps"].as_array().unwrap() {
        if map["in_scope"].as_bool().unwrap() {
            continue;
        }
        let file = map["file"].as_str().unwrap();
        let fmt = format(map["format"].as_str().unwrap());
        let path = maps_dir().join(file);
        let bytes = std::fs::read(&path).unwrap();
        let options = ReadOptions::default().with_layers(["*"]);
        let result = fmt.read(&path, &bytes, &mut FsResources, &options);
        let orientation = map["orientation"].as_str().unwrap();
        if orientation != "orthogonal" {
            let e = result.expect_err(file).to_string();
            assert!(
                e.contains(orientation) && e.contains("orthogonal maps only"),
                "{file}: {e}"
            );
            refused += 1;
        } else {
            // Orthogonal but without tile data worth tracing: read, and empty.
            let loaded = result.unwrap_or_else(|e| panic!("{file}: {e}"));
            assert!(
                loaded
                    .maps
                    .iter()
                    .all(|m| m.classes[0].grid.count_solid() == 0),
                "{file}"
            );
        }
    }
    assert!(refused >= 5);
}
