//! Writers: JSON (tilepoly's own schema, `docs/schema.md`), GeoJSON, an SVG
//! preview and Tiled object layers.
//!
//! Writers take any [`std::io::Write`]; give them a buffered one. Output is
//! deterministic: the same document gives the same bytes. Every writer walks
//! a class's geometry the same way, shape by shape ([`Geometry::shapes`]).

mod geojson;
mod json;
mod live;
mod stream;
mod svg;
#[cfg(feature = "tiled")]
mod tiled;

pub use geojson::write_geojson;
pub use json::{write_json, SCHEMA_VERSION};
pub use live::write_changes;
pub use stream::Stream;
pub use svg::write_svg;
#[cfg(feature = "tiled")]
pub use tiled::{write_tiled, write_tiled_moved, Moved, TiledForm};

use crate::{Map, Transform};
use std::io::{self, Write};
use tilepoly::{Connectivity, Geometry, Mode, Point};

/// Everything a writer needs: the transform, and per map (one, or one per
/// LDtk level) its size, place and classes' geometry (which records its mode
/// and connectivity; all classes share them).
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Document {
    /// Lattice → world: tile size, origin, y-up, reverse; the writers set
    /// each map's extent (its origin and height) themselves.
    pub transform: Transform,
    /// The maps, in output order.
    pub maps: Vec<MapGeometry>,
    /// Whether each map is moved to its [`MapGeometry::world`] position
    /// (LDtk levels laid out as in their world); default: every map at the
    /// transform's origin.
    pub place_levels: bool,
    /// JSON: write where each polygon and piece came from (its cells and
    /// bounding box, per edge the run of cells it borders; `docs/schema.md`,
    /// "Provenance"). Default: off.
    pub provenance: bool,
}

/// One map of a [`Document`]: where it is and its classes' geometry.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct MapGeometry {
    /// The level's identifier; empty for single maps.
    pub name: String,
    /// Width in cells.
    pub width: u32,
    /// Height in cells.
    pub height: u32,
    /// Tile coordinates of cell (0, 0), added to every point ([`Map::origin`]).
    pub origin: (i64, i64),
    /// Position in the world, in tiles ([`Map::world`]); written, not applied.
    pub world: (f64, f64),
    /// Pixels per cell, when the input says ([`Map::tile_pixels`]).
    pub tile_pixels: Option<(u32, u32)>,
    /// Class name and geometry, in output order.
    pub classes: Vec<(String, Geometry)>,
}

impl MapGeometry {
    /// The place and size of `map`, with these classes.
    pub fn new(map: &Map, classes: Vec<(String, Geometry)>) -> MapGeometry {
        MapGeometry {
            name: map.name.clone(),
            width: map.width,
            height: map.height,
            origin: map.origin,
            world: map.world,
            tile_pixels: map.tile_pixels,
            classes,
        }
    }
}

impl Document {
    /// A document of one map (`map`'s size and place) with these classes.
    pub fn new(map: &Map, transform: Transform, classes: Vec<(String, Geometry)>) -> Document {
        Document::of_maps(transform, vec![MapGeometry::new(map, classes)])
    }

    /// A document of several maps.
    pub fn of_maps(transform: Transform, maps: Vec<MapGeometry>) -> Document {
        Document {
            transform,
            maps,
            place_levels: false,
            provenance: false,
        }
    }

    /// Places each map at its world position ([`Document::place_levels`]).
    pub fn with_placed_levels(mut self) -> Document {
        self.place_levels = true;
        self
    }

    /// Writes provenance in the JSON output ([`Document::provenance`]).
    pub fn with_provenance(mut self) -> Document {
        self.provenance = true;
        self
    }

    /// The geometry of the first class (all classes share mode and connectivity).
    fn first(&self) -> Option<&Geometry> {
        self.maps
            .iter()
            .flat_map(|m| m.classes.first())
            .next()
            .map(|(_, g)| g)
    }

    /// The mode of the geometry ([`Mode::Outlines`] for a document without any).
    pub fn mode(&self) -> Mode {
        self.first().map_or(Mode::Outlines, Geometry::mode)
    }

    /// The connectivity of the geometry (4 for a document without any).
    pub fn connectivity(&self) -> Connectivity {
        self.first()
            .map_or(Connectivity::Four, Geometry::connectivity)
    }

    /// The transform for one of its maps: [`Document::transform`] with that
    /// map's extent, moved to its world position if [`Document::place_levels`]
    /// (y up: a level below another in LDtk's world is lower).
    pub fn transform_for(&self, map: &MapGeometry) -> Transform {
        let t = self.transform.for_map(map.origin, map.height);
        if !self.place_levels {
            return t;
        }
        let dy = if t.y_up { -map.world.1 } else { map.world.1 };
        let (x, y) = (
            t.origin_x + map.world.0 * t.tile_width,
            t.origin_y + dy * t.tile_height,
        );
        t.with_origin(x, y)
    }
}

/// The output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum OutputFormat {
    /// tilepoly's JSON schema.
    Json,
    /// RFC 7946 GeoJSON.
    GeoJson,
    /// An SVG preview.
    Svg,
}

impl OutputFormat {
    /// The format of a file extension (`json`, `geojson`, `svg`), case-insensitive.
    pub fn from_extension(ext: &str) -> Option<OutputFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "json" => Some(OutputFormat::Json),
            "geojson" => Some(OutputFormat::GeoJson),
            "svg" => Some(OutputFormat::Svg),
            _ => None,
        }
    }

    /// Writes `doc` in this format.
    ///
    /// # Errors
    ///
    /// Whatever `out` returns.
    pub fn write(self, out: &mut impl Write, doc: &Document) -> io::Result<()> {
        match self {
            OutputFormat::Json => write_json(out, doc),
            OutputFormat::GeoJson => write_geojson(out, doc),
            OutputFormat::Svg => write_svg(out, doc),
        }
    }
}

/// Writes coordinates: integers when the transform keeps them integral, else
/// the shortest decimal that reads back as the same `f64`.
///
/// Rings are formatted into one reused byte buffer and handed to the writer
/// in blocks, and an integral transform is one integer multiply-add per
/// coordinate: the writers run at hundreds of MB/s (`benches/writers.rs`).
pub(crate) struct Coords {
    t: Transform,
    integral: bool,
    /// An integral transform as x' = ax·x + bx, y' = ay·y + by (it is affine).
    lin: Option<[i64; 4]>,
    buf: std::cell::Cell<Vec<u8>>,
}

impl std::fmt::Debug for Coords {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Coords")
            .field("t", &self.t)
            .finish_non_exhaustive()
    }
}

/// Bytes gathered before a ring's text goes to the writer.
const BLOCK: usize = 1 << 16;

impl Coords {
    pub fn new(t: Transform) -> Coords {
        let integral = t.is_integral();
        let lin = integral
            .then(|| {
                let at = |x, y| t.apply_int(Point::new(x, y));
                let ([bx, by], [x1, _], [_, y1]) = (at(0, 0)?, at(1, 0)?, at(0, 1)?);
                Some([x1 - bx, bx, y1 - by, by])
            })
            .flatten();
        Coords {
            integral,
            lin,
            t,
            buf: Default::default(),
        }
    }

    /// The transform.
    pub fn transform(&self) -> &Transform {
        &self.t
    }

    /// Writes `[x,y]`.
    pub fn pair(&self, out: &mut impl Write, p: Point) -> io::Result<()> {
        out.write_all(b"[")?;
        self.xy(out, p, b",")?;
        out.write_all(b"]")
    }

    /// Writes `x{sep}y`.
    pub fn xy(&self, out: &mut impl Write, p: Point, sep: &[u8]) -> io::Result<()> {
        match self.t.apply_int(p).filter(|_| self.integral) {
            Some([x, y]) => {
                let mut b = itoa::Buffer::new();
                out.write_all(b.format(x).as_bytes())?;
                out.write_all(sep)?;
                out.write_all(b.format(y).as_bytes())
            }
            None => {
                let [x, y] = self.t.apply(p);
                if !(x.is_finite() && y.is_finite()) {
                    return Err(not_finite());
                }
                write!(out, "{x}")?;
                out.write_all(sep)?;
                write!(out, "{y}")
            }
        }
    }

    /// Writes a ring as `[[x,y],…]`, closed (first point repeated) if `close`.
    pub fn ring(&self, out: &mut impl Write, ring: &[Point], close: bool) -> io::Result<()> {
        let Some([ax, bx, ay, by]) = self.lin else {
            return self.ring_slow(out, ring, close);
        };
        let mut buf = self.buf.take();
        buf.clear();
        buf.push(b'[');
        let mut num = itoa::Buffer::new();
        let last = close.then(|| ring.first()).flatten();
        for (i, p) in self.t.ring_order(ring).chain(last.copied()).enumerate() {
            if i > 0 {
                buf.push(b',');
            }
            buf.push(b'[');
            buf.extend_from_slice(num.format(ax * p.x as i64 + bx).as_bytes());
            buf.push(b',');
            buf.extend_from_slice(num.format(ay * p.y as i64 + by).as_bytes());
            buf.push(b']');
            if buf.len() >= BLOCK {
                if let Err(e) = out.write_all(&buf) {
                    self.buf.set(buf);
                    return Err(e);
                }
                buf.clear();
            }
        }
        buf.push(b']');
        let r = out.write_all(&buf);
        self.buf.set(buf);
        r
    }

    /// [`Coords::ring`] point by point, for transforms that are not integral.
    fn ring_slow(&self, out: &mut impl Write, ring: &[Point], close: bool) -> io::Result<()> {
        out.write_all(b"[")?;
        for (i, p) in self.t.ring_order(ring).enumerate() {
            if i > 0 {
                out.write_all(b",")?;
            }
            self.pair(out, p)?;
        }
        if close && !ring.is_empty() {
            out.write_all(b",")?;
            self.pair(out, ring[0])?;
        }
        out.write_all(b"]")
    }
}

/// The error of a writer whose transform overflows `f64` (written instead of `inf`).
pub(crate) fn not_finite() -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        "a world coordinate is not finite (tile size or origin too large)",
    )
}

/// Writes `s` as a JSON string.
pub(crate) fn json_str(out: &mut impl Write, s: &str) -> io::Result<()> {
    out.write_all(b"\"")?;
    for c in s.chars() {
        match c {
            '"' => out.write_all(b"\\\"")?,
            '\\' => out.write_all(b"\\\\")?,
            c if (c as u32) < 0x20 => write!(out, "\\u{:04x}", c as u32)?,
            c => write!(out, "{c}")?,
        }
    }
    out.write_all(b"\"")
}

/// `s` with XML's special characters escaped, for attribute values.
pub(crate) fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
