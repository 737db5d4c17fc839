//! Tiled write-back: the input map, unchanged, with one object layer per class
//! holding the geometry as polygon objects in pixel coordinates.

use super::{xml_escape, Document, Mode};
use crate::Transform;
use quick_xml::events::BytesStart;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use tilepoly::Point;

/// Which of Tiled's forms the input map was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum TiledForm {
    /// XML (`.tmx`).
    Tmx,
    /// JSON (`.tmj`).
    Tmj,
}

/// One object to add: a ring in pixels × `unit` (1, or 2^16 for a class
/// with tile shapes), its name and type (a rectangle object for types
/// `rect` and `slab`, else a polygon).
struct Object {
    kind: &'static str,
    name: String,
    points: Vec<(i64, i64)>,
    unit: i64,
}

/// `v / unit` as Tiled reads it: an integer, or the shortest decimal that
/// reads back (exact: below 2^53, a quotient by a power of two is an f64).
fn px(v: i64, unit: i64) -> String {
    if v % unit == 0 {
        (v / unit).to_string()
    } else {
        (v as f64 / unit as f64).to_string()
    }
}

/// [`px`] as a JSON number.
fn px_json(v: i64, unit: i64) -> serde_json::Value {
    if v % unit == 0 {
        serde_json::Value::from(v / unit)
    } else {
        serde_json::Value::from(v as f64 / unit as f64)
    }
}

/// The object layers to add: (layer name, objects), one per class.
fn layers(doc: &Document) -> io::Result<Vec<(String, Vec<Object>)>> {
    let [map] = doc.maps.as_slice() else {
        return Err(invalid(
            "Tiled output holds one map; this input has several levels",
        ));
    };
    // Tiled's pixels: the map's own frame at its tile size, y down.
    let (tw, th) = map.tile_pixels.unwrap_or((1, 1));
    let pixels = Transform::default()
        .with_tile_size(tw as f64, th as f64)
        .for_map(map.origin, map.height);
    if !pixels.is_integral() {
        return Err(invalid(
            "the map's tile size or origin is too large for Tiled pixels",
        ));
    }
    // Pixels × unit: (origin × unit + point) × tile size, exact in i128.
    let ring = |r: &[Point], unit: i64| {
        let (ox, oy) = (
            map.origin.0 as i128 * unit as i128,
            map.origin.1 as i128 * unit as i128,
        );
        r.iter()
            .map(|p| {
                (
                    ((ox + p.x as i128) * tw as i128) as i64,
                    ((oy + p.y as i128) * th as i128) as i64,
                )
            })
            .collect::<Vec<_>>()
    };
    Ok(map
        .classes
        .iter()
        .map(|(class, geometry)| {
            let mode = geometry.mode();
            let unit = geometry.unit() as i64;
            let mut objects = Vec::new();
            for (i, shape) in geometry.shapes().enumerate() {
                // On a map with tile shapes, rects and slabs mode cut polygons
                // with shapes into convex pieces (docs/shapes.md).
                let rect = is_rectangle(shape.outer());
                let (kind, name) = match mode {
                    Mode::Outlines => ("outer", format!("polygon {i}")),
                    Mode::Bridged => ("bridged", format!("polygon {i}")),
                    Mode::Rects if rect => ("rect", format!("piece {i}")),
                    Mode::Slabs if rect => ("slab", format!("piece {i}")),
                    Mode::Triangles => ("triangle", format!("piece {i}")),
                    _ => ("convex", format!("piece {i}")),
                };
                objects.push(Object {
                    kind,
                    name,
                    points: ring(shape.outer(), unit),
                    unit,
                });
                // Tiled polygons have no holes: each is its own object.
                for (j, hole) in shape.holes().enumerate() {
                    objects.push(Object {
                        kind: "hole",
                        name: format!("polygon {i} hole {j}"),
                        points: ring(hole, unit),
                        unit,
                    });
                }
            }
            (format!("tilepoly {class}"), objects)
        })
        .collect())
}

/// Four points, edges axis-aligned.
fn is_rectangle(r: &[Point]) -> bool {
    r.len() == 4
        && (0..4).all(|i| {
            let (a, b) = (r[i], r[(i + 1) % 4]);
            a.x == b.x || a.y == b.y
        })
}

impl Object {
    /// Whether it is written as a Tiled rectangle object.
    fn is_rect(&self) -> bool {
        matches!(self.kind, "rect" | "slab")
    }
}

fn invalid(message: &str) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, message.to_string())
}

/// Writes `original` (the Tiled map the document was read from, in `form`)
/// with one object layer added per class, named `tilepoly CLASS`. Each
/// polygon is a Tiled polygon object in pixel coordinates: in outlines mode
/// the outer ring has type `outer` and each hole is its own object of type
/// `hole` (Tiled polygons have no holes); in bridged mode each ring is one
/// object of type `bridged`; in the piece modes each piece is one object of
/// type `triangle` or `convex` (polygons) or `rect` or `slab` (Tiled rectangle
/// objects, x/y/width/height). Each added layer has the property
/// `tilepoly_mode`; layers with it already (from an earlier write-back) are
/// replaced, not kept beside the new ones. The map's `nextlayerid` and
/// `nextobjectid` are advanced; nothing else of the original changes (in
/// `.tmx` not a byte outside the tags named here).
///
/// # Errors
///
/// [`io::ErrorKind::InvalidData`] if `original` is not a Tiled map of that
/// form or the document has several maps; else whatever `out` returns.
pub fn write_tiled(
    out: &mut impl Write,
    original: &[u8],
    form: TiledForm,
    doc: &Document,
) -> io::Result<()> {
    write_tiled_moved(out, original, form, doc, &Moved::default())
}

/// Where a written-back map goes relative to the map it was read from: the
/// relative paths in it (tilesets, images, templates, file properties) are
/// rewritten to reach the same files from the new folder.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Moved {
    /// The input map's folder, and the output's; both absolute (canonical).
    dirs: Option<(PathBuf, PathBuf)>,
}

impl Moved {
    /// From the folder of `input` to the folder of `output` (both files;
    /// the output's folder must exist). Unchanged paths if either folder
    /// cannot be resolved or they are the same.
    pub fn new(input: &Path, output: &Path) -> Moved {
        let dir = |p: &Path| {
            let d = p
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            std::fs::canonicalize(d).ok()
        };
        match (dir(input), dir(output)) {
            (Some(a), Some(b)) if a != b => Moved { dirs: Some((a, b)) },
            _ => Moved::default(),
        }
    }

    /// `path` as written in the input map, as the output map must write it.
    fn path(&self, path: &str) -> Option<String> {
        let (from, to) = self.dirs.as_ref()?;
        let p = Path::new(path);
        if path.is_empty() || p.is_absolute() || path.contains(':') {
            return None; // absolute, a URL or a drive: the same from anywhere
        }
        let target = crate::input::normalize(&from.join(p));
        let common = target
            .components()
            .zip(to.components())
            .take_while(|(a, b)| a == b)
            .count();
        let mut out = PathBuf::new();
        for _ in to.components().skip(common) {
            out.push("..");
        }
        for c in target.components().skip(common) {
            out.push(c);
        }
        Some(out.to_string_lossy().replace('\\', "/"))
    }
}

/// [`write_tiled`] for a map written to another folder ([`Moved`]).
///
/// # Errors
///
/// As [`write_tiled`].
pub fn write_tiled_moved(
    out: &mut impl Write,
    original: &[u8],
    form: TiledForm,
    doc: &Document,
    moved: &Moved,
) -> io::Result<()> {
    let layers = layers(doc)?;
    match form {
        TiledForm::Tmx => write_tmx(out, original, &layers, doc, moved),
        TiledForm::Tmj => write_tmj(out, original, &layers, doc, moved),
    }
}

/// An element's attributes: name and value, in order.
type Attributes = Vec<(String, String)>;

/// The attributes of `e`, values unescaped.
fn attributes(e: &BytesStart) -> Attributes {
    e.attributes()
        .flatten()
        .map(|a| {
            // The value as it reads, quotes and entities resolved; written
            // back escaped, since the file may have quoted it with '.
            let value = a.unescape_value().map_or_else(
                |_| String::from_utf8_lossy(&a.value).into_owned(),
                |v| v.into_owned(),
            );
            (String::from_utf8_lossy(a.key.as_ref()).into_owned(), value)
        })
        .collect()
}

/// A start tag written anew.
fn tag(name: &[u8], attrs: &[(String, String)], empty: bool) -> String {
    let mut tag = format!("<{}", String::from_utf8_lossy(name));
    for (k, v) in attrs {
        tag.push_str(&format!(" {k}=\"{}\"", xml_escape(v)));
    }
    tag.push_str(if empty { "/>" } else { ">" });
    tag
}

fn write_tmx(
    out: &mut impl Write,
    original: &[u8],
    layers: &[(String, Vec<Object>)],
    doc: &Document,
    moved: &Moved,
) -> io::Result<()> {
    use quick_xml::events::Event;
    let text = std::str::from_utf8(original).map_err(|_| invalid("the map is not UTF-8"))?;
    let mut reader = quick_xml::Reader::from_str(text);
    // Edits of the original, in order: (from, to, replacement).
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    // The <map> start tag: its span and attributes.
    let mut map_tag: Option<(usize, usize, Attributes)> = None;
    let mut depth = 0usize;
    // An object layer at the map's level being read: its start, and whether it is ours.
    let mut group: Option<(usize, bool)> = None;
    let mut close = None;
    loop {
        let before = reader.buffer_position();
        let (e, empty) = match reader.read_event() {
            Ok(Event::Start(e)) => (e, false),
            Ok(Event::Empty(e)) => (e, true),
            Ok(Event::End(e)) => {
                depth -= 1;
                if depth == 1 && e.name().as_ref() == b"objectgroup" {
                    if let Some((from, true)) = group.take() {
                        // The layer and the line it stood on.
                        let line = text[..from].rfind('\n').map_or(from, |i| i + 1);
                        let from = if text[line..from].trim().is_empty() {
                            line
                        } else {
                            from
                        };
                        let mut to = reader.buffer_position();
                        if text[to..].starts_with('\n') {
                            to += 1;
                        }
                        edits.retain(|&(f, _, _)| f < from);
                        edits.push((from, to, String::new()));
                    }
                }
                if depth == 0 && e.name().as_ref() == b"map" {
                    close = Some(before);
                }
                continue;
            }
            Ok(Event::Eof) => break,
            Err(_) => return Err(invalid("the map is not well-formed XML")),
            Ok(_) => continue,
        };
        let end = reader.buffer_position();
        let name = e.name().as_ref().to_vec();
        if depth == 0 && name == b"map" && !empty {
            map_tag = Some((before, end, attributes(&e)));
        }
        if depth == 1 && name == b"objectgroup" && !empty {
            group = Some((before, false));
        }
        if let Some(g) = group.as_mut() {
            let attrs = attributes(&e);
            if name == b"property"
                && attrs
                    .iter()
                    .any(|(k, v)| k == "name" && v == "tilepoly_mode")
            {
                g.1 = true;
            }
        }
        // Relative paths, rewritten for the output's folder.
        let key = match name.as_slice() {
            b"tileset" | b"image" => Some("source"),
            b"object" => Some("template"),
            b"property" => Some("value"),
            _ => None,
        };
        if let Some(key) = key {
            let mut attrs = attributes(&e);
            let is_file =
                name != b"property" || attrs.iter().any(|(k, v)| k == "type" && v == "file");
            let mut changed = false;
            for (_, v) in attrs.iter_mut().filter(|(k, _)| k == key && is_file) {
                if let Some(p) = moved.path(v) {
                    *v = p;
                    changed = true;
                }
            }
            if changed {
                edits.push((before, end, tag(&name, &attrs, empty)));
            }
        }
        if !empty {
            depth += 1;
        }
    }
    let (tag_start, tag_end, attrs) = map_tag.ok_or_else(|| invalid("no <map> element"))?;
    let close = close.ok_or_else(|| invalid("no </map>"))?;
    let get = |k: &str| {
        attrs
            .iter()
            .find(|(a, _)| a == k)
            .and_then(|(_, v)| v.parse::<u64>().ok())
    };
    let mut layer_id = get("nextlayerid").unwrap_or(1);
    let mut object_id = get("nextobjectid").unwrap_or(1);
    let mut added = Vec::new();
    let mode = doc.mode().name();
    for (name, objects) in layers {
        writeln!(
            added,
            " <objectgroup id=\"{layer_id}\" name=\"{}\">",
            xml_escape(name)
        )?;
        writeln!(
            added,
            "  <properties>\n   <property name=\"tilepoly_mode\" value=\"{mode}\"/>\n  </properties>"
        )?;
        layer_id += 1;
        for o in objects {
            let (x0, y0) = o.points[0];
            let u = o.unit;
            if o.is_rect() {
                let (x1, y1) = o.points[2];
                writeln!(
                    added,
                    "  <object id=\"{object_id}\" name=\"{}\" type=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>",
                    xml_escape(&o.name),
                    o.kind,
                    px(x0, u),
                    px(y0, u),
                    px(x1 - x0, u),
                    px(y1 - y0, u)
                )?;
                object_id += 1;
                continue;
            }
            write!(
                added,
                "  <object id=\"{object_id}\" name=\"{}\" type=\"{}\" x=\"{}\" y=\"{}\">\n   <polygon points=\"",
                xml_escape(&o.name),
                o.kind,
                px(x0, u),
                px(y0, u)
            )?;
            object_id += 1;
            for (i, &(x, y)) in o.points.iter().enumerate() {
                if i > 0 {
                    added.push(b' ');
                }
                write!(added, "{},{}", px(x - x0, u), px(y - y0, u))?;
            }
            added.extend_from_slice(b"\"/>\n  </object>\n");
        }
        added.extend_from_slice(b" </objectgroup>\n");
    }
    // The map tag with the two counters advanced (added if absent).
    let mut attrs = attrs.clone();
    for (k, v) in [("nextlayerid", layer_id), ("nextobjectid", object_id)] {
        match attrs.iter_mut().find(|(a, _)| a == k) {
            Some((_, old)) => *old = v.to_string(),
            None => attrs.push((k.to_string(), v.to_string())),
        }
    }
    edits.push((tag_start, tag_end, tag(b"map", &attrs, false)));
    edits.push((close, close, String::from_utf8_lossy(&added).into_owned()));
    edits.sort_by_key(|&(from, _, _)| from);
    let mut at = 0;
    for (from, to, text) in edits {
        if from < at {
            continue; // inside a removed layer
        }
        out.write_all(&original[at..from])?;
        out.write_all(text.as_bytes())?;
        at = to;
    }
    out.write_all(&original[at..])
}

/// Rewrites the relative paths of a `.tmj` (tileset `source`, `image`s,
/// object `template`s, `file` properties) for its new folder.
fn move_paths(v: &mut serde_json::Value, moved: &Moved) {
    use serde_json::Value;
    match v {
        Value::Object(o) => {
            let file = o.get("type").and_then(Value::as_str) == Some("file");
            for (k, x) in o.iter_mut() {
                let path =
                    matches!(k.as_str(), "source" | "image" | "template") || (file && k == "value");
                match x {
                    Value::String(p) if path => {
                        if let Some(new) = moved.path(p) {
                            *p = new;
                        }
                    }
                    _ => move_paths(x, moved),
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(|x| move_paths(x, moved)),
        _ => {}
    }
}

/// Whether a `.tmj` layer is one an earlier write-back added.
fn is_ours(layer: &serde_json::Value) -> bool {
    layer["type"] == "objectgroup"
        && layer["properties"]
            .as_array()
            .is_some_and(|p| p.iter().any(|p| p["name"] == "tilepoly_mode"))
}

fn write_tmj(
    out: &mut impl Write,
    original: &[u8],
    layers: &[(String, Vec<Object>)],
    doc: &Document,
    moved: &Moved,
) -> io::Result<()> {
    use serde_json::{json, Value};
    let mut map: Value = serde_json::from_slice(crate::input::strip_bom(original))
        .map_err(|_| invalid("the map is not JSON"))?;
    move_paths(&mut map, moved);
    let obj = map
        .as_object_mut()
        .ok_or_else(|| invalid("the map is not a JSON object"))?;
    let next = |v: Option<&Value>| v.and_then(Value::as_u64).unwrap_or(1);
    let mut layer_id = next(obj.get("nextlayerid"));
    let mut object_id = next(obj.get("nextobjectid"));
    let mode = doc.mode().name();
    let mut new_layers = Vec::new();
    for (name, objects) in layers {
        let objects: Vec<Value> = objects
            .iter()
            .map(|o| {
                let (x0, y0) = o.points[0];
                let u = o.unit;
                let id = object_id;
                object_id += 1;
                if o.is_rect() {
                    let (x1, y1) = o.points[2];
                    return json!({
                        "id": id, "name": o.name, "type": o.kind,
                        "x": px_json(x0, u), "y": px_json(y0, u), "width": px_json(x1 - x0, u),
                        "height": px_json(y1 - y0, u), "rotation": 0, "visible": true,
                    });
                }
                json!({
                    "id": id, "name": o.name, "type": o.kind,
                    "x": px_json(x0, u), "y": px_json(y0, u), "width": 0, "height": 0, "rotation": 0, "visible": true,
                    "polygon": o.points.iter().map(|&(x, y)| json!({"x": px_json(x - x0, u), "y": px_json(y - y0, u)})).collect::<Vec<_>>(),
                })
            })
            .collect();
        new_layers.push(json!({
            "draworder": "topdown", "id": layer_id, "name": name, "objects": objects,
            "opacity": 1, "type": "objectgroup", "visible": true, "x": 0, "y": 0,
            "properties": [{"name": "tilepoly_mode", "type": "string", "value": mode}],
        }));
        layer_id += 1;
    }
    match obj.get_mut("layers") {
        Some(Value::Array(l)) => {
            l.retain(|layer| !is_ours(layer));
            l.extend(new_layers)
        }
        _ => {
            obj.insert("layers".into(), Value::Array(new_layers));
        }
    }
    obj.insert("nextlayerid".into(), layer_id.into());
    obj.insert("nextobjectid".into(), object_id.into());
    serde_json::to_writer_pretty(&mut *out, &map).map_err(io::Error::other)?;
    out.write_all(b"\n")
}
