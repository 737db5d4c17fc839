//! LDtk projects: IntGrid layers, one map per level, external `.ldtkl` level files.

use super::{
    check_rules, claim, class_of, quoted, select_layers, Cell, ClassSpec, InputFormat, Loaded,
    ReadError, ReadOptions, Resources, SolidRule,
};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct Project {
    defs: Defs,
    #[serde(default)]
    world_layout: Option<String>,
    #[serde(default)]
    levels: Vec<Level>,
    #[serde(default)]
    worlds: Vec<World>,
}

#[derive(Deserialize)]
struct Defs {
    #[serde(default)]
    layers: Vec<LayerDef>,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct LayerDef {
    identifier: String,
    #[serde(rename = "type")]
    kind: String,
    grid_size: u32,
    #[serde(default)]
    int_grid_values: Vec<IntGridValue>,
}

#[derive(Deserialize)]
struct IntGridValue {
    value: i64,
    #[serde(default)]
    identifier: Option<String>,
}

#[derive(Deserialize)]
struct World {
    #[serde(default)]
    levels: Vec<Level>,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct Level {
    identifier: String,
    #[serde(default)]
    world_x: i64,
    #[serde(default)]
    world_y: i64,
    #[serde(default)]
    px_wid: u64,
    #[serde(default)]
    px_hei: u64,
    #[serde(default)]
    external_rel_path: Option<String>,
    #[serde(default)]
    layer_instances: Option<Vec<LayerInstance>>,
}

#[derive(Deserialize)]
struct LayerInstance {
    #[serde(rename = "__identifier")]
    identifier: String,
    #[serde(rename = "__type")]
    kind: String,
    #[serde(rename = "__cWid")]
    c_wid: u64,
    #[serde(rename = "__cHei")]
    c_hei: u64,
    #[serde(rename = "__gridSize")]
    grid_size: u32,
    /// Kept as JSON text and read value by value (8 bytes a cell as a vector).
    #[serde(rename = "intGridCsv", default)]
    int_grid_csv: Option<Box<serde_json::value::RawValue>>,
}

/// Reads an LDtk project. Each level becomes one [`Map`](crate::Map), named by
/// its identifier, with its world position in tiles (in the linear layouts,
/// where LDtk writes -1, the levels are placed one after another); levels stored in
/// separate `.ldtkl` files are read relative to `source` through
/// `resources`. Cells come from the IntGrid layers [`ReadOptions::layers`]
/// names (default: those named like collision layers), and a value belongs to
/// the first class whose rule it matches ([`crate::SolidRule::Any`]: non-zero;
/// [`crate::SolidRule::Values`]: in the list). [`ReadOptions::level`] keeps one level.
///
/// # Errors
///
/// Malformed JSON (line and column), a layer or level that does not exist
/// (naming those that do), layers of different grid sizes, IntGrid data of
/// the wrong length, an external level that cannot be read, a level over `max_cells`.
///
/// # Examples
///
/// ```
/// use std::path::Path;
/// use tilepoly_formats::{input::read_ldtk, NoResources, ReadOptions};
/// let ldtk = br#"{"defs":{"layers":[{"identifier":"Walls","type":"IntGrid","gridSize":16}]},
///   "levels":[{"identifier":"Start","worldX":32,"worldY":0,"pxWid":48,"pxHei":16,
///     "layerInstances":[{"__identifier":"Walls","__type":"IntGrid","__cWid":3,"__cHei":1,
///       "__gridSize":16,"intGridCsv":[1,0,2]}]}]}"#;
/// let loaded = read_ldtk(Path::new("w.ldtk"), ldtk, &mut NoResources, &ReadOptions::default())?;
/// let level = &loaded.maps[0];
/// assert_eq!((level.name.as_str(), level.world), ("Start", (2.0, 0.0)));
/// assert_eq!(level.classes[0].grid.count_solid(), 2);
/// # Ok::<(), tilepoly_formats::ReadError>(())
/// ```
pub fn read_ldtk(
    source: &Path,
    bytes: &[u8],
    resources: &mut dyn Resources,
    options: &ReadOptions,
) -> Result<Loaded, ReadError> {
    check_rules(&options.classes, InputFormat::Ldtk)?;
    let bytes = super::strip_bom(bytes);
    let project: Project = serde_json::from_slice(bytes).map_err(ReadError::json)?;
    let intgrid: Vec<&LayerDef> = project
        .defs
        .layers
        .iter()
        .filter(|l| l.kind == "IntGrid")
        .collect();
    let mut notes = Vec::new();
    let others: Vec<&LayerDef> = (project.defs.layers.iter())
        .filter(|l| l.kind != "IntGrid")
        .collect();
    if intgrid.is_empty() {
        return Err(ReadError::Unsupported(format!(
            "the project has no IntGrid layer, and tilepoly reads only IntGrid layers (its layers: {})",
            quoted(others.iter().map(|l| l.identifier.as_str()))
        )));
    }
    let unread = if others.is_empty() {
        String::new()
    } else {
        format!(
            "layers {} (tilepoly reads only IntGrid layers)",
            quoted(others.iter().map(|l| l.identifier.as_str()))
        )
    };
    let pick = |wanted: &[String]| {
        select_layers(
            &intgrid,
            |l| (&l.identifier, ""),
            wanted,
            "IntGrid layer",
            &unread,
        )
    };
    let chosen = if !options.layers.is_empty() {
        pick(&options.layers)?
    } else {
        let (chosen, why) = match pick(&[]) {
            Ok(found) => (found, "named like collision"),
            Err(_) => (
                intgrid.clone(),
                "none is named like collision, so all of them",
            ),
        };
        notes.push(format!(
            "read IntGrid layer{} {} ({why}; choose with --layer)",
            if chosen.len() == 1 { "" } else { "s" },
            quoted(chosen.iter().map(|l| l.identifier.as_str()))
        ));
        chosen
    };
    if let Some(l) = chosen.iter().find(|l| l.grid_size == 0) {
        return Err(ReadError::Invalid(format!(
            "IntGrid layer '{}' has gridSize 0 (cells of 0 pixels)",
            l.identifier
        )));
    }
    let grid_size = chosen[0].grid_size;
    if let Some(other) = chosen.iter().find(|l| l.grid_size != grid_size) {
        return Err(ReadError::Invalid(format!(
            "IntGrid layers '{}' ({} px) and '{}' ({} px) have different grid sizes; trace them separately",
            chosen[0].identifier, grid_size, other.identifier, other.grid_size
        )));
    }
    // Value names (`--solid walls`) become the values the chosen layers give them.
    let named = ReadOptions {
        classes: (options.classes.iter())
            .map(|c| match &c.rule {
                SolidRule::Names(names) => values_of(names, &chosen).map(|v| ClassSpec {
                    rule: SolidRule::Values(v),
                    ..c.clone()
                }),
                _ => Ok(c.clone()),
            })
            .collect::<Result<_, _>>()?,
        ..options.clone()
    };
    let options = &named;

    // Linear layouts leave worldX/worldY at -1: the levels follow each other.
    let linear = match project.world_layout.as_deref() {
        Some("LinearHorizontal") => Some(true),
        Some("LinearVertical") => Some(false),
        _ => None,
    };
    let mut levels: Vec<Level> = project.levels;
    if let Some(horizontal) = linear {
        let mut at = 0;
        for l in &mut levels {
            (l.world_x, l.world_y) = if horizontal { (at, 0) } else { (0, at) };
            at += if horizontal { l.px_wid } else { l.px_hei } as i64;
        }
    }
    for w in project.worlds {
        levels.extend(w.levels);
    }
    if let Some(want) = &options.level {
        if !levels.iter().any(|l| &l.identifier == want) {
            return Err(ReadError::UnknownName {
                what: "level",
                name: want.clone(),
                available: quoted(levels.iter().map(|l| l.identifier.as_str())),
            });
        }
        levels.retain(|l| &l.identifier == want);
    }

    let dir = source.parent().unwrap_or(Path::new(""));
    let mut maps = Vec::with_capacity(levels.len());
    for level in levels {
        // The project's entry has the position (placed above for linear layouts).
        let (world_x, world_y) = (level.world_x, level.world_y);
        let level = match (&level.layer_instances, &level.external_rel_path) {
            (None, Some(rel)) => {
                let path = dir.join(rel);
                let what = "external level";
                let bytes = resources
                    .read(&path)
                    .map_err(|e| ReadError::resource(&path, what, e))?;
                serde_json::from_slice::<Level>(&bytes)
                    .map_err(|e| ReadError::resource(&path, what, ReadError::json(e)))?
            }
            _ => level,
        };
        let g = grid_size as u64;
        let (w, h) = (level.px_wid.div_ceil(g), level.px_hei.div_ceil(g));
        let mut grids = options.grids(w, h)?;
        let mut shaped = super::Shaped::default();
        let shapes = !options.shapes.is_empty();
        for inst in level.layer_instances.iter().flatten() {
            if inst.kind != "IntGrid" || !chosen.iter().any(|l| l.identifier == inst.identifier) {
                continue;
            }
            let context = |message: String| {
                ReadError::Invalid(format!(
                    "level '{}', layer '{}': {message}",
                    level.identifier, inst.identifier
                ))
            };
            if (inst.c_wid, inst.c_hei) != (w, h) || inst.grid_size != grid_size {
                return Err(context(format!(
                    "{} × {} cells of {} px, but the level is {w} × {h} cells of {grid_size} px",
                    inst.c_wid, inst.c_hei, inst.grid_size
                )));
            }
            let csv = inst.int_grid_csv.as_ref().map_or("[]", |r| r.get());
            let values = csv
                .trim()
                .strip_prefix('[')
                .and_then(|t| t.strip_suffix(']'))
                .ok_or_else(|| context("intGridCsv is not an array".into()))?;
            let mut count = 0u64;
            for (i, field) in values.split(',').enumerate() {
                let field = field.trim();
                if field.is_empty() && i == 0 {
                    continue; // an empty array
                }
                let v: i64 = field.parse().map_err(|_| {
                    context(format!(
                        "intGridCsv value {}: {} is not an integer",
                        i + 1,
                        super::shown(field)
                    ))
                })?;
                if count == w * h {
                    count += 1;
                    break;
                }
                if let Some(k) = class_of(&options.classes, &Cell::Value(v)) {
                    let (x, y) = ((count % w) as u32, (count / w) as u32);
                    if shapes {
                        let id = shaped.id(v as u64, || options.value_shape(v).map(|b| b.shape()));
                        shaped.note(&grids, k, x, y, id);
                    }
                    claim(&mut grids, k, x, y)?;
                }
                count += 1;
            }
            if count != w * h {
                return Err(context(format!(
                    "intGridCsv holds {} values, but the layer has {} cells",
                    if count > w * h {
                        format!("more than {}", w * h)
                    } else {
                        count.to_string()
                    },
                    w * h
                )));
            }
        }
        let mut map = options.map_shaped(grids, shaped)?;
        map.name = level.identifier;
        map.world = (
            world_x as f64 / grid_size as f64,
            world_y as f64 / grid_size as f64,
        );
        map.tile_pixels = Some((grid_size, grid_size));
        maps.push(map);
    }
    Ok(Loaded {
        maps,
        warnings: Vec::new(),
        notes,
    })
}

/// The values `names` stand for in the layers' definitions (a name may
/// stand for a value in several layers).
fn values_of(names: &[String], layers: &[&LayerDef]) -> Result<Vec<i64>, ReadError> {
    let mut out = Vec::new();
    for name in names {
        let found: Vec<i64> = (layers.iter())
            .flat_map(|l| &l.int_grid_values)
            .filter(|v| v.identifier.as_deref() == Some(name.as_str()))
            .map(|v| v.value)
            .collect();
        if found.is_empty() {
            let mut known: Vec<&str> = (layers.iter())
                .flat_map(|l| &l.int_grid_values)
                .filter_map(|v| v.identifier.as_deref())
                .collect();
            known.sort_unstable();
            known.dedup();
            return Err(ReadError::UnknownName {
                what: "IntGrid value",
                name: name.clone(),
                available: quoted(known),
            });
        }
        out.extend(found);
    }
    Ok(out)
}
