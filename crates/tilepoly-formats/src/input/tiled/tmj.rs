//! `.tmj` maps (Tiled's JSON form, which the `tiled` crate does not read) and
//! `.tsj` external tilesets, with serde structs of our own.

use super::template::{Resolved, Templates};
use super::tmx::{tileset_info, tsx_tileset};
use super::{
    check_chunk_at, check_firstgid, check_orthogonal, Bounds, Budget, Cells, Chunk, TileInfo,
    TileLayer, TileMap, TilesetInfo,
};
use crate::input::{Loaded, ReadError, ReadOptions, Resources};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::Path;

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
struct JMap {
    #[serde(default)]
    orientation: String,
    #[serde(default)]
    width: u32,
    #[serde(default)]
    height: u32,
    #[serde(default)]
    tilewidth: u32,
    #[serde(default)]
    tileheight: u32,
    #[serde(default)]
    infinite: bool,
    #[serde(default)]
    layers: Vec<JLayer>,
    #[serde(default)]
    tilesets: Vec<JTileset>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
struct JLayer {
    #[serde(rename = "type", default)]
    kind: String,
    #[serde(default)]
    name: String,
    #[serde(default, alias = "type_")]
    class: String,
    #[serde(default)]
    width: u32,
    #[serde(default)]
    height: u32,
    data: Option<JData>,
    #[serde(default)]
    encoding: Option<String>,
    #[serde(default)]
    compression: Option<String>,
    #[serde(default)]
    chunks: Vec<JChunk>,
    #[serde(default)]
    layers: Vec<JLayer>,
    #[serde(default)]
    objects: Vec<serde_json::Value>,
    #[serde(default)]
    offsetx: f64,
    #[serde(default)]
    offsety: f64,
}

/// A layer's or chunk's `data`, kept as JSON text until the layer is read:
/// an array of gids, or a string (base64).
type JData = Box<serde_json::value::RawValue>;

#[derive(Deserialize)]
struct JChunk {
    #[serde(default)]
    x: i64,
    #[serde(default)]
    y: i64,
    #[serde(default)]
    width: u32,
    #[serde(default)]
    height: u32,
    data: JData,
}

#[derive(Deserialize)]
struct JTileset {
    #[serde(default)]
    firstgid: u32,
    source: Option<String>,
    #[serde(flatten)]
    body: JTilesetBody,
}

#[derive(Deserialize)]
struct JTilesetBody {
    #[serde(default)]
    name: String,
    #[serde(default)]
    tilecount: u32,
    #[serde(default)]
    image: Option<String>,
    /// Used when `tilecount` is absent (Tiled before 1.0): the image's tiles.
    #[serde(default)]
    imagewidth: u32,
    #[serde(default)]
    imageheight: u32,
    #[serde(default)]
    tilewidth: u32,
    #[serde(default)]
    tileheight: u32,
    #[serde(default)]
    margin: u32,
    #[serde(default)]
    spacing: u32,
    /// An array of tiles; before Tiled 1.2 an object keyed by tile id.
    #[serde(default, deserialize_with = "tiles")]
    tiles: Vec<JTile>,
    /// Before Tiled 1.2: the tiles' properties, keyed by tile id.
    #[serde(default)]
    tileproperties: std::collections::BTreeMap<String, serde_json::Map<String, serde_json::Value>>,
}

#[derive(Deserialize)]
struct JTile {
    #[serde(default)]
    id: u32,
    #[serde(default, rename = "type", alias = "class")]
    class: String,
    /// An array of `{name, type, value}`; before Tiled 1.2 an object of values.
    #[serde(default, deserialize_with = "properties")]
    properties: Vec<JProperty>,
    #[serde(default)]
    objectgroup: Option<JObjectGroup>,
    /// An image collection tile's own image size.
    #[serde(default)]
    imagewidth: u32,
    #[serde(default)]
    imageheight: u32,
}

#[derive(Deserialize)]
struct JProperty {
    name: String,
    #[serde(default)]
    value: serde_json::Value,
}

#[derive(Deserialize)]
struct JObjectGroup {
    #[serde(default)]
    objects: Vec<serde_json::Value>,
}

/// Reads a Tiled JSON map (`.tmj`, or `.json` with `--input-format tmj`).
/// External tilesets (`.tsj`/`.json`; a `.tsx` one goes through the `tiled`
/// crate) are resolved relative to `source` through `resources`. Everything
/// after parsing is shared with [`read_tmx`](crate::input::read_tmx), so the
/// same map in both forms gives the same grids.
///
/// # Errors
///
/// As [`read_tmx`](crate::input::read_tmx); malformed JSON gives line and column.
///
/// # Examples
///
/// ```
/// use std::path::Path;
/// use tilepoly_formats::{input::read_tmj, NoResources, ReadOptions};
/// let tmj = br#"{"orientation":"orthogonal","width":2,"height":1,"tilewidth":8,"tileheight":8,
///   "tilesets":[{"firstgid":1,"name":"t","tilecount":2}],
///   "layers":[{"type":"tilelayer","name":"Collision","width":2,"height":1,"data":[0,2]}]}"#;
/// let loaded = read_tmj(Path::new("a.tmj"), tmj, &mut NoResources, &ReadOptions::default())?;
/// assert_eq!(loaded.maps[0].classes[0].grid.count_solid(), 1);
/// # Ok::<(), tilepoly_formats::ReadError>(())
/// ```
pub fn read_tmj(
    source: &Path,
    bytes: &[u8],
    resources: &mut dyn Resources,
    options: &ReadOptions,
) -> Result<Loaded, ReadError> {
    let map: JMap =
        serde_json::from_slice(crate::input::strip_bom(bytes)).map_err(ReadError::json)?;
    check_orthogonal(&map.orientation)?;
    if !map.infinite {
        options.check_size(map.width as u64, map.height as u64)?;
    }
    let dir = source.parent().unwrap_or(Path::new(""));
    let mut templates = super::template::Templates::new(dir);
    let mut tilesets = Vec::new();
    for ts in map.tilesets {
        check_firstgid(ts.firstgid).map_err(ReadError::Syntax)?;
        tilesets.push(match &ts.source {
            None => ts
                .body
                .info(ts.firstgid, Some((&mut templates, &mut *resources)))?,
            Some(rel) => external_tileset(&dir.join(rel), ts.firstgid, resources)?,
        });
    }
    let mut layers = Vec::new();
    let mut object_layers = Vec::new();
    let mut budget = Budget::default();
    let mut out = (&mut layers, &mut object_layers);
    flatten(
        map.layers,
        (0.0, 0.0),
        map.infinite,
        options,
        &mut budget,
        &mut out,
        (&mut templates, resources),
    )?;
    TileMap {
        width: map.width,
        height: map.height,
        tile_width: map.tilewidth,
        tile_height: map.tileheight,
        infinite: map.infinite,
        tilesets,
        layers,
        object_layers,
    }
    .to_loaded(options)
}

/// The object layers found.
type ObjectLayers = Vec<super::ObjectLayer>;

/// A Tiled JSON object of an object layer (a template instance with its
/// template's fields); a tile object's tile is looked up by its gid later
/// (a template's own tile is found now).
fn map_object(
    v: &serde_json::Value,
    offset: (f64, f64),
    (templates, resources): (&mut Templates, &mut dyn Resources),
) -> Result<super::MapObject, ReadError> {
    let (mut obj, resolved) = resolved_obj(v, templates, resources)?;
    let v: &serde_json::Value = &resolved.object;
    obj.x += offset.0;
    obj.y += offset.1;
    let raw = v
        .get("gid")
        .and_then(serde_json::Value::as_u64)
        .unwrap_or(0) as u32;
    let bit = |b: u32| raw & b != 0;
    let text = |k: &str| v.get(k).and_then(serde_json::Value::as_str).unwrap_or("");
    let class = if text("class").is_empty() {
        text("type")
    } else {
        text("class")
    };
    let properties = v
        .get("properties")
        .and_then(serde_json::Value::as_array)
        .map(|ps| {
            ps.iter()
                .filter_map(|p| {
                    let name = p.get("name")?.as_str()?.to_string();
                    value_text(p.get("value")?).map(|t| (name, t))
                })
                .collect()
        })
        .unwrap_or_default();
    let is_tile = raw & !super::data::FLAGS != 0;
    Ok(super::MapObject {
        obj,
        // A template's tile is its own tileset's, found already.
        gid: if resolved.tile.is_some() {
            0
        } else {
            raw & !super::data::FLAGS
        },
        flips: (bit(1 << 31), bit(1 << 30), bit(1 << 29)),
        is_tile,
        tile: resolved.tile,
        class: class.to_string(),
        properties,
    })
}

/// Templates and the resources they are read through.
type TemplateReader<'a> = (&'a mut Templates, &'a mut dyn Resources);

/// A Tiled JSON object as collision needs it, its template (if any) under
/// its own fields.
fn resolved_obj<'v>(
    v: &'v serde_json::Value,
    templates: &mut Templates,
    resources: &mut dyn Resources,
) -> Result<(super::shapes::Obj, Resolved<'v>), ReadError> {
    let resolved = templates.resolve(v, resources)?;
    let mut obj = super::shapes::Obj::of_json(&resolved.object);
    if let Some(points) = &resolved.polygon {
        obj.shape = super::shapes::ObjShape::Polygon(points.as_ref().clone());
    }
    Ok((obj, resolved))
}

/// Tile layers at any group depth, in document order, their data kept for
/// decoding; and the object layers.
fn flatten(
    layers: Vec<JLayer>,
    offset: (f64, f64),
    infinite: bool,
    options: &ReadOptions,
    budget: &mut Budget,
    out: &mut (&mut Vec<TileLayer>, &mut ObjectLayers),
    (templates, resources): TemplateReader,
) -> Result<(), ReadError> {
    for l in layers {
        let offset = (offset.0 + l.offsetx, offset.1 + l.offsety);
        match l.kind.as_str() {
            "group" => flatten(
                l.layers,
                offset,
                infinite,
                options,
                budget,
                out,
                (&mut *templates, &mut *resources),
            )?,
            "objectgroup" => out.1.push(super::ObjectLayer {
                objects: l
                    .objects
                    .iter()
                    .map(|o| map_object(o, offset, (&mut *templates, &mut *resources)))
                    .collect::<Result<_, _>>()?,
                name: l.name,
                class: l.class,
            }),
            "tilelayer" => {
                // Sizes are checked (and counted in `budget`) before this.
                let cells = |data: JData| -> Result<Cells, ReadError> {
                    let raw = data.get();
                    if raw.starts_with('[') {
                        return Ok(Cells::Encoded {
                            encoding: Some("json".into()),
                            compression: None,
                            text: raw.to_string(),
                        });
                    }
                    let text: String =
                        serde_json::from_str(raw).map_err(|_| ReadError::LayerData {
                            layer: l.name.clone(),
                            message: "data is neither an array of tile ids nor a string".into(),
                        })?;
                    Ok(Cells::Encoded {
                        encoding: Some(l.encoding.clone().unwrap_or_else(|| "base64".into())),
                        compression: l.compression.clone(),
                        text,
                    })
                };
                let mut chunks = Vec::new();
                if infinite {
                    let mut bounds = Bounds::default();
                    for c in l.chunks {
                        check_chunk_at(c.x, c.y).map_err(|message| ReadError::LayerData {
                            layer: l.name.clone(),
                            message,
                        })?;
                        budget.chunk(&mut bounds, (c.x, c.y, c.width, c.height), options)?;
                        chunks.push(Chunk {
                            x: c.x,
                            y: c.y,
                            width: c.width,
                            height: c.height,
                            cells: cells(c.data)?,
                        });
                    }
                } else {
                    let data = l.data.ok_or_else(|| ReadError::LayerData {
                        layer: l.name.clone(),
                        message: "tile layer without data".into(),
                    })?;
                    options.check_size(l.width as u64, l.height as u64)?;
                    budget.add(l.width, l.height, options)?;
                    chunks.push(Chunk {
                        x: 0,
                        y: 0,
                        width: l.width,
                        height: l.height,
                        cells: cells(data)?,
                    });
                }
                out.0.push(TileLayer {
                    name: l.name,
                    class: l.class,
                    chunks,
                });
            }
            _ => {}
        }
    }
    Ok(())
}

impl JTilesetBody {
    /// What the tileset says, starting at `firstgid`; its tiles' collision
    /// objects that are template instances read with `templates` (else
    /// ignored, with a warning where they are placed).
    fn info(
        mut self,
        firstgid: u32,
        mut templates: Option<TemplateReader>,
    ) -> Result<TilesetInfo, ReadError> {
        let tile_size = (self.tilewidth, self.tileheight);
        if self.tilecount == 0 && self.image.is_some() {
            // As Tiled computes it: whole tiles between the margins.
            let (margin, spacing) = (self.margin as u64, self.spacing as u64);
            let fit = |size: u32, tile: u32| {
                ((size as u64).saturating_sub(2 * margin) + spacing)
                    .checked_div(tile as u64 + spacing)
                    .unwrap_or(0)
            };
            let count =
                fit(self.imagewidth, self.tilewidth) * fit(self.imageheight, self.tileheight);
            self.tilecount = count.min(u32::MAX as u64) as u32;
        }
        // Old maps keep tile properties apart, keyed by id.
        for (id, props) in std::mem::take(&mut self.tileproperties) {
            let Ok(id) = id.trim().parse::<u32>() else {
                continue;
            };
            let i = match self.tiles.iter().position(|t| t.id == id) {
                Some(i) => i,
                None => {
                    self.tiles.push(JTile {
                        id,
                        class: String::new(),
                        properties: Vec::new(),
                        objectgroup: None,
                        imagewidth: 0,
                        imageheight: 0,
                    });
                    self.tiles.len() - 1
                }
            };
            let tile = &mut self.tiles[i];
            for (name, value) in props {
                if !tile.properties.iter().any(|p| p.name == name) {
                    tile.properties.push(JProperty { name, value });
                }
            }
        }
        let mut objects_of =
            |g: Option<JObjectGroup>| -> Result<Vec<super::shapes::Obj>, ReadError> {
                let Some(g) = g else {
                    return Ok(Vec::new());
                };
                g.objects
                    .iter()
                    .map(|o| match templates.as_mut() {
                        Some((t, r)) => resolved_obj(o, t, &mut **r).map(|(obj, _)| obj),
                        None => Ok(super::shapes::Obj::of_json(o)),
                    })
                    .collect()
            };
        let mut tiles = HashMap::with_capacity(self.tiles.len());
        for t in self.tiles {
            let properties = t
                .properties
                .into_iter()
                .filter_map(|p| value_text(&p.value).map(|v| (p.name, v)))
                .collect();
            let objects = objects_of(t.objectgroup)?;
            let size = if t.imagewidth > 0 && t.imageheight > 0 {
                (t.imagewidth as f64, t.imageheight as f64)
            } else {
                (tile_size.0 as f64, tile_size.1 as f64)
            };
            tiles.insert(
                t.id,
                TileInfo {
                    properties,
                    has_shapes: !objects.is_empty(),
                    class: t.class,
                    objects,
                    size,
                },
            );
        }
        Ok(TilesetInfo {
            firstgid,
            name: self.name,
            tilecount: self.tilecount,
            tile_size: (tile_size.0 as f64, tile_size.1 as f64),
            collection: self.image.is_none(),
            unknown_size: false,
            tiles,
        })
    }
}

/// An external tileset: JSON (`.tsj`, `.json`) here, XML (`.tsx`) through the `tiled` crate.
pub(super) fn external_tileset(
    path: &Path,
    firstgid: u32,
    resources: &mut dyn Resources,
) -> Result<TilesetInfo, ReadError> {
    let what = "external tileset";
    let bytes = resources
        .read(path)
        .map_err(|e| ReadError::resource(path, what, e))?;
    let is_xml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("tsx"));
    if is_xml {
        let adapted = super::tmx::adapt(bytes)
            .map_err(|m| ReadError::resource(path, what, ReadError::Invalid(m)))?;
        let ts =
            tsx_tileset(path, adapted.bytes).map_err(|e| ReadError::resource(path, what, e))?;
        return Ok(tileset_info(&ts, firstgid, false));
    }
    // Its tiles' templates relative to its own folder.
    let mut templates = Templates::new(path.parent().unwrap_or(Path::new("")));
    serde_json::from_slice::<JTilesetBody>(crate::input::strip_bom(&bytes))
        .map_err(ReadError::json)
        .and_then(|body| body.info(firstgid, Some((&mut templates, &mut *resources))))
        .map_err(|e| ReadError::resource(path, what, e))
}

/// A tileset's `tiles`: an array (Tiled 1.2 on) or an object keyed by tile
/// id (before), whose entries then have no `id` of their own.
fn tiles<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<JTile>, D::Error> {
    use serde::de::Error;
    use serde_json::Value;
    match Value::deserialize(d)? {
        Value::Array(a) => a
            .into_iter()
            .map(|t| JTile::deserialize(t).map_err(D::Error::custom))
            .collect(),
        Value::Object(o) => o
            .into_iter()
            .map(|(k, t)| {
                let id: u32 = k
                    .trim()
                    .parse()
                    .map_err(|_| D::Error::custom(format!("tile id '{k}' is not a number")))?;
                let mut tile = JTile::deserialize(t).map_err(D::Error::custom)?;
                tile.id = id;
                Ok(tile)
            })
            .collect(),
        Value::Null => Ok(Vec::new()),
        _ => Err(D::Error::custom(
            "a tileset's tiles must be an array or an object",
        )),
    }
}

/// Properties: an array of `{name, value}` (Tiled 1.2 on) or an object of
/// values by name (before).
fn properties<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<JProperty>, D::Error> {
    use serde::de::Error;
    use serde_json::Value;
    match Value::deserialize(d)? {
        Value::Array(a) => a
            .into_iter()
            .map(|p| JProperty::deserialize(p).map_err(D::Error::custom))
            .collect(),
        Value::Object(o) => Ok(o
            .into_iter()
            .map(|(name, value)| JProperty { name, value })
            .collect()),
        Value::Null => Ok(Vec::new()),
        _ => Err(D::Error::custom("properties must be an array or an object")),
    }
}

/// A JSON tileset (`.tsj`) referred to from a `.tmx`; its first gid is 0
/// until the map sets it.
pub(super) fn json_tileset(bytes: &[u8]) -> Result<TilesetInfo, ReadError> {
    serde_json::from_slice::<JTilesetBody>(crate::input::strip_bom(bytes))
        .map_err(ReadError::json)
        .and_then(|body| body.info(0, None))
}

fn value_text(v: &serde_json::Value) -> Option<String> {
    match v {
        serde_json::Value::Bool(b) => Some(b.to_string()),
        serde_json::Value::Number(n) => Some(n.to_string()),
        serde_json::Value::String(s) => Some(s.clone()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;
    use std::path::PathBuf;

    #[test]
    fn a_byte_order_mark_before_the_json_is_skipped() {
        let tmj = "\u{feff}{\"orientation\":\"orthogonal\",\"width\":1,\"height\":1,\"tilesets\":[{\"firstgid\":1,\"tilecount\":1}],\"layers\":[{\"type\":\"tilelayer\",\"name\":\"walls\",\"width\":1,\"height\":1,\"data\":[1]}]}";
        let loaded = read_tmj(
            Path::new("m.tmj"),
            tmj.as_bytes(),
            &mut crate::NoResources,
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(loaded.maps[0].classes[0].grid.count_solid(), 1);
    }

    #[test]
    fn external_tilesets_in_json_and_xml() {
        let map =
            br#"{"orientation":"orthogonal","width":3,"height":1,"tilewidth":8,"tileheight":8,
          "tilesets":[{"firstgid":1,"source":"ts/a.tsj"},{"firstgid":3,"source":"ts/b.tsx"}],
          "layers":[{"type":"tilelayer","name":"walls","width":3,"height":1,"data":[1,2,4]}]}"#;
        let tsj = br#"{"name":"a","tilecount":2,"image":"a.png",
          "tiles":[{"id":1,"properties":[{"name":"collides","type":"bool","value":true}]}]}"#;
        let tsx = br#"<tileset version="1.10" name="b" tilewidth="8" tileheight="8" tilecount="2" columns="2">
          <image source="b.png" width="16" height="8"/>
          <tile id="1"><properties><property name="collides" type="bool" value="true"/></properties></tile>
        </tileset>"#;
        let mut files: HashMap<PathBuf, Vec<u8>> = HashMap::new();
        files.insert("maps/ts/a.tsj".into(), tsj.to_vec());
        files.insert("maps/ts/b.tsx".into(), tsx.to_vec());
        let options = ReadOptions::default().with_solid(crate::SolidRule::Property {
            name: "collides".into(),
            value: None,
        });
        let loaded = read_tmj(Path::new("maps/m.tmj"), map, &mut files, &options).unwrap();
        let g = &loaded.maps[0].classes[0].grid;
        // gid 2 is tile 1 of a.tsj, gid 4 tile 1 of b.tsx: both collide; gid 1 does not.
        assert_eq!((g.get(0, 0), g.get(1, 0), g.get(2, 0)), (false, true, true));
        let missing = read_tmj(
            Path::new("maps/m.tmj"),
            map,
            &mut crate::NoResources,
            &options,
        );
        assert!(matches!(missing, Err(ReadError::Resource { .. })));
    }
}
