//! Every kind of bad real-map input through the binary: exit 1, a message
//! naming the file and the cause, nothing written.

mod common;

use common::*;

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
        "no tile layer named 'Nope' (there are: 'Tile Layer 1'; not read: object layers 'Object group' (read with --objects))",
    );
    // Two tile layers, neither named nor holding tiles marked as collision.
    let layer_xml = &zlib[zlib.find("<layer").unwrap()..zlib.find("</layer>").unwrap() + 8];
    let two = zlib.replace(
        "</map>",
        &(layer_xml.replace("Tile Layer 1", "Tile Layer 2") + "</map>"),
    );
    refuses(
        "default.tmx",
        two.as_bytes(),
        &[],
        &[],
        "choose with --layer from: 'Tile Layer 1', 'Tile Layer 2'; not read: object layers 'Object group'",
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
    // A .json is read by content: neither a Tiled map nor an LDtk project, or not JSON.
    refuses(
        "other.json",
        br#"{"type":"FeatureCollection"}"#,
        &[],
        &[],
        "neither a Tiled map",
    );
    refuses("cut.json", b"{\"orientation\":", &[], &[], "malformed JSON");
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
        "no IntGrid layer named 'Nope' (there are: 'Collisions'; not read: layers 'Entities'",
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
