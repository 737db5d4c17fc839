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

mod adapt;
mod scan;

pub(crate) use adapt::adapt;

use super::{check_orthogonal, TileInfo, TileLayer, TileMap, TilesetInfo};
use crate::input::{Loaded, Position, ReadError, ReadOptions, Resources};
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;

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
    let text = std::str::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        at: Position::of(bytes, e.valid_up_to()),
    })?;
    let scan = scan::scan(text, options)?;
    check_orthogonal(&scan.orientation)?;
    let reader = Reader {
        source: source.to_path_buf(),
        bytes,
        resources,
        unknown_embedded: Vec::new(),
        unknown_external: Vec::new(),
        json_tilesets: Vec::new(),
        reads: Vec::new(),
    };
    let mut loader = tiled::Loader::with_reader(reader);
    let dir = source.parent().unwrap_or(Path::new(""));
    let tilesets: Vec<PathBuf> = scan
        .external
        .iter()
        .flatten()
        .map(|s| dir.join(s))
        .collect();
    let map = loader
        .load_tmx_map(source)
        .map_err(|e| match tiled_error(e, source) {
            // A tileset whose name does not say so (`source="/dev/zero"`).
            ReadError::Resource { path, source, .. }
                if tilesets.iter().any(|t| t.display().to_string() == path) =>
            {
                ReadError::Resource {
                    path,
                    what: "external tileset",
                    source,
                }
            }
            other => other,
        })?;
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
        .map(|(i, (ts, &firstgid))| {
            if let Some((_, info)) = reader.json_tilesets.iter().find(|(p, _)| *p == ts.source) {
                return TilesetInfo {
                    firstgid,
                    ..info.clone()
                };
            }
            let unknown_size = if scan.external[i].is_some() {
                reader.unknown_external.contains(&ts.source)
            } else {
                reader.unknown_embedded.contains(&i)
            };
            tileset_info(ts, firstgid, unknown_size)
        })
        .collect();

    // The crate's tile layers, in document order, matched with the scan's.
    let mut crate_layers = Vec::new();
    let mut object_layers = Vec::new();
    let firstgids: &[u32] = &scan.firstgids;
    collect(
        map.layers(),
        (0.0, 0.0),
        firstgids,
        &map,
        &mut crate_layers,
        &mut object_layers,
    );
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
        width: map.width,
        height: map.height,
        tile_width: map.tile_width,
        tile_height: map.tile_height,
        infinite: map.infinite(),
        tilesets,
        layers,
        object_layers,
    }
    .to_loaded(options)
}

/// Tile layers at any depth, in document order: name and class; and the
/// object layers, with their object counts.
/// Offsets (pixels) of the groups around a layer add up.
fn collect<'m>(
    layers: impl Iterator<Item = tiled::Layer<'m>>,
    offset: (f64, f64),
    firstgids: &[u32],
    map: &tiled::Map,
    out: &mut Vec<(String, String)>,
    objects: &mut Vec<super::ObjectLayer>,
) {
    for layer in layers {
        let (name, class) = (layer.name.clone(), layer.user_type.clone());
        let offset = (
            offset.0 + layer.offset_x as f64,
            offset.1 + layer.offset_y as f64,
        );
        match layer.layer_type() {
            tiled::LayerType::Tiles(_) => out.push((name, class)),
            tiled::LayerType::Objects(o) => objects.push(super::ObjectLayer {
                name,
                class,
                objects: o
                    .object_data()
                    .iter()
                    .map(|d| map_object(d, offset, firstgids, map))
                    .collect(),
            }),
            tiled::LayerType::Group(g) => collect(g.layers(), offset, firstgids, map, out, objects),
            _ => {}
        }
    }
}

/// One object of an object layer, its tile resolved (a template's own
/// tileset included).
fn map_object(
    d: &tiled::ObjectData,
    offset: (f64, f64),
    firstgids: &[u32],
    map: &tiled::Map,
) -> super::MapObject {
    let mut obj = super::shapes::Obj::of_tiled(d);
    obj.x += offset.0;
    obj.y += offset.1;
    let properties = d
        .properties
        .iter()
        .filter_map(|(k, v)| property_text(v).map(|v| (k.clone(), v)))
        .collect();
    let (mut gid, mut flips, mut tile, mut is_tile) = (0, (false, false, false), None, false);
    if let Some(t) = d.tile_data() {
        is_tile = true;
        flips = (t.flip_h, t.flip_v, t.flip_d);
        let ts = match t.tileset_location() {
            tiled::TilesetLocation::Map(i) => {
                gid = firstgids.get(*i).map_or(0, |f| f + t.id());
                map.tilesets().get(*i).cloned()
            }
            tiled::TilesetLocation::Template(ts) => Some(ts.clone()),
        };
        tile = ts.as_deref().map(|ts| match ts.get_tile(t.id()) {
            Some(tl) => tile_info(&tl, ts),
            None => TileInfo {
                size: (ts.tile_width as f64, ts.tile_height as f64),
                ..Default::default()
            },
        });
    }
    super::MapObject {
        obj,
        gid,
        flips,
        is_tile,
        tile,
        class: d.user_type.clone(),
        properties,
    }
}

/// What a tileset says of one of its tiles.
fn tile_info(tile: &tiled::TileData, ts: &tiled::Tileset) -> TileInfo {
    let properties = tile
        .properties
        .iter()
        .filter_map(|(k, v)| property_text(v).map(|v| (k.clone(), v)))
        .collect();
    let objects: Vec<super::shapes::Obj> = tile
        .collision
        .as_ref()
        .map(|c| {
            c.object_data()
                .iter()
                .map(super::shapes::Obj::of_tiled)
                .collect()
        })
        .unwrap_or_default();
    let size = match &tile.image {
        Some(i) => (i.width as f64, i.height as f64),
        None => (ts.tile_width as f64, ts.tile_height as f64),
    };
    TileInfo {
        properties,
        has_shapes: !objects.is_empty(),
        class: tile.user_type.clone(),
        objects,
        size,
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

/// What the crate says of a tileset, as [`TilesetInfo`]: the one route from
/// a `tiled::Tileset` (embedded or external, from a `.tmx` or a `.tmj`).
pub(crate) fn tileset_info(ts: &tiled::Tileset, firstgid: u32, unknown_size: bool) -> TilesetInfo {
    TilesetInfo {
        firstgid,
        name: ts.name.clone(),
        tilecount: ts.tilecount,
        tile_size: (ts.tile_width as f64, ts.tile_height as f64),
        collection: ts.image.is_none(),
        unknown_size,
        tiles: ts
            .tiles()
            .map(|(id, tile)| (id, tile_info(&tile, ts)))
            .collect(),
    }
}

/// An external `.tsx` tileset read by the crate on its own. The files it
/// refers to (templates of its tiles' objects) are not read: they fail as
/// [`ReadError::Resource`].
pub(crate) fn tsx_tileset(path: &Path, bytes: Vec<u8>) -> Result<tiled::Tileset, ReadError> {
    struct One(PathBuf, Vec<u8>);
    impl tiled::ResourceReader for One {
        type Resource = Cursor<Vec<u8>>;
        type Error = std::io::Error;
        fn read_from(&mut self, path: &Path) -> std::io::Result<Self::Resource> {
            if path != self.0 || self.1.is_empty() {
                return Err(std::io::Error::other("not read here"));
            }
            Ok(Cursor::new(std::mem::take(&mut self.1)))
        }
    }
    tiled::Loader::with_reader(One(path.to_path_buf(), bytes))
        .load_tsx_tileset(path)
        .map_err(|e| tiled_error(e, Path::new("")))
}

/// The crate's error; `source` is the file it was asked to load, whose own
/// problems are not "a file the map refers to".
fn tiled_error(e: tiled::Error, source: &Path) -> ReadError {
    match e {
        tiled::Error::ResourceLoadingError { path, err } if path == source => {
            ReadError::Invalid(err.to_string())
        }
        tiled::Error::ResourceLoadingError { path, err } => ReadError::Resource {
            path: path.display().to_string(),
            what: match path.extension().and_then(|e| e.to_str()) {
                Some("tsx" | "tsj") => "external tileset",
                Some("tx" | "tj") => "template",
                _ => "a file the map refers to",
            },
            source: Arc::from(err),
        },
        other => ReadError::Tiled {
            source: Arc::new(other),
        },
    }
}

/// The `tiled` crate's view of our [`Resources`]: the map itself from memory,
/// everything else through `resources`, checked and adapted first.
struct Reader<'a> {
    source: PathBuf,
    bytes: &'a [u8],
    resources: &'a mut dyn Resources,
    /// Embedded tilesets (file-order indices) and external ones (paths) of unknown size.
    unknown_embedded: Vec<usize>,
    unknown_external: Vec<PathBuf>,
    /// External JSON tilesets (`.tsj`), read here: the crate gets a stub.
    json_tilesets: Vec<(PathBuf, TilesetInfo)>,
    /// How often each file was read: the crate caches what it has loaded,
    /// so a file read again and again is one that refers back to itself.
    reads: Vec<(PathBuf, u32)>,
}

/// The most times one referenced file is read while loading a map.
const MAX_READS: u32 = 8;

impl Reader<'_> {
    /// A referenced file's bytes for the crate, or why not (an error naming
    /// nothing: the crate adds the path).
    fn referenced(&mut self, path: &Path) -> Result<Vec<u8>, String> {
        let key = crate::input::resources::normalize(path);
        let count = match self.reads.iter_mut().find(|(p, _)| *p == key) {
            Some((_, n)) => n,
            None => {
                self.reads.push((key, 0));
                &mut self.reads.last_mut().expect("just pushed").1
            }
        };
        *count += 1;
        if *count > MAX_READS {
            return Err(
                "it refers back to itself (through its templates or tilesets): a cycle".into(),
            );
        }
        let bytes = self.resources.read(path).map_err(|e| e.to_string())?;
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext.eq_ignore_ascii_case("tsj") || ext.eq_ignore_ascii_case("json") {
            let info = super::tmj::json_tileset(&bytes).map_err(|e| e.to_string())?;
            let stub = format!(
                r#"<tileset name="" tilewidth="1" tileheight="1" tilecount="{}" columns="0"/>"#,
                info.tilecount
            );
            self.json_tilesets.push((path.to_path_buf(), info));
            return Ok(stub.into_bytes());
        }
        let patched = adapt(bytes)?;
        if ext.eq_ignore_ascii_case("tsx") {
            // Parsed alone first, so that its own errors name it (the crate's do not).
            if let Err(e) = tsx_tileset(path, patched.bytes.clone()) {
                if !matches!(e, ReadError::Resource { .. }) {
                    return Err(e.to_string());
                }
            }
        }
        if !patched.unknown.is_empty() {
            self.unknown_external.push(path.to_path_buf());
        }
        Ok(patched.bytes)
    }
}

impl tiled::ResourceReader for Reader<'_> {
    type Resource = Cursor<Vec<u8>>;
    type Error = std::io::Error;

    fn read_from(&mut self, path: &Path) -> std::io::Result<Self::Resource> {
        if path == self.source {
            let patched = adapt(self.bytes.to_vec()).map_err(std::io::Error::other)?;
            self.unknown_embedded = patched.unknown;
            return Ok(Cursor::new(patched.bytes));
        }
        let bytes = self.referenced(path).map_err(std::io::Error::other)?;
        Ok(Cursor::new(bytes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoResources;

    fn read(xml: &str) -> Result<Loaded, ReadError> {
        let options = ReadOptions::default().with_layers(["*"]);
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
            include_bytes!("../../../../../../fuzz/seeds/tmx_reader/regression-crate-lookup.tmx");
        let tsx = include_bytes!("../../../../../../testdata/maps/rs-tiled/assets/tilesheet.tsx");
        let mut files: std::collections::HashMap<PathBuf, Vec<u8>> = Default::default();
        files.insert("tilesheet.tsx".into(), tsx.to_vec());
        let options = ReadOptions::default().with_layers(["*"]);
        let loaded = read_tmx(Path::new("m.tmx"), map, &mut files, &options).unwrap();
        assert_eq!((loaded.maps[0].width, loaded.maps[0].height), (6, 4));
        let nested = include_bytes!(
            "../../../../../../fuzz/seeds/tmx_reader/regression-data-outside-layer.tmx"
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
            .with_layers(["*"])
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
