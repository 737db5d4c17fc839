//! Every hard case, and every real map grid in `testdata/maps/grids/`, traced
//! in both connectivities: fast == reference, and all invariants of docs/coordinates.md
//! for outlines and bridged.

use std::path::{Path, PathBuf};
use testkit::{check_bridged, check_outlines, grid, reference_outlines};
use tilepoly::{Connectivity, Grid, OutlineOptions, Tracer};

const CASES: &[(&str, &str)] = &[
    ("pinch a-d", "#.\n.#"),
    ("pinch b-c", ".#\n#."),
    ("checker", "#.#.#\n.#.#.\n#.#.#\n.#.#.\n#.#.#"),
    ("hole touching outer", "###\n#.#\n##."),
    ("hole touching outer, other diagonal", "###\n#.#\n.##"),
    ("two holes touching", "####\n#.##\n##.#\n####"),
    ("hole chain", "#####\n#.###\n##.##\n###.#\n#####"),
    ("holes touching across a pinch of solid", "#####\n#.#.#\n##.##\n#.#.#\n#####"),
    (
        "nested islands",
        "#########\n#.......#\n#.#####.#\n#.#...#.#\n#.#.#.#.#\n#.#...#.#\n#.#####.#\n#.......#\n#########",
    ),
    ("spiral", "#######\n#.....#\n#.###.#\n#.#.#.#\n#.#...#\n#.#####\n#......"),
    ("comb", "#######\n#.#.#.#\n#.#.#.#"),
    ("row", "#####"),
    ("column", "#\n#\n#"),
    ("border corners", "#..#\n....\n#..#"),
    ("ring with island touching", "#####\n#...#\n#.#.#\n#..##\n#####"),
    ("U that closes at a pinch", "#.#\n#.#\n.#."),
    ("hole under a pinch", "##.##\n#.#.#\n#...#\n#####"),
    ("single", "#"),
    ("empty", "...\n..."),
    ("solid", "####\n####"),
];

fn check(name: &str, g: &Grid) {
    let mut tracer = Tracer::new();
    for conn in [Connectivity::Four, Connectivity::Eight] {
        let opts = OutlineOptions::default().with_connectivity(conn);
        let out = tracer.outlines(g, &opts);
        assert_eq!(
            out.to_polygons(),
            reference_outlines(g, conn),
            "{name} ({conn:?}): fast != reference"
        );
        check_outlines(g, conn, &out).unwrap_or_else(|e| panic!("{name} ({conn:?}): {e}"));
        let b = tracer.bridged(g, &opts);
        check_bridged(g, &out, &b).unwrap_or_else(|e| panic!("{name} ({conn:?}) bridged: {e}"));
        let small = g.width() as u64 * g.height() as u64 <= 400;
        testkit::check_piece_modes(g, conn, &out, small)
            .unwrap_or_else(|e| panic!("{name} ({conn:?}) {e}"));
    }
}

#[test]
fn hard_cases() {
    for (name, picture) in CASES {
        check(name, &grid(picture));
    }
}

fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            text_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "txt") {
            out.push(path);
        }
    }
}

#[test]
fn every_real_map_grid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/maps/grids");
    let mut files = Vec::new();
    text_files(&dir, &mut files);
    files.sort();
    assert!(
        files.len() >= 100,
        "expected the corpus's grids in {}",
        dir.display()
    );
    let mut polygons = 0;
    for file in &files {
        let g = grid(&std::fs::read_to_string(file).unwrap());
        check(&file.display().to_string(), &g);
        polygons += tilepoly::outlines(&g, &OutlineOptions::default()).num_polygons();
    }
    // The golden and example inputs too: their bridged goldens must be valid.
    let mut more = Vec::new();
    for sub in ["golden", "examples"] {
        text_files(&dir.join("../..").join(sub), &mut more);
    }
    assert!(more.len() >= 6);
    for file in &more {
        check(
            &file.display().to_string(),
            &grid(&std::fs::read_to_string(file).unwrap()),
        );
    }
    // The 119 grids hold 624 polygons in 4-connectivity: guard against tracing nothing.
    assert!(
        polygons >= 600,
        "expected the corpus's polygons, saw {polygons}"
    );
}

/// Sides of 2^20 cells: coordinates and areas must not overflow, and long runs
/// crossing thousands of words must trace like short ones.
#[test]
fn sides_of_a_million_cells() {
    let side = 1u32 << 20;
    let wide = Grid::from_fn(side, 3, |x, y| {
        y == 1 || (y == 0 && x % 1000 < 3) || (y == 2 && x > side - 5)
    })
    .unwrap();
    let tall = Grid::from_fn(2, side, |x, y| x == 0 || y % 4096 == 0).unwrap();
    for (g, polygons) in [(&wide, 1), (&tall, 1)] {
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let opts = OutlineOptions::default().with_connectivity(conn);
            let out = tilepoly::outlines(g, &opts);
            assert_eq!(out.num_polygons(), polygons);
            check_outlines(g, conn, &out).unwrap();
            assert_eq!(out.polygon(0).unwrap().area(), g.count_solid() as i64);
            let b = tilepoly::bridged(g, &opts);
            assert_eq!(
                tilepoly::signed_area2(b.ring(0).unwrap()),
                2 * g.count_solid() as i128
            );
        }
    }
}

/// A 4096² map is traced on one thread with its rings walked in windows as
/// the sweep goes (`outline/window.rs`; smaller maps, and maps with more
/// nodes than cells, take the plain walk): the output must be the banded
/// trace's on two threads (itself tested to be the plain walk's). Noise with
/// holes and pinches, a frame round the map and tall bars (rings that reach
/// past the windows, left to the join and merged in), both connectivities.
#[test]
fn windows_on_a_large_map_trace_as_bands_do() {
    let side = 4096u32;
    let g = Grid::from_fn(side, side, |x, y| {
        let h =
            (x.wrapping_mul(0x9E37_79B1) ^ y.wrapping_mul(0x85EB_CA77)).wrapping_mul(0xC2B2_AE3D);
        let frame = x == 0 || y == 0 || x == side - 1 || y == side - 1;
        frame || x % 1024 < 2 || (h >> 24) % 100 < 45
    })
    .unwrap();
    for conn in [Connectivity::Four, Connectivity::Eight] {
        let opts = OutlineOptions::default().with_connectivity(conn);
        let windows = Tracer::new().outlines(&g, &opts);
        let bands = Tracer::new().with_threads(2).outlines(&g, &opts);
        assert!(windows == bands, "{conn:?}");
        let area: i64 = windows.polygons().map(|p| p.area()).sum();
        assert_eq!(area, g.count_solid() as i64);
        // Bridged, walked in windows too (the unit tests compare it with
        // the plain walk's, byte for byte): a ring per polygon with the
        // polygon's area.
        let bridged = Tracer::new().bridged(&g, &opts);
        assert_eq!(bridged.num_rings(), windows.num_polygons());
        for (ring, polygon) in bridged.rings().zip(windows.polygons()) {
            assert_eq!(tilepoly::signed_area2(ring), 2 * polygon.area() as i128);
        }
    }
}

/// A staircase of one-cell holes under a solid block: every hole's up-left
/// stack reaches the top row, the case that made bridging quadratic before
/// both sides were climbed in step. Correctness only (speed is for benches).
#[test]
fn staircase_of_holes() {
    let (w, h) = (120u32, 130u32);
    let g = Grid::from_fn(w, h, |x, y| !(y >= 2 && y % 2 == 0 && x + y / 2 == 100)).unwrap();
    check("staircase", &g);
    let b = tilepoly::bridged(&g, &OutlineOptions::default());
    // Every channel is short: it ends a row or two above its hole.
    let ring = b.ring(0).unwrap();
    let long = ring
        .windows(2)
        .filter(|e| (e[0].y - e[1].y).abs() > 3 && e[0].x != e[1].x)
        .count();
    assert_eq!(long, 0, "long channels in {ring:?}");
}
