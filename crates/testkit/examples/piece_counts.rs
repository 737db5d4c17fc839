//! Piece counts per map for the README: tilepoly's triangles, convex pieces
//! (cap 8) and rectangles, against ear clipping + plain Hertel–Mehlhorn (what
//! Godot does) and greedy row merging (bevy_ecs_ldtk's walls example).
//! `piece_counts [SIZE]`: the real grids of testdata/maps/grids, then the
//! generated kinds at SIZE × SIZE (default 256).
use tilepoly::internals::hertel_mehlhorn;
use tilepoly::{bridged, build, outlines, BuildOptions, Connectivity, Grid, Mode, OutlineOptions};

fn row(name: &str, g: &Grid, totals: &mut [usize; 7]) -> String {
    let opts = OutlineOptions::default();
    let out = outlines(g, &opts);
    let pieces = |mode: Mode| {
        build(g, &BuildOptions::default().with_mode(mode))
            .counts()
            .0
    };
    let t = pieces(Mode::Triangles);
    let c = pieces(Mode::Convex); // 4-connected outlines, cap 8
    let hm = hertel_mehlhorn(g, Connectivity::Four, 8).num_pieces();
    let r = pieces(Mode::Rects);
    let ec = testkit::earclip_hm(&bridged(g, &opts), 8);
    let gr = testkit::greedy_rows(g);
    for (s, v) in totals
        .iter_mut()
        .zip([out.num_polygons(), t, hm, c, ec, r, gr])
    {
        *s += v;
    }
    format!(
        "| {name} | {} | {t} | {hm} | {c} | {ec} | {r} | {gr} |",
        out.num_polygons()
    )
}

fn main() {
    let size: u32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(256);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/maps/grids");
    let mut files = Vec::new();
    let mut stack = vec![dir.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "txt") {
                files.push(p);
            }
        }
    }
    files.sort();
    println!("| map | polygons | triangles | HM over CDT | convex (tilepoly) | ear clip + HM (Godot) | rects (tilepoly) | greedy rows (bevy) |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut totals = [0usize; 7];
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let rows: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
        let w = rows.first().map_or(0, |r| r.len()) as u32;
        let g = Grid::from_fn(w, rows.len() as u32, |x, y| {
            rows[y as usize].as_bytes()[x as usize] == b'#'
        })
        .unwrap();
        let name = f.strip_prefix(&dir).unwrap().display().to_string();
        eprintln!("{}", row(&name, &g, &mut totals));
    }
    println!(
        "| all {} real grids | {} | {} | {} | {} | {} | {} | {} |",
        files.len(),
        totals[0],
        totals[1],
        totals[2],
        totals[3],
        totals[4],
        totals[5],
        totals[6]
    );
    for kind in testkit::MapKind::ALL {
        let g = kind.generate(size, size, 1);
        println!(
            "{}",
            row(&format!("{} {size}²", kind.name()), &g, &mut [0; 7])
        );
    }
}
