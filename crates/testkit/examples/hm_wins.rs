//! Where Hertel–Mehlhorn beats the fewest rectangles, polygon by polygon (each
//! traced alone), on every generated kind at 512²: how often, by how much,
//! and the largest polygon where it does (the basis of `tilepoly::internals::HM_MAX_VERTICES`).
use tilepoly::internals::hertel_mehlhorn;
use tilepoly::{build, outlines, BuildOptions, Connectivity, Grid, Mode, OutlineOptions};
fn main() {
    for kind in testkit::MapKind::ALL {
        let g = kind.generate(512, 512, 3);
        let out = outlines(&g, &OutlineOptions::default());
        let (mut wins, mut saved, mut maxn, mut total) = (0, 0i64, 0, 0);
        for poly in out.polygons() {
            let q = poly.outer()[0];
            // One polygon alone on a grid of its own cells.
            let _ = q;
            let rings: Vec<Vec<tilepoly::Point>> = poly.rings().map(|r| r.to_vec()).collect();
            let (minx, miny) = rings[0]
                .iter()
                .fold((i32::MAX, i32::MAX), |a, p| (a.0.min(p.x), a.1.min(p.y)));
            let (maxx, maxy) = rings[0]
                .iter()
                .fold((0, 0), |a, p| (a.0.max(p.x), a.1.max(p.y)));
            let wind = testkit::rasterize(
                (maxx - minx) as u32,
                (maxy - miny) as u32,
                rings
                    .iter()
                    .map(|r| {
                        r.iter()
                            .map(|p| tilepoly::Point::new(p.x - minx, p.y - miny))
                            .collect::<Vec<_>>()
                    })
                    .collect::<Vec<_>>()
                    .iter()
                    .map(|v| v.as_slice()),
            );
            let w = (maxx - minx) as u32;
            let sub = Grid::from_fn(w, (maxy - miny) as u32, |x, y| {
                wind[(y * w + x) as usize] != 0
            })
            .unwrap();
            let hm = hertel_mehlhorn(&sub, Connectivity::Four, 8).num_pieces();
            let r = build(&sub, &BuildOptions::default().with_mode(Mode::Rects))
                .counts()
                .0;
            total += 1;
            if hm < r {
                wins += 1;
                saved += (r - hm) as i64;
                let n: usize = poly.rings().map(|r| r.len()).sum();
                maxn = maxn.max(n);
                if n > 200 {
                    println!("  {} win: n = {n}, hm {hm}, rects {r}", kind.name());
                }
            }
        }
        println!("{}: {total} polygons, HM fewer on {wins} (saving {saved} pieces), largest such polygon {maxn} vertices", kind.name());
    }
}
