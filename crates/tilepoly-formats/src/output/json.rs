//! tilepoly's JSON schema, version 1 (documented in the README).

use super::{json_str, Coords, Document, Geometry};
use std::io::{self, Write};
use tilepoly::Connectivity;

/// The schema version written in `"version"`.
pub const SCHEMA_VERSION: u32 = 1;

/// Writes `doc` as tilepoly JSON: one object with the map size, tile size,
/// origin, axis convention, and per class its polygons (`outer`, `holes`) or,
/// in bridged mode, its `rings`. One polygon (or ring) per line.
///
/// # Errors
///
/// Whatever `out` returns.
pub fn write_json(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    let t = &doc.transform;
    let c = Coords::new(*t);
    let conn = match doc.connectivity {
        Connectivity::Four => 4,
        _ => 8,
    };
    writeln!(
        out,
        "{{\"format\":\"tilepoly\",\"version\":{SCHEMA_VERSION},\"mode\":\"{}\",\"connectivity\":{conn},",
        doc.mode().name()
    )?;
    writeln!(
        out,
        "\"map\":{{\"width\":{},\"height\":{}}},\"tile\":{{\"width\":{},\"height\":{}}},\"origin\":[{},{}],\"y_axis\":\"{}\",\"orientation\":\"{}\",",
        doc.width,
        doc.height,
        t.tile_width,
        t.tile_height,
        t.origin_x,
        t.origin_y,
        if t.y_up { "up" } else { "down" },
        if t.reverse { "solid-right" } else { "solid-left" },
    )?;
    out.write_all(b"\"classes\":[")?;
    for (k, (name, geometry)) in doc.classes.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        out.write_all(b"\n{\"class\":")?;
        json_str(out, name)?;
        match geometry {
            Geometry::Outlines(o) => {
                out.write_all(b",\"polygons\":[")?;
                for (i, poly) in o.polygons().enumerate() {
                    out.write_all(if i > 0 { b",\n" } else { b"\n" })?;
                    out.write_all(b"{\"outer\":")?;
                    c.ring(out, poly.outer(), false)?;
                    out.write_all(b",\"holes\":[")?;
                    for (j, hole) in poly.holes().enumerate() {
                        if j > 0 {
                            out.write_all(b",")?;
                        }
                        c.ring(out, hole, false)?;
                    }
                    out.write_all(b"]}")?;
                }
            }
            Geometry::Bridged(b) => {
                out.write_all(b",\"rings\":[")?;
                for (i, ring) in b.rings().enumerate() {
                    out.write_all(if i > 0 { b",\n" } else { b"\n" })?;
                    c.ring(out, ring, false)?;
                }
            }
        }
        out.write_all(b"]}")?;
    }
    out.write_all(b"]}\n")
}
