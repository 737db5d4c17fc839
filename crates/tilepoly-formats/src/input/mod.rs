//! Readers: bytes in, a [`Map`] out. They never touch the file system, so tests
//! and fuzzers feed them directly; the CLI adds the file name to errors.

mod csv;
#[cfg(feature = "png")]
mod image;
#[cfg(feature = "ldtk")]
mod ldtk;
mod text;
#[cfg(feature = "tiled")]
pub(crate) mod tiled;

pub use csv::read_csv;
#[cfg(feature = "png")]
pub use image::read_png;
#[cfg(feature = "ldtk")]
pub use ldtk::read_ldtk;
pub use text::read_text;
#[cfg(feature = "tiled")]
pub use tiled::{read_tmj, read_tmx};

use std::collections::HashMap;
use std::fmt;
use std::io;
use std::path::{Component, Path, PathBuf};
use tilepoly::{Grid, GridError};

/// A map read from a file (one level of an LDtk project): its size, where it
/// lies, and per collision class a grid.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Map {
    /// The level's identifier (LDtk); empty for single-map formats.
    pub name: String,
    /// Width in cells.
    pub width: u32,
    /// Height in cells.
    pub height: u32,
    /// Tile coordinates of cell (0, 0) in the map's own frame: non-zero for
    /// infinite Tiled maps whose chunks start left of or above tile (0, 0).
    /// Writers add it to every point, so geometry lands where the tiles are.
    pub origin: (i64, i64),
    /// Where the level sits in its world, in tiles (LDtk's worldX/worldY
    /// divided by the grid size); (0, 0) elsewhere. Written, not applied.
    pub world: (f64, f64),
    /// The size of one cell in the file's pixels, when the file says (Tiled, LDtk).
    pub tile_pixels: Option<(u32, u32)>,
    /// The classes, each traced separately, in output order.
    pub classes: Vec<MapClass>,
}

/// One collision class of a [`Map`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct MapClass {
    /// The class name written to the output (`solid` unless chosen).
    pub name: String,
    /// Its cells.
    pub grid: Grid,
}

impl Map {
    /// A map of one class called `solid`.
    pub fn solid(grid: Grid) -> Map {
        Map::new(vec![MapClass {
            name: "solid".into(),
            grid,
        }])
        .expect("one class")
    }

    /// A map of these classes (all the same size), at the origin, unnamed;
    /// `None` if there is no class or the sizes differ.
    pub fn new(classes: Vec<MapClass>) -> Option<Map> {
        let first = classes.first()?;
        let (width, height) = (first.grid.width(), first.grid.height());
        if classes
            .iter()
            .any(|c| (c.grid.width(), c.grid.height()) != (width, height))
        {
            return None;
        }
        Some(Map {
            name: String::new(),
            width,
            height,
            origin: (0, 0),
            world: (0.0, 0.0),
            tile_pixels: None,
            classes,
        })
    }
}

/// What a reader returns: the maps (several for an LDtk project, one
/// otherwise) and warnings worth showing the user.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Loaded {
    /// The maps, in file order.
    pub maps: Vec<Map>,
    /// Things that are allowed but probably not what was meant, such as a
    /// property that no tile has.
    pub warnings: Vec<String>,
}

impl Loaded {
    /// One map, no warnings.
    pub fn one(map: Map) -> Loaded {
        Loaded {
            maps: vec![map],
            warnings: Vec::new(),
        }
    }
}

/// Which cells are solid (`--solid`, and the rule of each `--class`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum SolidRule {
    /// The format's default: `#` (text), any non-zero value (CSV, LDtk
    /// IntGrid), any non-empty tile (Tiled), alpha ≥ 128 (images).
    #[default]
    Any,
    /// These values: CSV values, LDtk IntGrid values, Tiled global tile ids.
    Values(Vec<i64>),
    /// Tiled: these global tile ids, as stored in the layer data (flip flags masked).
    Gids(Vec<u32>),
    /// Tiled: tiles whose tileset gives them this property, equal to `value`
    /// (`None`: a boolean `true`).
    Property {
        /// Property name.
        name: String,
        /// Its expected value, compared as text; `None` means `true`.
        value: Option<String>,
    },
    /// Tiled: tiles with collision shapes in their tileset (the whole cell counts).
    Shapes,
    /// Tiled: tiles whose class (Tiled's tile "Class", formerly "Type") is this.
    TileClass(String),
    /// Images: alpha at least this.
    Alpha(u8),
    /// Images: exactly this colour (red, green, blue), alpha not zero.
    Color([u8; 3]),
}

impl SolidRule {
    /// Parses a rule: `any`; a list `1,3` (or `values:1,3`); `gids:2,3`;
    /// `property:NAME` or `property:NAME=VALUE`; `shapes`; `class:NAME`;
    /// `alpha:N`; `color:#rrggbb`.
    ///
    /// # Errors
    ///
    /// A message saying what is wrong and what is expected.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly_formats::SolidRule;
    /// assert_eq!(SolidRule::parse("1, 3").unwrap(), SolidRule::Values(vec![1, 3]));
    /// assert_eq!(SolidRule::parse("gids:2,3").unwrap(), SolidRule::Gids(vec![2, 3]));
    /// assert_eq!(SolidRule::parse("color:#ff0080").unwrap(), SolidRule::Color([255, 0, 128]));
    /// assert!(SolidRule::parse("1,x").is_err());
    /// ```
    pub fn parse(spec: &str) -> Result<SolidRule, String> {
        let spec = spec.trim();
        let list = |s: &str| -> Result<Vec<i64>, String> {
            s.split(',')
                .map(|v| {
                    let v = v.trim();
                    v.parse::<i64>().map_err(|_| {
                        format!("'{v}' is not an integer (expected a list such as 1,3)")
                    })
                })
                .collect()
        };
        let (kind, arg) = match spec.split_once(':') {
            Some((k, a)) => (k.trim().to_ascii_lowercase(), Some(a.trim())),
            None => (spec.to_ascii_lowercase(), None),
        };
        match (kind.as_str(), arg) {
            ("any" | "nonempty" | "non-empty", None) => Ok(SolidRule::Any),
            ("shapes", None) => Ok(SolidRule::Shapes),
            ("values", Some(a)) => list(a).map(SolidRule::Values),
            ("gids", Some(a)) => list(a)?
                .into_iter()
                .map(|g| {
                    u32::try_from(g)
                        .ok()
                        .filter(|&g| g > 0 && g < 1 << 29)
                        .ok_or_else(|| format!("'{g}' is not a global tile id (1 to 2^29 - 1)"))
                })
                .collect::<Result<_, _>>()
                .map(SolidRule::Gids),
            ("property", Some(a)) if !a.is_empty() => Ok(match a.split_once('=') {
                Some((n, v)) => SolidRule::Property {
                    name: n.trim().to_string(),
                    value: Some(v.trim().to_string()),
                },
                None => SolidRule::Property {
                    name: a.to_string(),
                    value: None,
                },
            }),
            ("class", Some(a)) if !a.is_empty() => Ok(SolidRule::TileClass(a.to_string())),
            ("alpha", Some(a)) => a
                .parse::<u8>()
                .map(SolidRule::Alpha)
                .map_err(|_| format!("'{a}' is not an alpha threshold (0 to 255)")),
            ("color" | "colour", Some(a)) => parse_color(a).map(SolidRule::Color),
            _ if arg.is_none() && spec.starts_with(|c: char| c.is_ascii_digit() || c == '-') => {
                list(spec).map(SolidRule::Values)
            }
            _ => Err(format!(
                "'{spec}' is not a rule (expected any, 1,3, gids:2,3, property:NAME[=VALUE], shapes, class:NAME, alpha:N or color:#rrggbb)"
            )),
        }
    }

    /// The rule as written on the command line.
    pub fn describe(&self) -> String {
        let join = |v: &mut dyn Iterator<Item = String>| v.collect::<Vec<_>>().join(",");
        match self {
            SolidRule::Any => "any".into(),
            SolidRule::Values(v) => join(&mut v.iter().map(i64::to_string)),
            SolidRule::Gids(v) => format!("gids:{}", join(&mut v.iter().map(u32::to_string))),
            SolidRule::Property { name, value: None } => format!("property:{name}"),
            SolidRule::Property {
                name,
                value: Some(v),
            } => format!("property:{name}={v}"),
            SolidRule::Shapes => "shapes".into(),
            SolidRule::TileClass(c) => format!("class:{c}"),
            SolidRule::Alpha(a) => format!("alpha:{a}"),
            SolidRule::Color([r, g, b]) => format!("color:#{r:02x}{g:02x}{b:02x}"),
        }
    }

    /// For the value readers (CSV, LDtk): whether `value` is solid, or an
    /// error if this rule does not apply to `format`.
    pub(crate) fn value_matcher(
        &self,
        format: InputFormat,
    ) -> Result<Box<dyn Fn(i64) -> bool + '_>, ReadError> {
        match self {
            SolidRule::Any => Ok(Box::new(|v| v != 0)),
            SolidRule::Values(list) => Ok(Box::new(move |v| list.contains(&v))),
            _ => Err(self.not_for(format)),
        }
    }

    pub(crate) fn not_for(&self, format: InputFormat) -> ReadError {
        let expected = match format {
            InputFormat::Text => "a text grid has only '#' cells: no rule applies",
            InputFormat::Csv | InputFormat::Ldtk => "expected any or a list of values such as 1,3",
            InputFormat::Tiled | InputFormat::TiledJson => {
                "expected any, gids:2,3, property:NAME[=VALUE], shapes or class:NAME"
            }
            InputFormat::Png => "expected any, alpha:N or color:#rrggbb",
        };
        ReadError::Rule {
            rule: self.describe(),
            format,
            expected,
        }
    }
}

fn parse_color(s: &str) -> Result<[u8; 3], String> {
    let hex = s.strip_prefix('#').unwrap_or(s);
    let bad = || format!("'{s}' is not a colour (expected #rrggbb)");
    if hex.len() != 6 || !hex.is_ascii() {
        return Err(bad());
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
    Ok([byte(0)?, byte(2)?, byte(4)?])
}

/// A collision class to read: its name and the rule for its cells. A cell
/// belongs to the first class whose rule it matches.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct ClassSpec {
    /// Name written to the output.
    pub name: String,
    /// Which cells.
    pub rule: SolidRule,
}

impl ClassSpec {
    /// A class.
    pub fn new(name: impl Into<String>, rule: SolidRule) -> ClassSpec {
        ClassSpec {
            name: name.into(),
            rule,
        }
    }

    /// Parses `NAME=RULE` (`--class`).
    ///
    /// # Errors
    ///
    /// A message if there is no `=`, the name is empty, or the rule does not parse.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly_formats::{ClassSpec, SolidRule};
    /// let c = ClassSpec::parse("oneway=gids:12,13").unwrap();
    /// assert_eq!((c.name.as_str(), c.rule), ("oneway", SolidRule::Gids(vec![12, 13])));
    /// ```
    pub fn parse(s: &str) -> Result<ClassSpec, String> {
        let (name, rule) = s
            .split_once('=')
            .ok_or_else(|| format!("'{s}' is not NAME=RULE (e.g. solid=property:collides)"))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("'{s}': the class name is empty"));
        }
        Ok(ClassSpec::new(name, SolidRule::parse(rule)?))
    }
}

/// Options shared by the readers.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct ReadOptions {
    /// The classes to read, in output order. Default: one class `solid`
    /// with [`SolidRule::Any`].
    pub classes: Vec<ClassSpec>,
    /// Tiled and LDtk: the layers to read (a name matches at any group
    /// depth; the solid set is the union). Empty: every tile layer whose name
    /// or class contains collision, collide, wall or solid (any case).
    pub layers: Vec<String>,
    /// LDtk: read only the level with this identifier.
    pub level: Option<String>,
    /// Refuse maps with more cells than this, before allocating them.
    /// Default: 2^30 (also the core's [`Grid::MAX_CELLS`]).
    pub max_cells: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            classes: vec![ClassSpec::new("solid", SolidRule::Any)],
            layers: Vec::new(),
            level: None,
            max_cells: Grid::MAX_CELLS,
        }
    }
}

impl ReadOptions {
    /// One class `solid` with this rule.
    pub fn with_solid(mut self, rule: SolidRule) -> Self {
        self.classes = vec![ClassSpec::new("solid", rule)];
        self
    }

    /// Sets [`ReadOptions::classes`].
    pub fn with_classes(mut self, classes: Vec<ClassSpec>) -> Self {
        self.classes = classes;
        self
    }

    /// Sets [`ReadOptions::layers`].
    pub fn with_layers(mut self, layers: Vec<String>) -> Self {
        self.layers = layers;
        self
    }

    /// Sets [`ReadOptions::level`].
    pub fn with_level(mut self, level: Option<String>) -> Self {
        self.level = level;
        self
    }

    /// Sets [`ReadOptions::max_cells`].
    pub fn with_max_cells(mut self, max_cells: u64) -> Self {
        self.max_cells = max_cells;
        self
    }

    pub(crate) fn check_size(&self, width: u64, height: u64) -> Result<(), ReadError> {
        let cells = width.saturating_mul(height);
        if cells > self.max_cells {
            return Err(ReadError::TooLarge {
                width,
                height,
                max_cells: self.max_cells,
            });
        }
        Grid::check_size(width, height).map_err(ReadError::Grid)
    }

    /// Empty grids, one per class, after checking the size.
    pub(crate) fn grids(&self, width: u64, height: u64) -> Result<Vec<Grid>, ReadError> {
        self.check_classes()?;
        self.check_size(width, height)?;
        self.classes
            .iter()
            .map(|_| Grid::new(width as u32, height as u32).map_err(ReadError::Grid))
            .collect()
    }

    /// The classes with these grids, as a map.
    pub(crate) fn map(&self, grids: Vec<Grid>) -> Map {
        let classes: Vec<MapClass> = self
            .classes
            .iter()
            .zip(grids)
            .map(|(c, grid)| MapClass {
                name: c.name.clone(),
                grid,
            })
            .collect();
        Map::new(classes).expect("at least one class, all the same size")
    }

    /// Refuses an empty class list or a repeated class name (checked by
    /// [`ReadOptions::grids`], which every reader goes through).
    fn check_classes(&self) -> Result<(), ReadError> {
        if self.classes.is_empty() {
            return Err(ReadError::Invalid("no class to read".into()));
        }
        for (i, c) in self.classes.iter().enumerate() {
            if self.classes[..i].iter().any(|d| d.name == c.name) {
                return Err(ReadError::Invalid(format!(
                    "class '{}' is given twice",
                    c.name
                )));
            }
        }
        Ok(())
    }
}

/// Where readers find the files a map refers to (Tiled's external
/// tilesets, LDtk's external levels). Paths come joined to the map's folder.
pub trait Resources {
    /// The bytes of `path`.
    ///
    /// # Errors
    ///
    /// Why it cannot be read.
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>>;
}

/// Reads resources from the file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct FsResources;

impl Resources for FsResources {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }
}

/// No resources: every lookup fails with "not found".
#[derive(Clone, Copy, Debug, Default)]
pub struct NoResources;

impl Resources for NoResources {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        Err(io::Error::new(
            io::ErrorKind::NotFound,
            format!("{}: no such resource", path.display()),
        ))
    }
}

/// In-memory resources (tests, fuzzers): paths are compared after removing
/// `.` and resolving `..` lexically.
impl Resources for HashMap<PathBuf, Vec<u8>> {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        let want = normalize(path);
        self.iter()
            .find(|(k, _)| normalize(k) == want)
            .map(|(_, v)| v.clone())
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file"))
    }
}

/// `path` with `.` removed and `..` applied lexically.
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// The input formats, chosen by file extension or `--input-format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum InputFormat {
    /// Text grid: `#` solid, `.` empty, one row per line.
    Text,
    /// Comma-separated integers, one row per line.
    Csv,
    /// Tiled's XML map (`.tmx`), through the `tiled` crate.
    Tiled,
    /// Tiled's JSON map (`.tmj`, `.json`).
    TiledJson,
    /// An LDtk project (`.ldtk`).
    Ldtk,
    /// A PNG image: one pixel per cell.
    Png,
}

impl InputFormat {
    /// The format of a file extension (`txt`, `csv`, `tmx`, `tmj`, `ldtk`,
    /// `png`), case-insensitive. `json` is not guessed: Tiled and others use it.
    pub fn from_extension(ext: &str) -> Option<InputFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "txt" => Some(InputFormat::Text),
            "csv" => Some(InputFormat::Csv),
            "tmx" => Some(InputFormat::Tiled),
            "tmj" => Some(InputFormat::TiledJson),
            "ldtk" => Some(InputFormat::Ldtk),
            "png" => Some(InputFormat::Png),
            _ => None,
        }
    }

    /// Reads `bytes` in this format. `source` is the file's path: Tiled and
    /// LDtk resolve the files they refer to relative to it, through `resources`.
    ///
    /// # Errors
    ///
    /// As the format's reader; [`ReadError::NotBuilt`] for a format whose
    /// cargo feature is off.
    pub fn read(
        self,
        source: &Path,
        bytes: &[u8],
        resources: &mut dyn Resources,
        options: &ReadOptions,
    ) -> Result<Loaded, ReadError> {
        let _ = (source, &resources); // unused when the map formats are not built
        match self {
            InputFormat::Text => read_text(bytes, options).map(Loaded::one),
            InputFormat::Csv => read_csv(bytes, options).map(Loaded::one),
            #[cfg(feature = "tiled")]
            InputFormat::Tiled => read_tmx(source, bytes, resources, options),
            #[cfg(feature = "tiled")]
            InputFormat::TiledJson => read_tmj(source, bytes, resources, options),
            #[cfg(feature = "ldtk")]
            InputFormat::Ldtk => read_ldtk(source, bytes, resources, options),
            #[cfg(feature = "png")]
            InputFormat::Png => read_png(bytes, options).map(Loaded::one),
            #[allow(unreachable_patterns)]
            other => Err(ReadError::NotBuilt(other)),
        }
    }
}

/// Why a map could not be read. Line and column numbers start at 1; columns count characters.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// A character that is neither `#` nor `.` in a text grid.
    #[error(
        "{line}:{column}: unexpected character {found:?} (a text grid holds only '#' and '.')"
    )]
    BadChar {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The character.
        found: char,
    },
    /// A row whose length differs from the first row's.
    #[error("{line}:{column}: row has {found} cells, but the first row has {expected}")]
    Ragged {
        /// Line.
        line: usize,
        /// Column where the row ends or exceeds the expected width.
        column: usize,
        /// Cells in the first row.
        expected: usize,
        /// Cells in this row.
        found: usize,
    },
    /// A CSV field that is not an integer.
    #[error("{line}:{column}: '{field}' is not an integer")]
    NotAnInteger {
        /// Line.
        line: usize,
        /// Column of the field's first character.
        column: usize,
        /// The field, trimmed.
        field: String,
    },
    /// Not UTF-8 text.
    #[error("{line}:{column}: not UTF-8 text")]
    NotUtf8 {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
    },
    /// More cells than `max_cells`.
    #[error(
        "the map is {width} × {height} cells, more than the limit of {max_cells} (see --max-cells)"
    )]
    TooLarge {
        /// Declared width.
        width: u64,
        /// Declared height.
        height: u64,
        /// The limit.
        max_cells: u64,
    },
    /// The core refused the size.
    #[error("{0}")]
    Grid(GridError),
    /// Malformed XML or JSON, or a structure the format does not allow.
    #[error("{0}")]
    Syntax(String),
    /// Layer data that cannot be decoded (bad base64, corrupt or truncated
    /// compression, an unknown encoding, too few tiles).
    #[error("layer '{layer}': {message}")]
    LayerData {
        /// The layer's name.
        layer: String,
        /// What is wrong.
        message: String,
    },
    /// A tile id that no tileset holds.
    #[error("layer '{layer}': tile ({x}, {y}) has global tile id {gid}, which no tileset holds ({tilesets})")]
    UnknownGid {
        /// The layer's name.
        layer: String,
        /// Tile x.
        x: i64,
        /// Tile y.
        y: i64,
        /// The id, flip flags masked.
        gid: u32,
        /// The tilesets' id ranges.
        tilesets: String,
    },
    /// A file the map refers to that cannot be read.
    #[error("{path}: cannot read {what}: {message}")]
    Resource {
        /// Its path, joined to the map's folder.
        path: String,
        /// What it is (external tileset, external level).
        what: &'static str,
        /// Why.
        message: String,
    },
    /// A layer, level or other name that does not exist, with the ones that do.
    #[error("no {what} named '{name}' (there are: {available})")]
    UnknownName {
        /// What was looked for (layer, level).
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names there are, quoted and comma-separated.
        available: String,
    },
    /// No `--layer` given and no layer looks like a collision layer.
    #[error("no {what} is named like a collision layer (collision, collide, wall, solid); choose with --layer from: {available}")]
    NoCollisionLayer {
        /// tile layer (Tiled), IntGrid layer (LDtk).
        what: &'static str,
        /// The layers there are.
        available: String,
    },
    /// A map kind tilepoly does not trace (isometric, hexagonal, …).
    #[error("{0}")]
    Unsupported(String),
    /// A rule that does not apply to the format.
    #[error("--solid/--class rule '{rule}' does not apply to {format} input ({expected})")]
    Rule {
        /// The rule.
        rule: String,
        /// The format.
        format: InputFormat,
        /// What is expected instead.
        expected: &'static str,
    },
    /// Not an image, or a corrupt one.
    #[error("not a readable PNG image: {0}")]
    Image(String),
    /// Any other inconsistency, described.
    #[error("{0}")]
    Invalid(String),
    /// The format's cargo feature was not built in.
    #[error("{0} input is not built into this tilepoly (cargo feature off)")]
    NotBuilt(InputFormat),
}

#[cfg(any(feature = "tiled", feature = "ldtk"))]
/// Names quoted and joined for an error message (`'a', 'b'`), or `none`.
pub(crate) fn quoted<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let v: Vec<String> = names.into_iter().map(|n| format!("'{n}'")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// A serde_json error as `line:column: cause`.
#[cfg(any(feature = "tiled", feature = "ldtk"))]
pub(crate) fn json_error(what: &str, e: &serde_json::Error) -> ReadError {
    let msg = e.to_string();
    // serde_json ends its message with " at line L column C".
    let cause = msg.split(" at line ").next().unwrap_or(&msg);
    let kind = if e.is_syntax() || e.is_eof() {
        "malformed JSON: "
    } else {
        ""
    };
    ReadError::Syntax(format!("{}:{}: {what}{kind}{cause}", e.line(), e.column()))
}

#[cfg(any(feature = "tiled", feature = "ldtk"))]
/// The layers `wanted` names, in that order and each once (a name matches
/// every layer of that name; `*` matches all). With none wanted, the layers
/// whose name or class looks like a collision layer. `label` gives a layer's
/// name and class; `what` says what a layer is, for the errors, which list
/// the names there are.
pub(crate) fn select_layers<'a, T>(
    layers: &[&'a T],
    label: impl Fn(&T) -> (&str, &str),
    wanted: &[String],
    what: &'static str,
) -> Result<Vec<&'a T>, ReadError> {
    let available = || quoted(layers.iter().map(|l| label(l).0));
    if wanted.is_empty() {
        let found: Vec<&'a T> = layers
            .iter()
            .copied()
            .filter(|l| {
                let (name, class) = label(l);
                looks_like_collision(name) || looks_like_collision(class)
            })
            .collect();
        if found.is_empty() {
            return Err(ReadError::NoCollisionLayer {
                what,
                available: available(),
            });
        }
        return Ok(found);
    }
    let mut out: Vec<&'a T> = Vec::new();
    for want in wanted {
        let mut matched = false;
        for &l in layers.iter().filter(|l| want == "*" || label(l).0 == want) {
            matched = true;
            if !out.iter().any(|o| std::ptr::eq(*o, l)) {
                out.push(l);
            }
        }
        if !matched && want != "*" {
            return Err(ReadError::UnknownName {
                what,
                name: want.clone(),
                available: available(),
            });
        }
    }
    Ok(out)
}

#[cfg(any(feature = "tiled", feature = "ldtk"))]
/// Gives cell (x, y) to class `k`, unless an earlier class already has it,
/// taking it from any later one: with several layers, a cell belongs to the
/// first class any of its tiles matches.
pub(crate) fn claim(grids: &mut [Grid], k: usize, x: u32, y: u32) {
    if !grids[..k].iter().any(|g| g.get(x, y)) {
        grids[k].set(x, y, true);
        for g in &mut grids[k + 1..] {
            g.set(x, y, false);
        }
    }
}

#[cfg(any(feature = "tiled", feature = "ldtk"))]
/// Whether a layer name or class reads like a collision layer.
pub(crate) fn looks_like_collision(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    ["collision", "collide", "wall", "solid"]
        .iter()
        .any(|w| n.contains(w))
}

impl From<GridError> for ReadError {
    fn from(e: GridError) -> Self {
        ReadError::Grid(e)
    }
}

/// Line and column (1-based, in characters) of byte offset `at` of `bytes`.
pub(crate) fn line_col(bytes: &[u8], at: usize) -> (usize, usize) {
    let before = &bytes[..at.min(bytes.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = String::from_utf8_lossy(&before[start..]).chars().count() + 1;
    (line, column)
}

/// The lines of `bytes`: split on `\n`, a trailing `\r` dropped, with the byte
/// offset of each line's start; a final empty line (trailing newline) is not a line.
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    let mut start = 0;
    std::iter::from_fn(move || {
        if start >= bytes.len() {
            return None;
        }
        let end = bytes[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| start + i);
        let line = &bytes[start..end];
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let item = (start, line);
        start = end + 1;
        Some(item)
    })
}

impl fmt::Display for InputFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InputFormat::Text => "text",
            InputFormat::Csv => "CSV",
            InputFormat::Tiled => "Tiled (.tmx)",
            InputFormat::TiledJson => "Tiled JSON (.tmj)",
            InputFormat::Ldtk => "LDtk",
            InputFormat::Png => "PNG",
        })
    }
}
