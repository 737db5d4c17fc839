//! The latency of single edits on a live map, over many random cells:
//! `latency KIND SIZE [CHUNK]` (testkit's map kinds; CHUNK: chunked chains
//! of that size, else whole polygons; `TOGGLES=N`, default 300,000). Each
//! toggle flips one random cell and updates; it prints the median, p99,
//! p99.9 and the largest time, which is what a frame would see
//! (`docs/live.md`, "Measured").
use tilepoly::{Colliders, LiveMap, LiveOptions};

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "caves".into());
    let size: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(4096);
    let chunk: Option<u32> = args.next().and_then(|s| s.parse().ok());
    let toggles: usize = std::env::var("TOGGLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300_000);
    let kind = testkit::MapKind::ALL
        .into_iter()
        .find(|k| k.name() == kind)
        .expect("a testkit map kind");
    let grid = kind.generate(size, size, 7);
    let opts = match chunk {
        Some(n) => LiveOptions::default()
            .with_colliders(Colliders::ChunkChains)
            .with_chunk_size(n),
        None => LiveOptions::default(),
    };
    let mut live = LiveMap::new(grid, &opts);
    let mut rng = testkit::Rng::new(5);
    let mut times = Vec::with_capacity(toggles);
    for _ in 0..toggles {
        let (x, y) = (rng.below(size), rng.below(size));
        let solid = !live.grid().get(x, y);
        let t = std::time::Instant::now();
        live.set(x, y, solid).expect("a cell of the map");
        std::hint::black_box(live.update());
        times.push(t.elapsed());
    }
    times.sort();
    let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize].as_secs_f64() * 1e6;
    let m = live.memory();
    println!(
        "{} {size}² ({}): {toggles} random toggles, median {:.1} µs, p99 {:.1} µs, p99.9 {:.1} µs, max {:.1} µs; memory: grid {} B, index {} B, output {} B",
        kind.name(),
        chunk.map_or("whole polygons".to_string(), |n| format!("chunks of {n}")),
        at(0.5),
        at(0.99),
        at(0.999),
        at(1.0),
        m.grid,
        m.index,
        m.output
    );
}
