//! RFC 7946 GeoJSON.

use super::{json_str, Coords, Document};
use std::io::{self, Write};

/// Writes `doc` as a GeoJSON FeatureCollection: one Feature per polygon (per
/// ring in bridged mode, per piece in the piece modes), `Polygon` geometry with closed rings, exterior first,
/// and `properties` holding `class`, `mode` and, for a named level (LDtk),
/// `level`. Points are in the map's own frame (its origin added). One Feature per line.
///
/// # Errors
///
/// Whatever `out` returns.
pub fn write_geojson(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    out.write_all(b"{\"type\":\"FeatureCollection\",\"features\":[")?;
    let mut first = true;
    let mode = doc.mode().name();
    for map in &doc.maps {
        let t = doc.transform_for(map);
        let level = &map.name;
        for (name, geometry) in &map.classes {
            let c = Coords::new(t.with_unit_of(geometry.unit()));
            for shape in geometry.shapes() {
                start_feature(out, &mut first, name, mode, level)?;
                for (j, ring) in shape.rings().enumerate() {
                    if j > 0 {
                        out.write_all(b",")?;
                    }
                    c.ring(out, ring, true)?;
                }
                out.write_all(b"]}}")?;
            }
        }
    }
    out.write_all(b"\n]}\n")
}

/// Writes a Feature up to the start of its coordinates.
fn start_feature(
    out: &mut impl Write,
    first: &mut bool,
    class: &str,
    mode: &str,
    level: &str,
) -> io::Result<()> {
    out.write_all(if *first { b"\n" } else { b",\n" })?;
    *first = false;
    out.write_all(b"{\"type\":\"Feature\",\"properties\":{\"class\":")?;
    json_str(out, class)?;
    if !level.is_empty() {
        out.write_all(b",\"level\":")?;
        json_str(out, level)?;
    }
    write!(
        out,
        ",\"mode\":\"{mode}\"}},\"geometry\":{{\"type\":\"Polygon\",\"coordinates\":["
    )
}
