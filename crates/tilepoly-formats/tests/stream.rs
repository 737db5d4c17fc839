//! Documents written as they are made ([`Stream`]): in parts, the bytes of
//! the whole-document writers.

use tilepoly::{BuildOptions, Connectivity, Grid, Tracer};
use tilepoly_formats::output::Stream;
use tilepoly_formats::{input, Document, Mode, OutputFormat, ReadOptions, Transform};

/// `grid`'s classes streamed in the parts the tracer gives, with the
/// number of parts of the first class; and the whole document written.
fn streamed_and_whole(
    format: OutputFormat,
    doc: &Document,
    grids: &[&Grid],
    opts: &BuildOptions,
    threads: usize,
) -> (Vec<u8>, usize, Vec<u8>) {
    let mut tracer = Tracer::new().with_threads(threads);
    let mut s = Stream::new(format, Vec::new(), doc, opts.mode, opts.connectivity).unwrap();
    let mut parts = Vec::new();
    for (k, grid) in grids.iter().enumerate() {
        s.class(0, &format!("class{k}"), 1).unwrap();
        let mut n = 0;
        tracer
            .build_in_parts(grid, opts, |g| {
                n += 1;
                s.part(g)
            })
            .unwrap();
        parts.push(n);
    }
    let streamed = s.finish().unwrap();
    let mut whole = doc.clone();
    whole.maps[0].classes = grids
        .iter()
        .enumerate()
        .map(|(k, g)| (format!("class{k}"), tracer.build(g, opts)))
        .collect();
    let mut written = Vec::new();
    format.write(&mut written, &whole).unwrap();
    (streamed, parts[0], written)
}

#[test]
fn a_large_map_streams_in_parts_as_the_whole_document_writes() {
    // A 2048² checkerboard (8.4 M nodes): strips at 4-connectivity, so
    // its outlines come in parts; at 8-connectivity it has no cut.
    let checker = Grid::from_fn(2048, 2048, |x, y| (x + y) % 2 == 0).unwrap();
    let small = Grid::from_fn(9, 5, |x, y| (x * 3 + y) % 4 != 0).unwrap();
    let map = input::read_text(
        &vec![b'.'; 2048]
            .into_iter()
            .chain([b'\n'])
            .collect::<Vec<_>>()
            .repeat(2048),
        &ReadOptions::default(),
    )
    .unwrap();
    let doc = Document::new(&map, map.transform(), Vec::new());
    for (format, conn, threads) in [
        (OutputFormat::Json, Connectivity::Four, 1),
        (OutputFormat::GeoJson, Connectivity::Four, 2),
        (OutputFormat::Json, Connectivity::Eight, 2),
    ] {
        let opts = BuildOptions::default().with_connectivity(conn);
        let (streamed, parts, whole) =
            streamed_and_whole(format, &doc, &[&checker, &small], &opts, threads);
        assert_eq!(
            parts > 1,
            conn == Connectivity::Four,
            "{format:?} {conn:?}: {parts} parts"
        );
        assert!(streamed == whole, "{format:?} {conn:?} {threads} threads");
    }
}

#[test]
fn every_mode_and_format_streams_as_the_whole_document_writes() {
    let map = input::read_text(b"##.#\n#..#\n####\n", &ReadOptions::default()).unwrap();
    let grid = &map.classes[0].grid;
    for mode in Mode::ALL {
        for format in [OutputFormat::Json, OutputFormat::GeoJson, OutputFormat::Svg] {
            for doc in [
                Document::new(&map, map.transform(), Vec::new()),
                Document::new(
                    &map,
                    Transform::default().with_tile_size(16.0, 8.0).with_y_up(),
                    Vec::new(),
                )
                .with_provenance(),
            ] {
                let opts = BuildOptions::default().with_mode(mode);
                let (streamed, parts, whole) =
                    streamed_and_whole(format, &doc, &[grid, grid], &opts, 1);
                assert_eq!(parts, 1);
                assert_eq!(
                    String::from_utf8(streamed).unwrap(),
                    String::from_utf8(whole).unwrap(),
                    "{mode:?} {format:?}"
                );
            }
        }
    }
}

#[test]
fn maps_without_classes_are_written_and_misuse_is_an_error() {
    let map = input::read_text(b"#.\n", &ReadOptions::default()).unwrap();
    let doc = Document::of_maps(
        Transform::default(),
        vec![
            tilepoly_formats::MapGeometry::new(&map, Vec::new()),
            tilepoly_formats::MapGeometry::new(&map, Vec::new()),
            tilepoly_formats::MapGeometry::new(&map, Vec::new()),
        ],
    );
    let opts = BuildOptions::default();
    let g = tilepoly::build(&map.classes[0].grid, &opts);
    for format in [OutputFormat::Json, OutputFormat::GeoJson, OutputFormat::Svg] {
        // A class in the second map only: the first and third without.
        let mut s =
            Stream::new(format, Vec::new(), &doc, Mode::Outlines, Connectivity::Four).unwrap();
        assert!(s.part(&g).is_err(), "a part before any class");
        s.class(1, "solid", 1).unwrap();
        s.part(&g).unwrap();
        let bridged = tilepoly::build(&map.classes[0].grid, &opts.with_mode(Mode::Bridged));
        assert!(s.part(&bridged).is_err(), "another mode");
        assert!(s.class(0, "solid", 1).is_err(), "a map before");
        assert!(s.class(3, "solid", 1).is_err(), "no such map");
        assert!(s.class(1, "solid", 3).is_err(), "no such lattice");
        let streamed = s.finish().unwrap();
        let mut whole = doc.clone();
        whole.maps[1].classes.push(("solid".into(), g.clone()));
        let mut written = Vec::new();
        format.write(&mut written, &whole).unwrap();
        assert_eq!(
            String::from_utf8(streamed).unwrap(),
            String::from_utf8(written).unwrap(),
            "{format:?}"
        );
        // A whole document whose classes differ in mode: refused.
        let mut mixed = doc.clone();
        mixed.maps[0].classes.push(("a".into(), g.clone()));
        mixed.maps[0].classes.push(("b".into(), bridged));
        let e = format.write(&mut Vec::new(), &mixed).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput, "{format:?}");
    }
}
