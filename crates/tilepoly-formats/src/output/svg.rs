//! An SVG preview a person opens in a browser.

use super::{xml_escape, Document, MapGeometry};
use std::io::{self, Write};
use tilepoly::{Geometry, Mode, Point};

/// Fill colours, one per class in order (cycled).
const FILLS: [&str; 6] = [
    "#8fb3d9", "#e0a96d", "#9ccc9c", "#d99a9a", "#c2a5d9", "#d9d28f",
];
const STROKES: [&str; 6] = [
    "#1f4e79", "#8a4b08", "#2e6b2e", "#7f2a2a", "#553377", "#6b6520",
];

/// Writes `doc` as SVG: each map's extent as a light frame, each class's
/// solid area filled (holes left open, even-odd), every ring or piece
/// outlined (pieces in alternating shades), and every vertex marked. Drawn in tile units scaled by the tile size, y down
/// as on screen (the y-up option does not apply to the picture); several maps
/// (LDtk levels) are drawn at their world positions. Classes take colours in
/// order, the same class name the same colour in every map.
///
/// # Errors
///
/// Whatever `out` returns; `InvalidInput` where a class's geometry is of
/// another mode than the first class's (a document's classes share one).
pub fn write_svg(out: &mut impl Write, doc: &Document) -> io::Result<()> {
    super::stream::write_whole(super::OutputFormat::Svg, out, doc)
}

/// What the picture keeps from its head to its end: the tile size, the
/// stroke unit, the class names met (their colours, in order), the current
/// class's stroke colour, and a path's text gathered in blocks.
#[derive(Debug, Default)]
pub(super) struct Picture {
    tw: f64,
    th: f64,
    unit: f64,
    names: Vec<String>,
    stroke: &'static str,
    buf: Vec<u8>,
}

/// Map `m`'s top-left corner in picture units, for tile size `tw × th`.
fn corner(m: &MapGeometry, tw: f64, th: f64) -> (f64, f64) {
    (
        (m.world.0 + m.origin.0 as f64) * tw,
        (m.world.1 + m.origin.1 as f64) * th,
    )
}

/// The `<svg>` element's head, sized to every map of `doc`.
pub(super) fn head(out: &mut impl Write, doc: &Document) -> io::Result<Picture> {
    let t = &doc.transform;
    let (tw, th) = (t.tile_width, t.tile_height);
    let mut ext = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for m in &doc.maps {
        let (x, y) = corner(m, tw, th);
        ext = (
            ext.0.min(x),
            ext.1.min(y),
            ext.2.max(x + m.width as f64 * tw),
            ext.3.max(y + m.height as f64 * th),
        );
    }
    if doc.maps.is_empty() {
        ext = (0.0, 0.0, 0.0, 0.0);
    }
    if ![ext.0, ext.1, ext.2, ext.3, tw, th]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(super::not_finite());
    }
    let (w, h) = (ext.2 - ext.0, ext.3 - ext.1);
    let unit = tw.min(th).max(f64::MIN_POSITIVE);
    let px = (800.0 / w.max(h).max(1.0)).clamp(0.05, 64.0);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{} {} {} {}" width="{:.0}" height="{:.0}">"#,
        ext.0 - unit * 0.5,
        ext.1 - unit * 0.5,
        w + unit,
        h + unit,
        (w + unit) * px,
        (h + unit) * px
    )?;
    Ok(Picture {
        tw,
        th,
        unit,
        ..Picture::default()
    })
}

impl Picture {
    /// A map's frame.
    pub(super) fn map_head(&mut self, out: &mut impl Write, m: &MapGeometry) -> io::Result<()> {
        let (ox, oy) = corner(m, self.tw, self.th);
        writeln!(
            out,
            r##"<rect x="{ox}" y="{oy}" width="{}" height="{}" fill="#fbfbf8" stroke="#999" stroke-width="{}"/>"##,
            m.width as f64 * self.tw,
            m.height as f64 * self.th,
            self.unit * 0.04
        )
    }

    /// A class's group, in the colour of its name.
    pub(super) fn class_head(&mut self, out: &mut impl Write, name: &str) -> io::Result<()> {
        let k = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| {
                self.names.push(name.to_string());
                self.names.len() - 1
            });
        let (fill, stroke) = (FILLS[k % FILLS.len()], STROKES[k % STROKES.len()]);
        self.stroke = stroke;
        writeln!(
            out,
            r#"<g class="{}" fill="{fill}" stroke="{stroke}" stroke-width="{}" stroke-linejoin="round">"#,
            xml_escape(name),
            self.unit * 0.06
        )
    }

    /// The shapes of `geometry` (after `before` shapes of its class in map
    /// `m`), then a group marking its vertices.
    pub(super) fn shapes(
        &mut self,
        out: &mut impl Write,
        m: &MapGeometry,
        geometry: &Geometry,
        before: usize,
    ) -> io::Result<()> {
        let (ox, oy) = corner(m, self.tw, self.th);
        // Lattice points per tile: 1, or 2^16 for a class with tile shapes.
        let s = 1.0 / geometry.unit() as f64;
        let (sx, sy) = (self.tw * s, self.th * s);
        let xy = |p: Point| (p.x as f64 * sx + ox, p.y as f64 * sy + oy);
        // Outlines: holes open (even-odd); bridged: the channel-joined
        // ring filled; pieces: alternating fills (the class colour, then
        // lighter), so neighbouring pieces can be told apart.
        let mode = geometry.mode();
        let buf = &mut self.buf;
        for (i, shape) in geometry.shapes().enumerate() {
            match mode {
                Mode::Outlines => out.write_all(br#"<path fill-rule="evenodd" d=""#)?,
                Mode::Bridged => out.write_all(br#"<path fill-rule="nonzero" d=""#)?,
                _ => write!(
                    out,
                    r#"<path fill-opacity="{}" d=""#,
                    ["1", "0.6", "0.8"][(before + i) % 3]
                )?,
            }
            for ring in shape.rings() {
                buf.clear();
                for (j, &p) in ring.iter().enumerate() {
                    let (x, y) = xy(p);
                    buf.push(if j == 0 { b'M' } else { b'L' });
                    number(buf, x);
                    buf.push(b' ');
                    number(buf, y);
                    if buf.len() >= 1 << 16 {
                        out.write_all(buf)?;
                        buf.clear();
                    }
                }
                buf.push(b'Z');
                out.write_all(buf)?;
            }
            out.write_all(b"\"/>\n")?;
        }
        writeln!(out, r#"<g stroke="none" fill="{}">"#, self.stroke)?;
        let r = self.unit * 0.11;
        for &p in geometry.points() {
            let (x, y) = xy(p);
            writeln!(out, r#"<circle cx="{x}" cy="{y}" r="{r}"/>"#)?;
        }
        out.write_all(b"</g>\n")
    }
}

/// Appends `v` as `{v}` would print it: integers (the common case, tile
/// corners at integral sizes) through `itoa`, the rest as Rust's shortest
/// round-trip decimal.
fn number(buf: &mut Vec<u8>, v: f64) {
    // Below 2^53 an integral f64 is an exact i64; -0 prints as "-0".
    if v.fract() == 0.0 && v.abs() < (1u64 << 53) as f64 && !(v == 0.0 && v.is_sign_negative()) {
        buf.extend_from_slice(itoa::Buffer::new().format(v as i64).as_bytes());
    } else {
        use std::io::Write as _;
        let _ = write!(buf, "{v}");
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_print_as_display_does() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -3.0,
            0.5,
            1e15,
            9007199254740991.0,
            9007199254740992.0,
            1e20,
            -1e-7,
            0.1 + 0.2,
            123456.75,
        ] {
            let mut buf = Vec::new();
            super::number(&mut buf, v);
            assert_eq!(String::from_utf8(buf).unwrap(), format!("{v}"), "{v:?}");
        }
    }
}
