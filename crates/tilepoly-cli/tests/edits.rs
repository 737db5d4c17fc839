//! `--edits`: a replayed edit script's JSON lines rebuild, update by update,
//! exactly what a fresh run on the edited map gives (`docs/cli.md`, "Edit scripts").

mod common;

use common::*;
use serde_json::Value;
use std::collections::BTreeMap;
use tilepoly::{outlines, Connectivity, Grid, OutlineOptions};

fn example(name: &str) -> String {
    format!(
        "{}/../../testdata/examples/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn lines(o: &std::process::Output) -> Vec<Value> {
    assert!(o.status.success(), "{}", stderr(o));
    String::from_utf8(o.stdout.clone())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn points(v: &Value) -> Vec<(i64, i64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_i64().unwrap(), p[1].as_i64().unwrap()))
        .collect()
}

/// A polygon as its outer ring and holes.
type Poly = (Vec<(i64, i64)>, Vec<Vec<(i64, i64)>>);

fn fresh(grid: &Grid, c: Connectivity) -> Vec<Poly> {
    let out = outlines(grid, &OutlineOptions::default().with_connectivity(c));
    let pts = |r: &[tilepoly::Point]| r.iter().map(|p| (p.x as i64, p.y as i64)).collect();
    let mut v: Vec<Poly> = out
        .polygons()
        .map(|p| (pts(p.outer()), p.holes().map(pts).collect()))
        .collect();
    v.sort();
    v
}

#[test]
fn replayed_changes_rebuild_the_edited_map() {
    let map = example("cave.txt");
    let mut grid = testkit::grid(&std::fs::read_to_string(&map).unwrap());
    let (w, h) = (grid.width(), grid.height());
    let dir = scratch();
    // A deterministic script of 40 updates of a few edits each.
    let mut rng = testkit::Rng::new(3);
    let mut script = String::from("# random digging and building\n");
    let mut after: Vec<Grid> = Vec::new();
    for _ in 0..40 {
        for _ in 0..1 + rng.below(5) {
            let (x, y, s) = (rng.below(w), rng.below(h), rng.chance(0.5));
            if rng.chance(0.2) {
                let (fw, fh) = ((w - x).min(1 + rng.below(4)), (h - y).min(1 + rng.below(4)));
                script += &format!("fill {x} {y} {fw} {fh} {}\n", s as u8);
                for yy in y..y + fh {
                    for xx in x..x + fw {
                        grid.set(xx, yy, s).unwrap();
                    }
                }
            } else {
                script += &format!("set {x} {y} {}  # one cell\n", s as u8);
                grid.set(x, y, s).unwrap();
            }
        }
        script += "update\n";
        after.push(grid.clone());
    }
    let file = dir.join("edits.txt");
    std::fs::write(&file, &script).unwrap();
    for (c, flag) in [(Connectivity::Four, "4"), (Connectivity::Eight, "8")] {
        let out = run(&[&map, "--edits", path(&file), "--connectivity", flag]);
        let mut live: BTreeMap<u64, Poly> = BTreeMap::new();
        let mut next = 0; // lines after update 0
        for line in lines(&out) {
            let n = line["update"].as_u64().unwrap();
            assert_eq!(line["class"], "solid");
            for id in line["removed"].as_array().unwrap() {
                assert!(
                    live.remove(&id.as_u64().unwrap()).is_some(),
                    "removed an unknown id"
                );
            }
            for p in line["added"].as_array().unwrap() {
                let holes = p["holes"].as_array().unwrap().iter().map(points).collect();
                let id = p["id"].as_u64().unwrap();
                assert!(
                    live.insert(id, (points(&p["outer"]), holes)).is_none(),
                    "id reused"
                );
            }
            // Each update's line is the state after it (unchanged updates write none).
            if n > 0 {
                next += 1;
            }
            let mut now: Vec<Poly> = live.values().cloned().collect();
            now.sort();
            let want = if n == 0 {
                fresh(&testkit::grid(&std::fs::read_to_string(&map).unwrap()), c)
            } else {
                fresh(&after[n as usize - 1], c)
            };
            assert_eq!(now, want, "update {n}, connectivity {flag}");
        }
        assert!(
            next >= 30,
            "expected most updates to change something, saw {next}"
        );
    }
}

#[test]
fn chunked_replays_list_only_rebuilt_chunks() {
    let map = example("platformer.txt");
    let dir = scratch();
    let file = dir.join("edits.txt");
    std::fs::write(&file, "set 3 3 1\nupdate\nset 3 3 1\nupdate\nset 3 3 0\n").unwrap();
    let out = run(&[
        &map,
        "--edits",
        path(&file),
        "--chunk-size",
        "8",
        "-o",
        path(&dir.join("out.jsonl")),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(dir.join("out.jsonl")).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // Update 0 lists every chunk with colliders; update 1 only chunk (0, 0);
    // update 2 changed nothing (no line); the edit left at the end is update 3.
    assert!(lines[0]["chunks"].as_array().unwrap().len() > 4);
    assert_eq!(lines.len(), 3, "{text}");
    assert_eq!(lines[1]["update"], 1);
    assert_eq!(lines[1]["chunks"].as_array().unwrap().len(), 1);
    assert_eq!(lines[1]["chunks"][0]["chunk"], serde_json::json!([0, 0]));
    assert_eq!(lines[2]["update"], 3);
    // Chains are open or closed, points in world units.
    let chain = &lines[1]["chunks"][0]["chains"][0];
    assert!(chain["closed"].is_boolean() && chain["points"].as_array().unwrap().len() >= 2);
}

#[test]
fn script_errors_name_the_script_and_line() {
    let map = example("cave.txt");
    let dir = scratch();
    for (body, want) in [
        (
            "set 1 1 1\nset 999 1 1\n",
            "edits.txt:2: cell (999, 1) is outside the 64 × 40 grid",
        ),
        ("fill 1 1 2\n", "edits.txt:1: 'fill' takes 5 values, not 3"),
        ("set 1 -1 1\n", "edits.txt:1: '-1' is not a cell coordinate"),
        (
            "set 1 1 2\n",
            "edits.txt:1: '2' is not 0 (empty) or 1 (solid)",
        ),
        ("dig 1 1\n", "edits.txt:1: unknown step 'dig'"),
        (
            "class water\n",
            "edits.txt:1: no class 'water' (the classes are: solid)",
        ),
    ] {
        let file = dir.join("edits.txt");
        std::fs::write(&file, body).unwrap();
        let out = run(&[
            &map,
            "--edits",
            path(&file),
            "-o",
            path(&dir.join("out.json")),
        ]);
        assert_eq!(out.status.code(), Some(1), "{body}");
        assert!(stderr(&out).contains(want), "{body}: {}", stderr(&out));
        assert!(
            !dir.join("out.json").exists(),
            "nothing written on an error"
        );
    }
    // Usage errors: other modes without chunks, other formats.
    let file = dir.join("ok.txt");
    std::fs::write(&file, "update\n").unwrap();
    for extra in [
        &["--mode", "rects"][..],
        &["--format", "svg"],
        &["--chunk-size", "0"],
    ] {
        let mut args = vec![map.as_str(), "--edits", path(&file)];
        args.extend_from_slice(extra);
        assert_eq!(run(&args).status.code(), Some(2), "{extra:?}");
    }
    assert_eq!(run(&[&map, "--chunk-size", "8"]).status.code(), Some(2));
    let out = run(&[&map, "--edits", path(&dir.join("missing.txt"))]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("missing.txt: cannot read"),
        "{}",
        stderr(&out)
    );
}
