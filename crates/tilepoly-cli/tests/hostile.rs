//! Hostile and unusual inputs through the binary, one test per class of
//! failure the adversarial run found (issue 13): memory bounded by the
//! declared size, no stack overflow, referenced files checked, output files
//! cleaned up, clear messages, real Tiled forms that must load, first-run
//! guesses, write-back elsewhere, LDtk names and placement.

mod common;

use common::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn put(dir: &Path, name: &str, content: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// Exit 1, the file named, `cause` in the message.
#[track_caller]
fn fails(o: &Output, file: &Path, cause: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains(&file.display().to_string()),
        "names the file: {e}"
    );
    assert!(e.contains(cause), "expected {cause:?} in {e}");
}

/// The binary under an address-space limit of `kib` KiB (sh's `ulimit -v`).
fn run_limited(kib: u64, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_tilepoly"))
        .args(args)
        .output()
        .unwrap()
}

fn base64(bytes: &[u8]) -> String {
    use base64::Engine;
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

fn zlib(bytes: &[u8]) -> Vec<u8> {
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    z.write_all(bytes).unwrap();
    z.finish().unwrap()
}

const TILESET: &str =
    r#"<tileset firstgid="1" name="t" tilewidth="8" tileheight="8" tilecount="4" columns="4"/>"#;

fn tmx(n: u32, data: &str, compression: &str) -> String {
    format!(
        r#"<map version="1.10" orientation="orthogonal" width="{n}" height="{n}" tilewidth="8" tileheight="8">
 {TILESET}
 <layer name="walls" width="{n}" height="{n}"><data encoding="base64" compression="{compression}">{data}</data></layer>
</map>"#
    )
}

#[test]
fn memory_is_bounded_by_the_declared_size() {
    // 4096² cells: the bound is 64 MiB + 2 bytes a cell = 96 MiB of address
    // space. Decoding the layer twice at 16 bytes a cell (as the tiled crate
    // did) needs 256 MiB; a vector of gids alone 64 MiB more than the bound allows.
    let n = 4096u32;
    let cells = (n * n) as usize;
    let dir = scratch();
    let zeros = vec![0u8; cells * 4];
    let ones: Vec<u8> = std::iter::repeat_n(1u32.to_le_bytes(), cells)
        .flatten()
        .collect();
    let zstd_ones = zstd::encode_all(&ones[..], 3).unwrap();
    let zlib_ones = base64(&zlib(&ones));
    let maps = [
        put(&dir, "zeros.tmx", tmx(n, &base64(&zlib(&zeros)), "zlib")),
        put(&dir, "ones.tmx", tmx(n, &zlib_ones, "zlib")),
        put(&dir, "ones-zstd.tmx", tmx(n, &base64(&zstd_ones), "zstd")),
        put(
            &dir,
            "ones.tmj",
            format!(
                r#"{{"orientation":"orthogonal","width":{n},"height":{n},"tilewidth":8,"tileheight":8,
                "tilesets":[{{"firstgid":1,"name":"t","tilecount":4}}],
                "layers":[{{"type":"tilelayer","name":"walls","width":{n},"height":{n},
                  "encoding":"base64","compression":"zlib","data":"{zlib_ones}"}}]}}"#
            ),
        ),
    ];
    drop((zeros, ones));
    for map in &maps {
        let out = dir.join("out.json");
        let o = run_limited(96 << 10, &[path(map), "-o", path(&out)]);
        assert!(o.status.success(), "{}: {}", map.display(), stderr(&o));
        let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
        let polygons = doc["maps"][0]["classes"][0]["polygons"].as_array().unwrap();
        let full = !map.to_string_lossy().contains("zeros");
        assert_eq!(polygons.len(), full as usize, "{}", map.display());
    }
    // A 1-bit PNG, white (not solid): the image is decoded row by row.
    let png = dir.join("white.png");
    let mut e = png::Encoder::new(std::fs::File::create(&png).unwrap(), n, n);
    e.set_color(png::ColorType::Grayscale);
    e.set_depth(png::BitDepth::One);
    let mut w = e.write_header().unwrap();
    w.write_image_data(&vec![0xff; cells / 8]).unwrap();
    w.finish().unwrap();
    let o = run_limited(96 << 10, &[path(&png), "-o", path(&dir.join("png.json"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("no transparency"), "{}", stderr(&o));
    // An edit script filling every cell of it: 16 M edited cells are not
    // remembered one by one (40 bytes each would be 640 MiB).
    let script = put(
        &dir,
        "fill.txt",
        format!("fill 0 0 {n} {n} 1\nupdate\nset 5 5 0\n"),
    );
    let out = dir.join("fill.jsonl");
    let o = run_limited(
        96 << 10,
        &[
            path(&png),
            "--solid",
            "dark",
            "--edits",
            path(&script),
            "-o",
            path(&out),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3, "update 0 (nothing), the fill, the hole");
    assert_eq!(lines[1]["added"].as_array().unwrap().len(), 1);
    assert_eq!(lines[2]["added"][0]["holes"].as_array().unwrap().len(), 1);
}

#[test]
fn nesting_and_reference_cycles_are_refused_naming_the_file() {
    let dir = scratch();
    let head = format!(
        r#"<map version="1.10" orientation="orthogonal" width="1" height="1" tilewidth="8" tileheight="8">{TILESET}"#
    );
    let layer = r#"<layer name="walls" width="1" height="1"><data encoding="csv">1</data></layer>"#;
    // 10,000 nested groups.
    let groups = format!(
        "{head}{}{layer}{}</map>",
        r#"<group name="g">"#.repeat(10_000),
        "</group>".repeat(10_000)
    );
    let map = put(&dir, "groups.tmx", groups);
    fails(&run(&[path(&map)]), &map, "nested more than 100 deep");
    // 20,000 nested class properties.
    let props = format!(
        r#"{head}<layer name="walls" width="1" height="1">{}{}<data encoding="csv">1</data></layer></map>"#,
        r#"<properties><property name="p" type="class">"#.repeat(20_000),
        "</property></properties>".repeat(20_000)
    );
    let map = put(&dir, "props.tmx", props);
    fails(&run(&[path(&map)]), &map, "nested more than 100 deep");
    // A template whose object is an instance of itself.
    put(
        &dir,
        "self.tx",
        r#"<?xml version="1.0"?><template><object template="self.tx"/></template>"#,
    );
    let objects = format!(
        r#"{head}{layer}<objectgroup id="2" name="o"><object id="1" template="self.tx"/></objectgroup></map>"#
    );
    let map = put(&dir, "template.tmx", objects);
    let o = run(&[path(&map)]);
    fails(&o, &map, "a cycle");
    assert!(stderr(&o).contains("self.tx"), "{}", stderr(&o));
    // A tileset whose tile's template refers back to that tileset.
    put(
        &dir,
        "ts.tsx",
        r#"<tileset name="ts" tilewidth="8" tileheight="8" tilecount="1" columns="1">
        <tile id="0"><objectgroup><object id="1" template="back.tx"/></objectgroup></tile></tileset>"#,
    );
    put(
        &dir,
        "back.tx",
        r#"<template><tileset firstgid="1" source="ts.tsx"/><object gid="1"/></template>"#,
    );
    let map = put(
        &dir,
        "tileset.tmx",
        format!(
            r#"<map version="1.10" orientation="orthogonal" width="1" height="1" tilewidth="8" tileheight="8"><tileset firstgid="1" source="ts.tsx"/>{layer}</map>"#
        ),
    );
    fails(&run(&[path(&map)]), &map, "a cycle");
}

#[test]
fn referenced_files_are_checked_and_named() {
    let dir = scratch();
    let with = |name: &str, source: &str| {
        put(
            &dir,
            name,
            format!(
                r#"<map version="1.10" orientation="orthogonal" width="1" height="1" tilewidth="8" tileheight="8">
                <tileset firstgid="1" source="{source}"/>
                <layer name="walls" width="1" height="1"><data encoding="csv">1</data></layer></map>"#
            ),
        )
    };
    // A device: refused at once, not read for gigabytes.
    let map = with("zero.tmx", "/dev/zero");
    let o = run(&[path(&map)]);
    fails(
        &o,
        &map,
        "/dev/zero: cannot read external tileset: is not a regular file",
    );
    // Not XML at all.
    let map = with("passwd.tmx", "/etc/passwd");
    fails(
        &run(&[path(&map)]),
        &map,
        "/etc/passwd: cannot read external tileset: no XML element",
    );
    // A truncated tileset, and a folder.
    put(
        &dir,
        "cut.tsx",
        r#"<tileset name="t" tilewidth="8" tileheight="8" tilecount="4" col"#,
    );
    let map = with("cut.tmx", "cut.tsx");
    fails(
        &run(&[path(&map)]),
        &map,
        "cut.tsx: cannot read external tileset: ",
    );
    std::fs::create_dir(dir.join("folder.tsx")).unwrap();
    let map = with("folder.tmx", "folder.tsx");
    fails(
        &run(&[path(&map)]),
        &map,
        "folder.tsx: cannot read external tileset: is a directory",
    );
    // A tileset the tiled crate refuses (no tile size) is named, not just the crate's words.
    put(
        &dir,
        "bad.tsx",
        r#"<tileset name="t" tilecount="4" columns="4"/>"#,
    );
    let map = with("bad.tmx", "bad.tsx");
    fails(
        &run(&[path(&map)]),
        &map,
        "bad.tsx: cannot read external tileset: ",
    );
    // The map's own problem is not "a file the map refers to".
    let huge = put(
        &dir,
        "huge.tmx",
        format!(
            r#"<map version="1.10" orientation="orthogonal" width="1" height="1" tilewidth="8" tileheight="8">
            <tileset firstgid="1" name="t" tilewidth="8" tileheight="8" tilecount="{}" columns="4"/>
            <layer name="walls" width="1" height="1"><data encoding="csv">1</data></layer></map>"#,
            1u64 << 30
        ),
    );
    let o = run(&[path(&huge)]);
    fails(&o, &huge, "more than the 16777216 tilepoly accepts");
    assert!(!stderr(&o).contains("refers to"), "{}", stderr(&o));
}

/// The temporary files in `dir`.
fn temps(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".tilepoly-"))
        .collect()
}

#[test]
fn output_files_keep_their_mode_take_long_names_and_leave_nothing_behind() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch();
    let map = put(&dir, "m.txt", "#.\n##\n");
    // A 255-byte name (the longest most file systems take).
    let long = dir.join(format!("{}.json", "n".repeat(250)));
    let o = run(&[path(&map), "-o", path(&long)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(long.exists());
    // A replaced file keeps its mode.
    let private = put(&dir, "private.json", "old");
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    assert!(run(&[path(&map), "-o", path(&private)]).status.success());
    let mode = std::fs::metadata(&private).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o600);
    assert!(std::fs::read_to_string(&private)
        .unwrap()
        .contains("polygons"));
    // A killed run's temporary file (its process gone) is removed by the next
    // run writing the same file; another output's is left alone.
    let out = dir.join("out.json");
    assert!(run(&[path(&map), "-o", path(&out)]).status.success());
    let mut first = temps(&dir);
    assert!(first.is_empty(), "{first:?}");
    // Make one as a run killed with SIGKILL would leave it: a live run's name
    // with a process id that is not running.
    let mut child = Command::new(env!("CARGO_BIN_EXE_tilepoly"))
        .args([path(&map), "-o", path(&out)])
        .spawn()
        .unwrap();
    let pid = child.id();
    child.wait().unwrap();
    let hash = {
        let name = b"out.json";
        name.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
            (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
        })
    };
    let stale = format!(".tilepoly-{hash:016x}.{pid}.tmp");
    let other = format!(".tilepoly-{:016x}.{pid}.tmp", hash ^ 1);
    put(&dir, &stale, "half");
    put(&dir, &other, "half");
    assert!(run(&[path(&map), "-o", path(&out)]).status.success());
    first = temps(&dir);
    assert_eq!(
        first,
        [other],
        "only the stale temporary of out.json is removed"
    );
}

#[test]
fn a_terminated_run_removes_its_temporary_file() {
    let dir = scratch();
    // A checkerboard: millions of vertices, so writing takes a while.
    let n = 1600;
    let mut grid = String::with_capacity(n * (n + 1));
    for y in 0..n {
        grid.extend((0..n).map(|x| if (x + y) % 2 == 0 { '#' } else { '.' }));
        grid.push('\n');
    }
    let map = put(&dir, "checker.txt", grid);
    let out = put(&dir, "out.json", "old");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tilepoly"))
        .args([path(&map), "-o", path(&out)])
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while temps(&dir).is_empty() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let found = !temps(&dir).is_empty();
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    let status = child.wait().unwrap();
    if found && status.code() == Some(130) {
        assert!(temps(&dir).is_empty(), "{:?}", temps(&dir));
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    } else {
        // The run finished before the signal: the output is whole.
        assert!(status.success());
        assert!(temps(&dir).is_empty());
        assert!(std::fs::read_to_string(&out).unwrap().ends_with("}\n"));
    }
    assert!(found, "the run wrote through a temporary file");
}

#[test]
fn messages_are_clear() {
    let dir = scratch();
    // A NUL in a CSV field is shown escaped, not raw.
    let csv = put(&dir, "nul.csv", b"0,1\n0,\0x\n");
    let o = run(&[path(&csv)]);
    fails(&o, &csv, r"'\0x' is not an integer");
    assert!(!o.stderr.contains(&0), "no raw NUL");
    // Negative numbers are values, not "use '-- -1'".
    let txt = put(&dir, "m.txt", "#\n");
    for (flag, value) in [
        ("--tile-size", "-1"),
        ("--max-cells", "-5"),
        ("--connectivity", "-4"),
    ] {
        let o = run(&[path(&txt), flag, value]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains(&format!("invalid value '{value}'")), "{e}");
        assert!(!e.contains("tip:"), "{e}");
    }
    // JSON data of the wrong type names the layer, not serde's internals.
    let tmj = put(
        &dir,
        "type.tmj",
        r#"{"orientation":"orthogonal","width":1,"height":1,"tilewidth":8,"tileheight":8,
        "tilesets":[{"firstgid":1,"name":"t","tilecount":1}],
        "layers":[{"type":"tilelayer","name":"walls","width":1,"height":1,"data":true}]}"#,
    );
    let o = run(&[path(&tmj)]);
    fails(&o, &tmj, "layer 'walls'");
    assert!(!stderr(&o).contains("JData") && !stderr(&o).contains("untagged"));
    // A zero-size chunk with data says where.
    let chunk = put(
        &dir,
        "chunk.tmx",
        format!(
            r#"<map version="1.10" orientation="orthogonal" width="4" height="4" tilewidth="8" tileheight="8" infinite="1">{TILESET}
            <layer name="walls" width="4" height="4"><data encoding="csv"><chunk x="0" y="0" width="0" height="0">1</chunk></data></layer></map>"#
        ),
    );
    fails(
        &run(&[path(&chunk)]),
        &chunk,
        "layer 'walls': chunk at (0, 0), 0 × 0",
    );
    // A layer inflating far past its size.
    let bomb = put(
        &dir,
        "bomb.tmx",
        tmx(4, &base64(&zlib(&vec![0; 1 << 24])), "zlib"),
    );
    fails(
        &run(&[path(&bomb)]),
        &bomb,
        "inflates to more than the 64 bytes its 16 tiles need",
    );
    // A map without an orientation.
    let bare = put(
        &dir,
        "bare.tmx",
        format!(
            r#"<map version="1.10" width="1" height="1" tilewidth="8" tileheight="8">{TILESET}</map>"#
        ),
    );
    fails(
        &run(&[path(&bare)]),
        &bare,
        "the map declares no orientation",
    );
    // LDtk cells of 0 pixels.
    let ldtk = put(
        &dir,
        "zero.ldtk",
        r#"{"defs":{"layers":[{"identifier":"Walls","type":"IntGrid","gridSize":0}]},"levels":[]}"#,
    );
    fails(
        &run(&[path(&ldtk)]),
        &ldtk,
        "IntGrid layer 'Walls' has gridSize 0",
    );
    // An LDtk project without IntGrid layers says that only those are read.
    let none = put(
        &dir,
        "none.ldtk",
        r#"{"defs":{"layers":[{"identifier":"Tiles","type":"Tiles","gridSize":16}]},"levels":[]}"#,
    );
    fails(
        &run(&[path(&none)]),
        &none,
        "has no IntGrid layer, and tilepoly reads only IntGrid layers (its layers: 'Tiles')",
    );
}

#[test]
fn tiled_forms_found_in_the_wild_load() {
    let dir = scratch();
    // Tiled JSON before 1.2: tiles keyed by id, properties apart.
    let old = put(
        &dir,
        "old.json",
        r#"{"orientation":"orthogonal","width":3,"height":1,"tilewidth":8,"tileheight":8,"version":1,
        "tilesets":[{"firstgid":1,"name":"t","image":"t.png","imagewidth":24,"imageheight":8,"tilewidth":8,"tileheight":8,
          "tiles":{"1":{"terrain":[0,0,0,0]}},
          "tileproperties":{"2":{"collides":true}},"tilepropertytypes":{"2":{"collides":"bool"}}}],
        "layers":[{"type":"tilelayer","name":"World","width":3,"height":1,"data":[1,2,3]}]}"#,
    );
    let o = run(&[path(&old), "--solid", "property:collides"]);
    let doc = json(&o);
    assert_eq!(class_areas(&doc), [("solid".to_string(), 1)]);
    // With no options it finds the property itself, and says so.
    let o = run(&[path(&old)]);
    assert_eq!(class_areas(&json(&o)), [("solid".to_string(), 1)]);
    assert!(stderr(&o).contains("collides=true"), "{}", stderr(&o));
    // A .tmx whose tileset is JSON (.tsj).
    put(
        &dir,
        "ts.tsj",
        r#"{"name":"ts","tilewidth":8,"tileheight":8,"tilecount":2,"columns":2,"image":"a.png",
        "tiles":[{"id":1,"properties":[{"name":"solid","type":"bool","value":true}]}]}"#,
    );
    let tsj = put(
        &dir,
        "tsj.tmx",
        r#"<map version="1.10" orientation="orthogonal" width="3" height="1" tilewidth="8" tileheight="8">
        <tileset firstgid="1" source="ts.tsj"/>
        <layer name="ground" width="3" height="1"><data encoding="csv">1,2,2</data></layer></map>"#,
    );
    let o = run(&[path(&tsj), "--solid", "property:solid"]);
    assert_eq!(class_areas(&json(&o)), [("solid".to_string(), 2)]);
    // An image collection whose tile image is embedded (no source).
    let collection = put(
        &dir,
        "collection.tmx",
        r#"<map version="1.10" orientation="orthogonal" width="2" height="1" tilewidth="8" tileheight="8">
        <tileset firstgid="1" name="c" tilewidth="8" tileheight="8" tilecount="2" columns="0">
         <tile id="0"><image width="8" height="8"><data encoding="base64">AAAA</data></image></tile>
         <tile id="1"><image width="8" height="8" source="b.png"/></tile>
        </tileset>
        <layer name="walls" width="2" height="1"><data encoding="csv">1,0</data></layer></map>"#,
    );
    assert_eq!(
        class_areas(&json(&run(&[path(&collection)]))),
        [("solid".to_string(), 1)]
    );
}

#[test]
fn the_first_run_guesses_and_says_what_it_chose() {
    let dir = scratch();
    // Collision drawn in an object layer: said, and which layers there are.
    let objects = put(
        &dir,
        "objects.tmx",
        format!(
            r#"<map version="1.10" orientation="orthogonal" width="2" height="1" tilewidth="8" tileheight="8">{TILESET}
            <layer name="art" width="2" height="1"><data encoding="csv">1,1</data></layer>
            <layer name="deco" width="2" height="1"><data encoding="csv">0,1</data></layer>
            <objectgroup id="3" name="Collisions"><object id="1" x="0" y="0" width="8" height="8"/></objectgroup></map>"#
        ),
    );
    // (read now: its objects are the collision shapes, no tile layer is read)
    let o = run(&[path(&objects)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(class_areas(&json(&o)), [("solid".to_string(), 1)]);
    assert!(
        stderr(&o).contains("read only object layer 'Collisions'"),
        "{}",
        stderr(&o)
    );
    // An opaque PNG: dark pixels, said in a note.
    let png = dir.join("opaque.png");
    let mut e = png::Encoder::new(std::fs::File::create(&png).unwrap(), 3, 1);
    e.set_color(png::ColorType::Rgb);
    let mut w = e.write_header().unwrap();
    w.write_image_data(&[0, 0, 0, 255, 255, 255, 20, 20, 20])
        .unwrap();
    w.finish().unwrap();
    let o = run(&[path(&png)]);
    assert_eq!(class_areas(&json(&o)), [("solid".to_string(), 2)]);
    assert!(stderr(&o).contains("note:") && stderr(&o).contains("dark pixels"));
    // A class that comes out empty: a warning; with --strict an error, nothing written.
    let txt = put(&dir, "m.csv", "0,1\n1,1\n");
    let o = run(&[path(&txt), "--class", "solid=1", "--class", "water=7"]);
    assert!(o.status.success());
    assert!(
        stderr(&o).contains("class 'water' is empty"),
        "{}",
        stderr(&o)
    );
    let out = dir.join("strict.json");
    let o = run(&[
        path(&txt),
        "--class",
        "solid=1",
        "--class",
        "water=7",
        "--strict",
        "-o",
        path(&out),
    ]);
    fails(&o, &txt, "1 warning with --strict; nothing written");
    assert!(!out.exists());
}

#[test]
fn written_back_maps_reopen_from_another_folder_and_replace_their_own_layers() {
    let (dir, input) = map_with_external_tileset();
    std::fs::create_dir(dir.join("out")).unwrap();
    let first = dir.join("out/first.tmx");
    let layer = ["--layer", "Tile Layer 1"];
    let o = run(&[&[path(&input), "-o", path(&first)][..], &layer].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&first).unwrap();
    assert!(text.contains(r#"source="../tilesheet.tsx""#), "{text}");
    // Written back again, from there and back beside the original: one layer of ours.
    let second = dir.join("second.tmx");
    let o = run(&[&[path(&first), "-o", path(&second)][..], &layer].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&second).unwrap();
    assert!(text.contains(r#"source="tilesheet.tsx""#), "{text}");
    assert_eq!(text.matches("tilepoly_mode").count(), 1, "{text}");
    assert_eq!(
        text.matches("<objectgroup").count(),
        2,
        "the map's own and ours: {text}"
    );
    // And the result reads as the original does.
    let a = json(&run(&[&[path(&input)][..], &layer].concat()));
    let b = json(&run(&[&[path(&second)][..], &layer].concat()));
    assert_eq!(a["maps"][0]["classes"], b["maps"][0]["classes"]);
}

#[test]
fn ldtk_values_by_name_and_levels_in_place() {
    let ldtk = maps("ldtk-samples/Typical_2D_platformer_example.ldtk");
    let named = json(&run(&[path(&ldtk), "--solid", "dirt,stone"]));
    let values = json(&run(&[path(&ldtk), "--solid", "1,3"]));
    assert_eq!(named["maps"], values["maps"]);
    let o = run(&[path(&ldtk), "--solid", "lava"]);
    fails(
        &o,
        &ldtk,
        "no IntGrid value named 'lava' (there are: 'dirt', 'ladder', 'stone')",
    );
    // Placed: level 'Top' (worldX 352, worldY -352, 16 px cells) moves by (22, -22) tiles.
    let first_x = |doc: &serde_json::Value, level: &str| {
        let map = doc["maps"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == level)
            .unwrap();
        let ring = &map["classes"][0]["polygons"][0]["outer"][0];
        (ring[0].as_f64().unwrap(), ring[1].as_f64().unwrap())
    };
    let placed = json(&run(&[path(&ldtk), "--place-levels"]));
    let plain = json(&run(&[path(&ldtk)]));
    let (a, b) = (first_x(&plain, "Top"), first_x(&placed, "Top"));
    assert_eq!((b.0 - a.0, b.1 - a.1), (22.0, -22.0));
}
