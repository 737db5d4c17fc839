//! Readers and writers for tilepoly: tile maps in, collision geometry out.
//!
//! - [`input`]: text grids, CSV, Tiled (`.tmx`, `.tmj`), LDtk and PNG images
//!   (bytes in, [`Map`]s out; files a map refers to come through [`Resources`]).
//! - [`output`]: JSON (tilepoly's versioned schema), GeoJSON and an SVG preview.
//! - [`Transform`]: lattice coordinates to world units (tile size, origin, y-up).
//!
//! # Examples
//!
//! ```
//! use tilepoly::{outlines, OutlineOptions};
//! use tilepoly_formats::{input, output, Document, Geometry, ReadOptions, Transform};
//!
//! let map = input::read_text(b"##\n#.\n", &ReadOptions::default())?;
//! let out = outlines(&map.classes[0].grid, &OutlineOptions::default());
//! let doc = Document::new(&map, Transform::default(), vec![("solid".into(), Geometry::Outlines(out))]);
//! let mut json = Vec::new();
//! output::write_json(&mut json, &doc)?;
//! assert!(String::from_utf8(json).unwrap().contains(r#""outer":[[0,0],[2,0],[2,1],[1,1],[1,2],[0,2]]"#));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod input;
pub mod output;
mod transform;

pub use input::{
    ClassSpec, FsResources, InputFormat, Loaded, Map, MapClass, NoResources, ReadError,
    ReadOptions, Resources, SolidRule,
};
pub use output::{Document, Geometry, MapGeometry, Mode, OutputFormat};
pub use transform::Transform;

/// The top-level README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
