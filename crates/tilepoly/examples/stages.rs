//! Times the stages of the piece modes on one generated map:
//! `stages KIND SIZE [STAGE]` (outlines, triangles, hm, rects, convex);
//! with STAGE only that one, e.g. for callgrind.
use std::time::Instant;
use tilepoly::internals::{hertel_mehlhorn, rects_with_stats, HM_MAX_VERTICES};
use tilepoly::{build, outlines, BuildOptions, Connectivity, Mode, OutlineOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kind = testkit::MapKind::ALL
        .into_iter()
        .find(|k| k.name() == args[0])
        .expect("kind");
    let size: u32 = args[1].parse().expect("size");
    let grid = kind.generate(size, size, 7);
    let only = args.get(2).cloned();
    let time = |name: &str, f: &mut dyn FnMut() -> usize| {
        if only.as_deref().is_some_and(|o| o != name.trim()) {
            return;
        }
        let mut best = f64::MAX;
        let mut n = 0;
        for _ in 0..5 {
            let t = Instant::now();
            n = f();
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
        println!("{name:>10}: {best:8.2} ms (best of 5), {n}");
    };
    let out = outlines(&grid, &OutlineOptions::default());
    if only.is_none() {
        let sizes: Vec<usize> = out
            .polygons()
            .map(|p| p.rings().map(<[_]>::len).sum())
            .collect();
        let small: usize = sizes.iter().filter(|&&n| n <= HM_MAX_VERTICES).sum();
        println!(
            "{} polygons, {} vertices, {} of them in polygons of at most {} vertices",
            sizes.len(),
            out.num_vertices(),
            small,
            HM_MAX_VERTICES
        );
    }
    time("outlines", &mut || {
        outlines(&grid, &OutlineOptions::default()).num_vertices()
    });
    // Each piece mode as build runs it: tracing included.
    let pieces = |mode: Mode| {
        build(&grid, &BuildOptions::default().with_mode(mode))
            .counts()
            .0
    };
    time("triangles", &mut || pieces(Mode::Triangles));
    time("hm", &mut || {
        hertel_mehlhorn(&grid, Connectivity::Four, 8).num_pieces()
    });
    time("rects", &mut || pieces(Mode::Rects));
    if only.is_none() {
        println!("{:?}", rects_with_stats(&grid, Connectivity::Four).1);
    }
    time("convex", &mut || pieces(Mode::Convex));
}
