//! The binary on real maps (Tiled, LDtk, PNG): outputs, classes, Tiled
//! write-back, and piece modes in every format (bad input: `bad_maps.rs`).

mod common;

use common::*;
use serde_json::Value;
use std::path::Path;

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
    for (mode, corners) in [
        ("triangles", 3..=3),
        ("convex", 3..=8),
        ("rects", 4..=4),
        ("slabs", 4..=4),
    ] {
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

#[test]
fn json_input_is_read_by_content() {
    // An LDtk project saved as .json reads as LDtk, the same as its .ldtk.
    let dir = scratch();
    let ldtk = maps("ldtk-samples/Typical_2D_platformer_example.ldtk");
    let renamed = dir.join("platformer.json");
    std::fs::copy(&ldtk, &renamed).unwrap();
    let args = ["--class", "ground=1,3", "--class", "ladder=2"];
    let as_json = json(&run(&[&[path(&renamed)][..], &args].concat()));
    let as_ldtk = json(&run(&[&[path(&ldtk)][..], &args].concat()));
    assert_eq!(as_json, as_ldtk);
    assert!(as_json["maps"].as_array().unwrap().len() > 1);
}

#[test]
fn write_back_keeps_map_attributes_that_hold_quotes() {
    // A legal class='say "hi"' on <map>: written back, the map still parses
    // and the attribute reads the same.
    let (dir, input) = map_with_external_tileset();
    let text = std::fs::read_to_string(&input).unwrap();
    let quoted = text.replacen("<map ", "<map class='say \"hi\" &amp; go' ", 1);
    std::fs::write(&input, quoted).unwrap();
    let out = dir.join("quoted.tmx");
    let o = run(&[path(&input), "--layer", "Tile Layer 1", "-o", path(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let map = tiled::Loader::new().load_tmx_map(&out).unwrap();
    assert_eq!(map.user_type, "say \"hi\" & go");
}

#[test]
fn world_coordinates_that_overflow_are_a_usage_error() {
    let cave = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/examples/cave.txt");
    let cases: [&[&str]; 2] = [
        &["--tile-size", "1e308"],
        &["--tile-size", "1e306", "--origin", "1.7e308,0"],
    ];
    for args in cases {
        let dir = scratch();
        let out = dir.join("out.json");
        let o = run(&[&[path(&cave)][..], args, &["-o", path(&out)]].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("not finite"),
            "{args:?}: {}",
            stderr(&o)
        );
        assert!(!out.exists(), "{args:?}: nothing written");
    }
}
