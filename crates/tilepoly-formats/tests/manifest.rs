//! The manifest test: every in-scope target of `testdata/maps/manifest.json`
//! (real maps nobody here wrote), read with that target's layers and rule,
//! gives exactly the grid in `testdata/maps/grids/` (cells and origin), and
//! tracing it meets the outline invariants in both connectivities.

use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use tilepoly::{Connectivity, Grid, OutlineOptions, Point, Tracer, SUBTILE};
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
        // The manifest's grids count such a tile as its whole cell.
        "tile_objects" => SolidRule::ShapesWhole,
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
    read_target_as(file, fmt, target, rule(&target["rule"]))
}

/// [`read_target`] with another rule.
fn read_target_as(file: &str, fmt: InputFormat, target: &Value, solid: SolidRule) -> Map {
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
        .with_solid(solid)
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

/// Where `(px, py) / den` lies against rings on the sub-tile lattice
/// (non-zero winding): `Some(inside)`, or `None` on an edge.
fn locate<'a>(
    rings: impl Iterator<Item = &'a [Point]>,
    o: (i128, i128),
    px: i128,
    py: i128,
    den: i128,
) -> Option<bool> {
    let mut wind = 0;
    for r in rings {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            let (ax, ay) = ((o.0 + a.x as i128) * den, (o.1 + a.y as i128) * den);
            let (bx, by) = ((o.0 + b.x as i128) * den, (o.1 + b.y as i128) * den);
            let cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
            if cross == 0
                && px >= ax.min(bx)
                && px <= ax.max(bx)
                && py >= ay.min(by)
                && py <= ay.max(by)
            {
                return None;
            }
            if ay <= py && by > py && cross > 0 {
                wind += 1;
            } else if by <= py && ay > py && cross < 0 {
                wind -= 1;
            }
        }
    }
    Some(wind != 0)
}

#[test]
fn tile_object_maps_union_their_collision_shapes() {
    // Under `--solid shapes` a tile with collision objects is the union of
    // them: checked against the objects themselves, sample point by sample
    // point (no boolean code shared with the union), on every real map of
    // the manifest whose rule is tile_objects.
    let m = manifest();
    let mut maps = 0;
    let mut partial = 0;
    let u = SUBTILE as i128;
    for map in m["maps"].as_array().unwrap() {
        if !map["in_scope"].as_bool().unwrap() {
            continue;
        }
        let file = map["file"].as_str().unwrap();
        let fmt = format(map["format"].as_str().unwrap());
        for target in map["targets"].as_array().unwrap() {
            if target["rule"]["kind"] != "tile_objects" {
                continue;
            }
            let id = target["id"].as_str().unwrap();
            let got = read_target_as(file, fmt, target, SolidRule::Shapes);
            let want = expected_grid(target["grid"].as_str().unwrap());
            let class = &got.classes[0];
            // Only cells the whole-cell rule makes solid hold anything.
            for &(x, y, _) in &class.shaped {
                assert!(
                    want.get(x, y),
                    "{id}: ({x}, {y}) shaped but not a collision tile"
                );
            }
            for (x, y) in (0..want.height()).flat_map(|y| (0..want.width()).map(move |x| (x, y))) {
                assert!(!class.grid.get(x, y) || want.get(x, y), "{id}: ({x}, {y})");
            }
            partial += class.shaped.len();
            let shaped = class.to_shaped().unwrap();
            let out = tilepoly::shaped_outlines(&shaped, &OutlineOptions::default());
            let k = u / out.unit() as i128;
            let rings: Vec<Vec<Point>> = out
                .rings()
                .map(|r| {
                    r.iter()
                        .map(|p| Point::new(p.x * k as i32, p.y * k as i32))
                        .collect()
                })
                .collect();
            let den = 16i128;
            // Per cell, the shaped cells around it: (x, y, shape).
            type Near = Vec<(u32, u32, u32)>;
            let mut by_cell: HashMap<(u32, u32), Near> = HashMap::new();
            for &(sx, sy, s) in &class.shaped {
                for (dx, dy) in (0..3).flat_map(|j| (0..3).map(move |i| (i, j))) {
                    if let (Some(x), Some(y)) = ((sx + dx).checked_sub(1), (sy + dy).checked_sub(1))
                    {
                        by_cell.entry((x, y)).or_default().push((sx, sy, s));
                    }
                }
            }
            let none = Vec::new();
            for (x, y) in (0..want.height()).flat_map(|y| (0..want.width()).map(move |x| (x, y))) {
                let near = by_cell.get(&(x, y)).unwrap_or(&none);
                if near.is_empty() && !class.grid.get(x, y) && !want.get(x, y) {
                    continue; // empty and away from every shape
                }
                for (sx, sy) in (0..4).flat_map(|j| (0..4).map(move |i| (i, j))) {
                    let (px, py) = (
                        (x as i128 * u) * den + (4 * sx + 1) * u,
                        (y as i128 * u) * den + (4 * sy + 3) * u,
                    );
                    let mut solid = Some(class.grid.get(x, y));
                    for &(cx, cy, s) in near {
                        if solid == Some(true) {
                            break;
                        }
                        let o = (cx as i128 * u, cy as i128 * u);
                        let shape = &class.palette[s as usize];
                        match locate(shape.rings().iter().map(Vec::as_slice), o, px, py, den) {
                            Some(true) => solid = Some(true),
                            None => solid = None,
                            Some(false) => {}
                        }
                        if solid.is_none() {
                            break;
                        }
                    }
                    let (Some(a), Some(b)) = (
                        solid,
                        locate(rings.iter().map(Vec::as_slice), (0, 0), px, py, den),
                    ) else {
                        continue;
                    };
                    assert_eq!(a, b, "{id}: cell ({x}, {y}) sample ({sx}, {sy})");
                }
            }
            maps += 1;
        }
    }
    assert!(maps >= 4, "{maps} tile_objects targets");
    assert!(partial > 0, "no partial shapes on the tile_objects maps");
}
