//! Adapts what the `tiled` crate does not read but Tiled writes, by editing
//! the XML text before the crate sees it.

use super::scan::attr;
use quick_xml::events::{BytesStart, Event};

/// A tileset without `tilecount` being read: what its count is computed from.
struct Open {
    /// Where its attributes go (just past `<tileset`), and its depth.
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
    /// The attributes to add: `tilecount` and `columns`, as Tiled computes them.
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

/// Adapts what the `tiled` crate does not read but Tiled writes:
/// - tilesets without `tilecount` (Tiled before 1.0), which the crate
///   requires: it is added (and `columns`), computed from the image as Tiled
///   does (or, for an image collection, the number of tiles);
/// - an `<image>` without `source` (a tile of an image collection whose
///   image is embedded or was removed), which the crate refuses: it gets an
///   empty `source`.
///
/// And it removes every tile layer's `<data>`: the cells come from our own
/// scan, and the crate would decode them again at 16 bytes a cell. It
/// refuses elements nested deeper than [`MAX_DEPTH`] (the crate recurses
/// into groups, properties and templates and would overflow its stack).
/// Everything else passes unchanged.
pub(crate) fn adapt(bytes: Vec<u8>) -> Result<Patched, String> {
    let Ok(text) = std::str::from_utf8(&bytes) else {
        return Ok(Patched {
            bytes,
            unknown: Vec::new(),
        });
    };
    let n = |e: &BytesStart, k: &str| attr(e, k).and_then(|v| v.trim().parse::<u64>().ok());
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    let mut open: Option<Open> = None;
    let mut inserts: Vec<(usize, usize, String)> = Vec::new();
    let mut unknown = Vec::new();
    // The element names from the root down, and a layer's <data> being removed: its depth and start.
    let mut names: Vec<Vec<u8>> = Vec::new();
    let mut data: Option<(usize, usize)> = None;
    let mut tileset_index = 0;
    let mut seen_root = false;
    loop {
        let before = reader.buffer_position();
        let (e, empty) = match reader.read_event() {
            Err(e) => return Err(format!("malformed XML: {e}")),
            Ok(Event::Eof) if depth > 0 => {
                return Err(format!(
                    "the file ends inside <{}> (truncated?)",
                    String::from_utf8_lossy(names.last().map_or(&b""[..], |n| n))
                ))
            }
            Ok(Event::Eof) if !seen_root => {
                return Err("no XML element in it (not a Tiled file?)".into())
            }
            Ok(Event::Eof) => break,
            Ok(Event::Start(e)) => (e, false),
            Ok(Event::Empty(e)) => (e, true),
            Ok(Event::End(_)) => {
                depth = depth.saturating_sub(1);
                names.pop();
                if let Some(o) = open.take_if(|o| o.depth == depth) {
                    if o.sizeless_image {
                        unknown.push(tileset_index - 1);
                    }
                    inserts.push((o.at, o.at, o.attrs()));
                }
                if let Some((_, from)) = data.take_if(|d| d.0 == depth) {
                    inserts.push((from, reader.buffer_position(), String::new()));
                }
                continue;
            }
            Ok(_) => continue,
        };
        if depth >= MAX_DEPTH {
            return Err(format!(
                "elements are nested more than {MAX_DEPTH} deep (at <{}>)",
                String::from_utf8_lossy(e.name().as_ref())
            ));
        }
        seen_root = true;
        let parent = names.last().map(Vec::as_slice);
        if e.name().as_ref() == b"data" && parent == Some(b"layer") && data.is_none() {
            if empty {
                inserts.push((before, reader.buffer_position(), String::new()));
            } else {
                data = Some((depth, before));
            }
        }
        if e.name().as_ref() == b"image" && attr(&e, "source").is_none() {
            let at = before + "<image".len();
            inserts.push((at, at, " source=\"\"".into()));
        }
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
            names.push(e.name().as_ref().to_vec());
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

/// How deep elements may nest in a map, tileset or template: Tiled's own
/// files nest a group or class property per level, a handful deep.
pub(crate) const MAX_DEPTH: usize = 100;

/// The most tiles a tileset may declare: the `tiled` crate allocates an entry
/// per declared tile, so an absurd `tilecount` is refused before it sees it.
const MAX_TILECOUNT: u64 = 1 << 24;

/// A map or tileset after [`adapt`].
pub(crate) struct Patched {
    pub bytes: Vec<u8>,
    /// Indices (in file order) of the tilesets whose tile count is unknown.
    pub unknown: Vec<usize>,
}
