//! Golden files in `testdata/golden/`: for each input, every writer's output in
//! each mode and connectivity. `BLESS=1 cargo test -p tilepoly-formats --test golden`
//! rewrites them after a reviewed change.

use std::path::{Path, PathBuf};
use testkit::golden_dir;
use tilepoly::{pieces, Connectivity, OutlineOptions, Tracer};
use tilepoly_formats::{
    Document, Geometry, InputFormat, Mode, NoResources, OutputFormat, ReadOptions, SolidRule,
    Transform,
};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/golden")
}

/// Reads `path`, traces it and writes it; `transform` gets the map height.
fn render(
    path: &Path,
    mode: &str,
    conn: Connectivity,
    format: OutputFormat,
    transform: impl Fn(u32) -> Transform,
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
    let opts = OutlineOptions::default().with_connectivity(conn);
    let mut tracer = Tracer::new();
    let classes = map
        .classes
        .iter()
        .map(|c| {
            let out = tracer.outlines(&c.grid, &opts);
            let g = match mode {
                "bridged" => Geometry::Bridged(tracer.bridged(&c.grid, &opts)),
                "triangles" => Geometry::Pieces(Mode::Triangles, pieces::triangles(&out)),
                "convex" => Geometry::Pieces(
                    Mode::Convex,
                    pieces::convex(
                        &c.grid,
                        &out,
                        &pieces::ConvexOptions::default().with_connectivity(conn),
                    ),
                ),
                "rects" => Geometry::Pieces(Mode::Rects, pieces::rects(&c.grid, &out).0),
                _ => Geometry::Outlines(out),
            };
            (c.name.clone(), g)
        })
        .collect();
    let doc = Document::new(&map, transform(map.height), classes).with_connectivity(conn);
    let mut out = Vec::new();
    format.write(&mut out, &doc).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn golden_outputs() {
    let (four, eight) = (Connectivity::Four, Connectivity::Eight);
    let plain = |_| Transform::default();
    for input in [".txt", ".csv"] {
        let golden = |suffix: &str, mode, conn, format, t: &dyn Fn(u32) -> Transform| {
            golden_dir(&dir(), input, &format!("{input}{suffix}"), |p| {
                render(p, mode, conn, format, t)
            })
        };
        golden(
            ".outlines.json",
            "outlines",
            four,
            OutputFormat::Json,
            &plain,
        );
        golden(
            ".outlines8.json",
            "outlines",
            eight,
            OutputFormat::Json,
            &plain,
        );
        golden(".bridged.json", "bridged", four, OutputFormat::Json, &plain);
        golden(".geojson", "outlines", four, OutputFormat::GeoJson, &plain);
        golden(
            ".bridged.geojson",
            "bridged",
            eight,
            OutputFormat::GeoJson,
            &plain,
        );
        golden(
            ".triangles.json",
            "triangles",
            four,
            OutputFormat::Json,
            &plain,
        );
        golden(".convex8.json", "convex", eight, OutputFormat::Json, &plain);
        golden(
            ".rects.geojson",
            "rects",
            four,
            OutputFormat::GeoJson,
            &plain,
        );
        golden(".yup16.json", "outlines", four, OutputFormat::Json, &|h| {
            Transform::default()
                .with_tile_size(16.0, 16.0)
                .with_origin(8.0, -4.0)
                .with_y_up(h)
        });
    }
    for mode in ["outlines", "bridged", "triangles", "convex", "rects"] {
        let name = if mode == "outlines" {
            "cave.txt.svg".to_string()
        } else {
            format!("cave.txt.{mode}.svg")
        };
        golden_dir(&dir(), "cave.txt", &name, |p| {
            render(p, mode, four, OutputFormat::Svg, plain)
        });
    }
}
