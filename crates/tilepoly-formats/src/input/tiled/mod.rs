//! Tiled maps. Both of Tiled's forms, `.tmx` (XML, read through the `tiled`
//! crate) and `.tmj` (JSON, read with serde structs of our own), become the
//! same [`TileMap`]; from there one code path picks the layers, applies the
//! rules and builds the grids.

mod data;
pub(crate) mod shapes;
mod template;
mod tmj;
mod tmx;

pub use tmj::read_tmj;
pub use tmx::read_tmx;

use super::{
    check_rules, claim, class_of, looks_like_collision, quoted, select_layers, Cell, InputFormat,
    Loaded, ReadError, ReadOptions, SolidRule,
};
use std::collections::HashMap;

/// Refuses a map that is not orthogonal (isometric, staggered, hexagonal).
pub(crate) fn check_orthogonal(orientation: &str) -> Result<(), ReadError> {
    if orientation == "orthogonal" {
        return Ok(());
    }
    Err(ReadError::Unsupported(if orientation.is_empty() {
        "the map declares no orientation (Tiled writes orientation \"orthogonal\", \"isometric\", …); tilepoly traces orthogonal maps only".into()
    } else {
        format!("the map is {orientation}; tilepoly traces orthogonal maps only")
    }))
}

/// Refuses a tileset's first gid of 0 or with flip flags set.
pub(crate) fn check_firstgid(firstgid: u32) -> Result<(), String> {
    if firstgid == 0 || firstgid & data::FLAGS != 0 {
        return Err(format!(
            "tileset firstgid {firstgid} is not a valid tile id"
        ));
    }
    Ok(())
}

/// The farthest a chunk of an infinite map may lie from tile (0, 0), in tiles.
const MAX_CHUNK_COORD: i64 = 1 << 30;

/// Refuses a chunk farther out than [`MAX_CHUNK_COORD`].
pub(crate) fn check_chunk_at(x: i64, y: i64) -> Result<(), String> {
    if x.abs() > MAX_CHUNK_COORD || y.abs() > MAX_CHUNK_COORD {
        return Err(format!("chunk at ({x}, {y}) is too far out"));
    }
    Ok(())
}

/// All the layer data a map may decode, over all its layers and chunks:
/// four times the cell limit, so a small file of repeated or compressed
/// chunks cannot grow without bound.
#[derive(Default)]
pub(crate) struct Budget(u64);

impl Budget {
    pub(crate) fn add(&mut self, w: u32, h: u32, options: &ReadOptions) -> Result<(), ReadError> {
        self.0 = self.0.saturating_add(w as u64 * h as u64);
        let limit = options.max_cells.saturating_mul(4);
        if self.0 > limit {
            return Err(ReadError::Invalid(format!(
                "the layers declare more than {limit} cells of data in all (4 × --max-cells)"
            )));
        }
        Ok(())
    }
}

/// The bounding box (x0, y0, x1, y1) of the chunks added so far.
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct Bounds(pub Option<(i64, i64, i64, i64)>);

impl Bounds {
    pub(crate) fn add(&mut self, x: i64, y: i64, w: u32, h: u32) {
        let (x1, y1) = (x + w as i64, y + h as i64);
        let b = self.0.get_or_insert((x, y, x1, y1));
        *b = (b.0.min(x), b.1.min(y), b.2.max(x1), b.3.max(y1));
    }
}

impl Budget {
    /// Counts a chunk of an infinite layer, after checking that the layer's
    /// chunks so far (`bounds`, which it grows) fit the cell limit together.
    pub(crate) fn chunk(
        &mut self,
        bounds: &mut Bounds,
        (x, y, w, h): (i64, i64, u32, u32),
        options: &ReadOptions,
    ) -> Result<(), ReadError> {
        options.check_size(w as u64, h as u64)?;
        bounds.add(x, y, w, h);
        let (x0, y0, x1, y1) = bounds.0.expect("just added");
        options.check_size((x1 - x0) as u64, (y1 - y0) as u64)?;
        self.add(w, h, options)
    }
}

/// A Tiled map as far as collision needs it.
#[derive(Debug, Default)]
pub(crate) struct TileMap {
    pub width: u32,
    pub height: u32,
    pub tile_width: u32,
    pub tile_height: u32,
    pub infinite: bool,
    pub tilesets: Vec<TilesetInfo>,
    /// Tile layers at any group depth, in document order.
    pub layers: Vec<TileLayer>,
    /// Object layers at any group depth, in document order.
    pub object_layers: Vec<ObjectLayer>,
}

/// An object layer: name, class, objects.
#[derive(Debug, Default)]
pub(crate) struct ObjectLayer {
    pub name: String,
    pub class: String,
    pub objects: Vec<MapObject>,
}

/// An object of an object layer, as collision needs it.
#[derive(Clone, Debug)]
pub(crate) struct MapObject {
    /// Its own shape, in map pixels (the offsets of its layer and groups added).
    pub obj: shapes::Obj,
    /// A tile object's gid, flags masked (0: not a tile object, or a tile of
    /// a template's own tileset, then in `tile`).
    pub gid: u32,
    /// A tile object's flips: horizontal, vertical, diagonal.
    pub flips: (bool, bool, bool),
    /// Whether it is a tile object.
    pub is_tile: bool,
    /// The tile of a tile object when the reader resolved it (`.tmx`).
    pub tile: Option<TileInfo>,
    /// Its class (Tiled's object "Class", formerly "Type") and properties.
    pub class: String,
    pub properties: Vec<(String, String)>,
}

/// One tileset: its first gid, its size and what its tiles say.
#[derive(Clone, Debug, Default)]
pub(crate) struct TilesetInfo {
    pub firstgid: u32,
    pub name: String,
    pub tilecount: u32,
    /// An image collection: its tile ids need not be contiguous (ids past
    /// `tilecount` are held if the tileset defines them).
    pub collection: bool,
    /// The file does not say how many tiles it has (an old map whose image
    /// has no size): it holds every id up to the next tileset.
    pub unknown_size: bool,
    /// Tiles with data, by local id.
    pub tiles: HashMap<u32, TileInfo>,
    /// The size of its tiles in pixels (an image collection's tiles have their own).
    pub tile_size: (f64, f64),
}

/// What a tileset says of one tile.
#[derive(Clone, Debug, Default)]
pub(crate) struct TileInfo {
    /// Custom properties, values as text (`true`, `12`, `lava`).
    pub properties: Vec<(String, String)>,
    /// Whether it has collision shapes (an object group with objects).
    pub has_shapes: bool,
    /// Its class (Tiled's tile "Class", formerly "Type"); empty if none.
    pub class: String,
    /// Its collision objects (the `--solid shapes` rule unions them).
    pub objects: Vec<shapes::Obj>,
    /// Its size in pixels: its own image's in an image collection, else the tileset's tiles'.
    pub size: (f64, f64),
}

/// A tile layer: name, class, and its cells as chunks (one for a finite map).
#[derive(Debug, Default)]
pub(crate) struct TileLayer {
    pub name: String,
    pub class: String,
    pub chunks: Vec<Chunk>,
}

/// A rectangle of cells, row by row; gids with flags (they are masked here).
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    pub x: i64,
    pub y: i64,
    pub width: u32,
    pub height: u32,
    pub cells: Cells,
}

/// A chunk's gids, kept as the file stores them until its layer is read:
/// decoding hands each gid to the grids and stores none, so memory is the
/// file's size plus the grids, not 4 bytes per cell.
#[derive(Debug)]
pub(crate) enum Cells {
    /// Already parsed (the XML encoding's `<tile>` elements), checked to be
    /// the chunk's size.
    Gids(Vec<u32>),
    /// Tiled's data text: `csv` or `base64` (`compression` none, zlib, gzip,
    /// zstd), or `json` (a `.tmj` array); see [`data::visit`].
    Encoded {
        encoding: Option<String>,
        compression: Option<String>,
        text: String,
    },
}

impl Default for Cells {
    fn default() -> Self {
        Cells::Gids(Vec::new())
    }
}

impl Chunk {
    /// Hands every gid to `cell` with its index, decoding if need be.
    fn visit(
        &self,
        layer: &TileLayer,
        infinite: bool,
        mut cell: impl FnMut(usize, u32) -> Result<(), ReadError>,
    ) -> Result<(), ReadError> {
        let expected = self.width as usize * self.height as usize;
        match &self.cells {
            Cells::Gids(gids) => gids.iter().enumerate().try_for_each(|(i, &g)| cell(i, g)),
            Cells::Encoded {
                encoding,
                compression,
                text,
            } => data::visit(
                encoding.as_deref(),
                compression.as_deref(),
                text,
                expected,
                cell,
            )
            .map_err(|f| match f {
                data::Failure::Visitor(e) => e,
                data::Failure::Data(m) => ReadError::LayerData {
                    layer: layer.name.clone(),
                    message: if infinite {
                        format!(
                            "chunk at ({}, {}), {} × {}: {m}",
                            self.x, self.y, self.width, self.height
                        )
                    } else {
                        m
                    },
                },
            }),
        }
    }
}

impl TilesetInfo {
    /// Whether local `id` is a tile of this tileset.
    fn holds(&self, id: u32) -> bool {
        id < self.tilecount || (self.collection && self.tiles.contains_key(&id))
    }
}

impl TileMap {
    /// The tileset and local id of a (masked, non-zero) gid, or an error naming the cell.
    fn lookup(
        &self,
        gid: u32,
        layer: &str,
        x: i64,
        y: i64,
    ) -> Result<(&TilesetInfo, u32), ReadError> {
        let ts = self.tilesets.iter().rev().find(|t| t.firstgid <= gid);
        match ts {
            Some(t) if t.unknown_size || t.holds(gid - t.firstgid) => Ok((t, gid - t.firstgid)),
            _ => Err(ReadError::UnknownGid {
                layer: layer.to_string(),
                x,
                y,
                gid,
                tilesets: if self.tilesets.is_empty() {
                    "the map has no tileset".into()
                } else {
                    self.tilesets
                        .iter()
                        .map(|t| {
                            format!(
                                "'{}' has {} to {}",
                                t.name,
                                t.firstgid,
                                t.firstgid as i64 + t.tilecount as i64 - 1
                            )
                        })
                        .collect::<Vec<_>>()
                        .join(", ")
                },
            }),
        }
    }

    /// The object layers `options.objects` names (`*`: all); without any,
    /// those named like collision that hold objects, except the ones
    /// tilepoly's Tiled write-back added.
    fn select_objects(
        &self,
        options: &ReadOptions,
        notes: &mut Vec<String>,
    ) -> Result<Vec<&ObjectLayer>, ReadError> {
        let all: Vec<&ObjectLayer> = self.object_layers.iter().collect();
        if options.objects.is_empty() {
            let found: Vec<&ObjectLayer> = all
                .into_iter()
                // Not the layers tilepoly's own write-back adds (`tilepoly CLASS`).
                .filter(|l| {
                    !l.objects.is_empty()
                        && !l.name.starts_with("tilepoly ")
                        && (looks_like_collision(&l.name) || looks_like_collision(&l.class))
                })
                .collect();
            if !found.is_empty() {
                notes.push(format!(
                    "read object layer{} {} (named like collision; choose with --objects)",
                    if found.len() == 1 { "" } else { "s" },
                    quoted(found.iter().map(|l| l.name.as_str()))
                ));
            }
            return Ok(found);
        }
        select_layers(
            &all,
            |l| (&l.name, &l.class),
            &options.objects,
            "object layer",
            "",
        )
    }

    /// The layers that `options` selects; on a first run (no layers, the
    /// default rule) what the map declares as collision, and the options
    /// that says (`None`: `options` as given), with a note saying what was chosen.
    fn select(
        &self,
        options: &ReadOptions,
        objects: &[&ObjectLayer],
        notes: &mut Vec<String>,
    ) -> Result<(Vec<&TileLayer>, Option<ReadOptions>), ReadError> {
        let all: Vec<&TileLayer> = self.layers.iter().collect();
        let unread = if self.object_layers.is_empty() {
            String::new()
        } else {
            format!(
                "object layers {} (read with --objects)",
                quoted(self.object_layers.iter().map(|l| l.name.as_str()))
            )
        };
        let pick = |wanted: &[String]| {
            select_layers(&all, |l| (&l.name, &l.class), wanted, "tile layer", &unread)
        };
        if !options.layers.is_empty() {
            return Ok((pick(&options.layers)?, None));
        }
        let names = |layers: &[&TileLayer]| quoted(layers.iter().map(|l| l.name.as_str()));
        if let Ok(found) = pick(&[]) {
            notes.push(format!(
                "read tile layer{} {} (named like collision; choose with --layer)",
                if found.len() == 1 { "" } else { "s" },
                names(&found)
            ));
            return Ok((found, None));
        }
        if !objects.is_empty() {
            notes.push(format!(
                "no tile layer is named like collision: read only object layer{} {} (add tile layers with --layer from: {})",
                if objects.len() == 1 { "" } else { "s" },
                quoted(objects.iter().map(|l| l.name.as_str())),
                names(&all)
            ));
            return Ok((Vec::new(), None));
        }
        let default_rule = options.classes == ReadOptions::default().classes;
        let tiles = || self.tilesets.iter().flat_map(|t| t.tiles.values());
        let property = tiles()
            .flat_map(|t| &t.properties)
            .find(|(n, v)| looks_like_collision(n) && v == "true")
            .map(|(n, _)| n.clone());
        let guess = match property {
            Some(name) if default_rule => Some((
                SolidRule::Property {
                    name: name.clone(),
                    value: None,
                },
                format!("tiles whose tileset gives them {name}=true"),
            )),
            _ if default_rule && tiles().any(|t| t.has_shapes) => Some((
                SolidRule::Shapes,
                "tiles with collision shapes in their tileset (their shapes, unioned)".to_string(),
            )),
            _ => None,
        };
        match guess {
            Some((rule, what)) if !all.is_empty() => {
                notes.push(format!(
                    "no tile layer is named like collision: solid = {what}, on every tile layer ({}); the rule is --solid {rule}",
                    names(&all)
                ));
                let guessed = options.clone().with_solid(rule);
                Ok((all, Some(guessed)))
            }
            // One tile layer and nothing that says otherwise: it is the map.
            _ if all.len() == 1 => {
                notes.push(format!(
                    "no layer or tile is marked as collision; read the map's only tile layer {} (choose with --layer, --solid)",
                    names(&all)
                ));
                Ok((all, None))
            }
            _ => Ok((pick(&[])?, None)),
        }
    }

    /// The grids of `options`' classes over the selected layers (the
    /// readers have checked the orientation).
    pub(crate) fn to_loaded(&self, options: &ReadOptions) -> Result<Loaded, ReadError> {
        check_rules(&options.classes, InputFormat::Tiled)?;
        let mut notes = Vec::new();
        let objects = self.select_objects(options, &mut notes)?;
        let (layers, guessed) = self.select(options, &objects, &mut notes)?;
        let options = guessed.as_ref().unwrap_or(options);
        // The extent: the map for a finite map, the chunks' bounding box for an infinite one.
        let (x0, y0, x1, y1) = if self.infinite {
            let mut b = Bounds::default();
            for c in layers.iter().flat_map(|l| &l.chunks) {
                b.add(c.x, c.y, c.width, c.height);
            }
            b.0.unwrap_or((0, 0, 0, 0))
        } else {
            (0, 0, self.width as i64, self.height as i64)
        };
        let mut grids = options.grids((x1 - x0) as u64, (y1 - y0) as u64)?;
        let mut warnings = Vec::new();
        for c in &options.classes {
            if let SolidRule::TileClass(want) = &c.rule {
                let mut classes: Vec<&str> = self
                    .tilesets
                    .iter()
                    .flat_map(|t| t.tiles.values())
                    .map(|t| t.class.as_str())
                    .chain(
                        objects
                            .iter()
                            .flat_map(|l| &l.objects)
                            .map(|o| o.class.as_str()),
                    )
                    .filter(|c| !c.is_empty())
                    .collect();
                classes.sort_unstable();
                classes.dedup();
                if !classes.contains(&want.as_str()) {
                    return Err(ReadError::UnknownName {
                        what: if objects.is_empty() {
                            "tile class"
                        } else {
                            "tile or object class"
                        },
                        name: want.clone(),
                        available: quoted(classes),
                    });
                }
            }
            if let SolidRule::Property { name, .. } = &c.rule {
                let somewhere = self
                    .tilesets
                    .iter()
                    .flat_map(|t| t.tiles.values())
                    .any(|t| t.properties.iter().any(|(n, _)| n == name));
                if !somewhere {
                    warnings.push(format!(
                        "no tile in any tileset has the property '{name}', so class '{}' is empty",
                        c.name
                    ));
                }
            }
        }
        // Each distinct gid is classified once; runs of one gid skip the table.
        let mut classified: HashMap<u32, Option<usize>> = HashMap::new();
        let mut shaped = super::Shaped::default();
        // Gids whose collision objects include some without area (warned once).
        let mut ignored: Vec<u32> = Vec::new();
        let mut ignored_objects = 0usize;
        let shapes = !options.shapes.is_empty();
        let mut last: Option<(u32, Option<usize>)> = None;
        for layer in &layers {
            for chunk in &layer.chunks {
                let w = chunk.width.max(1) as usize;
                chunk.visit(layer, self.infinite, |i, raw| {
                    let gid = raw & !data::FLAGS;
                    if gid == 0 {
                        return Ok(());
                    }
                    let (x, y) = (chunk.x + (i % w) as i64, chunk.y + (i / w) as i64);
                    if x < x0 || y < y0 || x >= x1 || y >= y1 {
                        return Ok(()); // a finite layer larger than its map
                    }
                    let class = match last {
                        Some((g, c)) if g == gid => c,
                        _ => {
                            let c = match classified.get(&gid) {
                                Some(&c) => c,
                                None => {
                                    let (ts, id) = self.lookup(gid, &layer.name, x, y)?;
                                    let tile = ts.tiles.get(&id);
                                    let cell = Cell::Tile {
                                        gid,
                                        properties: tile.map_or(&[], |t| &t.properties[..]),
                                        has_shapes: tile.is_some_and(|t| t.has_shapes),
                                        class: tile.map_or("", |t| &t.class),
                                    };
                                    let c = class_of(&options.classes, &cell);
                                    classified.insert(gid, c);
                                    c
                                }
                            };
                            last = Some((gid, c));
                            c
                        }
                    };
                    if let Some(k) = class {
                        let (x, y) = ((x - x0) as u32, (y - y0) as u32);
                        let objects = options.classes[k].rule == SolidRule::Shapes;
                        if shapes || objects {
                            // The tile's flips flip its shape (Tiled's order: diagonal first).
                            let f = |bit: u32| raw & bit != 0;
                            let flips = (f(1 << 31), f(1 << 30), f(1 << 29));
                            let make = || -> Result<Option<tilepoly::TileShape>, ReadError> {
                                if let Some(b) = options.value_shape(gid as i64) {
                                    return Ok(Some(b.shape().flipped(flips.0, flips.1, flips.2)));
                                }
                                if !objects {
                                    return Ok(None);
                                }
                                let (ts, id) =
                                    self.lookup(gid, &layer.name, x as i64 + x0, y as i64 + y0)?;
                                let Some(tile) = ts.tiles.get(&id) else {
                                    return Ok(None);
                                };
                                let mut rings = Vec::new();
                                for o in &tile.objects {
                                    match o.ring(options.max_deviation) {
                                        Some(r) => rings.push(r),
                                        None => ignored.push(gid),
                                    }
                                }
                                let cell = (self.tile_width, self.tile_height);
                                shapes::tile_shape(&rings, tile.size, cell, flips)
                                    .map(Some)
                                    .map_err(|e| {
                                        ReadError::Invalid(format!(
                                            "tile {gid}'s collision objects: {e}"
                                        ))
                                    })
                            };
                            let id = shaped.try_id(raw as u64 | (k as u64) << 32, make)?;
                            shaped.note(&grids, k, x, y, id);
                        }
                        claim(&mut grids, k, x, y)?;
                    }
                    Ok(())
                })?;
            }
        }
        // Objects of the selected object layers: shapes placed on the map.
        let tile = (
            self.tile_width.max(1) as f64,
            self.tile_height.max(1) as f64,
        );
        for layer in &objects {
            for o in &layer.objects {
                // The tile: resolved by the reader, or by its gid here (a tile
                // the tileset says nothing of: just its size).
                let bare;
                let t: Option<&TileInfo> = match (&o.tile, o.gid) {
                    (Some(t), _) => Some(t),
                    (None, 0) => None,
                    (None, gid) => {
                        let (ts, id) = self.lookup(gid, &layer.name, 0, 0)?;
                        match ts.tiles.get(&id) {
                            Some(t) => Some(t),
                            None => {
                                bare = TileInfo {
                                    size: ts.tile_size,
                                    ..Default::default()
                                };
                                Some(&bare)
                            }
                        }
                    }
                };
                let props = if o.properties.is_empty() {
                    t.map_or(&[][..], |t| &t.properties[..])
                } else {
                    &o.properties[..]
                };
                let cell = Cell::Tile {
                    gid: o.gid,
                    properties: props,
                    // A drawn object is a collision shape; a tile object has its tile's.
                    has_shapes: !o.is_tile || t.is_some_and(|t| t.has_shapes),
                    class: if o.class.is_empty() {
                        t.map_or("", |t| &t.class)
                    } else {
                        &o.class
                    },
                };
                let Some(k) = class_of(&options.classes, &cell) else {
                    continue;
                };
                let tile_objects = if o.is_tile {
                    Some(t.map_or((&[][..], tile), |t| (&t.objects[..], t.size)))
                } else {
                    None
                };
                let Some(rings) =
                    shapes::object_rings(&o.obj, tile_objects, o.flips, options.max_deviation)
                else {
                    ignored_objects += 1;
                    continue;
                };
                let lattice = rings
                    .iter()
                    .map(|r| {
                        r.iter()
                            .map(|&(px, py)| {
                                shapes::to_lattice(px / tile.0 - x0 as f64, py / tile.1 - y0 as f64)
                            })
                            .collect::<Option<Vec<_>>>()
                    })
                    .collect::<Option<Vec<_>>>()
                    .ok_or_else(|| {
                        ReadError::Invalid(format!(
                            "object layer '{}': an object lies too far from the map",
                            layer.name
                        ))
                    })?;
                shaped.place(k, lattice);
            }
        }
        if ignored_objects > 0 {
            warnings.push(format!(
                "{ignored_objects} object{} without area (points, polylines, text) ignored in the object layers",
                if ignored_objects == 1 { "" } else { "s" }
            ));
        }
        ignored.sort_unstable();
        ignored.dedup();
        if !ignored.is_empty() {
            warnings.push(format!(
                "collision objects without area (points, polylines, text) are ignored, on {} tile{} (gid {})",
                ignored.len(),
                if ignored.len() == 1 { "" } else { "s" },
                ignored.iter().take(5).map(u32::to_string).collect::<Vec<_>>().join(", ")
            ));
        }
        let mut map = options.map_shaped(grids, shaped)?;
        map.origin = (x0, y0);
        map.tile_pixels = Some((self.tile_width, self.tile_height));
        Ok(Loaded {
            maps: vec![map],
            warnings,
            notes,
        })
    }
}
