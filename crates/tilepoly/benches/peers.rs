//! Side by side: tilepoly against the fastest existing tools on the five 4096² maps of
//! `testdata/bench` (1-bit PNG, black = solid; see its README), in one process, the
//! contenders interleaved rep by rep, medians printed with the ratio table of the README.
//!
//! Run: `cargo bench -p tilepoly --bench peers` (add map names to pick some, e.g.
//! `-- caves solid`; `PEERS_REPS=9` for more reps, default 5). Each rep runs the
//! contenders in a rotated order, so that none keeps the slot after another.
//!
//! Every contender starts from the same byte grid (one byte per cell, non-zero = solid)
//! and builds what it needs from it inside the timed region:
//! - tilepoly: `Grid::from_bytes` then `outlines` (4-connectivity, a fresh output,
//!   the tracer's scratch reused, as a game re-tracing its level does), on one
//!   thread (the ratio) and on every core (`Tracer::with_threads(0)`); and on one
//!   thread into an `Outlines` kept from the rep before (`outlines_into`): its
//!   memory is written already, where a fresh output's may be touched for the
//!   first time (on the project's machines that costs about 0.6 ms per MB: half
//!   the checkerboard's time when it is traced alone; mostly less in this
//!   process, for a reason not found: see the README, "Speed");
//!   Beside them, bridged rings (`bridged_into`, one thread, into a `Bridged`
//!   kept from the rep before), and their time over the reused outlines'
//!   (the goal: 1.3× at most on every map); and every core into an
//!   `Outlines` kept from the rep before, with one thread's reused time over
//!   it (the goal: 1.7× on two threads on caves, noise and the
//!   checkerboard), which no first touch of fresh memory blurs;
//! - imageproc 0.27 `find_contours` (Suzuki–Abe, every boundary pixel) on a copy of the
//!   grid framed by one empty pixel, so that borders touching the map's edge are found;
//! - x_overlay 0.1: union (`OverlayRule::Subject`, non-zero) of one rectangle per row
//!   run of solid cells, one thread (its `allow_multithreading` feature off);
//! - floor: one popcount pass over the packed grid plus writing 8 bytes per output
//!   vertex — what no exact tracer can beat.

use std::hint::black_box;
use std::time::{Duration, Instant};
use tilepoly::{Bridged, Grid, OutlineOptions, Outlines, Tracer};

const MAPS: [&str; 5] = ["caves", "platformer", "noise", "checker", "solid"];

/// The map as one byte per cell (1 = solid, black), row-major.
fn load(name: &str) -> (u32, u32, Vec<u8>) {
    let path = format!(
        "{}/../../testdata/bench/{name}_4096.png",
        env!("CARGO_MANIFEST_DIR")
    );
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    let (w, h) = (info.width, info.height);
    assert_eq!(info.color_type, png::ColorType::Grayscale, "{path}");
    let bytes = buf[..info.buffer_size()]
        .iter()
        .map(|&v| (v == 0) as u8)
        .collect();
    (w, h, bytes)
}

fn tilepoly_outlines(w: u32, h: u32, bytes: &[u8], tracer: &mut Tracer) -> usize {
    let grid = Grid::from_bytes(w, h, bytes).unwrap();
    tracer
        .outlines(&grid, &OutlineOptions::default())
        .num_vertices()
}

fn tilepoly_into(w: u32, h: u32, bytes: &[u8], tracer: &mut Tracer, out: &mut Outlines) -> usize {
    let grid = Grid::from_bytes(w, h, bytes).unwrap();
    tracer.outlines_into(&grid, &OutlineOptions::default(), out);
    out.num_vertices()
}

fn tilepoly_bridged(w: u32, h: u32, bytes: &[u8], tracer: &mut Tracer, out: &mut Bridged) -> usize {
    let grid = Grid::from_bytes(w, h, bytes).unwrap();
    tracer.bridged_into(&grid, &OutlineOptions::default(), out);
    out.num_vertices()
}

fn imageproc(w: u32, h: u32, bytes: &[u8]) -> usize {
    let mut img = imageproc::image::GrayImage::new(w + 2, h + 2);
    let stride = w as usize + 2;
    let raw: &mut [u8] = &mut img;
    for (y, row) in bytes.chunks_exact(w as usize).enumerate() {
        let at = (y + 1) * stride + 1;
        raw[at..at + w as usize].copy_from_slice(row);
    }
    imageproc::contours::find_contours::<i32>(&img)
        .iter()
        .map(|c| c.points.len())
        .sum()
}

fn x_overlay(w: u32, _h: u32, bytes: &[u8]) -> usize {
    use x_overlay::core::fill_rule::FillRule;
    use x_overlay::core::overlay::Overlay;
    use x_overlay::core::overlay_rule::OverlayRule;
    use x_overlay::i_float::int::point::IntPoint;
    let mut runs: Vec<Vec<IntPoint<i32>>> = Vec::new();
    for (y, row) in bytes.chunks_exact(w as usize).enumerate() {
        let y = y as i32;
        let mut x = 0;
        while x < row.len() {
            if row[x] == 0 {
                x += 1;
                continue;
            }
            let x0 = x;
            while x < row.len() && row[x] != 0 {
                x += 1;
            }
            let (a, b) = (x0 as i32, x as i32);
            runs.push(vec![
                IntPoint::new(a, y),
                IntPoint::new(a, y + 1),
                IntPoint::new(b, y + 1),
                IntPoint::new(b, y),
            ]);
        }
    }
    Overlay::<i32>::with_contours(&runs, &[])
        .overlay(OverlayRule::Subject, FillRule::NonZero)
        .iter()
        .flatten()
        .map(Vec::len)
        .sum()
}

/// One popcount pass over the packed grid and one 8-byte write per vertex.
fn floor(grid: &Grid, vertices: usize, out: &mut Vec<[i32; 2]>) -> usize {
    let mut n = 0u64;
    for y in 0..grid.height() {
        n += grid
            .row(y)
            .iter()
            .map(|w| w.count_ones() as u64)
            .sum::<u64>();
    }
    out.clear();
    out.extend((0..vertices as i32).map(|i| [i, n as i32]));
    out.len()
}

fn median(v: &mut [Duration]) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn main() {
    let wanted: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let reps: usize = std::env::var("PEERS_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let threads = Tracer::new().with_threads(0).threads();
    println!(
        "peers: medians of {reps} interleaved reps, ms; vertices = exact outline vertices (4-connectivity)"
    );
    println!(
        "| 4096² map (vertices) | fastest peer ÷ tilepoly | tilepoly bytes→outlines | tilepoly, {threads} threads | tilepoly, output reused (ratio) | {threads} threads, output reused (one thread's ÷ it) | bridged, output reused (÷ outlines reused) | imageproc find_contours | x_overlay (runs) | floor |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for name in MAPS {
        if !wanted.is_empty() && !wanted.iter().any(|w| name.contains(w.as_str())) {
            continue;
        }
        let (w, h, bytes) = load(name);
        let mut tracer = Tracer::new();
        let mut all = Tracer::new().with_threads(0);
        let grid = Grid::from_bytes(w, h, &bytes).unwrap();
        let vertices = tilepoly_outlines(w, h, &bytes, &mut tracer);
        // Both tracers warmed once, outside the timing (their scratch grown).
        assert_eq!(tilepoly_outlines(w, h, &bytes, &mut all), vertices);
        let mut scratch = Vec::new();
        let mut kept = Outlines::default();
        let mut reuse = Tracer::new();
        assert_eq!(tilepoly_into(w, h, &bytes, &mut reuse, &mut kept), vertices);
        let (mut every, mut kept_every) = (Tracer::new().with_threads(0), Outlines::default());
        assert_eq!(
            tilepoly_into(w, h, &bytes, &mut every, &mut kept_every),
            vertices
        );
        let (mut bridger, mut joined) = (Tracer::new(), Bridged::default());
        let bridged = tilepoly_bridged(w, h, &bytes, &mut bridger, &mut joined);
        let mut times = vec![Vec::new(); 8];
        // Each rep runs the eight in a rotated order: what ran just before a
        // contender (a large allocation freed, 268 MB written) changes its
        // time by up to 40 % on the checkerboard, so no one keeps a slot.
        for rep in 0..reps {
            for k in 0..8 {
                let c = (k + rep) % 8;
                let t = Instant::now();
                match c {
                    0 => assert_eq!(
                        black_box(tilepoly_outlines(w, h, &bytes, &mut tracer)),
                        vertices
                    ),
                    1 => {
                        black_box(imageproc(w, h, black_box(&bytes)));
                    }
                    2 => {
                        black_box(x_overlay(w, h, black_box(&bytes)));
                    }
                    3 => {
                        black_box(floor(black_box(&grid), vertices, &mut scratch));
                    }
                    4 => assert_eq!(
                        black_box(tilepoly_outlines(w, h, &bytes, &mut all)),
                        vertices
                    ),
                    5 => assert_eq!(
                        black_box(tilepoly_into(w, h, &bytes, &mut reuse, &mut kept)),
                        vertices
                    ),
                    6 => assert_eq!(
                        black_box(tilepoly_bridged(w, h, &bytes, &mut bridger, &mut joined)),
                        bridged
                    ),
                    _ => assert_eq!(
                        black_box(tilepoly_into(w, h, &bytes, &mut every, &mut kept_every)),
                        vertices
                    ),
                }
                times[c].push(t.elapsed());
            }
        }
        let m: Vec<f64> = times.iter_mut().map(|t| median(t)).collect();
        let fastest = m[1].min(m[2]);
        println!(
            "| {name} ({vertices}) | {:.1}× | {:.1} | {:.1} | {:.1} ({:.1}×) | {:.1} ({:.2}×) | {:.1} ({:.2}×) | {:.0} | {:.0} | {:.1} |",
            fastest / m[0],
            m[0],
            m[4],
            m[5],
            fastest / m[5],
            m[7],
            m[5] / m[7],
            m[6],
            m[6] / m[5],
            m[1],
            m[2],
            m[3]
        );
    }
}
