//! An SVG preview a person opens in a browser.

use super::{Document, Geometry};
use std::io::{self, Write};
use tilepoly::Point;

/// Fill colours, one per class in order (cycled).
const FILLS: [&str; 6] = [
    "#8fb3d9", "#e0a96d", "#9ccc9c", "#d99a9a", "#c2a5d9", "#d9d28f",
];
const STROKES: [&str; 6] = [
    "#1f4e79", "#8a4b08", "#2e6b2e", "#7f2a2a", "#553377", "#6b6520",
];

/// Writes `doc` as SVG: the map's extent as a light frame, each class's solid
/// area filled (holes left open, even-odd), every ring outlined, and every
/// vertex marked. Drawn in lattice units scaled by the tile size, y down as on
/// screen (the y-up option does not apply to the picture).
///
/// # Errors
///
/// Whatever `out` returns.
pub fn write_svg(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    let t = &doc.transform;
    let (w, h) = (
        doc.width as f64 * t.tile_width,
        doc.height as f64 * t.tile_height,
    );
    let unit = t.tile_width.min(t.tile_height).max(f64::MIN_POSITIVE);
    let px = (800.0 / w.max(h).max(1.0)).clamp(0.05, 64.0);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{} {} {} {}" width="{:.0}" height="{:.0}">"#,
        -unit * 0.5,
        -unit * 0.5,
        w + unit,
        h + unit,
        (w + unit) * px,
        (h + unit) * px
    )?;
    writeln!(
        out,
        r##"<rect x="0" y="0" width="{w}" height="{h}" fill="#fbfbf8" stroke="#999" stroke-width="{}"/>"##,
        unit * 0.04
    )?;
    let xy = |p: Point| (p.x as f64 * t.tile_width, p.y as f64 * t.tile_height);
    let path = |out: &mut dyn Write, ring: &[Point]| -> io::Result<()> {
        for (i, &p) in ring.iter().enumerate() {
            let (x, y) = xy(p);
            write!(out, "{}{x} {y}", if i == 0 { "M" } else { "L" })?;
        }
        out.write_all(b"Z")
    };
    let stroke_w = unit * 0.06;
    for (k, (name, geometry)) in doc.classes.iter().enumerate() {
        let (fill, stroke) = (FILLS[k % FILLS.len()], STROKES[k % STROKES.len()]);
        writeln!(
            out,
            r#"<g class="{}" fill="{fill}" stroke="{stroke}" stroke-width="{stroke_w}" stroke-linejoin="round">"#,
            escape(name)
        )?;
        match geometry {
            Geometry::Outlines(o) => {
                for poly in o.polygons() {
                    out.write_all(br#"<path fill-rule="evenodd" d=""#)?;
                    for ring in poly.rings() {
                        path(out, ring)?;
                    }
                    out.write_all(b"\"/>\n")?;
                }
            }
            Geometry::Bridged(b) => {
                for ring in b.rings() {
                    out.write_all(br#"<path fill-rule="nonzero" d=""#)?;
                    path(out, ring)?;
                    out.write_all(b"\"/>\n")?;
                }
            }
        }
        writeln!(out, r#"<g stroke="none" fill="{stroke}">"#)?;
        let r = unit * 0.11;
        let vertices = match geometry {
            Geometry::Outlines(o) => o.points(),
            Geometry::Bridged(b) => b.points(),
        };
        for &p in vertices {
            let (x, y) = xy(p);
            writeln!(out, r#"<circle cx="{x}" cy="{y}" r="{r}"/>"#)?;
        }
        out.write_all(b"</g>\n</g>\n")?;
    }
    out.write_all(b"</svg>\n")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
