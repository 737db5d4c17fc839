//! tilepoly's JSON schema, version 2 (documented in the README).

use super::{json_str, Coords, Document, MapGeometry};
use std::io::{self, Write};
use tilepoly::{edge_cell, Connectivity, Geometry, Mode, Point};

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
/// Whatever `out` returns; `InvalidInput` where a class's geometry is of
/// another mode than the first class's (a document's classes share one).
pub fn write_json(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    super::stream::write_whole(super::OutputFormat::Json, out, doc)
}

/// The document's head, up to its list of maps.
pub(super) fn head(
    out: &mut impl Write,
    doc: &Document,
    mode: Mode,
    connectivity: Connectivity,
) -> io::Result<()> {
    let t = &doc.transform;
    let conn = match connectivity {
        Connectivity::Four => 4,
        _ => 8,
    };
    writeln!(
        out,
        "{{\"format\":\"tilepoly\",\"version\":{SCHEMA_VERSION},\"mode\":\"{}\",\"connectivity\":{conn},",
        mode.name()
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
    out.write_all(b"\"maps\":[")
}

/// Map `m`'s head (`map`), up to its list of classes.
pub(super) fn map_head(out: &mut impl Write, m: usize, map: &MapGeometry) -> io::Result<()> {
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
    out.write_all(b",\"classes\":[")
}

/// Class `k`'s head (of its map), up to its list of shapes.
pub(super) fn class_head(
    out: &mut impl Write,
    k: usize,
    name: &str,
    unit: u32,
    mode: Mode,
) -> io::Result<()> {
    if k > 0 {
        out.write_all(b",")?;
    }
    out.write_all(b"\n{\"class\":")?;
    json_str(out, name)?;
    // A class with tile shapes: points on the 2^-16 tile lattice (docs/shapes.md).
    if unit > 1 {
        write!(out, ",\"subtile\":{unit}")?;
    }
    out.write_all(match mode {
        Mode::Outlines => b",\"polygons\":[",
        Mode::Bridged => b",\"rings\":[",
        _ => b",\"pieces\":[",
    })
}

/// The shapes of `geometry`, after `before` shapes of its class.
pub(super) fn shapes(
    out: &mut impl Write,
    c: &Coords,
    geometry: &Geometry,
    before: usize,
    provenance: bool,
) -> io::Result<()> {
    let mode = geometry.mode();
    let pieces = match geometry {
        Geometry::Pieces(p) if provenance => Some(p),
        _ => None,
    };
    for (i, shape) in geometry.shapes().enumerate() {
        out.write_all(if before + i > 0 { b",\n" } else { b"\n" })?;
        if mode != Mode::Outlines {
            match pieces {
                Some(p) => {
                    out.write_all(b"{\"ring\":")?;
                    c.ring(out, shape.outer(), false)?;
                    piece_provenance(out, shape.outer(), p.polygon_of(i))?;
                    out.write_all(b"}")?;
                }
                None => c.ring(out, shape.outer(), false)?,
            }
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
        out.write_all(b"]")?;
        if provenance {
            polygon_provenance(out, c, shape.rings())?;
        }
        out.write_all(b"}")?;
    }
    Ok(())
}

/// A polygon's provenance: `"cells"` (its area in cells), `"bbox"` (the
/// cells it spans, `[x0, y0, x1, y1]`, ends exclusive) and `"edges"`: per
/// ring (outer first), per edge in output order, the run of cells on its
/// solid side, `[first x, first y, last x, last y]` (first the cell at the
/// edge's start). Cells are the map's own cell coordinates.
fn polygon_provenance<'a>(
    out: &mut impl Write,
    c: &Coords,
    rings: impl Iterator<Item = &'a [Point]>,
) -> io::Result<()> {
    let rings: Vec<&[Point]> = rings.collect();
    let area: i128 = rings
        .iter()
        .map(|r| tilepoly::signed_area2(r))
        .sum::<i128>()
        / 2;
    let (mut x0, mut y0, mut x1, mut y1) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
    for p in rings[0] {
        (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
    }
    write!(
        out,
        ",\"cells\":{area},\"bbox\":[{x0},{y0},{x1},{y1}],\"edges\":["
    )?;
    let t = c.transform();
    for (k, ring) in rings.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        out.write_all(b"[")?;
        let pts: Vec<Point> = t.ring_order(ring).collect();
        let n = pts.len();
        for i in 0..n {
            if i > 0 {
                out.write_all(b",")?;
            }
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            let len = (b.x - a.x).abs().max((b.y - a.y).abs()) as f64;
            // The lattice edge runs a → b, or b → a where the output reverses rings.
            let (first, last) = if t.reverses() {
                let e = [b, a];
                (edge_cell(&e, 0, len - 0.5), edge_cell(&e, 0, 0.5))
            } else {
                let e = [a, b];
                (edge_cell(&e, 0, 0.5), edge_cell(&e, 0, len - 0.5))
            };
            let ((fx, fy), (lx, ly)) = (first.unwrap_or_default(), last.unwrap_or_default());
            write!(out, "[{fx},{fy},{lx},{ly}]")?;
        }
        out.write_all(b"]")?;
    }
    out.write_all(b"]")
}

/// A piece's provenance: `"cells"` (its area) and `"bbox"`; rects and
/// slabs cover exactly their bounding box's cells; triangles and convex
/// pieces say which polygon (index in the outlines) they were cut from.
fn piece_provenance(
    out: &mut impl Write,
    ring: &[Point],
    polygon: Option<usize>,
) -> io::Result<()> {
    let area2 = tilepoly::signed_area2(ring);
    let (mut x0, mut y0, mut x1, mut y1) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
    for p in ring {
        (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
    }
    if area2 % 2 == 0 {
        write!(out, ",\"cells\":{}", area2 / 2)?;
    } else {
        write!(out, ",\"cells\":{}.5", area2 / 2)?;
    }
    write!(out, ",\"bbox\":[{x0},{y0},{x1},{y1}]")?;
    if let Some(p) = polygon {
        write!(out, ",\"polygon\":{p}")?;
    }
    Ok(())
}
