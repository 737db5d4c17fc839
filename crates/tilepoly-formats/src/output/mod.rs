//! Writers: JSON (tilepoly's own schema), GeoJSON and an SVG preview (SPEC §5).
//!
//! Writers take any [`std::io::Write`]; give them a buffered one. Output is
//! deterministic: the same document gives the same bytes.

mod geojson;
mod json;
mod svg;
#[cfg(feature = "tiled")]
mod tiled;

pub use geojson::write_geojson;
pub use json::{write_json, SCHEMA_VERSION};
pub use svg::write_svg;
#[cfg(feature = "tiled")]
pub use tiled::{write_tiled, TiledForm};

use crate::{Map, Transform};
use std::io::{self, Write};
use tilepoly::{Bridged, Connectivity, Outlines, Pieces, Point};

/// The output kinds ("modes") of SPEC §2 that tilepoly writes today.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Mode {
    /// Polygons with holes.
    Outlines,
    /// One ring per polygon, holes joined by zero-width channels.
    Bridged,
    /// Constrained Delaunay triangles.
    Triangles,
    /// Convex pieces under a vertex cap.
    Convex,
    /// The fewest axis-aligned rectangles.
    Rects,
}

impl Mode {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Outlines => "outlines",
            Mode::Bridged => "bridged",
            Mode::Triangles => "triangles",
            Mode::Convex => "convex",
            Mode::Rects => "rects",
        }
    }
}

/// The geometry of one class.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum Geometry {
    /// From [`tilepoly::outlines`].
    Outlines(Outlines),
    /// From [`tilepoly::bridged`].
    Bridged(Bridged),
    /// From one of [`tilepoly::pieces`]: triangles, convex pieces or rectangles.
    Pieces(Mode, Pieces),
}

impl Geometry {
    /// Its mode.
    pub fn mode(&self) -> Mode {
        match self {
            Geometry::Outlines(_) => Mode::Outlines,
            Geometry::Bridged(_) => Mode::Bridged,
            Geometry::Pieces(mode, _) => *mode,
        }
    }

    /// Polygons (pieces in the piece modes), holes and vertices (points, in
    /// bridged mode channel ends counted each time they occur).
    pub fn counts(&self) -> (usize, usize, usize) {
        match self {
            Geometry::Outlines(o) => (o.num_polygons(), o.num_holes(), o.num_vertices()),
            Geometry::Bridged(b) => (b.num_rings(), b.num_holes(), b.num_vertices()),
            Geometry::Pieces(_, p) => (p.num_pieces(), 0, p.num_vertices()),
        }
    }
}

/// Everything a writer needs: the transform, the connectivity, and per map
/// (one, or one per LDtk level) its size, place and classes.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Document {
    /// Lattice → world; each map's offset and height are filled in by the writers.
    pub transform: Transform,
    /// The connectivity the geometry was traced with. Default: 4.
    pub connectivity: Connectivity,
    /// The maps, in output order.
    pub maps: Vec<MapGeometry>,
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
            connectivity: Connectivity::Four,
            maps,
        }
    }

    /// Sets [`Document::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Document {
        self.connectivity = connectivity;
        self
    }

    /// The mode of the geometry (of the first class; all classes share it).
    pub fn mode(&self) -> Mode {
        self.maps
            .iter()
            .flat_map(|m| m.classes.first())
            .next()
            .map_or(Mode::Outlines, |(_, g)| g.mode())
    }

    /// The transform for one of its maps.
    pub fn transform_for(&self, map: &MapGeometry) -> Transform {
        self.transform.for_map(map.origin, map.height)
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
pub(crate) struct Coords {
    t: Transform,
    integral: bool,
}

impl Coords {
    pub fn new(t: Transform) -> Coords {
        Coords {
            integral: t.is_integral(),
            t,
        }
    }

    /// Writes `[x,y]`.
    pub fn pair(&self, out: &mut impl Write, p: Point) -> io::Result<()> {
        out.write_all(b"[")?;
        self.xy(out, p, b",")?;
        out.write_all(b"]")
    }

    /// Writes `x{sep}y`.
    pub fn xy(&self, out: &mut impl Write, p: Point, sep: &[u8]) -> io::Result<()> {
        if self.integral {
            let (x, y) = self.t.apply_int(p);
            let mut b = itoa::Buffer::new();
            out.write_all(b.format(x).as_bytes())?;
            out.write_all(sep)?;
            out.write_all(b.format(y).as_bytes())
        } else {
            let (x, y) = self.t.apply(p);
            write!(out, "{x}")?;
            out.write_all(sep)?;
            write!(out, "{y}")
        }
    }

    /// Writes a ring as `[[x,y],…]`, closed (first point repeated) if `close`.
    pub fn ring(&self, out: &mut impl Write, ring: &[Point], close: bool) -> io::Result<()> {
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
