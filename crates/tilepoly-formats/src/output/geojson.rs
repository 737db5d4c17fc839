//! RFC 7946 GeoJSON.

use super::{json_str, Coords, Document};
use std::io::{self, Write};
use tilepoly::Geometry;

/// Writes `doc` as a GeoJSON FeatureCollection: one Feature per polygon (per
/// ring in bridged mode, per piece in the piece modes), `Polygon` geometry with closed rings, exterior first,
/// and `properties` holding `class`, `mode` and, for a named level (LDtk),
/// `level`. Points are in the map's own frame (its origin added). One Feature per line.
///
/// # Errors
///
/// Whatever `out` returns; `InvalidInput` where a class's geometry is of
/// another mode than the first class's (a document's classes share one).
pub fn write_geojson(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    super::stream::write_whole(super::OutputFormat::GeoJson, out, doc)
}

/// The collection's head, up to its features.
pub(super) fn head(out: &mut impl Write) -> io::Result<()> {
    out.write_all(b"{\"type\":\"FeatureCollection\",\"features\":[")
}

/// A Feature per shape of `geometry`, of class `class` in mode `mode` and
/// level `level` (`first`: none written before).
pub(super) fn shapes(
    out: &mut impl Write,
    c: &Coords,
    geometry: &Geometry,
    first: &mut bool,
    class: &str,
    mode: &str,
    level: &str,
) -> io::Result<()> {
    for shape in geometry.shapes() {
        start_feature(out, first, class, mode, level)?;
        for (j, ring) in shape.rings().enumerate() {
            if j > 0 {
                out.write_all(b",")?;
            }
            c.ring(out, ring, true)?;
        }
        out.write_all(b"]}}")?;
    }
    Ok(())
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
