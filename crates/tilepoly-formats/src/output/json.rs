//! tilepoly's JSON schema, version 2 (documented in the README).

use super::{json_str, Coords, Document};
use std::io::{self, Write};
use tilepoly::{Connectivity, Mode};

/// The schema version written in `"version"`.
pub const SCHEMA_VERSION: u32 = 2;

/// Writes `doc` as tilepoly JSON: one object with the tile size, offset and
/// axis convention, and per map (one, or one per LDtk level) its name, size,
/// origin and world position, and per class its polygons (`outer`, `holes`)
/// or, in bridged mode, its `rings`, or in the piece modes its `pieces`. One
/// polygon (ring, piece) per line.
///
/// # Errors
///
/// Whatever `out` returns.
pub fn write_json(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    let t = &doc.transform;
    let conn = match doc.connectivity() {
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
        "\"tile\":{{\"width\":{},\"height\":{}}},\"offset\":[{},{}],\"y_axis\":\"{}\",\"orientation\":\"{}\",",
        t.tile_width,
        t.tile_height,
        t.origin_x,
        t.origin_y,
        if t.y_up { "up" } else { "down" },
        if t.reverse { "solid-right" } else { "solid-left" },
    )?;
    out.write_all(b"\"maps\":[")?;
    for (m, map) in doc.maps.iter().enumerate() {
        let c = Coords::new(doc.transform_for(map));
        if m > 0 {
            out.write_all(b",")?;
        }
        out.write_all(b"\n{\"name\":")?;
        json_str(out, &map.name)?;
        write!(
            out,
            ",\"width\":{},\"height\":{},\"origin\":[{},{}],\"world\":[{},{}],\"tile_pixels\":",
            map.width, map.height, map.origin.0, map.origin.1, map.world.0, map.world.1
        )?;
        match map.tile_pixels {
            Some((w, h)) => write!(out, "[{w},{h}]")?,
            None => out.write_all(b"null")?,
        }
        out.write_all(b",\"classes\":[")?;
        for (k, (name, geometry)) in map.classes.iter().enumerate() {
            if k > 0 {
                out.write_all(b",")?;
            }
            out.write_all(b"\n{\"class\":")?;
            json_str(out, name)?;
            let mode = geometry.mode();
            out.write_all(match mode {
                Mode::Outlines => b",\"polygons\":[",
                Mode::Bridged => b",\"rings\":[",
                _ => b",\"pieces\":[",
            })?;
            for (i, shape) in geometry.shapes().enumerate() {
                out.write_all(if i > 0 { b",\n" } else { b"\n" })?;
                if mode != Mode::Outlines {
                    c.ring(out, shape.outer(), false)?;
                    continue;
                }
                out.write_all(b"{\"outer\":")?;
                c.ring(out, shape.outer(), false)?;
                out.write_all(b",\"holes\":[")?;
                for (j, hole) in shape.holes().enumerate() {
                    if j > 0 {
                        out.write_all(b",")?;
                    }
                    c.ring(out, hole, false)?;
                }
                out.write_all(b"]}")?;
            }
            out.write_all(b"]}")?;
        }
        out.write_all(b"]}")?;
    }
    out.write_all(b"]}\n")
}
