//! Traces one generated map five times, for profilers: `profile KIND SIZE [bridged|reuse|bridged-reuse]`
//! (`EIGHT=1` for 8-connectivity).
fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "noise".into());
    let size: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1024);
    let mode = args.next().unwrap_or_default();
    let bridged = mode == "bridged";
    let bridged_reuse = mode == "bridged-reuse";
    let reuse = mode == "reuse";
    let kind = testkit::MapKind::ALL
        .into_iter()
        .find(|k| k.name() == kind)
        .expect("kind");
    let grid = kind.generate(size, size, 7);
    let mut tracer = tilepoly::Tracer::new();
    let eight = std::env::var_os("EIGHT").is_some();
    let opts = tilepoly::OutlineOptions::default().with_connectivity(if eight {
        tilepoly::Connectivity::Eight
    } else {
        tilepoly::Connectivity::Four
    });
    let t = std::time::Instant::now();
    let mut v = 0;
    let mut out = tilepoly::Outlines::default();
    let mut ring = tilepoly::Bridged::default();
    for _ in 0..5 {
        v += if bridged {
            tracer.bridged(&grid, &opts).num_vertices()
        } else if bridged_reuse {
            tracer.bridged_into(&grid, &opts, &mut ring);
            ring.num_vertices()
        } else if reuse {
            tracer.outlines_into(&grid, &opts, &mut out);
            out.num_vertices()
        } else {
            tracer.outlines(&grid, &opts).num_vertices()
        };
    }
    eprintln!("{} vertices, {:?} per run", v / 5, t.elapsed() / 5);
}
