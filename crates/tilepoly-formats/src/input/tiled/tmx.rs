//! `.tmx` maps through the `tiled` crate.
//!
//! The crate reads the map: its tilesets (embedded, or external `.tsx`
//! through our [`Resources`]), their tiles' properties, classes and
//! collision shapes, and the layer tree with names and classes. A pass of our
//! own over the XML comes first and supplies the cells: the crate's tile
//! lookup indexes its decoded data without checking its length (found by
//! fuzzing: a malformed attribute made the two disagree, and the lookup
//! panicked), so the cells come from our decoding, which checks every layer
//! and chunk against its declared size, refuses absurd sizes before
//! decoding, bounds decompression, and rejects gids below the first tileset
//! (which the crate reads as empty). It also records what the crate does not
//! expose: each tileset's first gid and each chunk's rectangle. The crate's
//! tile layers must match ours in number, order and names.

use super::data::{self, FLAGS};
use super::{Bounds, Budget, Chunk, TileInfo, TileLayer, TileMap, TilesetInfo};
use crate::input::{line_col, Loaded, ReadError, ReadOptions, Resources};
use quick_xml::events::{BytesStart, Event};
use std::io::Cursor;
use std::path::{Path, PathBuf};

/// Reads a Tiled `.tmx` map. `source` is its path (external tilesets `.tsx`
/// and templates are resolved relative to it and read through `resources`);
/// `bytes` its content. Which layers and which tiles are solid come from
/// `options` (see [`ReadOptions::layers`] and [`crate::SolidRule`]).
///
/// # Errors
///
/// Malformed XML (with line and column), undecodable layer data, a tile id no
/// tileset holds, an external file that cannot be read, a non-orthogonal map,
/// a layer that does not exist, a map over `max_cells`.
///
/// # Examples
///
/// ```
/// use std::path::Path;
/// use tilepoly_formats::{input::read_tmx, NoResources, ReadOptions};
/// let tmx = br#"<map version="1.10" orientation="orthogonal" width="3" height="1" tilewidth="16" tileheight="16">
///  <tileset firstgid="1" name="t" tilewidth="16" tileheight="16" tilecount="4" columns="4"/>
///  <layer name="walls" width="3" height="1"><data encoding="csv">1,0,2</data></layer>
/// </map>"#;
/// let loaded = read_tmx(Path::new("a.tmx"), tmx, &mut NoResources, &ReadOptions::default())?;
/// assert_eq!(loaded.maps[0].classes[0].grid.count_solid(), 2);
/// # Ok::<(), tilepoly_formats::ReadError>(())
/// ```
pub fn read_tmx(
    source: &Path,
    bytes: &[u8],
    resources: &mut dyn Resources,
    options: &ReadOptions,
) -> Result<Loaded, ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let (line, column) = line_col(bytes, e.valid_up_to());
        ReadError::NotUtf8 { line, column }
    })?;
    let scan = scan(text, options)?;
    if scan.orientation != "orthogonal" {
        return Err(ReadError::Unsupported(format!(
            "the map is {}; tilepoly traces orthogonal maps only",
            scan.orientation
        )));
    }
    let reader = Reader {
        source: source.to_path_buf(),
        bytes,
        resources,
        unknown_embedded: Vec::new(),
        unknown_external: Vec::new(),
    };
    let mut loader = tiled::Loader::with_reader(reader);
    let map = loader.load_tmx_map(source).map_err(tiled_error)?;
    let (_, reader) = loader.into_inner();
    if map.tilesets().len() != scan.firstgids.len() {
        return Err(ReadError::Syntax(format!(
            "{} tilesets declared, {} read",
            scan.firstgids.len(),
            map.tilesets().len()
        )));
    }
    let tilesets = map
        .tilesets()
        .iter()
        .zip(&scan.firstgids)
        .enumerate()
        .map(|(i, (ts, &firstgid))| TilesetInfo {
            firstgid,
            name: ts.name.clone(),
            tilecount: ts.tilecount,
            collection: ts.image.is_none(),
            unknown_size: if scan.external[i] {
                reader.unknown_external.contains(&ts.source)
            } else {
                reader.unknown_embedded.contains(&i)
            },
            tiles: ts
                .tiles()
                .map(|(id, tile)| {
                    let properties = tile
                        .properties
                        .iter()
                        .filter_map(|(k, v)| property_text(v).map(|v| (k.clone(), v)))
                        .collect();
                    let has_shapes = tile
                        .collision
                        .as_ref()
                        .is_some_and(|c| !c.object_data().is_empty());
                    (
                        id,
                        TileInfo {
                            properties,
                            has_shapes,
                            class: tile.user_type.clone(),
                        },
                    )
                })
                .collect(),
        })
        .collect();

    // The crate's tile layers, in document order, matched with the scan's.
    let mut crate_layers = Vec::new();
    collect(map.layers(), &mut crate_layers);
    if crate_layers.len() != scan.layers.len() {
        return Err(ReadError::Syntax(format!(
            "{} tile layers found, {} read",
            scan.layers.len(),
            crate_layers.len()
        )));
    }
    let mut layers = Vec::with_capacity(scan.layers.len());
    for (scanned, (name, class)) in scan.layers.into_iter().zip(crate_layers) {
        if scanned.name != name {
            return Err(ReadError::Syntax(format!(
                "tile layer '{}' read as '{name}'",
                scanned.name
            )));
        }
        layers.push(TileLayer {
            name,
            class,
            chunks: scanned.chunks,
        });
    }
    TileMap {
        orientation: scan.orientation,
        width: map.width,
        height: map.height,
        tile_width: map.tile_width,
        tile_height: map.tile_height,
        infinite: map.infinite(),
        tilesets,
        layers,
    }
    .to_loaded(options)
}

/// Tile layers at any depth, in document order: name and class.
fn collect<'m>(layers: impl Iterator<Item = tiled::Layer<'m>>, out: &mut Vec<(String, String)>) {
    for layer in layers {
        let (name, class) = (layer.name.clone(), layer.user_type.clone());
        match layer.layer_type() {
            tiled::LayerType::Tiles(_) => out.push((name, class)),
            tiled::LayerType::Group(g) => collect(g.layers(), out),
            _ => {}
        }
    }
}

fn property_text(v: &tiled::PropertyValue) -> Option<String> {
    use tiled::PropertyValue as P;
    Some(match v {
        P::BoolValue(b) => b.to_string(),
        P::FloatValue(f) => f.to_string(),
        P::IntValue(i) => i.to_string(),
        P::StringValue(s) | P::FileValue(s) => s.clone(),
        P::ObjectValue(o) => o.to_string(),
        _ => return None,
    })
}

fn tiled_error(e: tiled::Error) -> ReadError {
    match e {
        tiled::Error::ResourceLoadingError { path, err } => ReadError::Resource {
            path: path.display().to_string(),
            what: "a file the map refers to",
            message: err.to_string(),
        },
        other => ReadError::Syntax(format!("Tiled map: {other}")),
    }
}

/// The `tiled` crate's view of our [`Resources`]: the map itself from memory,
/// everything else through `resources`.
struct Reader<'a> {
    source: PathBuf,
    bytes: &'a [u8],
    resources: &'a mut dyn Resources,
    /// Embedded tilesets (file-order indices) and external ones (paths) of unknown size.
    unknown_embedded: Vec<usize>,
    unknown_external: Vec<PathBuf>,
}

impl tiled::ResourceReader for Reader<'_> {
    type Resource = Cursor<Vec<u8>>;
    type Error = std::io::Error;

    fn read_from(&mut self, path: &Path) -> std::io::Result<Self::Resource> {
        let is_map = path == self.source;
        let bytes = if is_map {
            self.bytes.to_vec()
        } else {
            self.resources.read(path)?
        };
        let patched = with_tilecounts(bytes).map_err(std::io::Error::other)?;
        if is_map {
            self.unknown_embedded = patched.unknown;
        } else if !patched.unknown.is_empty() {
            self.unknown_external.push(path.to_path_buf());
        }
        Ok(Cursor::new(patched.bytes))
    }
}

/// Adapts what the `tiled` crate does not read but Tiled writes:
/// - tilesets without `tilecount` (Tiled before 1.0), which the crate
///   requires: it is added (and `columns`), computed from the image as Tiled
///   does (or, for an image collection, the number of tiles);
/// - layer data in the XML encoding (`<tile gid=…/>` elements), which the
///   crate refuses: it is rewritten as the same gids in CSV.
///
/// Everything else passes unchanged.
pub(crate) fn with_tilecounts(bytes: Vec<u8>) -> Result<Patched, String> {
    let Ok(text) = std::str::from_utf8(&bytes) else {
        return Ok(Patched {
            bytes,
            unknown: Vec::new(),
        });
    };
    struct Open {
        at: usize,
        depth: usize,
        tile: (u64, u64),
        spacing: u64,
        margin: u64,
        image: Option<(u64, u64)>,
        sizeless_image: bool,
        tiles: u64,
    }
    impl Open {
        fn attrs(&self) -> String {
            let (count, columns) = match self.image {
                _ if self.sizeless_image => (0, 0),
                Some((iw, ih)) => {
                    let fit = |size: u64, tile: u64| {
                        (size.saturating_sub(2 * self.margin) + self.spacing)
                            .checked_div(tile + self.spacing)
                            .unwrap_or(0)
                    };
                    let columns = fit(iw, self.tile.0);
                    (columns * fit(ih, self.tile.1), columns)
                }
                None => (self.tiles, 0),
            };
            format!(" tilecount=\"{count}\" columns=\"{columns}\"")
        }
    }
    let n = |e: &BytesStart, k: &str| attr(e, k).and_then(|v| v.trim().parse::<u64>().ok());
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    let mut open: Option<Open> = None;
    let mut inserts: Vec<(usize, usize, String)> = Vec::new();
    let mut unknown = Vec::new();
    // XML-encoded data: the container's depth, and the span and gids of its <tile>s.
    let mut xml_data: Option<usize> = None;
    let mut xml_tiles: Option<(usize, usize, Vec<String>)> = None;
    let mut container: Option<usize> = None;
    let mut tileset_index = 0;
    loop {
        let before = reader.buffer_position();
        let (e, empty) = match reader.read_event() {
            Err(_) => return Ok(Patched { bytes, unknown }), // malformed: the crate reports it
            Ok(Event::Eof) => break,
            Ok(Event::Start(e)) => (e, false),
            Ok(Event::Empty(e)) => (e, true),
            Ok(Event::End(_)) => {
                depth = depth.saturating_sub(1);
                if let Some(o) = open.take_if(|o| o.depth == depth) {
                    if o.sizeless_image {
                        unknown.push(tileset_index - 1);
                    }
                    inserts.push((o.at, o.at, o.attrs()));
                }
                if container == Some(depth) {
                    container = None;
                    if let Some((from, to, gids)) = xml_tiles.take() {
                        inserts.push((from, to, gids.join(",")));
                    }
                }
                if xml_data == Some(depth) {
                    xml_data = None;
                }
                continue;
            }
            Ok(_) => continue,
        };
        if e.name().as_ref() == b"tileset" && depth <= 1 {
            tileset_index += 1;
            if let Some(c) = n(&e, "tilecount").filter(|&c| c > MAX_TILECOUNT) {
                return Err(format!(
                    "a tileset declares {c} tiles, more than the {MAX_TILECOUNT} tilepoly accepts"
                ));
            }
        }
        if e.name().as_ref() == b"tileset"
            && depth <= 1
            && attr(&e, "tilecount").is_none()
            && attr(&e, "source").is_none()
        {
            let o = Open {
                at: before + "<tileset".len(),
                depth,
                tile: (
                    n(&e, "tilewidth").unwrap_or(0),
                    n(&e, "tileheight").unwrap_or(0),
                ),
                spacing: n(&e, "spacing").unwrap_or(0),
                margin: n(&e, "margin").unwrap_or(0),
                image: None,
                sizeless_image: false,
                tiles: 0,
            };
            if empty {
                inserts.push((o.at, o.at, o.attrs()));
            } else {
                open = Some(o);
            }
        } else if e.name().as_ref() == b"data" && attr(&e, "encoding").is_none() && !empty {
            let at = before + "<data".len();
            inserts.push((at, at, " encoding=\"csv\"".into()));
            xml_data = Some(depth);
            container = Some(depth);
        } else if e.name().as_ref() == b"chunk"
            && xml_data.is_some_and(|d| depth == d + 1)
            && !empty
        {
            container = Some(depth);
        } else if e.name().as_ref() == b"tile" && container.is_some_and(|d| depth == d + 1) {
            let end = reader.buffer_position();
            let gid = attr(&e, "gid").unwrap_or_else(|| "0".into());
            let t = xml_tiles.get_or_insert_with(|| (before, end, Vec::new()));
            t.1 = end;
            t.2.push(gid.trim().to_string());
        } else if let Some(o) = open.as_mut().filter(|o| depth == o.depth + 1) {
            match e.name().as_ref() {
                b"image" => match (n(&e, "width"), n(&e, "height")) {
                    (Some(w), Some(h)) => o.image = Some((w, h)),
                    // Without its size (and the image file) the tile count is
                    // unknown: give the crate a 0 × 0 image, and treat the
                    // tileset as holding every id up to the next tileset.
                    _ => {
                        o.sizeless_image = true;
                        let at = before + "<image".len();
                        inserts.push((at, at, " width=\"0\" height=\"0\"".into()));
                    }
                },
                b"tile" => o.tiles += 1,
                _ => {}
            }
        }
        if !empty {
            depth += 1;
        }
    }
    if inserts.is_empty() {
        return Ok(Patched { bytes, unknown });
    }
    inserts.sort_by_key(|&(at, _, _)| at);
    // Edits that overlap come only from malformed nesting: leave those
    // files as they are, for the crate to report.
    if inserts.windows(2).any(|w| w[1].0 < w[0].1) {
        return Ok(Patched { bytes, unknown });
    }
    let mut out = Vec::with_capacity(bytes.len() + 40 * inserts.len());
    let mut from = 0;
    for (at, to, text) in inserts {
        out.extend_from_slice(&bytes[from..at]);
        out.extend_from_slice(text.as_bytes());
        from = to;
    }
    out.extend_from_slice(&bytes[from..]);
    Ok(Patched {
        bytes: out,
        unknown,
    })
}

/// The most tiles a tileset may declare: the `tiled` crate allocates an entry
/// per declared tile, so an absurd `tilecount` is refused before it sees it.
const MAX_TILECOUNT: u64 = 1 << 24;

/// A map or tileset after [`with_tilecounts`].
pub(crate) struct Patched {
    pub bytes: Vec<u8>,
    /// Indices (in file order) of the tilesets whose tile count is unknown.
    pub unknown: Vec<usize>,
}

/// What the scan learns.
#[derive(Debug, Default)]
struct Scan {
    orientation: String,
    firstgids: Vec<u32>,
    /// Per tileset: whether it is external (`source=`).
    external: Vec<bool>,
    layers: Vec<ScannedLayer>,
}

#[derive(Debug, Default)]
struct ScannedLayer {
    name: String,
    width: u32,
    height: u32,
    /// Its cells, checked: one chunk for a finite map.
    chunks: Vec<Chunk>,
    /// The bounding box of its chunks so far.
    bounds: Bounds,
}

/// The data element being read.
#[derive(Default)]
struct Pending {
    encoding: Option<String>,
    compression: Option<String>,
    rect: (i64, i64, u32, u32),
    text: String,
    xml_gids: Vec<u32>,
}

fn attr(e: &BytesStart, name: &str) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == name.as_bytes())
        .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
}

fn num<T: std::str::FromStr>(e: &BytesStart, name: &str, default: T) -> Result<T, String> {
    match attr(e, name) {
        None => Ok(default),
        Some(v) => v.trim().parse().map_err(|_| {
            format!(
                "<{}> attribute {name}=\"{v}\" is not a valid number",
                String::from_utf8_lossy(e.name().as_ref())
            )
        }),
    }
}

fn scan(text: &str, options: &ReadOptions) -> Result<Scan, ReadError> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.check_end_names(true);
    let mut out = Scan::default();
    let mut stack: Vec<String> = Vec::new();
    let mut infinite = false;
    let mut seen_map = false;
    let mut pending: Option<Pending> = None;
    let mut chunk_encoding: (Option<String>, Option<String>) = (None, None);
    let mut decoded = Budget::default();
    // The stack depth of the tile layer being read (a <layer> the crate reads too).
    let mut layer_depth: Option<usize> = None;
    let at = |reader: &quick_xml::Reader<&[u8]>, message: String| {
        let (line, column) = line_col(text.as_bytes(), reader.buffer_position());
        ReadError::Syntax(format!("{line}:{column}: {message}"))
    };
    loop {
        let event = reader
            .read_event()
            .map_err(|e| at(&reader, format!("malformed XML: {e}")))?;
        let (e, empty) = match event {
            Event::Eof => {
                if let Some(open) = stack.last() {
                    return Err(at(
                        &reader,
                        format!("malformed XML: the file ends inside <{open}> (truncated?)"),
                    ));
                }
                break;
            }
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if name == "data" || name == "chunk" {
                    finish(&mut out, pending.take()).map_err(|m| at(&reader, m))?;
                }
                stack.pop();
                if layer_depth == Some(stack.len()) {
                    layer_depth = None;
                }
                continue;
            }
            Event::Text(t) => {
                if let Some(p) = pending.as_mut() {
                    p.text.push_str(&String::from_utf8_lossy(&t));
                }
                continue;
            }
            Event::CData(t) => {
                if let Some(p) = pending.as_mut() {
                    p.text.push_str(&String::from_utf8_lossy(&t));
                }
                continue;
            }
            _ => continue,
        };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let parent = stack.last().map(String::as_str);
        let err = |m: String| at(&reader, m);
        match (name.as_str(), parent) {
            ("map", None) => {
                seen_map = true;
                out.orientation = attr(&e, "orientation").unwrap_or_default();
                infinite = attr(&e, "infinite").as_deref() == Some("1");
                let w: u64 = num(&e, "width", 0).map_err(err)?;
                let h: u64 = num(&e, "height", 0).map_err(err)?;
                if !infinite && out.orientation == "orthogonal" {
                    options.check_size(w, h)?;
                }
            }
            (_, None) => {
                return Err(at(
                    &reader,
                    format!("the root element is <{name}>, not <map>"),
                ))
            }
            ("tileset", Some("map")) => {
                let first: u32 = num(&e, "firstgid", 0).map_err(err)?;
                if first == 0 || first & FLAGS != 0 {
                    return Err(at(
                        &reader,
                        format!("tileset firstgid {first} is not a valid tile id"),
                    ));
                }
                out.firstgids.push(first);
                out.external.push(attr(&e, "source").is_some());
            }
            ("layer", Some("map" | "group")) => {
                // A layer without data holds no chunk, so nothing of it is looked up.
                layer_depth = (!empty).then_some(stack.len());
                out.layers.push(ScannedLayer {
                    name: attr(&e, "name").unwrap_or_default(),
                    width: num(&e, "width", 0).map_err(err)?,
                    height: num(&e, "height", 0).map_err(err)?,
                    chunks: Vec::new(),
                    bounds: Bounds::default(),
                });
            }
            ("data", Some("layer")) if layer_depth == stack.len().checked_sub(1) => {
                let Some(layer) = out.layers.last() else {
                    return Err(at(&reader, "<data> outside a tile layer".into()));
                };
                let encoding = attr(&e, "encoding");
                let compression = attr(&e, "compression");
                if !infinite {
                    options.check_size(layer.width as u64, layer.height as u64)?;
                    decoded.add(layer.width, layer.height, options)?;
                    pending = Some(Pending {
                        encoding,
                        compression,
                        rect: (0, 0, layer.width, layer.height),
                        ..Pending::default()
                    });
                    if empty {
                        finish(&mut out, pending.take()).map_err(err)?;
                    }
                } else {
                    // The chunks inside inherit the encoding.
                    chunk_encoding = (encoding, compression);
                }
            }
            ("chunk", Some("data")) if infinite && layer_depth == stack.len().checked_sub(2) => {
                let x: i64 = num(&e, "x", 0).map_err(err)?;
                let y: i64 = num(&e, "y", 0).map_err(err)?;
                let w: u32 = num(&e, "width", 0).map_err(err)?;
                let h: u32 = num(&e, "height", 0).map_err(err)?;
                if x.abs() > 1 << 30 || y.abs() > 1 << 30 {
                    return Err(at(&reader, format!("chunk at ({x}, {y}) is too far out")));
                }
                let layer = out.layers.last_mut().expect("inside a tile layer");
                decoded.chunk(&mut layer.bounds, (x, y, w, h), options)?;
                let (encoding, compression) = chunk_encoding.clone();
                pending = Some(Pending {
                    encoding,
                    compression,
                    rect: (x, y, w, h),
                    ..Pending::default()
                });
                if empty {
                    finish(&mut out, pending.take()).map_err(err)?;
                }
            }
            ("tile", Some("data" | "chunk")) => {
                if let Some(p) = pending.as_mut() {
                    let gid: u32 = num(&e, "gid", 0).map_err(err)?;
                    p.xml_gids.push(gid);
                }
            }
            _ => {}
        }
        if !empty {
            stack.push(name);
        }
    }
    if !seen_map {
        return Err(ReadError::Syntax("no <map> element".into()));
    }
    Ok(out)
}

/// Checks one data block (a finite layer's, or a chunk) and records its rectangle.
fn finish(out: &mut Scan, pending: Option<Pending>) -> Result<(), String> {
    let Some(p) = pending else { return Ok(()) };
    let Some(layer) = out.layers.last_mut() else {
        return Err("layer data outside a tile layer".into());
    };
    let (x, y, w, h) = p.rect;
    let expected = w as usize * h as usize;
    let gids = match p.encoding.as_deref() {
        None | Some("xml") if p.compression.is_none() => {
            if p.xml_gids.len() != expected {
                return Err(format!(
                    "layer '{}': data holds {} <tile> elements, but the layer has {expected}",
                    layer.name,
                    p.xml_gids.len()
                ));
            }
            p.xml_gids
        }
        enc => data::decode(enc, p.compression.as_deref(), &p.text, expected)
            .map_err(|m| format!("layer '{}': {m}", layer.name))?,
    };
    let first = out.firstgids.iter().copied().min().unwrap_or(u32::MAX);
    if let Some(i) = gids
        .iter()
        .position(|&g| g & !FLAGS != 0 && g & !FLAGS < first)
    {
        return Err(format!(
            "layer '{}': tile ({}, {}) has global tile id {}, which no tileset holds ({})",
            layer.name,
            x + (i % w.max(1) as usize) as i64,
            y + (i / w.max(1) as usize) as i64,
            gids[i] & !FLAGS,
            if out.firstgids.is_empty() {
                "the map has no tileset".to_string()
            } else {
                format!("the first tileset starts at {first}")
            }
        ));
    }
    layer.chunks.push(Chunk {
        x,
        y,
        width: w,
        height: h,
        gids,
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoResources;

    fn read(xml: &str) -> Result<Loaded, ReadError> {
        let options = ReadOptions::default().with_layers(vec!["*".into()]);
        read_tmx(
            Path::new("m.tmx"),
            xml.as_bytes(),
            &mut NoResources,
            &options,
        )
    }

    const HEAD: &str = r#"<map version="1.10" orientation="orthogonal" width="2" height="1" tilewidth="8" tileheight="8">
 <tileset firstgid="1" name="t" tilewidth="8" tileheight="8" tilecount="4" columns="4"/>"#;

    #[test]
    fn layers_where_the_crate_does_not_read_them_do_not_panic() {
        // Found by the tmx_reader fuzzer: a layer inside an unclosed tileset.
        let nested = r#"<map version="1.10" orientation="orthogonal" width="2" height="1" tilewidth="8" tileheight="8">
 <tileset firstgid="1" name="t" tilewidth="8" tileheight="8" tilecount="4" columns="4">
 <layer name="x" width="2" height="1"><data encoding="csv">1,2</data></layer>
 </tileset></map>"#;
        assert!(read(nested).is_ok_and(|l| l.maps[0].classes[0].grid.count_solid() == 0));
        // A layer without data: read, and empty.
        let empty = format!(r#"{HEAD}<layer name="x" width="2" height="1"/></map>"#);
        assert_eq!(
            read(&empty).unwrap().maps[0].classes[0].grid.count_solid(),
            0
        );
        // Data that is short of the layer's size is an error, not an out-of-bounds index.
        let short = format!(
            r#"{HEAD}<layer name="x" width="2" height="1"><data encoding="csv">1</data></layer></map>"#
        );
        assert!(read(&short).unwrap_err().to_string().contains("truncated"));
    }

    #[test]
    fn fuzzer_regressions() {
        // The crate's tile lookup disagreed with its data here and panicked;
        // the cells now come from our checked decoding.
        let map =
            include_bytes!("../../../../../fuzz/seeds/tmx_reader/regression-crate-lookup.tmx");
        let tsx = include_bytes!("../../../../../testdata/maps/rs-tiled/assets/tilesheet.tsx");
        let mut files: std::collections::HashMap<PathBuf, Vec<u8>> = Default::default();
        files.insert("tilesheet.tsx".into(), tsx.to_vec());
        let options = ReadOptions::default().with_layers(vec!["*".into()]);
        let loaded = read_tmx(Path::new("m.tmx"), map, &mut files, &options).unwrap();
        assert_eq!((loaded.maps[0].width, loaded.maps[0].height), (6, 4));
        let nested = include_bytes!(
            "../../../../../fuzz/seeds/tmx_reader/regression-data-outside-layer.tmx"
        );
        let _ = read_tmx(Path::new("m.tmx"), nested, &mut files, &options);
    }

    #[test]
    fn infinite_maps_are_bounded_before_decoding() {
        let chunk = |x: i64| {
            format!(
                r#"<chunk x="{x}" y="0" width="16" height="16">{}</chunk>"#,
                "0,".repeat(255) + "0"
            )
        };
        let map = |chunks: String| {
            format!(
                r#"<map version="1.10" orientation="orthogonal" width="16" height="16" tilewidth="8" tileheight="8" infinite="1">
 <tileset firstgid="1" name="t" tilewidth="8" tileheight="8" tilecount="4" columns="4"/>
 <layer name="x" width="16" height="16"><data encoding="csv">{chunks}</data></layer></map>"#
            )
        };
        let small = ReadOptions::default()
            .with_layers(vec!["*".into()])
            .with_max_cells(4096);
        let read =
            |xml: &str| read_tmx(Path::new("m.tmx"), xml.as_bytes(), &mut NoResources, &small);
        // Two chunks 1,000 tiles apart: their bounding box is over the limit.
        let far = map(chunk(0) + &chunk(1000));
        assert!(matches!(read(&far), Err(ReadError::TooLarge { .. })));
        // The same chunk 100 times: over 4 × the limit of data in all.
        let repeated = map((0..100).map(|_| chunk(0)).collect());
        assert!(read(&repeated)
            .unwrap_err()
            .to_string()
            .contains("4 × --max-cells"));
        assert!(read(&map(chunk(0) + &chunk(16))).is_ok());
    }

    #[test]
    fn old_tilesets_and_xml_data_are_adapted_for_the_crate() {
        let old = r#"<map version="0.9" orientation="orthogonal" width="3" height="1" tilewidth="8" tileheight="8">
 <tileset firstgid="1" name="t" tilewidth="8" tileheight="8"><image source="t.png" width="16" height="8"/></tileset>
 <layer name="x" width="3" height="1"><data><tile gid="1"/><tile/><tile gid="2"/></data></layer></map>"#;
        let map = &read(old).unwrap().maps[0];
        assert_eq!(map.classes[0].grid.count_solid(), 2);
        // gid 3 is past the 2 tiles a 16 × 8 image of 8 × 8 tiles holds.
        let past = old.replace(r#"<tile gid="2"/>"#, r#"<tile gid="3"/>"#);
        assert!(matches!(
            read(&past),
            Err(ReadError::UnknownGid { gid: 3, .. })
        ));
    }
}
