#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod bridge;
mod geom;
mod grid;
mod outline;
pub mod pieces;

#[doc(inline)]
pub use geom::{signed_area2, Bridged, Outlines, Point, Polygon, PolygonRef};
#[doc(inline)]
pub use grid::{Grid, GridError};
#[doc(inline)]
pub use outline::{bridged, outlines, Connectivity, OutlineOptions, Tracer};
#[doc(inline)]
pub use pieces::Pieces;
