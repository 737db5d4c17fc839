//! Object templates of Tiled JSON maps (`.tx` in XML, `.tj`/`.json` in
//! JSON; XML maps have theirs resolved by the `tiled` crate): a template's
//! object, as a Tiled JSON object, under the fields an instance sets itself;
//! a template's tile object takes its tile from the template's own tileset
//! (the contract: `docs/shapes.md`, "Object layers").

use super::{TileInfo, TilesetInfo};
use crate::input::{ReadError, Resources};
use serde_json::{Map, Value};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// A template: its object (Tiled JSON fields) and its tileset, if it has one.
#[derive(Debug)]
pub(super) struct Template {
    /// Its object's fields, its polygon's points left out (they are `polygon`).
    object: Map<String, Value>,
    /// Its object's polygon, read once: instances share it until they are placed.
    polygon: Option<Rc<Vec<(f64, f64)>>>,
    tileset: Option<TilesetInfo>,
}

/// The templates of one map (or JSON tileset), each read once, relative to
/// its folder.
pub(super) struct Templates {
    dir: PathBuf,
    cache: HashMap<PathBuf, Rc<Template>>,
    /// Polygon and polyline points copied out of templates so far.
    expanded: u64,
}

/// The most polygon points a map's template instances may copy out of their
/// templates (16 bytes each; a template tile's collision objects count too):
/// each instance is a copy, so a small map could otherwise name one large
/// template a million times.
pub(super) const MAX_TEMPLATE_POINTS: u64 = 1 << 22;

/// An instance of a template, resolved: the object, and the tile a tile
/// object takes from the template's tileset (the instance did not set a
/// tile of its own).
pub(super) struct Resolved<'v> {
    /// The object itself (borrowed when it is no template instance).
    pub object: std::borrow::Cow<'v, Value>,
    /// The template's polygon, when the instance did not draw its own.
    pub polygon: Option<Rc<Vec<(f64, f64)>>>,
    pub tile: Option<TileInfo>,
}

const WHAT: &str = "object template";

impl Templates {
    pub fn new(dir: &Path) -> Templates {
        Templates {
            dir: dir.to_path_buf(),
            cache: HashMap::new(),
            expanded: 0,
        }
    }

    /// `v` itself if it is no template instance; else its template's object
    /// with `v`'s own fields over it (properties merged by name).
    pub fn resolve<'v>(
        &mut self,
        v: &'v Value,
        resources: &mut dyn Resources,
    ) -> Result<Resolved<'v>, ReadError> {
        let Some(rel) = v.get("template").and_then(Value::as_str) else {
            return Ok(Resolved {
                object: std::borrow::Cow::Borrowed(v),
                polygon: None,
                tile: None,
            });
        };
        let path = self.dir.join(rel);
        let template = match self.cache.get(&path) {
            Some(t) => Rc::clone(t),
            None => {
                let t = Rc::new(read(&path, resources)?);
                self.cache.insert(path.clone(), Rc::clone(&t));
                t
            }
        };
        let polygon = template
            .polygon
            .as_ref()
            .filter(|_| v.get("polygon").is_none())
            .map(Rc::clone);
        self.expanded += polygon.as_ref().map_or(0, |p| p.len() as u64);
        if self.expanded > MAX_TEMPLATE_POINTS {
            return Err(self.over(&path));
        }
        let mut object = template.object.clone();
        let own = v.as_object().cloned().unwrap_or_default();
        for (k, val) in own {
            match k.as_str() {
                "template" => {}
                "properties" => {
                    let mut merged: Vec<Value> = object
                        .get("properties")
                        .and_then(Value::as_array)
                        .cloned()
                        .unwrap_or_default();
                    for p in val.as_array().into_iter().flatten() {
                        let name = p.get("name");
                        match merged.iter_mut().find(|q| q.get("name") == name) {
                            Some(q) => *q = p.clone(),
                            None => merged.push(p.clone()),
                        }
                    }
                    object.insert(k, Value::Array(merged));
                }
                _ => {
                    object.insert(k, val);
                }
            }
        }
        // A tile the instance did not set is the template's tileset's.
        let tile = match (v.get("gid"), object.get("gid").and_then(Value::as_u64)) {
            (None, Some(raw)) => {
                let gid = raw as u32 & !super::data::FLAGS;
                let ts = template.tileset.as_ref().ok_or_else(|| {
                    ReadError::resource(
                        &path,
                        WHAT,
                        ReadError::Invalid("a tile object, but no tileset".into()),
                    )
                })?;
                let id = gid.checked_sub(ts.firstgid).ok_or_else(|| {
                    ReadError::resource(
                        &path,
                        WHAT,
                        ReadError::Invalid(format!(
                            "tile {gid} is not in its tileset (its first tile is {})",
                            ts.firstgid
                        )),
                    )
                })?;
                Some(ts.tiles.get(&id).cloned().unwrap_or_else(|| TileInfo {
                    size: ts.tile_size,
                    ..TileInfo::default()
                }))
            }
            _ => None,
        };
        // The tile's collision objects are copied too: in the budget.
        let tile_points: u64 = tile
            .iter()
            .flat_map(|t| &t.objects)
            .map(|o| match &o.shape {
                super::shapes::ObjShape::Polygon(p) => p.len() as u64,
                _ => 4,
            })
            .sum();
        self.expanded += tile_points;
        if self.expanded > MAX_TEMPLATE_POINTS {
            return Err(self.over(&path));
        }
        Ok(Resolved {
            object: std::borrow::Cow::Owned(Value::Object(object)),
            polygon,
            tile,
        })
    }

    /// The budget of copied points is spent.
    fn over(&self, path: &Path) -> ReadError {
        ReadError::resource(
            path,
            WHAT,
            ReadError::Invalid(format!(
                "the map's template instances copy more than {MAX_TEMPLATE_POINTS} polygon points out of their templates"
            )),
        )
    }
}

/// A template file (`.tx` XML, else JSON), its tileset read.
fn read(path: &Path, resources: &mut dyn Resources) -> Result<Template, ReadError> {
    let bytes = resources
        .read(path)
        .map_err(|e| ReadError::resource(path, WHAT, e))?;
    let is_xml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("tx"));
    let (mut object, tileset) = if is_xml {
        xml_template(&bytes).map_err(|m| ReadError::resource(path, WHAT, ReadError::Invalid(m)))?
    } else {
        json_template(&bytes).map_err(|e| ReadError::resource(path, WHAT, e))?
    };
    let tileset = match tileset {
        None => None,
        Some((firstgid, source)) => {
            super::check_firstgid(firstgid)
                .map_err(|m| ReadError::resource(path, WHAT, ReadError::Syntax(m)))?;
            let dir = path.parent().unwrap_or(Path::new(""));
            Some(super::tmj::external_tileset(
                &dir.join(source),
                firstgid,
                resources,
            )?)
        }
    };
    // The polygon's points once, as the object's own reader takes them;
    // the fields keep an empty one, so that the object stays a polygon.
    let polygon = object.get("polygon").map(|_| {
        let shape = super::shapes::Obj::of_json(&Value::Object(object.clone())).shape;
        match shape {
            super::shapes::ObjShape::Polygon(points) => Rc::new(points),
            _ => Rc::new(Vec::new()),
        }
    });
    if polygon.is_some() {
        object.insert("polygon".into(), Value::Array(Vec::new()));
    }
    Ok(Template {
        object,
        polygon,
        tileset,
    })
}

/// A tileset reference: first gid, file.
type TilesetRef = Option<(u32, String)>;

/// A `.tj` template: `{"type": "template", "object": {…}, "tileset": {"firstgid", "source"}}`.
fn json_template(bytes: &[u8]) -> Result<(Map<String, Value>, TilesetRef), ReadError> {
    let v: Value =
        serde_json::from_slice(crate::input::strip_bom(bytes)).map_err(ReadError::json)?;
    let object = v
        .get("object")
        .and_then(Value::as_object)
        .cloned()
        .ok_or_else(|| ReadError::Invalid("no \"object\" in the template".into()))?;
    let tileset = match v.get("tileset") {
        None | Some(Value::Null) => None,
        Some(t) => {
            let firstgid = t.get("firstgid").and_then(Value::as_u64).unwrap_or(0);
            let source = t.get("source").and_then(Value::as_str).ok_or_else(|| {
                ReadError::Invalid("a template's tileset without a \"source\"".into())
            })?;
            Some((firstgid.min(u32::MAX as u64) as u32, source.to_string()))
        }
    };
    Ok((object, tileset))
}

/// A `.tx` template: `<template><tileset firstgid source/><object …>…</object></template>`,
/// the object turned into the fields of a Tiled JSON object.
fn xml_template(bytes: &[u8]) -> Result<(Map<String, Value>, TilesetRef), String> {
    use quick_xml::events::{BytesStart, Event};
    let mut reader = quick_xml::Reader::from_reader(crate::input::strip_bom(bytes));
    let attrs = |e: &BytesStart| -> Result<Vec<(String, String)>, String> {
        e.attributes()
            .map(|a| {
                let a = a.map_err(|e| e.to_string())?;
                let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
                let value = a.unescape_value().map_err(|e| e.to_string())?.into_owned();
                Ok((key, value))
            })
            .collect()
    };
    let number = |s: &str| -> Value {
        s.trim()
            .parse::<f64>()
            .ok()
            .and_then(serde_json::Number::from_f64)
            .map_or(Value::Null, Value::Number)
    };
    let points = |s: &str| -> Result<Value, String> {
        s.split_whitespace()
            .map(|p| {
                let (x, y) = p
                    .split_once(',')
                    .ok_or_else(|| format!("a point '{p}' that is not x,y"))?;
                Ok(serde_json::json!({"x": number(x), "y": number(y)}))
            })
            .collect::<Result<Vec<Value>, String>>()
            .map(Value::Array)
    };
    let mut object: Option<Map<String, Value>> = None;
    let mut tileset: TilesetRef = None;
    let mut properties: Vec<Value> = Vec::new();
    let mut buf = Vec::new();
    loop {
        let ev = reader
            .read_event_into(&mut buf)
            .map_err(|e| format!("XML: {e}"))?;
        let start = match &ev {
            Event::Start(e) | Event::Empty(e) => Some(e.clone()),
            Event::Eof => break,
            _ => None,
        };
        let Some(e) = start else {
            buf.clear();
            continue;
        };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let a = attrs(&e)?;
        let get = |k: &str| a.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str());
        match (name.as_str(), object.as_mut()) {
            ("tileset", None) => {
                let firstgid = get("firstgid").and_then(|s| s.parse().ok()).unwrap_or(0);
                let source = get("source").ok_or("a template's tileset without a source")?;
                tileset = Some((firstgid, source.to_string()));
            }
            ("object", None) => {
                let mut o = Map::new();
                for (k, v) in &a {
                    let v = match k.as_str() {
                        "x" | "y" | "width" | "height" | "rotation" => number(v),
                        "gid" | "id" => v.trim().parse::<u64>().map_or(Value::Null, Value::from),
                        "visible" => Value::Bool(v.trim() != "0"),
                        _ => Value::String(v.clone()),
                    };
                    o.insert(k.clone(), v);
                }
                object = Some(o);
            }
            (kind @ ("ellipse" | "point" | "capsule"), Some(o)) => {
                o.insert(kind.to_string(), Value::Bool(true));
            }
            (kind @ ("polygon" | "polyline"), Some(o)) => {
                o.insert(kind.to_string(), points(get("points").unwrap_or(""))?);
            }
            ("text", Some(o)) => {
                o.insert("text".into(), serde_json::json!({}));
            }
            ("property", Some(_)) => {
                let mut p = Map::new();
                for (k, v) in &a {
                    p.insert(k.clone(), Value::String(v.clone()));
                }
                properties.push(Value::Object(p));
            }
            _ => {}
        }
        buf.clear();
    }
    let mut object = object.ok_or("no object in the template")?;
    if !properties.is_empty() {
        object.insert("properties".into(), Value::Array(properties));
    }
    Ok((object, tileset))
}
