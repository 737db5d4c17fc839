//! Arbitrary bytes as a grid and a script of edits and updates on a
//! `LiveMap` (docs/live.md): never a panic, and after every update the
//! colliders a game holds — the map's first snapshot with every `Changes`
//! applied — equal those of a fresh `LiveMap` of the same grid; with whole
//! polygons, also a fresh trace, ids never reused and a removed id always one
//! that was live.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::collections::{BTreeMap, BTreeSet};
use tilepoly::{
    ChunkColliders, Colliders, Connectivity, Edit, Grid, LiveMap, LiveOptions, Mode,
    OutlineOptions, Point, Polygon, Rect,
};

/// A chunk's colliders as a game holds them: owned (a `ChunkColliders`
/// borrows the `Changes` or the live map it came from).
type Held = (Rect, Vec<(Vec<Point>, bool)>, Vec<Vec<Point>>);

fn held(c: ChunkColliders<'_>) -> Held {
    (
        c.cells,
        c.chains().map(|ch| (ch.points.to_vec(), ch.closed)).collect(),
        c.pieces().map(<[Point]>::to_vec).collect(),
    )
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let (w, h) = (data[0] as u32 % 24 + 1, data[1] as u32 % 24 + 1);
    let flags = data[2];
    let conn = if flags & 1 == 0 {
        Connectivity::Four
    } else {
        Connectivity::Eight
    };
    let colliders = match flags >> 1 & 3 {
        0 | 1 => Colliders::Polygons,
        2 => Colliders::ChunkChains,
        _ => Colliders::ChunkPieces(Mode::Slabs),
    };
    let every_path = flags >> 1 & 3 == 1;
    let chunk = (flags >> 3 & 7) as u32 + 1;
    let bits = &data[3..];
    let cells = (w * h) as usize;
    let grid = Grid::from_fn(w, h, |x, y| {
        let i = (y * w + x) as usize;
        bits.get(i / 8).is_some_and(|b| b >> (i % 8) & 1 == 1)
    })
    .unwrap();
    let script = bits.get(cells.div_ceil(8)..).unwrap_or(&[]);
    let opts = LiveOptions::default()
        .with_connectivity(conn)
        .with_chunk_size(chunk)
        .with_colliders(colliders);
    let mut live = if every_path {
        tilepoly::internals::live_map_on_every_path(grid, &opts)
    } else {
        LiveMap::new(grid, &opts)
    };
    // What a game holds: polygons by id, or chunks by (row, column).
    let first = live.snapshot();
    let mut polygons: BTreeMap<u64, Polygon> = first
        .added
        .iter()
        .cloned()
        .map(|(id, p)| (id.get(), p))
        .collect();
    let mut chunks: BTreeMap<(u32, u32), Held> = first
        .chunks()
        .filter(|c| !c.is_empty())
        .map(|c| ((c.chunk.1, c.chunk.0), held(c)))
        .collect();
    let mut ever: BTreeSet<u64> = polygons.keys().copied().collect();
    let mut batch = Vec::new();
    for op in script.chunks(3) {
        let [a, b, c] = *op else { break };
        let (x, y) = (a as u32 % (w + 1), b as u32 % (h + 1));
        let solid = c & 1 == 1;
        if c & 2 == 0 {
            batch.push(Edit::Set { x, y, solid });
        } else {
            let rect = Rect::new(x, y, (c >> 2 & 7) as u32, (c >> 5 & 3) as u32 + 1);
            batch.push(Edit::Fill { rect, solid });
        }
        if c & 0x80 == 0 {
            continue;
        }
        // Edits past the edge are refused whole: the map is unchanged.
        let before = live.grid().clone();
        if live.apply(batch.drain(..)).is_err() {
            assert_eq!(*live.grid(), before, "a refused batch changed the map");
        }
        let changes = live.update();
        for id in &changes.removed {
            assert!(
                polygons.remove(&id.get()).is_some(),
                "removed {id:?}, not live"
            );
        }
        for (id, p) in changes.added.iter().cloned() {
            assert!(ever.insert(id.get()), "id {id:?} used twice");
            polygons.insert(id.get(), p);
        }
        for c in changes.chunks() {
            let at = (c.chunk.1, c.chunk.0);
            if c.is_empty() {
                chunks.remove(&at);
            } else {
                chunks.insert(at, held(c));
            }
        }
        let fresh = LiveMap::new(live.grid().clone(), &opts);
        if colliders.is_chunked() {
            let want: Vec<Held> = fresh.chunks().filter(|c| !c.is_empty()).map(held).collect();
            let got: Vec<Held> = chunks.values().cloned().collect();
            assert_eq!(got, want, "chunks after an update");
        } else {
            let mut got: Vec<&Polygon> = polygons.values().collect();
            got.sort_by(|p, q| p.outer[0].yx().cmp(&q.outer[0].yx()));
            let traced = tilepoly::outlines(
                live.grid(),
                &OutlineOptions::default().with_connectivity(conn),
            )
            .to_polygons();
            assert_eq!(
                got,
                traced.iter().collect::<Vec<_>>(),
                "polygons after an update"
            );
        }
    }
});
