//! Tile shapes through the binary (docs/shapes.md): `--shape`, `--solid
//! shapes`, object layers; every mode; refusals.

mod common;

use common::{json, maps, path, run, scratch, stderr};
use std::path::{Path, PathBuf};

fn testdata(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata")
        .join(rel)
}

/// The README's slopes example.
const SHAPES: [&str; 22] = [
    "--shape",
    "2=slope45-br",
    "--shape",
    "3=slope45-bl",
    "--shape",
    "4=slope22-br-low",
    "--shape",
    "5=slope22-br-high",
    "--shape",
    "6=slope22-bl-low",
    "--shape",
    "7=slope22-bl-high",
    "--shape",
    "8=half-bottom",
    "--shape",
    "10=slope45-tl",
    "--shape",
    "11=slope45-tr",
    "--shape",
    "12=half-left",
    "--shape",
    "13=slope45-tr",
];

#[test]
fn the_slopes_example_gives_its_golden_json_on_any_number_of_threads() {
    let csv = testdata("examples/slopes.csv");
    let golden = std::fs::read(testdata("golden/slopes.csv.outlines16.json")).unwrap();
    for threads in ["1", "2"] {
        let o = run(&[
            &[path(&csv), "--tile-size", "16", "--threads", threads][..],
            &SHAPES,
        ]
        .concat());
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(o.stdout, golden, "--threads {threads}");
    }
    // Every mode, every format.
    for mode in [
        "outlines",
        "bridged",
        "triangles",
        "convex",
        "rects",
        "slabs",
    ] {
        for format in ["json", "geojson", "svg"] {
            let o = run(&[
                &[path(&csv), "--mode", mode, "--format", format][..],
                &SHAPES,
            ]
            .concat());
            assert!(o.status.success(), "{mode} {format}: {}", stderr(&o));
            assert!(!o.stdout.is_empty());
        }
    }
    let doc = json(&run(&[&[path(&csv)][..], &SHAPES].concat()));
    assert_eq!(doc["maps"][0]["classes"][0]["subtile"], 65536);
}

#[test]
fn shapes_are_refused_where_they_cannot_apply() {
    let txt = testdata("examples/cave.txt");
    let o = run(&[path(&txt), "--shape", "1=slope45-br"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--shape gives shapes to values"),
        "{}",
        stderr(&o)
    );
    let csv = testdata("examples/slopes.csv");
    let o = run(&[&[path(&csv), "--provenance"][..], &SHAPES].concat());
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--provenance is not available for maps with tile shapes"),
        "{}",
        stderr(&o)
    );
    let o = run(&[path(&csv), "--shape", "2=ramp"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is not VALUE=KIND"), "{}", stderr(&o));
    let o = run(&[path(&csv), "--max-deviation", "-1"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn tiled_collision_objects_are_written_back_and_read_again_alike() {
    // pixelwheels' tiles carry partial collision shapes.
    let map = maps("pixelwheels/android/assets/maps/race.tmx");
    let dir = scratch();
    let out = dir.join("race.tmx");
    let args = ["--layer", "*", "--solid", "shapes"];
    let o = run(&[&[path(&map), "-o", path(&out)][..], &args].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("tilepoly solid"), "an object layer of ours");
    // The written-back map traces as the original: its own added layer is
    // not taken for collision.
    let a = json(&run(&[&[path(&map)][..], &args].concat()));
    let b = json(&run(&[&[path(&out)][..], &args].concat()));
    assert_eq!(a["maps"][0]["classes"], b["maps"][0]["classes"]);
    assert_eq!(a["maps"][0]["classes"][0]["subtile"], 65536);
}
