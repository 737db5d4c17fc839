//! Our own pass over a `.tmx`, before the `tiled` crate sees it: it checks
//! what the crate trusts (declared sizes against the limits before decoding,
//! every layer and chunk decoded to exactly its declared size, gids below the
//! first tileset) and records what the crate does not expose (each tileset's
//! first gid, each chunk's rectangle). The cells come from here.

use super::super::{check_chunk_at, check_firstgid, Bounds, Budget, Cells, Chunk};
use crate::input::{Position, ReadError, ReadOptions};
use quick_xml::events::{BytesStart, Event};

/// What the scan learns.
#[derive(Debug, Default)]
pub(super) struct Scan {
    pub orientation: String,
    pub firstgids: Vec<u32>,
    /// Per tileset: its `source=` if it is external.
    pub external: Vec<Option<String>>,
    pub layers: Vec<ScannedLayer>,
}

#[derive(Debug, Default)]
pub(super) struct ScannedLayer {
    pub name: String,
    width: u32,
    height: u32,
    /// Its cells, checked: one chunk for a finite map.
    pub chunks: Vec<Chunk>,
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

pub(super) fn attr(e: &BytesStart, name: &str) -> Option<String> {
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

/// Scans `text`, a `.tmx` map.
pub(super) fn scan(text: &str, options: &ReadOptions) -> Result<Scan, ReadError> {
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
    let at = |reader: &quick_xml::Reader<&[u8]>, message: String| ReadError::Xml {
        at: Position::of(text.as_bytes(), reader.buffer_position()),
        message,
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
        if stack.len() >= super::adapt::MAX_DEPTH {
            return Err(at(
                &reader,
                format!(
                    "elements are nested more than {} deep (at <{name}>)",
                    super::adapt::MAX_DEPTH
                ),
            ));
        }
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
                check_firstgid(first).map_err(err)?;
                out.firstgids.push(first);
                out.external.push(attr(&e, "source"));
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
                check_chunk_at(x, y).map_err(err)?;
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

/// Records one data block (a finite layer's, or a chunk): its rectangle and
/// its data as stored, decoded only if its layer is read
/// ([`super::super::Chunk::visit`]).
fn finish(out: &mut Scan, pending: Option<Pending>) -> Result<(), String> {
    let Some(p) = pending else { return Ok(()) };
    let Some(layer) = out.layers.last_mut() else {
        return Err("layer data outside a tile layer".into());
    };
    let (x, y, w, h) = p.rect;
    let expected = w as usize * h as usize;
    let cells = match p.encoding.as_deref() {
        None | Some("xml") if p.compression.is_none() => {
            if p.xml_gids.len() != expected {
                return Err(format!(
                    "layer '{}': data holds {} <tile> elements, but the layer has {expected}",
                    layer.name,
                    p.xml_gids.len()
                ));
            }
            Cells::Gids(p.xml_gids)
        }
        _ => Cells::Encoded {
            encoding: p.encoding,
            compression: p.compression,
            text: p.text,
        },
    };
    layer.chunks.push(Chunk {
        x,
        y,
        width: w,
        height: h,
        cells,
    });
    Ok(())
}
