//! Writing a document as its geometry is made: class by class, and a class
//! in parts (as [`tilepoly::Tracer::build_in_parts`] gives them), so that a
//! large map's geometry need not be held whole. The whole-document writers
//! ([`super::write_json`], [`super::write_geojson`], [`super::write_svg`])
//! are this stream with one part per class.

use super::{geojson, json, svg, Coords, Document, MapGeometry, OutputFormat};
use std::io::{self, Write};
use tilepoly::{Connectivity, Geometry, Mode};

/// A [`Document`] written as it is made, in JSON, GeoJSON or SVG.
///
/// Make it with the document's maps (their places and sizes; their classes
/// are not read), then name each class with [`Stream::class`] and hand
/// over its geometry in one part or several with [`Stream::part`], maps
/// and classes in output order; [`Stream::finish`] ends the document. The
/// bytes are those the whole-document writer gives for the same classes,
/// whatever the parts, except in SVG, which marks each part's vertices
/// after that part's shapes, and for pieces with provenance, whose
/// `"polygon"` is an index in the piece's own part (one part per class:
/// the same bytes).
///
/// # Examples
///
/// ```
/// use tilepoly::{BuildOptions, Tracer};
/// use tilepoly_formats::output::{self, Stream};
/// use tilepoly_formats::{input, Document, MapGeometry, OutputFormat, ReadOptions};
///
/// let map = input::read_text(b"#.#\n#.#\n", &ReadOptions::default())?;
/// let grid = &map.classes[0].grid;
/// let opts = BuildOptions::default();
/// let places = Document::new(&map, map.transform(), Vec::new());
/// let mut stream = Stream::new(OutputFormat::Json, Vec::new(), &places, opts.mode, opts.connectivity)?;
/// stream.class(0, "solid", 1)?;
/// Tracer::new().build_in_parts(grid, &opts, |part| stream.part(part))?;
/// let streamed = stream.finish()?;
///
/// let whole = Document::new(&map, map.transform(), vec![("solid".into(), tilepoly::build(grid, &opts))]);
/// let mut written = Vec::new();
/// output::write_json(&mut written, &whole)?;
/// assert_eq!(streamed, written);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Stream<W: Write> {
    out: W,
    format: OutputFormat,
    /// The maps' places (no classes) and the options.
    doc: Document,
    mode: Mode,
    /// The map being written, and how many of its classes were begun.
    map: Option<usize>,
    classes: usize,
    /// The class being written.
    class: Option<Class>,
    /// GeoJSON: no feature written yet.
    first_feature: bool,
    /// SVG: the picture's scale, and the class names met, in order (their colours).
    svg: svg::Picture,
}

/// The class being written: its name, its lattice, and the shapes so far.
#[derive(Debug)]
struct Class {
    name: String,
    unit: u32,
    coords: Coords,
    shapes: usize,
}

fn invalid(what: &str) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, what.to_string())
}

impl<W: Write> Stream<W> {
    /// Starts a document of `doc`'s maps in `format`, its geometry of
    /// `mode` and `connectivity`, and writes its head.
    ///
    /// # Errors
    ///
    /// Whatever `out` returns; in SVG, `InvalidData` where the maps' extent
    /// is not finite.
    pub fn new(
        format: OutputFormat,
        mut out: W,
        doc: &Document,
        mode: Mode,
        connectivity: Connectivity,
    ) -> io::Result<Stream<W>> {
        let doc = Document {
            transform: doc.transform,
            maps: doc
                .maps
                .iter()
                .map(|m| MapGeometry {
                    classes: Vec::new(),
                    name: m.name.clone(),
                    ..*m
                })
                .collect(),
            place_levels: doc.place_levels,
            provenance: doc.provenance,
        };
        let mut svg = svg::Picture::default();
        match format {
            OutputFormat::Json => json::head(&mut out, &doc, mode, connectivity)?,
            OutputFormat::GeoJson => geojson::head(&mut out)?,
            OutputFormat::Svg => svg = svg::head(&mut out, &doc)?,
        }
        Ok(Stream {
            out,
            format,
            doc,
            mode,
            map: None,
            classes: 0,
            class: None,
            first_feature: true,
            svg,
        })
    }

    /// Begins class `name` of map `map` (an index in the document's maps;
    /// the maps before it are ended, those between written without
    /// classes), on a lattice of `unit` points per tile side
    /// ([`Geometry::unit`]: 1, or [`tilepoly::SUBTILE`] for a class with tile
    /// shapes).
    ///
    /// # Errors
    ///
    /// Whatever `out` returns; `InvalidInput` for a map before the one
    /// being written or past the last, or a `unit` that is not a power of two.
    pub fn class(&mut self, map: usize, name: &str, unit: u32) -> io::Result<()> {
        if map >= self.doc.maps.len() || self.map.is_some_and(|m| map < m) {
            return Err(invalid("a class of a map out of order or out of range"));
        }
        if !unit.is_power_of_two() {
            return Err(invalid("a lattice unit that is not a power of two"));
        }
        self.end_class()?;
        while self.map != Some(map) {
            self.next_map()?;
        }
        let m = &self.doc.maps[map];
        let t = self.doc.transform_for(m).with_unit_of(unit);
        match self.format {
            OutputFormat::Json => {
                json::class_head(&mut self.out, self.classes, name, unit, self.mode)?
            }
            OutputFormat::GeoJson => {}
            OutputFormat::Svg => self.svg.class_head(&mut self.out, name)?,
        }
        self.classes += 1;
        self.class = Some(Class {
            name: name.to_string(),
            unit,
            coords: Coords::new(t),
            shapes: 0,
        });
        Ok(())
    }

    /// Writes a part of the class begun last: its shapes follow the
    /// class's shapes so far.
    ///
    /// # Errors
    ///
    /// Whatever `out` returns; `InvalidInput` before any class, or for a
    /// part of another mode or lattice than the stream's and class's.
    pub fn part(&mut self, geometry: &Geometry) -> io::Result<()> {
        let Some(class) = &mut self.class else {
            return Err(invalid("a part before any class"));
        };
        if geometry.mode() != self.mode || geometry.unit() != class.unit {
            return Err(invalid("a part of another mode or lattice than its class"));
        }
        let map = &self.doc.maps[self.map.expect("a class is in a map")];
        let out = &mut self.out;
        match self.format {
            OutputFormat::Json => json::shapes(
                out,
                &class.coords,
                geometry,
                class.shapes,
                self.doc.provenance,
            )?,
            OutputFormat::GeoJson => geojson::shapes(
                out,
                &class.coords,
                geometry,
                &mut self.first_feature,
                &class.name,
                self.mode.name(),
                &map.name,
            )?,
            OutputFormat::Svg => self.svg.shapes(out, map, geometry, class.shapes)?,
        }
        class.shapes += geometry.counts().0;
        Ok(())
    }

    /// Ends the document (every map not yet written, without classes) and
    /// gives the writer back.
    ///
    /// # Errors
    ///
    /// Whatever `out` returns.
    pub fn finish(mut self) -> io::Result<W> {
        self.end_class()?;
        while self.map.map_or(0, |m| m + 1) < self.doc.maps.len() {
            self.next_map()?;
        }
        if self.map.is_some() {
            self.end_map()?;
        }
        match self.format {
            OutputFormat::Json => self.out.write_all(b"]}\n")?,
            OutputFormat::GeoJson => self.out.write_all(b"\n]}\n")?,
            OutputFormat::Svg => self.out.write_all(b"</svg>\n")?,
        }
        Ok(self.out)
    }

    fn end_class(&mut self) -> io::Result<()> {
        if self.class.take().is_some() {
            match self.format {
                OutputFormat::Json => self.out.write_all(b"]}")?,
                OutputFormat::GeoJson => {}
                OutputFormat::Svg => self.out.write_all(b"</g>\n")?,
            }
        }
        Ok(())
    }

    fn end_map(&mut self) -> io::Result<()> {
        if self.format == OutputFormat::Json {
            self.out.write_all(b"]}")?;
        }
        Ok(())
    }

    /// Ends the map being written (if any) and begins the next.
    fn next_map(&mut self) -> io::Result<()> {
        if self.map.is_some() {
            self.end_map()?;
        }
        let m = self.map.map_or(0, |m| m + 1);
        self.map = Some(m);
        self.classes = 0;
        let map = &self.doc.maps[m];
        match self.format {
            OutputFormat::Json => json::map_head(&mut self.out, m, map)?,
            OutputFormat::GeoJson => {}
            OutputFormat::Svg => self.svg.map_head(&mut self.out, map)?,
        }
        Ok(())
    }
}

/// The whole-document writers: `doc` streamed, one part per class.
pub(crate) fn write_whole(
    format: OutputFormat,
    out: &mut impl Write,
    doc: &Document,
) -> io::Result<()> {
    let mut s = Stream::new(format, out, doc, doc.mode(), doc.connectivity())?;
    for (m, map) in doc.maps.iter().enumerate() {
        for (name, geometry) in &map.classes {
            s.class(m, name, geometry.unit())?;
            s.part(geometry)?;
        }
    }
    s.finish()?;
    Ok(())
}
