//! Golden files in `testdata/golden/`: for each input, every writer's output in
//! each mode and connectivity. `BLESS=1 cargo test -p tilepoly-formats --test golden`
//! rewrites them after a reviewed change.

use std::path::{Path, PathBuf};
use testkit::golden_dir;
use tilepoly::{BuildOptions, Connectivity, Tracer};
use tilepoly_formats::{
    Document, InputFormat, Mode, NoResources, OutputFormat, ReadOptions, SolidRule, Transform,
};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/golden")
}

/// Reads `path`, builds it in `mode` and writes it.
fn render(
    path: &Path,
    mode: Mode,
    conn: Connectivity,
    format: OutputFormat,
    transform: Transform,
) -> String {
    let bytes = std::fs::read(path).unwrap();
    let ext = path.extension().unwrap().to_str().unwrap();
    // CSV goldens: the values 1 and 3 are solid, 0 and others empty.
    let solid = if ext == "csv" {
        SolidRule::Values(vec![1, 3])
    } else {
        SolidRule::Any
    };
    let map = InputFormat::from_extension(ext)
        .unwrap()
        .read(
            path,
            &bytes,
            &mut NoResources,
            &ReadOptions::default().with_solid(solid),
        )
        .unwrap()
        .maps
        .remove(0);
    let opts = BuildOptions::default()
        .with_mode(mode)
        .with_connectivity(conn);
    let mut tracer = Tracer::new();
    let classes = map
        .classes
        .iter()
        .map(|c| (c.name.clone(), tracer.build(&c.grid, &opts)))
        .collect();
    let doc = Document::new(&map, transform, classes);
    let mut out = Vec::new();
    format.write(&mut out, &doc).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn golden_outputs() {
    let (four, eight) = (Connectivity::Four, Connectivity::Eight);
    let plain = Transform::default();
    for input in [".txt", ".csv"] {
        let golden = |suffix: &str, mode, conn, format, t: Transform| {
            golden_dir(&dir(), input, &format!("{input}{suffix}"), |p| {
                render(p, mode, conn, format, t)
            })
        };
        golden(
            ".outlines.json",
            Mode::Outlines,
            four,
            OutputFormat::Json,
            plain,
        );
        golden(
            ".outlines8.json",
            Mode::Outlines,
            eight,
            OutputFormat::Json,
            plain,
        );
        golden(
            ".bridged.json",
            Mode::Bridged,
            four,
            OutputFormat::Json,
            plain,
        );
        golden(
            ".geojson",
            Mode::Outlines,
            four,
            OutputFormat::GeoJson,
            plain,
        );
        golden(
            ".bridged.geojson",
            Mode::Bridged,
            eight,
            OutputFormat::GeoJson,
            plain,
        );
        golden(
            ".triangles.json",
            Mode::Triangles,
            four,
            OutputFormat::Json,
            plain,
        );
        golden(
            ".convex8.json",
            Mode::Convex,
            eight,
            OutputFormat::Json,
            plain,
        );
        golden(
            ".rects.geojson",
            Mode::Rects,
            four,
            OutputFormat::GeoJson,
            plain,
        );
        let yup16 = Transform::default()
            .with_tile_size(16.0, 16.0)
            .with_origin(8.0, -4.0)
            .with_y_up();
        golden(
            ".yup16.json",
            Mode::Outlines,
            four,
            OutputFormat::Json,
            yup16,
        );
    }
    for mode in Mode::ALL {
        let name = if mode == Mode::Outlines {
            "cave.txt.svg".to_string()
        } else {
            format!("cave.txt.{mode}.svg")
        };
        golden_dir(&dir(), "cave.txt", &name, |p| {
            render(p, mode, four, OutputFormat::Svg, plain)
        });
    }
}

#[test]
fn writers_refuse_coordinates_that_overflow() {
    let map = tilepoly_formats::input::read_text(b"##\n#.\n", &ReadOptions::default()).unwrap();
    let geometry = tilepoly::build(&map.classes[0].grid, &BuildOptions::default());
    let huge = Transform::default().with_tile_size(1e308, 1e308);
    let doc = Document::new(&map, huge, vec![("solid".into(), geometry)]);
    for format in [OutputFormat::Json, OutputFormat::GeoJson, OutputFormat::Svg] {
        let mut out = Vec::new();
        let err = format.write(&mut out, &doc).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput, "{format:?}");
    }
}
