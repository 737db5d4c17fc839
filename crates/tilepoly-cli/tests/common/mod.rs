//! Helpers shared by the CLI's integration tests.
#![allow(dead_code)] // each test file uses its own subset

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

pub fn maps(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata/maps")
        .join(rel)
}

/// A fresh directory for one test's files, removed with everything in it
/// when dropped (a failed test too), so test runs leave nothing behind.
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub fn scratch() -> Scratch {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "tilepoly-maps-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

/// A fresh directory holding rs-tiled's base64 map and its external
/// tileset (so a map written beside it resolves the tileset too); the map's path.
pub fn map_with_external_tileset() -> (Scratch, PathBuf) {
    let dir = scratch();
    for f in ["tiled_base64_external.tmx", "tilesheet.tsx"] {
        std::fs::copy(maps(&format!("rs-tiled/assets/{f}")), dir.join(f)).unwrap();
    }
    let input = dir.join("tiled_base64_external.tmx");
    (dir, input)
}

pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tilepoly"))
        .args(args)
        .output()
        .unwrap()
}

/// A path as a command-line argument.
pub fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Twice the signed area of a ring of `[x, y]` pairs.
pub fn area2(ring: &Value) -> i64 {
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
pub fn class_areas(doc: &Value) -> Vec<(String, i64)> {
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
