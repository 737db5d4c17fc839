//! Growth: time per output vertex as maps grow, on testkit's caves and noise
//! at 1024², 4096² and 16384² (16384² noise is about 200 M vertices: the
//! tracer's scratch and the output take about 6 GB), one thread and all cores,
//! with the peak memory of the process after each size. First it times a
//! copy of 256 MB on one thread and split across two (buffers already
//! touched), to show how far streaming memory scales on the machine.
//!
//! Run: `cargo bench -p tilepoly --bench growth` (`GROWTH_MAX=4096` to stop
//! earlier; `GROWTH_REPS=5` for more reps, default 3; the best rep is shown,
//! the map built once per size and the tracer reused, as a game re-tracing its
//! level does).

use std::hint::black_box;
use std::time::Instant;
use testkit::MapKind;
use tilepoly::{OutlineOptions, Outlines, Tracer};

/// The process's peak resident memory so far (Linux), in MiB.
fn peak_mib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024)
}

/// Best time of copying 256 MB on one thread, and on two (each half).
fn copy_scaling(reps: usize) {
    let n = 256 << 20;
    let src = vec![1u8; n];
    let mut dst = vec![0u8; n];
    dst.copy_from_slice(&src);
    let (mut one, mut two) = (f64::MAX, f64::MAX);
    for _ in 0..reps.max(3) {
        let t = Instant::now();
        dst.copy_from_slice(black_box(&src));
        one = one.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let (d1, d2) = dst.split_at_mut(n / 2);
        let (s1, s2) = src.split_at(n / 2);
        std::thread::scope(|s| {
            s.spawn(|| d1.copy_from_slice(black_box(s1)));
            d2.copy_from_slice(black_box(s2));
        });
        two = two.min(t.elapsed().as_secs_f64());
    }
    println!(
        "copy of 256 MB: one thread {:.1} ms, two threads {:.1} ms ({:.2}× faster on two)",
        one * 1e3,
        two * 1e3,
        one / two
    );
}

fn main() {
    let max: u32 = std::env::var("GROWTH_MAX")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16384);
    let reps: usize = std::env::var("GROWTH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    copy_scaling(reps);
    let opts = OutlineOptions::default();
    println!("growth: best of {reps}, ns per output vertex (4-connectivity)");
    println!("| map | size | vertices | 1 thread | all cores | per vertex ÷ 1024²'s (1 thread) | peak RSS |");
    println!("|---|---|---|---|---|---|---|");
    for kind in [MapKind::Caves, MapKind::Noise] {
        let mut base = None;
        for size in [1024u32, 4096, 16384].into_iter().filter(|&s| s <= max) {
            let grid = kind.generate(size, size, 7);
            let mut out = Outlines::default();
            let (mut one, mut all) = (Tracer::new(), Tracer::new().with_threads(0));
            let (mut t1, mut tn) = (f64::MAX, f64::MAX);
            for _ in 0..reps {
                let t = Instant::now();
                one.outlines_into(&grid, &opts, &mut out);
                t1 = t1.min(t.elapsed().as_secs_f64());
                black_box(out.num_vertices());
                let t = Instant::now();
                all.outlines_into(&grid, &opts, &mut out);
                tn = tn.min(t.elapsed().as_secs_f64());
            }
            let v = out.num_vertices() as f64;
            let (p1, pn) = (t1 * 1e9 / v, tn * 1e9 / v);
            let ratio = p1 / *base.get_or_insert(p1);
            println!(
                "| {} | {size}² | {} | {p1:.1} | {pn:.1} | {ratio:.2} | {} MiB |",
                kind.name(),
                out.num_vertices(),
                peak_mib().map_or("?".to_string(), |m| m.to_string())
            );
            drop((one, all, out, grid));
        }
    }
}
