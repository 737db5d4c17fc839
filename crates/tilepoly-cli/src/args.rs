//! Command-line arguments (the contract: `docs/cli.md`).

use clap::{Parser, ValueEnum};
use std::path::PathBuf;
use tilepoly::{Connectivity, Mode};
use tilepoly_formats::{ClassSpec, InputFormat, ShapeSpec, SolidRule};

/// Collision geometry from tile maps: exact outlines, zero-width-channel rings, triangles,
/// convex pieces and the fewest rectangles.
#[derive(Parser, Debug)]
#[command(
    name = "tilepoly",
    version,
    about,
    max_term_width = 100,
    allow_negative_numbers = true
)]
pub struct Args {
    /// The map: text grid (.txt), CSV (.csv), Tiled (.tmx, .tmj), LDtk (.ldtk), PNG (.png),
    /// or .json (a Tiled map or an LDtk project, told apart by content).
    /// `-` reads a text grid from standard input.
    pub input: PathBuf,

    /// Where to write; standard output if absent. Written atomically (a temporary file renamed into place).
    #[arg(short, long, value_name = "OUTPUT")]
    pub output: Option<PathBuf>,

    /// Output format. Default: from the OUTPUT extension (.json, .geojson, .svg, .tmx/.tmj = tiled), else json.
    #[arg(long, value_enum)]
    pub format: Option<Format>,

    /// What to produce.
    #[arg(long, value_enum, default_value_t = ModeArg::Outlines)]
    pub mode: ModeArg,

    /// convex: the most vertices a piece may have (Box2D: 8), at least 3.
    #[arg(long, value_name = "N", value_parser = parse_max_vertices)]
    pub max_vertices: Option<usize>,

    /// Which cells form one polygon: 4 (edges only) or 8 (corners too).
    #[arg(long, default_value = "4", value_parser = parse_connectivity)]
    pub connectivity: u8,

    /// Tile size in world units: W or WxH.
    #[arg(long, value_name = "W[xH]", default_value = "1", value_parser = parse_tile_size)]
    pub tile_size: TileSize,

    /// World coordinates of the map's top-left corner: X,Y (bottom-left with --y-up).
    #[arg(long, value_name = "X,Y", default_value = "0,0", value_parser = parse_origin, allow_hyphen_values = true)]
    pub origin: (f64, f64),

    /// Flip y to grow upward (y = height − row); rings are reversed so the solid stays on the left.
    #[arg(long)]
    pub y_up: bool,

    /// Reverse every ring (solid on the right), for engines that want the opposite winding.
    #[arg(long)]
    pub reverse: bool,

    /// Which cells are solid: `any` (default: non-empty tile, non-zero value, alpha ≥ 128),
    /// a value list `1,3` (CSV, LDtk IntGrid), `gids:2,3`, `property:NAME[=VALUE]`, `shapes`, `class:NAME` (Tiled),
    /// `alpha:N`, `color:#rrggbb` (PNG).
    #[arg(long, value_name = "RULE", value_parser = str::parse::<SolidRule>, conflicts_with = "class")]
    pub solid: Option<SolidRule>,

    /// A collision class NAME=RULE, traced separately (repeatable; a cell goes to the first
    /// class it matches), e.g. `--class solid=property:collides --class oneway=gids:12,13`.
    #[arg(long, value_name = "NAME=RULE", value_parser = str::parse::<ClassSpec>)]
    pub class: Vec<ClassSpec>,

    /// A built-in tile shape for cells of a value (repeatable): VALUE=KIND, VALUE a CSV or
    /// LDtk IntGrid value or a Tiled gid (its flips flip the shape), KIND one of full,
    /// half-top|bottom|left|right, slope45-bl|br|tl|tr, slope22-bl|br|tl|tr-low|high.
    #[arg(long, value_name = "VALUE=KIND", value_parser = str::parse::<ShapeSpec>)]
    pub shape: Vec<ShapeSpec>,

    /// Tiled: how far (pixels) the polygon of an ellipse or capsule collision object may
    /// stray inside the curve; its vertices lie on it. Default 0.0625 (1/16 px).
    #[arg(long, value_name = "PX", default_value_t = 0.0625, value_parser = parse_deviation)]
    pub max_deviation: f64,

    /// Tiled: read the objects of this object layer as collision shapes (repeatable; `*` = all):
    /// rectangles, polygons, ellipses, capsules, rotated, tile objects as their tile's
    /// collision shapes. Default: the object layers named like collision.
    #[arg(long, value_name = "LAYER")]
    pub objects: Vec<String>,

    /// Tiled/LDtk: read this tile/IntGrid layer (repeatable; `*` = all). Default: the layers named
    /// like collision, collide, wall or solid.
    #[arg(long, value_name = "NAME")]
    pub layer: Vec<String>,

    /// LDtk: read only this level (default: every level, each its own output map).
    #[arg(long, value_name = "NAME")]
    pub level: Option<String>,

    /// Read INPUT as this format, whatever its extension.
    #[arg(long, value_enum)]
    pub input_format: Option<InputFormatArg>,

    /// Refuse maps with more cells than this, before allocating them.
    #[arg(long, value_name = "N", default_value_t = 1 << 30)]
    pub max_cells: u64,

    /// Print polygons, holes, vertices and elapsed time to standard error.
    #[arg(long)]
    pub stats: bool,

    /// Treat warnings (a property no tile has, a class that comes out empty or solid
    /// everywhere) as errors: exit 1 before writing anything. For build scripts.
    #[arg(long)]
    pub strict: bool,

    /// LDtk: place each level at its world position (worldX, worldY) in the output's
    /// coordinates, instead of every level at the origin.
    #[arg(long)]
    pub place_levels: bool,

    /// JSON: write where each polygon or piece came from — its cell count and bounding box,
    /// per edge the run of cells it borders, the polygon a triangle or convex piece lies in.
    #[arg(long)]
    pub provenance: bool,

    /// Replay an edit script (`set X Y 0|1`, `fill X Y W H 0|1`, `class NAME`, `update`;
    /// see docs/cli.md) on a live map and write each update's changes as a line of JSON.
    #[arg(long, value_name = "SCRIPT")]
    pub edits: Option<PathBuf>,

    /// With --edits: colliders per chunk of N × N cells (chains of the outline's own edges,
    /// or the pieces of --mode per chunk), so an edit rebuilds only the chunks it touches.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub chunk_size: Option<u32>,

    /// Trace on N threads (0: every core). The output is the same whatever N; large maps
    /// are traced in bands of rows, one per thread (docs/cli.md, "Threads").
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
}

impl Args {
    /// The connectivity asked for.
    pub fn connectivity(&self) -> Connectivity {
        if self.connectivity == 8 {
            Connectivity::Eight
        } else {
            Connectivity::Four
        }
    }

    /// Combinations clap cannot express: a usage error (exit 2) naming the options.
    pub fn check(&self) -> Result<(), clap::Error> {
        use clap::CommandFactory;
        if self.max_vertices.is_some() && self.mode != ModeArg::Convex {
            return Err(Args::command().error(
                clap::error::ErrorKind::ArgumentConflict,
                format!(
                    "--max-vertices applies to --mode convex only, not --mode {}",
                    self.mode
                        .to_possible_value()
                        .map_or("?".into(), |v| v.get_name().to_string())
                ),
            ));
        }
        let conflict =
            |msg: String| Err(Args::command().error(clap::error::ErrorKind::ArgumentConflict, msg));
        if self.provenance {
            let json = match self.format {
                Some(f) => f == Format::Json,
                None => self.output.as_deref().is_none_or(|o| {
                    o.as_os_str() == "-"
                        || o.extension()
                            .and_then(|e| e.to_str())
                            .is_none_or(|e| e.eq_ignore_ascii_case("json"))
                }),
            };
            if !json || self.edits.is_some() {
                return conflict("--provenance is written in the JSON output only (not with --edits, GeoJSON, SVG or Tiled)".into());
            }
            if self.mode == ModeArg::Bridged {
                return conflict(
                    "--provenance is written for outlines and pieces, not bridged rings".into(),
                );
            }
        }
        if self.chunk_size.is_some() && self.edits.is_none() {
            return conflict("--chunk-size applies to --edits only".into());
        }
        if self.edits.is_some() {
            if self.format.is_some_and(|f| f != Format::Json)
                || self.output.as_deref().is_some_and(|o| {
                    o.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                        !e.eq_ignore_ascii_case("json") && !e.eq_ignore_ascii_case("jsonl")
                    })
                })
            {
                return conflict(
                    "--edits writes JSON lines: the output must be .json or .jsonl".into(),
                );
            }
            if self.place_levels {
                return conflict(
                    "--edits works on one map; --place-levels cannot be combined with it".into(),
                );
            }
            if self.chunk_size.is_none() && self.mode != ModeArg::Outlines {
                return conflict(
                    "--edits keeps whole polygons (--mode outlines) unless --chunk-size is given"
                        .into(),
                );
            }
            if self.mode == ModeArg::Bridged {
                return conflict(
                    "--edits with --chunk-size makes chains or pieces, not bridged rings".into(),
                );
            }
        }
        let tiled_out = self.format == Some(Format::Tiled)
            || (self.format.is_none() && self.output.as_deref().is_some_and(is_tiled_path));
        if tiled_out {
            let world = [
                (self.y_up, "--y-up"),
                (self.reverse, "--reverse"),
                (
                    self.tile_size
                        != TileSize {
                            width: 1.0,
                            height: 1.0,
                        },
                    "--tile-size",
                ),
                (self.origin != (0.0, 0.0), "--origin"),
            ];
            if let Some((_, flag)) = world.iter().find(|(on, _)| *on) {
                return Err(Args::command().error(
                    clap::error::ErrorKind::ArgumentConflict,
                    format!("Tiled output is in the map's own pixels; {flag} cannot be combined with it"),
                ));
            }
        }
        Ok(())
    }
}

/// Whether `path` names a Tiled map (`.tmx`, `.tmj`).
pub fn is_tiled_path(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("tmx") || e.eq_ignore_ascii_case("tmj"))
}

/// `--format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// tilepoly's JSON schema.
    Json,
    /// GeoJSON FeatureCollection.
    Geojson,
    /// SVG preview.
    Svg,
    /// The input Tiled map with one object layer of polygons per class added.
    Tiled,
}

/// `--mode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Polygons with holes, one vertex per corner.
    Outlines,
    /// One ring per polygon, holes joined by zero-width channels.
    Bridged,
    /// Constrained Delaunay triangles of each polygon with its holes.
    Triangles,
    /// Convex pieces of at most --max-vertices vertices.
    Convex,
    /// The fewest axis-aligned rectangles.
    Rects,
    /// Floor-safe rectangles: no seam between two pieces ends on a floor, so nothing bumps there.
    Slabs,
}

impl ModeArg {
    /// The core's mode.
    pub fn mode(self) -> Mode {
        match self {
            ModeArg::Outlines => Mode::Outlines,
            ModeArg::Bridged => Mode::Bridged,
            ModeArg::Triangles => Mode::Triangles,
            ModeArg::Convex => Mode::Convex,
            ModeArg::Rects => Mode::Rects,
            ModeArg::Slabs => Mode::Slabs,
        }
    }
}

/// `--input-format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum InputFormatArg {
    /// `#`/`.` text grid.
    Text,
    /// Comma-separated integers.
    Csv,
    /// Tiled XML map.
    Tmx,
    /// Tiled JSON map.
    Tmj,
    /// LDtk project.
    Ldtk,
    /// PNG image.
    Png,
}

impl InputFormatArg {
    /// The readers' format.
    pub fn format(self) -> InputFormat {
        match self {
            InputFormatArg::Text => InputFormat::Text,
            InputFormatArg::Csv => InputFormat::Csv,
            InputFormatArg::Tmx => InputFormat::Tiled,
            InputFormatArg::Tmj => InputFormat::TiledJson,
            InputFormatArg::Ldtk => InputFormat::Ldtk,
            InputFormatArg::Png => InputFormat::Png,
        }
    }
}

/// `--tile-size`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TileSize {
    pub width: f64,
    pub height: f64,
}

fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a positive number")),
    }
}

fn parse_tile_size(s: &str) -> Result<TileSize, String> {
    let (w, h) = match s.split_once(['x', 'X']) {
        Some((w, h)) => (positive(w)?, positive(h)?),
        None => {
            let v = positive(s)?;
            (v, v)
        }
    };
    Ok(TileSize {
        width: w,
        height: h,
    })
}

fn parse_origin(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("'{s}' is not X,Y (two numbers)");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let num = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)
    };
    Ok((num(x)?, num(y)?))
}

fn parse_max_vertices(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 3 => Ok(n),
        Ok(n) => Err(format!("{n} is below 3 (a piece has at least 3 vertices)")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

fn parse_deviation(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v),
        _ => Err(format!("'{s}' is not a positive number of pixels")),
    }
}

fn parse_connectivity(s: &str) -> Result<u8, String> {
    match s {
        "4" => Ok(4),
        "8" => Ok(8),
        _ => Err(format!("'{s}' is not 4 or 8")),
    }
}
