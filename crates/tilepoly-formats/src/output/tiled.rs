//! Tiled write-back: the input map, unchanged, with one object layer per class
//! holding the geometry as polygon objects in pixel coordinates.

use super::{xml_escape, Document, Mode};
use crate::Transform;
use std::io::{self, Write};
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

/// One object to add: a ring in pixels, its name and type (a rectangle
/// object for types `rect` and `slab`, else a polygon).
struct Object {
    kind: &'static str,
    name: String,
    points: Vec<(i64, i64)>,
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
    let ring = |r: &[Point]| {
        r.iter()
            .filter_map(|&p| pixels.apply_int(p))
            .map(|[x, y]| (x, y))
            .collect::<Vec<_>>()
    };
    Ok(map
        .classes
        .iter()
        .map(|(class, geometry)| {
            let mode = geometry.mode();
            let mut objects = Vec::new();
            for (i, shape) in geometry.shapes().enumerate() {
                let (kind, name) = match mode {
                    Mode::Outlines => ("outer", format!("polygon {i}")),
                    Mode::Bridged => ("bridged", format!("polygon {i}")),
                    Mode::Rects => ("rect", format!("piece {i}")),
                    Mode::Slabs => ("slab", format!("piece {i}")),
                    Mode::Triangles => ("triangle", format!("piece {i}")),
                    _ => ("convex", format!("piece {i}")),
                };
                objects.push(Object {
                    kind,
                    name,
                    points: ring(shape.outer()),
                });
                // Tiled polygons have no holes: each is its own object.
                for (j, hole) in shape.holes().enumerate() {
                    objects.push(Object {
                        kind: "hole",
                        name: format!("polygon {i} hole {j}"),
                        points: ring(hole),
                    });
                }
            }
            (format!("tilepoly {class}"), objects)
        })
        .collect())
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
/// objects, x/y/width/height). The map's `nextlayerid` and `nextobjectid` are
/// advanced; nothing else of the original changes (in `.tmx` not a byte
/// outside the `<map>` tag).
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
    let layers = layers(doc)?;
    match form {
        TiledForm::Tmx => write_tmx(out, original, &layers, doc),
        TiledForm::Tmj => write_tmj(out, original, &layers, doc),
    }
}

fn write_tmx(
    out: &mut impl Write,
    original: &[u8],
    layers: &[(String, Vec<Object>)],
    doc: &Document,
) -> io::Result<()> {
    let text = std::str::from_utf8(original).map_err(|_| invalid("the map is not UTF-8"))?;
    // The <map> start tag's span.
    let mut reader = quick_xml::Reader::from_str(text);
    let (tag_start, tag_end, attrs) = loop {
        let before = reader.buffer_position();
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(e)) if e.name().as_ref() == b"map" => {
                let attrs: Vec<(String, String)> = e
                    .attributes()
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
                    .collect();
                break (before, reader.buffer_position(), attrs);
            }
            Ok(quick_xml::events::Event::Eof) | Err(_) => return Err(invalid("no <map> element")),
            Ok(_) => {}
        }
    };
    let close = text.rfind("</map>").ok_or_else(|| invalid("no </map>"))?;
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
            if o.is_rect() {
                let (x1, y1) = o.points[2];
                writeln!(
                    added,
                    "  <object id=\"{object_id}\" name=\"{}\" type=\"{}\" x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\"/>",
                    xml_escape(&o.name),
                    o.kind,
                    x1 - x0,
                    y1 - y0
                )?;
                object_id += 1;
                continue;
            }
            write!(
                added,
                "  <object id=\"{object_id}\" name=\"{}\" type=\"{}\" x=\"{x0}\" y=\"{y0}\">\n   <polygon points=\"",
                xml_escape(&o.name),
                o.kind
            )?;
            object_id += 1;
            for (i, &(x, y)) in o.points.iter().enumerate() {
                if i > 0 {
                    added.push(b' ');
                }
                write!(added, "{},{}", x - x0, y - y0)?;
            }
            added.extend_from_slice(b"\"/>\n  </object>\n");
        }
        added.extend_from_slice(b" </objectgroup>\n");
    }
    // The map tag with the two counters advanced (added if absent).
    let mut tag = String::from("<map");
    let mut seen = (false, false);
    for (k, v) in &attrs {
        let v = match k.as_str() {
            "nextlayerid" => {
                seen.0 = true;
                layer_id.to_string()
            }
            "nextobjectid" => {
                seen.1 = true;
                object_id.to_string()
            }
            _ => v.clone(),
        };
        tag.push_str(&format!(" {k}=\"{}\"", xml_escape(&v)));
    }
    if !seen.0 {
        tag.push_str(&format!(" nextlayerid=\"{layer_id}\""));
    }
    if !seen.1 {
        tag.push_str(&format!(" nextobjectid=\"{object_id}\""));
    }
    tag.push('>');
    out.write_all(&original[..tag_start])?;
    out.write_all(tag.as_bytes())?;
    out.write_all(&original[tag_end..close])?;
    out.write_all(&added)?;
    out.write_all(&original[close..])
}

fn write_tmj(
    out: &mut impl Write,
    original: &[u8],
    layers: &[(String, Vec<Object>)],
    doc: &Document,
) -> io::Result<()> {
    use serde_json::{json, Value};
    let mut map: Value =
        serde_json::from_slice(original).map_err(|_| invalid("the map is not JSON"))?;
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
                let id = object_id;
                object_id += 1;
                if o.is_rect() {
                    let (x1, y1) = o.points[2];
                    return json!({
                        "id": id, "name": o.name, "type": o.kind,
                        "x": x0, "y": y0, "width": x1 - x0, "height": y1 - y0, "rotation": 0, "visible": true,
                    });
                }
                json!({
                    "id": id, "name": o.name, "type": o.kind,
                    "x": x0, "y": y0, "width": 0, "height": 0, "rotation": 0, "visible": true,
                    "polygon": o.points.iter().map(|&(x, y)| json!({"x": x - x0, "y": y - y0})).collect::<Vec<_>>(),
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
        Some(Value::Array(l)) => l.extend(new_layers),
        _ => {
            obj.insert("layers".into(), Value::Array(new_layers));
        }
    }
    obj.insert("nextlayerid".into(), layer_id.into());
    obj.insert("nextobjectid".into(), object_id.into());
    serde_json::to_writer_pretty(&mut *out, &map).map_err(io::Error::other)?;
    out.write_all(b"\n")
}
