//! `--provenance`: every polygon's cells and bounding box, every edge's run
//! of cells, every piece's cells and polygon, checked against the grid
//! (`docs/schema.md`, "Provenance").

mod common;

use common::*;
use serde_json::Value;

fn example(name: &str) -> String {
    format!(
        "{}/../../testdata/examples/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn ints(v: &Value) -> Vec<i64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_i64().unwrap())
        .collect()
}

#[test]
fn polygons_edges_and_pieces_name_their_cells() {
    for name in ["cave.txt", "pinches.txt", "platformer.txt"] {
        let map = example(name);
        let grid = testkit::grid(&std::fs::read_to_string(&map).unwrap());
        let solid = |x: i64, y: i64| grid.get_i(x, y);
        for conn in ["4", "8"] {
            for world in [&[][..], &["--y-up", "--tile-size", "16"]] {
                let mut args = vec![map.as_str(), "--provenance", "--connectivity", conn];
                args.extend_from_slice(world);
                let doc = json(&run(&args));
                let polys = doc["maps"][0]["classes"][0]["polygons"]
                    .as_array()
                    .unwrap()
                    .clone();
                let mut cells = 0;
                for p in &polys {
                    cells += p["cells"].as_i64().unwrap();
                    let b = ints(&p["bbox"]);
                    let rings = std::iter::once(&p["outer"]).chain(p["holes"].as_array().unwrap());
                    for (ring, edges) in rings.zip(p["edges"].as_array().unwrap()) {
                        let n = ring.as_array().unwrap().len();
                        assert_eq!(
                            edges.as_array().unwrap().len(),
                            n,
                            "{name}: one run per edge"
                        );
                        let pts: Vec<Vec<i64>> =
                            ring.as_array().unwrap().iter().map(ints).collect();
                        for (i, e) in edges.as_array().unwrap().iter().enumerate() {
                            let [fx, fy, lx, ly] = ints(e)[..] else {
                                panic!()
                            };
                            if world.is_empty() {
                                // Lattice coordinates: the run is the solid side of this edge,
                                // cell by cell, the other side empty.
                                let (a, b) = (&pts[i], &pts[(i + 1) % n]);
                                let (ux, uy) = ((b[0] - a[0]).signum(), (b[1] - a[1]).signum());
                                let len = (b[0] - a[0]).abs().max((b[1] - a[1]).abs());
                                let run = (lx - fx).abs().max((ly - fy).abs()) + 1;
                                assert_eq!(run, len, "{name}: edge {a:?}→{b:?} run {e}");
                                for k in 0..len {
                                    let (px, py) = (a[0] + ux * k, a[1] + uy * k);
                                    let sides = if uy == 0 {
                                        [(px.min(px + ux), py), (px.min(px + ux), py - 1)]
                                    } else {
                                        [(px, py.min(py + uy)), (px - 1, py.min(py + uy))]
                                    };
                                    let cell =
                                        (fx + (lx - fx).signum() * k, fy + (ly - fy).signum() * k);
                                    let other = if sides[0] == cell { sides[1] } else { sides[0] };
                                    assert!(
                                        sides.contains(&cell),
                                        "{name}: {cell:?} is not beside {a:?}→{b:?}"
                                    );
                                    assert!(
                                        !solid(other.0, other.1),
                                        "{name}: both sides of {a:?}→{b:?} solid"
                                    );
                                }
                            }
                            // A straight run of solid cells inside the bounding box.
                            assert!(fx == lx || fy == ly, "{name}: {e}");
                            let (dx, dy) = ((lx - fx).signum(), (ly - fy).signum());
                            let (mut x, mut y) = (fx, fy);
                            loop {
                                assert!(solid(x, y), "{name} {conn}: ({x}, {y}) of {e} is empty");
                                assert!(b[0] <= x && x < b[2] && b[1] <= y && y < b[3]);
                                if (x, y) == (lx, ly) {
                                    break;
                                }
                                (x, y) = (x + dx, y + dy);
                            }
                        }
                    }
                }
                assert_eq!(cells, grid.count_solid() as i64, "{name} {conn}");
            }
            // Pieces: rects cover their boxes, triangles name a polygon.
            let doc = json(&run(&[
                &map,
                "--provenance",
                "--connectivity",
                conn,
                "--mode",
                "rects",
            ]));
            let mut cells = 0;
            for piece in doc["maps"][0]["classes"][0]["pieces"].as_array().unwrap() {
                let b = ints(&piece["bbox"]);
                let n = piece["cells"].as_i64().unwrap();
                assert_eq!(n, (b[2] - b[0]) * (b[3] - b[1]));
                for y in b[1]..b[3] {
                    for x in b[0]..b[2] {
                        assert!(solid(x, y));
                    }
                }
                cells += n;
            }
            assert_eq!(cells, grid.count_solid() as i64);
            let outlines = json(&run(&[&map, "--connectivity", conn]));
            let polygons = outlines["maps"][0]["classes"][0]["polygons"]
                .as_array()
                .unwrap()
                .len();
            let doc = json(&run(&[
                &map,
                "--provenance",
                "--connectivity",
                conn,
                "--mode",
                "triangles",
            ]));
            let mut per_polygon = vec![0.0; polygons];
            for piece in doc["maps"][0]["classes"][0]["pieces"].as_array().unwrap() {
                let i = piece["polygon"].as_u64().unwrap() as usize;
                per_polygon[i] += piece["cells"].as_f64().unwrap();
            }
            // The triangles of each polygon add up to its area.
            let doc = json(&run(&[&map, "--provenance", "--connectivity", conn]));
            let areas: Vec<f64> = doc["maps"][0]["classes"][0]["polygons"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p["cells"].as_f64().unwrap())
                .collect();
            assert_eq!(per_polygon, areas, "{name} {conn}");
        }
    }
}

#[test]
fn provenance_is_json_only() {
    let map = example("cave.txt");
    for extra in [
        &["--format", "svg"][..],
        &["--mode", "bridged"],
        &["-o", "x.geojson"],
    ] {
        let mut args = vec![map.as_str(), "--provenance"];
        args.extend_from_slice(extra);
        assert_eq!(run(&args).status.code(), Some(2), "{extra:?}");
    }
    // Without it, the JSON is as before: no provenance fields.
    let doc = json(&run(&[&map]));
    assert!(doc["maps"][0]["classes"][0]["polygons"][0]
        .get("cells")
        .is_none());
}
