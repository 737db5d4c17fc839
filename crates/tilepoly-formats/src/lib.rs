//! Readers and writers for tilepoly: tile maps in, collision geometry out.
//!
//! - [`load`]: a map file from the file system, in any format, in one call;
//!   [`input`] has the readers underneath (text grids, CSV, Tiled `.tmx`/`.tmj`,
//!   LDtk, PNG: bytes in, [`Map`]s out; files a map refers to come through [`Resources`]).
//! - [`output`]: JSON (tilepoly's versioned schema, `docs/schema.md`), GeoJSON,
//!   an SVG preview and Tiled object layers.
//! - [`Transform`] (re-exported from the core): lattice coordinates to world
//!   units; [`Map::transform`] gives a map's own.
//!
//! # Examples
//!
//! ```
//! use tilepoly::{build, BuildOptions};
//! use tilepoly_formats::{input, output, Document, ReadOptions};
//!
//! let map = input::read_text(b"##\n#.\n", &ReadOptions::default())?;
//! let geometry = build(&map.classes[0].grid, &BuildOptions::default());
//! let doc = Document::new(&map, map.transform(), vec![("solid".into(), geometry)]);
//! let mut json = Vec::new();
//! output::write_json(&mut json, &doc)?;
//! assert!(String::from_utf8(json).unwrap().contains(r#""outer":[[0,0],[2,0],[2,1],[1,1],[1,2],[0,2]]"#));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod input;
pub mod output;

pub use input::{
    load, Class, ClassSpec, FsResources, InputFormat, Loaded, Map, NoResources, Position,
    ReadError, ReadOptions, Resources, RuleError, ShapeSpec, SolidRule,
};
pub use output::{Document, MapGeometry, OutputFormat};
pub use tilepoly::{Geometry, Mode, Transform};

/// The top-level README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
