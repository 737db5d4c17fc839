//! Live maps against fresh traces: random edit sequences on random and real
//! grids, both connectivities, whole polygons and chunked colliders
//! (`docs/live.md`).

use proptest::prelude::*;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;
use testkit::grid;
use tilepoly::{
    build, outlines, BuildOptions, Colliders, Connectivity, Edit, Grid, LiveMap, LiveOptions, Mode,
    OutlineOptions, Point, Polygon, PolygonId, Rect,
};

fn fresh(grid: &Grid, c: Connectivity) -> Vec<Polygon> {
    outlines(grid, &OutlineOptions::default().with_connectivity(c)).to_polygons()
}

fn neighbours(c: Connectivity) -> &'static [(i64, i64)] {
    match c {
        Connectivity::Four => &[(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)],
        Connectivity::Eight => &[
            (0, 0),
            (-1, 0),
            (1, 0),
            (0, -1),
            (0, 1),
            (-1, -1),
            (1, -1),
            (-1, 1),
            (1, 1),
        ],
    }
}

/// Checks everything a live map promises after an update:
/// - its polygons are a fresh trace's, in the same order;
/// - `polygon_at` names, for every solid cell, a polygon whose area is the
///   number of cells naming it, one id per polygon;
/// - polygons not touched by an edit kept their ids, the removed ones were
///   touched, and new ids were never used before.
fn check_update(
    live: &mut LiveMap,
    before: &BTreeMap<PolygonId, Polygon>,
    edited: &BTreeSet<(u32, u32)>,
    seen_max: &mut Option<u64>,
) -> BTreeMap<PolygonId, Polygon> {
    let c = live.options().connectivity;
    let (w, h) = (live.grid().width(), live.grid().height());
    // Which polygons the edits touch, asked before the update.
    let mut touched = BTreeSet::new();
    for &(x, y) in edited {
        for &(dx, dy) in neighbours(c) {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            if nx >= 0 && ny >= 0 && nx < w as i64 && ny < h as i64 {
                if let Some(id) = live.polygon_at(nx as u32, ny as u32) {
                    touched.insert(id);
                }
            }
        }
    }
    let changes = live.update();
    // Removed ids ascending, added polygons in canonical order (by first vertex).
    assert!(
        changes.removed.windows(2).all(|w| w[0] < w[1]),
        "removed not sorted"
    );
    let first = |p: &Polygon| (p.outer[0].y, p.outer[0].x);
    assert!(
        changes
            .added
            .windows(2)
            .all(|w| first(&w[0].1) < first(&w[1].1)),
        "added not in canonical order"
    );
    let now: Vec<(PolygonId, Polygon)> = live
        .polygons()
        .map(|(id, p)| (id, p.to_polygon()))
        .collect();
    let polys: Vec<Polygon> = now.iter().map(|(_, p)| p.clone()).collect();
    assert_eq!(polys, fresh(live.grid(), c), "live polygons ≠ fresh trace");
    let after: BTreeMap<PolygonId, Polygon> = now.into_iter().collect();
    // Removed = touched (an edit next to or in a polygon always changes it).
    let removed: BTreeSet<PolygonId> = changes.removed.iter().copied().collect();
    assert!(removed.is_subset(&touched), "removed untouched polygons");
    for (id, p) in before {
        if !removed.contains(id) {
            assert_eq!(after.get(id), Some(p), "untouched polygon {id} changed");
        } else {
            assert!(!after.contains_key(id));
        }
    }
    for (id, p) in &changes.added {
        assert!(seen_max.is_none_or(|m| id.get() > m), "id {id} reused");
        assert_eq!(after.get(id), Some(p));
    }
    assert_eq!(
        after.len(),
        before.len() - removed.len() + changes.added.len()
    );
    *seen_max = after.keys().map(|id| id.get()).max().max(*seen_max);
    // Provenance: cell → polygon.
    let mut cells: HashMap<PolygonId, i128> = HashMap::new();
    for y in 0..h {
        for x in 0..w {
            match live.polygon_at(x, y) {
                Some(id) => *cells.entry(id).or_default() += 1,
                None => assert!(!live.grid().get(x, y), "solid ({x}, {y}) has no polygon"),
            }
        }
    }
    assert_eq!(cells.len(), after.len());
    for (id, n) in cells {
        assert_eq!(after[&id].area(), n, "polygon {id}'s cells");
    }
    after
}

/// Runs `script` (edits, an update after each batch) on `grid`, checking every update.
fn run_polygons(grid: Grid, c: Connectivity, script: &[Vec<Edit>]) {
    run_polygons_of(
        LiveMap::new(grid, &LiveOptions::default().with_connectivity(c)),
        script,
    );
}

/// As [`run_polygons`], every group of edits re-made around its edits only
/// (with 4-connectivity) and every polygon listed as wide: what large maps
/// do when a polygon is much larger than the edits (`docs/live.md`).
fn run_spliced(grid: Grid, c: Connectivity, script: &[Vec<Edit>]) {
    let opts = LiveOptions::default().with_connectivity(c);
    let live = tilepoly::internals::live_map_on_every_path(grid, &opts);
    run_polygons_of(live, script);
}

fn run_polygons_of(mut live: LiveMap, script: &[Vec<Edit>]) {
    let mut seen = None;
    let mut before: BTreeMap<PolygonId, Polygon> = live
        .polygons()
        .map(|(id, p)| (id, p.to_polygon()))
        .collect();
    seen = before.keys().map(|id| id.get()).max().max(seen);
    for batch in script {
        let mut edited = BTreeSet::new();
        for e in batch {
            match *e {
                Edit::Set { x, y, .. } => {
                    edited.insert((x, y));
                }
                Edit::Fill { rect, .. } => {
                    for y in rect.y..rect.y + rect.height {
                        for x in rect.x..rect.x + rect.width {
                            edited.insert((x, y));
                        }
                    }
                }
            }
        }
        live.apply(batch.iter().copied()).unwrap();
        before = check_update(&mut live, &before, &edited, &mut seen);
    }
}

/// Runs `script` with chunked colliders: after every update the chunks
/// equal a fresh live map's of the same grid, and the changes listed exactly
/// the chunks that differ from before.
fn run_chunks(grid: Grid, c: Connectivity, colliders: Colliders, size: u32, script: &[Vec<Edit>]) {
    let opts = LiveOptions::default()
        .with_connectivity(c)
        .with_chunk_size(size)
        .with_colliders(colliders);
    let mut live = LiveMap::new(grid, &opts);
    for batch in script {
        // (A snapshot owns its chunks; `chunks()` borrows the live map.)
        let before = live.snapshot();
        live.apply(batch.iter().copied()).unwrap();
        let changes = live.update();
        let after: Vec<_> = live.chunks().collect();
        let fresh = LiveMap::new(live.grid().clone(), &opts);
        assert_eq!(after, fresh.chunks().collect::<Vec<_>>());
        // The changes are the chunks that differ.
        let b: BTreeMap<_, _> = before.chunks().map(|c| (c.chunk, c)).collect();
        let a: BTreeMap<_, _> = after.iter().map(|&c| (c.chunk, c)).collect();
        let differ: BTreeSet<(u32, u32)> = b
            .keys()
            .chain(a.keys())
            .filter(|k| b.get(k) != a.get(k))
            .copied()
            .collect();
        let listed: BTreeSet<(u32, u32)> = changes.chunks().map(|c| c.chunk).collect();
        assert_eq!(listed, differ);
        check_chunks(&live, colliders);
    }
}

/// Chunk chains hold exactly the outline's unit edges, oriented, and chunk
/// pieces cover exactly the solid cells.
fn check_chunks(live: &LiveMap, colliders: Colliders) {
    let g = live.grid();
    match colliders {
        Colliders::ChunkChains => {
            let mut edges: Vec<(Point, Point)> = Vec::new();
            for chunk in live.chunks() {
                for chain in chunk.chains() {
                    let n = chain.points.len();
                    let m = if chain.closed { n } else { n - 1 };
                    for i in 0..m {
                        let (a, b) = (chain.points[i], chain.points[(i + 1) % n]);
                        let d = Point::new((b.x - a.x).signum(), (b.y - a.y).signum());
                        let mut p = a;
                        while p != b {
                            let q = Point::new(p.x + d.x, p.y + d.y);
                            edges.push((p, q));
                            p = q;
                        }
                    }
                }
            }
            edges.sort();
            // Every boundary unit edge, solid on its left (lattice y down).
            let mut want = Vec::new();
            let s = |x: i64, y: i64| g.get_i(x, y);
            for y in 0..=g.height() as i64 {
                for x in 0..=g.width() as i64 {
                    let (p, px, py) = (
                        Point::new(x as i32, y as i32),
                        Point::new(x as i32 + 1, y as i32),
                        Point::new(x as i32, y as i32 + 1),
                    );
                    // Horizontal edge from (x, y) to (x+1, y): cell below is (x, y), above (x, y−1).
                    match (s(x, y), s(x, y - 1)) {
                        (true, false) => want.push((p, px)),
                        (false, true) => want.push((px, p)),
                        _ => {}
                    }
                    // Vertical edge from (x, y) to (x, y+1): left cell (x−1, y), right (x, y).
                    match (s(x - 1, y), s(x, y)) {
                        (true, false) => want.push((p, py)),
                        (false, true) => want.push((py, p)),
                        _ => {}
                    }
                }
            }
            want.sort();
            assert_eq!(edges, want, "chains ≠ the outline's edges");
        }
        Colliders::ChunkPieces(_) => {
            let mut area = 0i128;
            for chunk in live.chunks() {
                for piece in chunk.pieces() {
                    area += tilepoly::signed_area2(piece) / 2;
                    for p in piece {
                        let r = chunk.cells;
                        assert!(
                            (r.x as i32..=(r.x + r.width) as i32).contains(&p.x)
                                && (r.y as i32..=(r.y + r.height) as i32).contains(&p.y),
                            "a piece leaves its chunk"
                        );
                    }
                }
            }
            assert_eq!(area, g.count_solid() as i128);
        }
        _ => unreachable!(),
    }
}

fn edit(w: u32, h: u32) -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (0..w, 0..h, any::<bool>()).prop_map(|(x, y, solid)| Edit::Set { x, y, solid }),
        1 => (0..w, 0..h, 1..4u32, 1..4u32, any::<bool>()).prop_map(move |(x, y, rw, rh, solid)| {
            Edit::Fill {
                rect: Rect::new(x, y, rw.min(w - x), rh.min(h - y)),
                solid,
            }
        }),
    ]
}

fn map_and_script() -> impl Strategy<Value = (Grid, Vec<Vec<Edit>>)> {
    // Half solid, or sparse: there most edits are lone cells (a polygon of
    // their own before or after), which an update adds or removes directly.
    (1..24u32, 1..24u32, prop_oneof![Just(0.5), Just(0.1)]).prop_flat_map(|(w, h, density)| {
        (
            proptest::collection::vec(proptest::bool::weighted(density), (w * h) as usize)
                .prop_map(move |cells| Grid::from_bools(w, h, &cells).unwrap()),
            proptest::collection::vec(proptest::collection::vec(edit(w, h), 1..6), 1..8),
        )
    })
}

fn conn() -> impl Strategy<Value = Connectivity> {
    prop_oneof![Just(Connectivity::Four), Just(Connectivity::Eight)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn live_polygons_equal_fresh_traces((g, script) in map_and_script(), c in conn()) {
        run_polygons(g, c, &script);
    }

    #[test]
    fn spliced_polygons_equal_fresh_traces((g, script) in map_and_script(), c in conn()) {
        run_spliced(g, c, &script);
    }

    #[test]
    fn chunk_chains_equal_fresh_chunks((g, script) in map_and_script(), c in conn(), size in 1..9u32) {
        run_chunks(g, c, Colliders::ChunkChains, size, &script);
    }

    #[test]
    fn chunk_slabs_equal_fresh_chunks((g, script) in map_and_script(), c in conn(), size in 1..9u32) {
        run_chunks(g, c, Colliders::ChunkPieces(Mode::Slabs), size, &script);
    }
}

/// A deterministic edit script: `n` batches of up to 8 single-cell toggles
/// and an occasional small fill.
fn script_for(g: &Grid, n: usize, seed: u64) -> Vec<Vec<Edit>> {
    let mut rng = testkit::Rng::new(seed);
    let (w, h) = (g.width(), g.height());
    (0..n)
        .map(|_| {
            let k = 1 + rng.below(8);
            (0..k)
                .map(|_| {
                    let (x, y) = (rng.below(w), rng.below(h));
                    if rng.chance(0.1) {
                        let rect = Rect::new(
                            x,
                            y,
                            (w - x).min(1 + rng.below(3)),
                            (h - y).min(1 + rng.below(3)),
                        );
                        Edit::Fill {
                            rect,
                            solid: rng.chance(0.5),
                        }
                    } else {
                        Edit::Set {
                            x,
                            y,
                            solid: rng.chance(0.5),
                        }
                    }
                })
                .collect()
        })
        .collect()
}

#[test]
fn real_map_grids_edited_at_random() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/maps/grids");
    let mut files: Vec<_> = walk(&dir);
    files.sort();
    assert!(
        files.len() >= 100,
        "expected the corpus's grids in {}",
        dir.display()
    );
    // Every 6th grid, so the test stays quick; both connectivities, both kinds.
    for (i, file) in files.iter().enumerate().step_by(6) {
        let g = grid(&std::fs::read_to_string(file).unwrap());
        let c = if i % 12 == 0 {
            Connectivity::Four
        } else {
            Connectivity::Eight
        };
        let script = script_for(&g, 12, i as u64);
        run_polygons(g.clone(), c, &script);
        run_spliced(g.clone(), c, &script);
        run_chunks(g, c, Colliders::ChunkChains, 16, &script);
    }
}

#[test]
fn generated_maps_edited_at_random() {
    for kind in testkit::MapKind::ALL {
        let g = kind.generate(96, 80, 5);
        for c in [Connectivity::Four, Connectivity::Eight] {
            let script = script_for(&g, 20, 9);
            run_polygons(g.clone(), c, &script);
            run_spliced(g.clone(), c, &script);
            run_chunks(g.clone(), c, Colliders::ChunkChains, 32, &script);
            run_chunks(
                g.clone(),
                c,
                Colliders::ChunkPieces(Mode::Slabs),
                32,
                &script,
            );
        }
    }
}

#[test]
fn chunk_pieces_are_the_chunks_own_build() {
    // Per chunk, exactly what `build` makes of the chunk's cells.
    let g = testkit::MapKind::Caves.generate(64, 48, 3);
    let opts = LiveOptions::default()
        .with_chunk_size(16)
        .with_colliders(Colliders::ChunkPieces(Mode::Rects));
    let live = LiveMap::new(g.clone(), &opts);
    let mut n = 0;
    for chunk in live.chunks() {
        let r = chunk.cells;
        let window = g.crop(r.x, r.y, r.width, r.height).unwrap();
        let geometry = build(&window, &BuildOptions::default().with_mode(Mode::Rects));
        let want: Vec<Vec<Point>> = geometry
            .rings()
            .map(|ring| {
                ring.iter()
                    .map(|p| Point::new(p.x + r.x as i32, p.y + r.y as i32))
                    .collect()
            })
            .collect();
        assert_eq!(chunk.pieces().collect::<Vec<_>>(), want);
        n += 1;
    }
    assert!(n > 6);
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(walk(&path));
        } else if path.extension().is_some_and(|e| e == "txt") {
            out.push(path);
        }
    }
    out
}
