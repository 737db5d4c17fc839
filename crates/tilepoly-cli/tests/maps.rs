//! The binary on real maps (Tiled, LDtk, PNG): outputs, classes, Tiled
//! write-back, and every kind of bad input the formats issue lists (exit 1, a
//! message naming the file and the cause, nothing written).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

fn maps(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata/maps")
        .join(rel)
}

fn scratch() -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "tilepoly-maps-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A fresh directory holding rs-tiled's base64 map and its external
/// tileset (so a map written beside it resolves the tileset too); the map's path.
fn map_with_external_tileset() -> (PathBuf, PathBuf) {
    let dir = scratch();
    for f in ["tiled_base64_external.tmx", "tilesheet.tsx"] {
        std::fs::copy(maps(&format!("rs-tiled/assets/{f}")), dir.join(f)).unwrap();
    }
    let input = dir.join("tiled_base64_external.tmx");
    (dir, input)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tilepoly"))
        .args(args)
        .output()
        .unwrap()
}

/// A path as a command-line argument.
fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Twice the signed area of a ring of `[x, y]` pairs.
fn area2(ring: &Value) -> i64 {
    let p: Vec<(i64, i64)> = ring
        .as_array()
        .unwrap()
        .iter()
        .map(|q| (q[0].as_i64().unwrap(), q[1].as_i64().unwrap()))
        .collect();
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

/// Solid area per class of a tilepoly JSON document (outlines mode).
fn class_areas(doc: &Value) -> Vec<(String, i64)> {
    let mut out = Vec::new();
    for map in doc["maps"].as_array().unwrap() {
        for class in map["classes"].as_array().unwrap() {
            let mut a = 0;
            for poly in class["polygons"].as_array().unwrap() {
                a += area2(&poly["outer"]);
                for h in poly["holes"].as_array().unwrap() {
                    a += area2(h);
                }
            }
            out.push((class["class"].as_str().unwrap().to_string(), a.abs() / 2));
        }
    }
    out
}

#[test]
fn tiled_ldtk_and_png_through_the_cli() {
    // Tiled XML with a property rule: the area is the manifest's solid cell count.
    let tmx = maps("phaser3-tilemap-blog-posts/post-1/assets/tilemaps/tuxemon-town.tmx");
    let o = run(&[
        path(&tmx),
        "--layer",
        "World",
        "--solid",
        "property:collides",
    ]);
    let from_tmx = json(&o);
    let areas = class_areas(&from_tmx);
    assert_eq!(areas, [("solid".to_string(), 689)]);
    assert_eq!(
        from_tmx["maps"][0]["tile_pixels"],
        serde_json::json!([32, 32])
    );
    // The same map in Tiled JSON gives the same document.
    let tmj = maps("phaser3-tilemap-blog-posts/post-1/assets/tilemaps/tuxemon-town.json");
    let o = run(&[
        path(&tmj),
        "--input-format",
        "tmj",
        "--layer",
        "World",
        "--solid",
        "property:collides",
    ]);
    assert_eq!(json(&o), from_tmx);
    // An infinite map: the origin is carried into the coordinates.
    let inf = maps("rs-tiled/assets/tiled_base64_zlib_infinite.tmx");
    let doc = json(&run(&[path(&inf), "--layer", "*"]));
    assert_eq!(doc["maps"][0]["origin"], serde_json::json!([-32, 0]));
    let xs: Vec<i64> = doc["maps"][0]["classes"][0]["polygons"][0]["outer"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[0].as_i64().unwrap())
        .collect();
    assert!(xs.iter().any(|&x| x < 0), "{xs:?}");
    // LDtk: every level is its own map, with its identifier.
    let ldtk = maps("ldtk-samples/Typical_TopDown_example.ldtk");
    let doc = json(&run(&[path(&ldtk), "--solid", "1"]));
    let names: Vec<&str> = doc["maps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["World_Level_0", "World_Level_1", "World_Level_2"]);
    let one = json(&run(&[path(&ldtk), "--level", "World_Level_1"]));
    assert_eq!(one["maps"].as_array().unwrap().len(), 1);
    assert_eq!(one["maps"][0], doc["maps"][1]);
    // Levels in separate files; a linear layout places them one after another.
    let sep = maps("ldtk-samples/SeparateLevelFiles.ldtk");
    let doc = json(&run(&[path(&sep), "--layer", "IntGrid"]));
    let worlds: Vec<&Value> = doc["maps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| &m["world"])
        .collect();
    assert_eq!(
        worlds,
        [
            &serde_json::json!([0, 0]),
            &serde_json::json!([15, 0]),
            &serde_json::json!([30, 0])
        ]
    );
    // GeoJSON features carry the class and the level.
    let o = run(&[
        path(&ldtk),
        "--format",
        "geojson",
        "--level",
        "World_Level_1",
    ]);
    let gj: Value = serde_json::from_slice(&o.stdout).unwrap();
    let props = &gj["features"][0]["properties"];
    assert_eq!(
        (props["class"].as_str(), props["level"].as_str()),
        (Some("solid"), Some("World_Level_1"))
    );
}

#[test]
fn classes_are_traced_separately_in_every_format() {
    // love-platformer: collidable tiles, some of them one-way platforms.
    let map = maps("love-platformer/art/blue-1.tmx");
    let args = |fmt: &str| {
        run(&[
            path(&map),
            "--layer",
            "*",
            "--class",
            "oneway=property:class=one_way",
            "--class",
            "solid=property:collidable",
            "--format",
            fmt,
        ])
    };
    let doc = json(&args("json"));
    let areas = class_areas(&doc);
    let names: Vec<&str> = areas.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["oneway", "solid"]);
    // Together they are the manifest's collidable cells; each is non-empty.
    assert_eq!(areas[0].1 + areas[1].1, 172);
    assert!(areas[0].1 > 0 && areas[1].1 > 0);
    let gj = String::from_utf8(args("geojson").stdout).unwrap();
    assert!(gj.contains(r#""class":"oneway""#) && gj.contains(r#""class":"solid""#));
    let svg = String::from_utf8(args("svg").stdout).unwrap();
    assert!(
        svg.contains(r##"<g class="oneway" fill="#8fb3d9""##),
        "one colour per class"
    );
    assert!(svg.contains(r##"<g class="solid" fill="#e0a96d""##));
}

#[test]
fn tiled_write_back_adds_object_layers_and_keeps_the_rest() {
    let (dir, input) = map_with_external_tileset();
    let out = dir.join("with-colliders.tmx");
    let o = run(&[path(&input), "--layer", "Tile Layer 1", "-o", path(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = tiled::Loader::new().load_tmx_map(&input).unwrap();
    let after = tiled::Loader::new().load_tmx_map(&out).unwrap();
    assert_eq!(after.layers().len(), before.layers().len() + 1);
    // The original layers, tile by tile.
    for (a, b) in before.layers().zip(after.layers()) {
        assert_eq!(a.name, b.name);
        let (Some(ta), Some(tb)) = (a.as_tile_layer(), b.as_tile_layer()) else {
            let (oa, ob) = (a.as_object_layer().unwrap(), b.as_object_layer().unwrap());
            assert_eq!(oa.objects().len(), ob.objects().len());
            continue;
        };
        for y in 0..before.height as i32 {
            for x in 0..before.width as i32 {
                let id = |t: &tiled::TileLayer, x, y| {
                    t.get_tile(x, y).map(|t| (t.tileset_index(), t.id()))
                };
                assert_eq!(id(&ta, x, y), id(&tb, x, y));
            }
        }
    }
    // The added layer: one polygon object per ring, in pixels, with the map's 32 px tiles.
    let layer = after.layers().last().unwrap();
    assert_eq!(layer.name, "tilepoly solid");
    let objects = layer.as_object_layer().unwrap();
    let doc = json(&run(&[path(&input), "--layer", "Tile Layer 1"]));
    let polys = doc["maps"][0]["classes"][0]["polygons"].as_array().unwrap();
    let rings: usize = polys
        .iter()
        .map(|p| 1 + p["holes"].as_array().unwrap().len())
        .sum();
    assert_eq!(objects.objects().len(), rings);
    let first = objects.objects().next().unwrap();
    let tiled::ObjectShape::Polygon { points } = &first.shape else {
        panic!("polygon")
    };
    let outer = polys[0]["outer"].as_array().unwrap();
    assert_eq!(points.len(), outer.len());
    assert_eq!(first.x, outer[0][0].as_f64().unwrap() as f32 * 32.0);
    assert_eq!(first.user_type, "outer");
    // Everything outside the <map> tag and before </map> is byte-identical.
    let (a, b) = (
        std::fs::read_to_string(&input).unwrap(),
        std::fs::read_to_string(&out).unwrap(),
    );
    let body = |s: &str| {
        s[s.find("<map").unwrap()..]
            .split_once('>')
            .unwrap()
            .1
            .rsplit_once("</map>")
            .unwrap()
            .0
            .to_string()
    };
    assert!(body(&b).starts_with(&body(&a)), "original content kept");
    // Tiled JSON: written back as JSON, and read again gives the same cells.
    let tmj_in = maps("phaser3-tilemap-blog-posts/post-2/assets/tilemaps/platformer.json");
    let tmj_out = dir.join("platformer.tmj");
    let o = run(&[
        path(&tmj_in),
        "--input-format",
        "tmj",
        "--layer",
        "Ground",
        "--solid",
        "property:collides",
        "-o",
        path(&tmj_out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let written: Value = serde_json::from_slice(&std::fs::read(&tmj_out).unwrap()).unwrap();
    let original: Value = serde_json::from_slice(&std::fs::read(&tmj_in).unwrap()).unwrap();
    let (wl, ol) = (
        written["layers"].as_array().unwrap(),
        original["layers"].as_array().unwrap(),
    );
    assert_eq!(wl.len(), ol.len() + 1);
    assert_eq!(&wl[..ol.len()], &ol[..], "original layers unchanged");
    assert_eq!(wl[ol.len()]["type"], "objectgroup");
    let again = run(&[
        path(&tmj_out),
        "--layer",
        "Ground",
        "--solid",
        "property:collides",
    ]);
    let direct = run(&[
        path(&tmj_in),
        "--input-format",
        "tmj",
        "--layer",
        "Ground",
        "--solid",
        "property:collides",
    ]);
    assert_eq!(json(&again), json(&direct));
    // Tiled output needs a Tiled input, and pixel coordinates.
    let o = run(&[
        path(&maps("ldtk-samples/Entities.ldtk")),
        "-o",
        path(&dir.join("x.tmx")),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("the input must be a Tiled map"),
        "{}",
        stderr(&o)
    );
    let o = run(&[path(&input), "--y-up", "-o", path(&dir.join("y.tmx"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--y-up cannot be combined"),
        "{}",
        stderr(&o)
    );
}

/// Writes `content` as `name` in a fresh directory (with `extra` files beside
/// it), runs the binary on it with `args` and `-o out.json`, and checks exit
/// 1, a message naming the file and `cause`, and that nothing was written.
#[track_caller]
fn refuses(name: &str, content: &[u8], extra: &[(&str, &[u8])], args: &[&str], cause: &str) {
    let dir = scratch();
    let input = dir.join(name);
    std::fs::write(&input, content).unwrap();
    for (n, c) in extra {
        std::fs::write(dir.join(n), c).unwrap();
    }
    let out = dir.join("out.json");
    let mut all = vec![path(&input)];
    all.extend(args);
    all.extend(["-o", path(&out)]);
    let o = run(&all);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{name}: {e}");
    assert!(
        e.contains(&input.display().to_string()),
        "{name}: names the file: {e}"
    );
    assert!(e.contains(cause), "{name}: expected {cause:?} in {e}");
    let files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|f| f.unwrap().file_name())
        .collect();
    assert_eq!(
        files.len(),
        1 + extra.len(),
        "{name}: nothing written: {files:?}"
    );
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(maps(rel)).unwrap()
}

#[test]
fn bad_tiled_input() {
    let zlib = read("rs-tiled/assets/tiled_base64_zlib.tmx");
    let layer = ["--layer", "Tile Layer 1"];
    // Malformed XML.
    refuses(
        "cut.tmx",
        &zlib.as_bytes()[..zlib.len() / 2],
        &[],
        &layer,
        "the file ends inside <",
    );
    refuses(
        "tags.tmx",
        zlib.replace("</layer>", "</layr>").as_bytes(),
        &[],
        &layer,
        "malformed XML",
    );
    // Layer data: truncated, corrupt, bad base64, unknown encoding and compression.
    let start = zlib.find("compression=\"zlib\">").unwrap() + "compression=\"zlib\">".len();
    let end = start + zlib[start..].find("</data>").unwrap();
    let data = zlib[start..end].trim();
    let with = |d: &str| format!("{}{d}{}", &zlib[..start], &zlib[end..]);
    refuses(
        "short.tmx",
        with(&data[..data.len() / 2 / 4 * 4]).as_bytes(),
        &[],
        &layer,
        "zlib",
    );
    let corrupt: String = data
        .chars()
        .enumerate()
        .map(|(i, c)| if i > 8 && i % 7 == 0 { 'A' } else { c })
        .collect();
    refuses(
        "corrupt.tmx",
        with(&corrupt).as_bytes(),
        &[],
        &layer,
        "layer 'Tile Layer 1'",
    );
    refuses(
        "b64.tmx",
        with(&format!("*{data}")).as_bytes(),
        &[],
        &layer,
        "bad base64",
    );
    refuses(
        "enc.tmx",
        zlib.replace("encoding=\"base64\"", "encoding=\"base65\"")
            .as_bytes(),
        &[],
        &layer,
        "unknown encoding 'base65'",
    );
    refuses(
        "comp.tmx",
        zlib.replace("compression=\"zlib\"", "compression=\"lz4\"")
            .as_bytes(),
        &[],
        &layer,
        "unknown compression 'lz4'",
    );
    // A missing external tileset.
    let ext = read("rs-tiled/assets/tiled_base64_external.tmx");
    refuses(
        "ext.tmx",
        ext.as_bytes(),
        &[],
        &layer,
        "tilesheet.tsx: cannot read",
    );
    // Names that do not exist list those that do.
    refuses(
        "names.tmx",
        zlib.as_bytes(),
        &[],
        &["--layer", "Nope"],
        "no tile layer named 'Nope' (there are: 'Tile Layer 1')",
    );
    refuses(
        "default.tmx",
        zlib.as_bytes(),
        &[],
        &[],
        "choose with --layer from: 'Tile Layer 1'",
    );
    let town = read("phaser3-tilemap-blog-posts/post-1/assets/tilemaps/tuxemon-town.tmx");
    refuses(
        "class.tmx",
        town.as_bytes(),
        &[],
        &["--layer", "World", "--solid", "class:wall"],
        "no tile class named 'wall'",
    );
    // Non-orthogonal maps.
    refuses(
        "hex.tmx",
        read("tiled-examples/hexagonal-mini.tmx").as_bytes(),
        &[],
        &[],
        "the map is hexagonal; tilepoly traces orthogonal maps only",
    );
    refuses(
        "iso.tmx",
        read("tiled-examples/isometric_grass_and_water.tmx").as_bytes(),
        &[],
        &[],
        "the map is isometric",
    );
    // Absurd declared sizes, refused before anything is allocated.
    let huge = zlib.replacen(
        "width=\"100\" height=\"100\"",
        "width=\"100000000\" height=\"100000000\"",
        1,
    );
    refuses(
        "huge.tmx",
        huge.as_bytes(),
        &[],
        &layer,
        "more than the limit of 1073741824",
    );
    refuses(
        "limit.tmx",
        zlib.as_bytes(),
        &[],
        &["--layer", "Tile Layer 1", "--max-cells", "9999"],
        "more than the limit of 9999",
    );
    let tiles = zlib.replace("tilecount=\"84\"", "tilecount=\"4000000000\"");
    refuses(
        "tilecount.tmx",
        tiles.as_bytes(),
        &[],
        &layer,
        "4000000000 tiles",
    );
    // A gid no tileset holds.
    let csv = read("rs-tiled/assets/tiled_csv.tmx");
    let i = csv.find("encoding=\"csv\">").unwrap() + "encoding=\"csv\">".len();
    let bad = format!(
        "{}\n999{}",
        &csv[..i],
        &csv[i..]
            .trim_start()
            .split_once(',')
            .unwrap()
            .1
            .replacen("", ",", 1)
    );
    refuses(
        "gid.tmx",
        bad.as_bytes(),
        &[],
        &layer,
        "global tile id 999, which no tileset holds",
    );
    // Tiled JSON: malformed, and bad layer data.
    let tmj = read("phaser3-tilemap-blog-posts/post-2/assets/tilemaps/platformer.json");
    refuses(
        "cut.tmj",
        &tmj.as_bytes()[..tmj.len() / 3],
        &[],
        &[],
        "malformed JSON",
    );
    let b64 = r#"{"orientation":"orthogonal","width":2,"height":1,"tilesets":[{"firstgid":1,"tilecount":4}],
      "layers":[{"type":"tilelayer","name":"walls","width":2,"height":1,"encoding":"base64","compression":"gzip","data":"AQAAAA=="}]}"#;
    refuses(
        "gzip.tmj",
        b64.as_bytes(),
        &[],
        &[],
        "layer 'walls': corrupt or truncated gzip data",
    );
}

#[test]
fn bad_ldtk_png_and_warnings() {
    let ldtk = read("ldtk-samples/Typical_TopDown_example.ldtk");
    refuses(
        "cut.ldtk",
        &ldtk.as_bytes()[..ldtk.len() / 2],
        &[],
        &[],
        "malformed JSON",
    );
    refuses(
        "level.ldtk",
        ldtk.as_bytes(),
        &[],
        &["--level", "Nope"],
        "no level named 'Nope' (there are: 'World_Level_0', 'World_Level_1', 'World_Level_2')",
    );
    refuses(
        "layer.ldtk",
        ldtk.as_bytes(),
        &[],
        &["--layer", "Nope"],
        "no IntGrid layer named 'Nope' (there are: 'Collisions')",
    );
    refuses(
        "rule.ldtk",
        ldtk.as_bytes(),
        &[],
        &["--solid", "gids:1"],
        "does not apply to LDtk input",
    );
    let sep = read("ldtk-samples/SeparateLevelFiles.ldtk");
    refuses(
        "sep.ldtk",
        sep.as_bytes(),
        &[],
        &["--layer", "IntGrid"],
        "World_Level_0.ldtkl: cannot read external level",
    );
    // Images.
    refuses(
        "text.png",
        b"hello, not an image",
        &[],
        &[],
        "not a readable PNG image",
    );
    // A property no tile has: a warning, not silence, and the (empty) output is written.
    let dir = scratch();
    let town = maps("phaser3-tilemap-blog-posts/post-1/assets/tilemaps/tuxemon-town.tmx");
    let out = dir.join("out.json");
    let o = run(&[
        path(&town),
        "--layer",
        "World",
        "--solid",
        "property:colides",
        "-o",
        path(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning")
            && stderr(&o).contains("no tile in any tileset has the property 'colides'"),
        "{}",
        stderr(&o)
    );
    assert!(out.exists());
}

#[test]
fn png_input() {
    let dir = scratch();
    let png = dir.join("level.png");
    // 3 × 2: opaque red, faint, clear / clear, opaque red, opaque blue.
    let px: [[u8; 4]; 6] = [
        [255, 0, 0, 255],
        [0, 0, 0, 60],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [255, 0, 0, 255],
        [0, 0, 255, 255],
    ];
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, 3, 2);
        enc.set_color(png::ColorType::Rgba);
        let mut w = enc.write_header().unwrap();
        w.write_image_data(&px.concat()).unwrap();
    }
    std::fs::write(&png, bytes).unwrap();
    let any = class_areas(&json(&run(&[path(&png)])));
    assert_eq!(any, [("solid".to_string(), 3)]);
    let red = class_areas(&json(&run(&[
        path(&png),
        "--class",
        "lava=color:#ff0000",
        "--class",
        "rest=alpha:50",
    ])));
    assert_eq!(red, [("lava".to_string(), 2), ("rest".to_string(), 2)]);
}

#[test]
fn piece_modes_in_every_format() {
    let cave = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/examples/cave.txt");
    let solid = std::fs::read_to_string(&cave).unwrap().matches('#').count() as i64;
    for (mode, corners) in [("triangles", 3..=3), ("convex", 3..=8), ("rects", 4..=4)] {
        let doc = json(&run(&[path(&cave), "--mode", mode]));
        assert_eq!(doc["mode"], mode);
        let pieces = doc["maps"][0]["classes"][0]["pieces"].as_array().unwrap();
        let area: i64 = pieces.iter().map(area2).sum();
        assert_eq!(area, 2 * solid, "{mode}: pieces cover the solid cells once");
        assert!(
            pieces
                .iter()
                .all(|p| corners.contains(&p.as_array().unwrap().len())),
            "{mode}"
        );
        let gj: Value = serde_json::from_slice(
            &run(&[path(&cave), "--mode", mode, "--format", "geojson"]).stdout,
        )
        .unwrap();
        assert_eq!(
            gj["features"].as_array().unwrap().len(),
            pieces.len(),
            "{mode}: a feature per piece"
        );
        let svg = String::from_utf8(run(&[path(&cave), "--mode", mode, "--format", "svg"]).stdout)
            .unwrap();
        assert_eq!(
            svg.matches("<path fill-opacity=").count(),
            pieces.len(),
            "{mode}: a path per piece"
        );
        assert!(
            svg.contains(r#"fill-opacity="0.6""#),
            "{mode}: alternating shades"
        );
    }
    // Convex pieces under a smaller cap; never more than the triangles.
    let count = |args: &[&str]| {
        let mut all = vec![path(&cave)];
        all.extend(args);
        json(&run(&all))["maps"][0]["classes"][0]["pieces"]
            .as_array()
            .unwrap()
            .len()
    };
    let (tri, four, eight) = (
        count(&["--mode", "triangles"]),
        count(&["--mode", "convex", "--max-vertices", "4"]),
        count(&["--mode", "convex"]),
    );
    assert!(eight <= four && four < tri, "{eight} {four} {tri}");
    // Tiled write-back of rects: rectangle objects, in pixels.
    let (dir, input) = map_with_external_tileset();
    let out = dir.join("rects.tmx");
    let o = run(&[
        path(&input),
        "--layer",
        "Tile Layer 1",
        "--mode",
        "rects",
        "-o",
        path(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let map = tiled::Loader::new().load_tmx_map(&out).unwrap();
    let layer = map.layers().last().unwrap().as_object_layer().unwrap();
    let mut area = 0.0;
    for obj in layer.objects() {
        let tiled::ObjectShape::Rect { width, height } = obj.shape else {
            panic!("a rectangle object")
        };
        assert_eq!(obj.user_type, "rect");
        area += width * height;
    }
    let doc = json(&run(&[path(&input), "--layer", "Tile Layer 1"]));
    assert_eq!(
        area as i64,
        class_areas(&doc)[0].1 * 32 * 32,
        "rectangles cover the solid tiles, in pixels"
    );
}
