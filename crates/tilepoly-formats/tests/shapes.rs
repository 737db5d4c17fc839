//! Built-in tile shapes by value (`--shape VALUE=KIND`) through the readers
//! and the writers (docs/shapes.md).

use std::path::Path;
use tilepoly::{build_shaped, BuildOptions, BuiltinShape, Corner, Mode, Point, SUBTILE};
use tilepoly_formats::input::{read_csv, read_text, read_tmx};
use tilepoly_formats::output::{write_json, write_tiled, TiledForm};
use tilepoly_formats::{
    Document, Map, MapGeometry, NoResources, ReadOptions, ShapeSpec, Transform,
};

fn shapes(specs: &[&str]) -> ReadOptions {
    ReadOptions::default().with_shapes(specs.iter().map(|s| s.parse::<ShapeSpec>().unwrap()))
}

/// The JSON of `map`'s classes in `mode`, at tile size 1 or the map's pixels.
fn json(map: &Map, mode: Mode, transform: Transform) -> serde_json::Value {
    let classes = map
        .classes
        .iter()
        .map(|c| {
            let opts = BuildOptions::default().with_mode(mode);
            (c.name.clone(), build_shaped(&c.to_shaped().unwrap(), &opts))
        })
        .collect();
    let doc = Document::of_maps(transform, vec![MapGeometry::new(map, classes)]);
    let mut out = Vec::new();
    write_json(&mut out, &doc).unwrap();
    serde_json::from_slice(&out).unwrap()
}

#[test]
fn csv_values_take_their_shapes_and_the_json_carries_halves_exactly() {
    let map = read_csv(
        b"0,2,3\n1,1,1\n",
        &shapes(&["2=slope45-br", "3=half-bottom"]),
    )
    .unwrap();
    let class = &map.classes[0];
    assert_eq!(
        class.grid.count_solid(),
        3,
        "the floor; the shaped cells are not full"
    );
    assert_eq!(class.shaped.len(), 2);
    let v = json(&map, Mode::Outlines, Transform::default());
    let c = &v["maps"][0]["classes"][0];
    assert_eq!(c["subtile"], SUBTILE);
    let outer = c["polygons"][0]["outer"].clone();
    let want: serde_json::Value =
        serde_json::from_str("[[2,0],[2,0.5],[3,0.5],[3,2],[0,2],[0,1],[1,1]]").unwrap();
    assert_eq!(outer, want);
}

#[test]
fn a_value_without_a_shape_and_a_full_shape_are_full_cells() {
    let map = read_csv(b"2,3\n", &shapes(&["3=full"])).unwrap();
    assert_eq!(map.classes[0].grid.count_solid(), 2);
    assert!(!map.classes[0].has_shapes());
}

#[test]
fn shapes_follow_the_class_rules() {
    // Value 2 is not solid under this rule, so its shape does not count.
    let opts = shapes(&["2=slope45-br"]).with_solid("1".parse().unwrap());
    let map = read_csv(b"2,1\n", &opts).unwrap();
    assert!(!map.classes[0].has_shapes());
    assert_eq!(map.classes[0].grid.count_solid(), 1);
}

#[test]
fn formats_without_values_refuse_shapes() {
    let e = read_text(b"#.\n", &shapes(&["1=full"])).unwrap_err();
    assert!(e.to_string().contains("--shape"), "{e}");
}

const TMX: &str = r#"<map version="1.10" orientation="orthogonal" width="3" height="2" tilewidth="16" tileheight="16" nextlayerid="2" nextobjectid="1">
 <tileset firstgid="1" name="t" tilewidth="16" tileheight="16" tilecount="4" columns="4"/>
 <layer id="1" name="collision" width="3" height="2"><data encoding="csv">
0,2,2147483650,
1,1,1
</data></layer>
</map>"#;

#[test]
fn tiled_gids_take_shapes_and_their_flips_flip_them() {
    let loaded = read_tmx(
        Path::new("m.tmx"),
        TMX.as_bytes(),
        &mut NoResources,
        &shapes(&["2=slope45-br"]),
    )
    .unwrap();
    let class = &loaded.maps[0].classes[0];
    let s = class.to_shaped().unwrap();
    let got: Vec<(u32, u32, tilepoly::TileShape)> =
        s.shaped().map(|(x, y, t)| (x, y, t.clone())).collect();
    // Gid 2 as is, and gid 2 flipped horizontally (bit 31): the other slope.
    assert_eq!(
        got,
        [
            (1, 0, BuiltinShape::Slope45(Corner::BottomRight).shape()),
            (2, 0, BuiltinShape::Slope45(Corner::BottomLeft).shape()),
        ]
    );
    // Together a hill: one polygon, its peak at the middle of x = 2.
    let out = tilepoly::shaped_outlines(&s, &Default::default());
    assert_eq!(out.ring(0).unwrap()[0], Point::new(2 * SUBTILE, 0));
}

#[test]
fn tiled_write_back_carries_fractional_pixels() {
    // Half tiles on 5-px tiles put vertices at 2.5 px.
    let tmx = TMX.replace("\"16\"", "\"5\"");
    let opts = shapes(&["2=half-bottom"]);
    let loaded = read_tmx(Path::new("m.tmx"), tmx.as_bytes(), &mut NoResources, &opts).unwrap();
    let map = &loaded.maps[0];
    let classes = map
        .classes
        .iter()
        .map(|c| {
            (
                c.name.clone(),
                build_shaped(&c.to_shaped().unwrap(), &BuildOptions::default()),
            )
        })
        .collect();
    let doc = Document::of_maps(map.transform(), vec![MapGeometry::new(map, classes)]);
    let mut out = Vec::new();
    write_tiled(&mut out, tmx.as_bytes(), TiledForm::Tmx, &doc).unwrap();
    let text = String::from_utf8(out).unwrap();
    // The floor with two half tiles on it: the object starts at (5, 2.5).
    assert!(text.contains(r#"x="5" y="2.5""#), "{text}");
    assert!(
        text.contains(r#"points="0,0 10,0 10,7.5 -5,7.5 -5,2.5 0,2.5""#),
        "{text}"
    );
    // And the JSON of the same document reads 2.5 back exactly.
    let mut out = Vec::new();
    write_json(&mut out, &doc).unwrap();
    assert!(String::from_utf8(out).unwrap().contains("[5,2.5]"));
}

const OBJECTS_TMX: &str = r#"<map version="1.10" orientation="orthogonal" width="4" height="3" tilewidth="16" tileheight="16" nextlayerid="4" nextobjectid="9">
 <tileset firstgid="1" name="t" tilewidth="16" tileheight="16" tilecount="4" columns="4">
  <tile id="1"><objectgroup><object id="1" x="0" y="8" width="16" height="8"/></objectgroup></tile>
 </tileset>
 <layer id="1" name="art" width="4" height="3"><data encoding="csv">
1,1,1,1,
0,0,0,0,
1,1,1,1
</data></layer>
 <objectgroup id="3" name="Collisions" offsetx="0" offsety="0">
  <object id="1" x="0" y="32" width="64" height="16"/>
  <object id="2" type="OneWay" x="8" y="16"><polygon points="0,0 8,-8 16,0"/></object>
  <object id="4" gid="2147483650" x="32" y="32" width="32" height="16"/>
  <object id="5" x="1" y="1"><point/></object>
  <object id="6" x="48" y="0" width="16" height="8" rotation="90"/>
 </objectgroup>
</map>"#;

/// Rings in pixels.
type Rings = Vec<Vec<(f64, f64)>>;

/// The rings of `map`'s classes in pixels, by class name.
fn pixel_rings(map: &Map) -> Vec<(String, Rings)> {
    map.classes
        .iter()
        .map(|c| {
            let g = build_shaped(&c.to_shaped().unwrap(), &BuildOptions::default());
            let t = map.transform().with_unit_of(g.unit());
            let rings = g
                .rings()
                .map(|r| {
                    r.iter()
                        .map(|&p| {
                            let [x, y] = t.apply(p);
                            (x, y)
                        })
                        .collect()
                })
                .collect();
            (c.name.clone(), rings)
        })
        .collect()
}

#[test]
fn object_layers_named_like_collision_are_read_rotated_flipped_and_by_class() {
    let opts = ReadOptions::default().with_classes([
        "oneway=class:OneWay".parse().unwrap(),
        "solid=any".parse().unwrap(),
    ]);
    let loaded = read_tmx(
        Path::new("m.tmx"),
        OBJECTS_TMX.as_bytes(),
        &mut NoResources,
        &opts,
    )
    .unwrap();
    assert!(
        loaded
            .notes
            .iter()
            .any(|n| n.contains("read only object layer 'Collisions'")),
        "{:?}",
        loaded.notes
    );
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.contains("1 object without area")),
        "{:?}",
        loaded.warnings
    );
    let rings = pixel_rings(&loaded.maps[0]);
    // The OneWay triangle alone in its class.
    assert_eq!(
        rings[0],
        (
            "oneway".to_string(),
            vec![vec![(16.0, 8.0), (24.0, 16.0), (8.0, 16.0)]]
        )
    );
    let solid = &rings[1].1;
    // The 16 × 8 rectangle rotated 90° clockwise about (48, 0): x 40..48, y 0..16.
    assert_eq!(
        solid[0],
        [(40.0, 0.0), (48.0, 0.0), (48.0, 16.0), (40.0, 16.0)]
    );
    // The floor, and on it the tile object: gid 2 flipped horizontally, drawn
    // 32 × 16 from its bottom-left corner (32, 32): its tile's bottom half,
    // scaled, is y 24..32 over x 32..64.
    assert_eq!(
        solid[1],
        [
            (32.0, 24.0),
            (64.0, 24.0),
            (64.0, 48.0),
            (0.0, 48.0),
            (0.0, 32.0),
            (32.0, 32.0)
        ]
    );
    assert_eq!(solid.len(), 2);
    // Unknown object layers are named with those there are.
    let e = read_tmx(
        Path::new("m.tmx"),
        OBJECTS_TMX.as_bytes(),
        &mut NoResources,
        &ReadOptions::default().with_objects(["Nope"]),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("no object layer named 'Nope' (there are: 'Collisions')"),
        "{e}"
    );
}

#[test]
fn tiled_json_object_layers_read_as_the_xml_ones() {
    let tmj = r#"{"type":"map","orientation":"orthogonal","width":4,"height":3,"tilewidth":16,"tileheight":16,"infinite":false,
      "tilesets":[{"firstgid":1,"name":"t","tilewidth":16,"tileheight":16,"tilecount":4,"columns":4,
        "tiles":[{"id":1,"objectgroup":{"type":"objectgroup","objects":[{"id":1,"x":0,"y":8,"width":16,"height":8}]}}]}],
      "layers":[{"type":"tilelayer","name":"art","width":4,"height":3,"data":[1,1,1,1,0,0,0,0,1,1,1,1]},
        {"type":"objectgroup","name":"Collisions","objects":[
          {"id":1,"x":0,"y":32,"width":64,"height":16},
          {"id":2,"type":"OneWay","x":8,"y":16,"polygon":[{"x":0,"y":0},{"x":8,"y":-8},{"x":16,"y":0}]},
          {"id":4,"gid":2147483650,"x":32,"y":32,"width":32,"height":16},
          {"id":5,"x":1,"y":1,"point":true},
          {"id":6,"x":48,"y":0,"width":16,"height":8,"rotation":90}]}]}"#;
    let opts = ReadOptions::default().with_classes([
        "oneway=class:OneWay".parse().unwrap(),
        "solid=any".parse().unwrap(),
    ]);
    let json = tilepoly_formats::input::read_tmj(
        Path::new("m.tmj"),
        tmj.as_bytes(),
        &mut NoResources,
        &opts,
    )
    .unwrap();
    let xml = read_tmx(
        Path::new("m.tmx"),
        OBJECTS_TMX.as_bytes(),
        &mut NoResources,
        &opts,
    )
    .unwrap();
    assert_eq!(pixel_rings(&json.maps[0]), pixel_rings(&xml.maps[0]));
}

/// Object templates: `.tx` (XML) in both map forms, `.tj` (JSON) in a JSON
/// map; a template's tile object takes its tile from the template's tileset.
fn template_files() -> std::collections::HashMap<std::path::PathBuf, Vec<u8>> {
    let files = [
        (
            "t/ramp.tx",
            r#"<?xml version="1.0" encoding="UTF-8"?>
<template>
 <object name="ramp"><properties><property name="kind" value="ramp"/></properties><polygon points="0,0 16,0 16,-16"/></object>
</template>"#,
        ),
        (
            "t/crate.tx",
            r#"<?xml version="1.0" encoding="UTF-8"?>
<template>
 <tileset firstgid="1" source="../props.tsx"/>
 <object name="crate" gid="1" width="16" height="16"/>
</template>"#,
        ),
        (
            "props.tsx",
            r#"<?xml version="1.0" encoding="UTF-8"?>
<tileset version="1.10" name="props" tilewidth="16" tileheight="16" tilecount="1" columns="1">
 <image source="props.png" width="16" height="16"/>
 <tile id="0"><objectgroup><object id="1" x="0" y="8" width="16" height="8"/></objectgroup></tile>
</tileset>"#,
        ),
        (
            "t/box.tj",
            r#"{"type":"template","object":{"name":"box","width":32,"height":16,"rotation":0,"visible":true,
              "properties":[{"name":"kind","type":"string","value":"box"}]}}"#,
        ),
    ];
    files
        .into_iter()
        .map(|(k, v)| (std::path::PathBuf::from(k), v.as_bytes().to_vec()))
        .collect()
}

#[test]
fn object_templates_are_read_in_both_map_forms() {
    let tmx = r#"<?xml version="1.0" encoding="UTF-8"?>
<map version="1.10" orientation="orthogonal" renderorder="right-down" width="4" height="4" tilewidth="16" tileheight="16" infinite="0">
 <objectgroup id="1" name="Collisions">
  <object id="1" template="t/ramp.tx" x="0" y="48"/>
  <object id="2" template="t/crate.tx" x="16" y="32"/>
 </objectgroup>
</map>"#;
    let tmj = r#"{"type":"map","orientation":"orthogonal","width":4,"height":4,"tilewidth":16,"tileheight":16,"infinite":false,
      "tilesets":[],
      "layers":[{"type":"objectgroup","name":"Collisions","objects":[
        {"id":1,"template":"t/ramp.tx","x":0,"y":48},
        {"id":2,"template":"t/crate.tx","x":16,"y":32},
        {"id":3,"template":"t/box.tj","x":32,"y":0,"width":16,
         "properties":[{"name":"kind","type":"string","value":"small box"}]}]}]}"#;
    let opts = ReadOptions::default().with_classes([
        "ramps=property:kind=ramp".parse().unwrap(),
        "boxes=property:kind=small box".parse().unwrap(),
        "solid=any".parse().unwrap(),
    ]);
    let xml = read_tmx(
        Path::new("m.tmx"),
        tmx.as_bytes(),
        &mut template_files(),
        &opts,
    )
    .unwrap();
    let json = tilepoly_formats::input::read_tmj(
        Path::new("m.tmj"),
        tmj.as_bytes(),
        &mut template_files(),
        &opts,
    )
    .unwrap();
    let (x, j) = (pixel_rings(&xml.maps[0]), pixel_rings(&json.maps[0]));
    // The ramp (its template's property picks its class): the triangle from (0, 48).
    let ramp = vec![vec![(16.0, 32.0), (16.0, 48.0), (0.0, 48.0)]];
    assert_eq!(x[0], ("ramps".to_string(), ramp.clone()));
    assert_eq!(j[0], ("ramps".to_string(), ramp));
    // The box: its template's 32 × 16 rectangle, 16 wide as the instance
    // says, its property overridden by the instance's.
    assert_eq!(
        j[1],
        (
            "boxes".to_string(),
            vec![vec![(32.0, 0.0), (48.0, 0.0), (48.0, 16.0), (32.0, 16.0)]]
        )
    );
    // The crate: a tile object of the template's own tileset, drawn from
    // its bottom-left corner (16, 32); its tile's collision is the bottom half.
    let crate_ = vec![vec![(16.0, 24.0), (32.0, 24.0), (32.0, 32.0), (16.0, 32.0)]];
    assert_eq!(x[2], ("solid".to_string(), crate_.clone()));
    assert_eq!(j[2], ("solid".to_string(), crate_));
}

#[test]
fn a_missing_or_broken_template_is_an_error_naming_it() {
    let tmj = |template: &str| {
        format!(
            r#"{{"type":"map","orientation":"orthogonal","width":2,"height":2,"tilewidth":16,"tileheight":16,
          "tilesets":[],"layers":[{{"type":"objectgroup","name":"Collisions","objects":[
            {{"id":1,"template":"{template}","x":0,"y":0}}]}}]}}"#
        )
    };
    let mut files = template_files();
    files.insert(
        "t/tile.tj".into(),
        br#"{"type":"template","object":{"gid":3,"width":16,"height":16}}"#.to_vec(),
    );
    files.insert(
        "t/bad.tx".into(),
        b"<template><object><polygon points=\"0,0 1\"/></object></template>".to_vec(),
    );
    for (template, want) in [
        ("t/nope.tj", "t/nope.tj"),
        ("t/tile.tj", "a tile object, but no tileset"),
        ("t/bad.tx", "a point '1' that is not x,y"),
    ] {
        let e = tilepoly_formats::input::read_tmj(
            Path::new("m.tmj"),
            tmj(template).as_bytes(),
            &mut files,
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains(want), "{template}: {e}");
        assert!(e.to_string().contains(template), "{template}: {e}");
    }
}

#[test]
fn a_large_template_named_many_times_is_refused_before_it_is_copied() {
    // A 100,000-point polygon template and 200 instances: 2 × 10^7 points
    // to copy from a map of a few kB (refused after 41 copies).
    let points: Vec<String> = (0..100_000)
        .map(|i| format!("{{\"x\":{},\"y\":{}}}", i % 7, i % 5))
        .collect();
    let mut files = template_files();
    files.insert(
        "t/huge.tj".into(),
        format!(
            r#"{{"type":"template","object":{{"polygon":[{}]}}}}"#,
            points.join(",")
        )
        .into_bytes(),
    );
    let objects: Vec<String> = (0..200)
        .map(|i| format!(r#"{{"id":{i},"template":"t/huge.tj","x":0,"y":0}}"#))
        .collect();
    let tmj = format!(
        r#"{{"type":"map","orientation":"orthogonal","width":2,"height":2,"tilewidth":16,"tileheight":16,
          "tilesets":[],"layers":[{{"type":"objectgroup","name":"Collisions","objects":[{}]}}]}}"#,
        objects.join(",")
    );
    let e = tilepoly_formats::input::read_tmj(
        Path::new("m.tmj"),
        tmj.as_bytes(),
        &mut files,
        &ReadOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("t/huge.tj"), "{e}");
    assert!(
        e.to_string().contains("more than 4194304 polygon points"),
        "{e}"
    );
}

#[test]
fn templates_of_a_json_tilesets_collision_objects_are_read_relative_to_it() {
    // A tile whose collision object is the ramp template: in an embedded
    // tileset (relative to the map) and in an external one (relative to it).
    let mut files = template_files();
    files.insert(
        "ts/ramps.tsj".into(),
        br#"{"type":"tileset","name":"r","tilewidth":16,"tileheight":16,"tilecount":1,"columns":1,
          "tiles":[{"id":0,"objectgroup":{"type":"objectgroup","objects":[
            {"id":1,"template":"../t/ramp.tx","x":0,"y":16}]}}]}"#
            .to_vec(),
    );
    let tmj = r#"{"type":"map","orientation":"orthogonal","width":2,"height":1,"tilewidth":16,"tileheight":16,
      "tilesets":[{"firstgid":1,"name":"e","tilewidth":16,"tileheight":16,"tilecount":1,"columns":1,
          "tiles":[{"id":0,"objectgroup":{"type":"objectgroup","objects":[
            {"id":1,"template":"t/ramp.tx","x":0,"y":16}]}}]},
        {"firstgid":2,"source":"ts/ramps.tsj"}],
      "layers":[{"type":"tilelayer","name":"Collision","width":2,"height":1,"data":[1,2]}]}"#;
    let opts = ReadOptions::default().with_classes(["solid=shapes".parse().unwrap()]);
    let json =
        tilepoly_formats::input::read_tmj(Path::new("m.tmj"), tmj.as_bytes(), &mut files, &opts)
            .unwrap();
    // Both tiles: the ramp's triangle from their bottom-left corner, two
    // polygons meeting at the point (16, 16).
    assert_eq!(
        pixel_rings(&json.maps[0]),
        vec![(
            "solid".to_string(),
            vec![
                vec![(16.0, 0.0), (16.0, 16.0), (0.0, 16.0)],
                vec![(32.0, 0.0), (32.0, 16.0), (16.0, 16.0)]
            ]
        )]
    );
}
