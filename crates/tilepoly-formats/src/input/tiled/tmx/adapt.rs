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
/// - layer data in the XML encoding (`<tile gid=…/>` elements), which the
///   crate refuses: it is rewritten as the same gids in CSV.
///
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

/// A map or tileset after [`adapt`].
pub(crate) struct Patched {
    pub bytes: Vec<u8>,
    /// Indices (in file order) of the tilesets whose tile count is unknown.
    pub unknown: Vec<usize>,
}
