#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod bridge;
mod build;
mod cellunion;
mod chunkchains;
mod geom;
mod grid;
mod live;
mod outline;
mod pieces;
mod shapes;
mod shapesweep;
mod splice;
mod transform;

#[cfg(feature = "internals")]
#[doc(hidden)]
pub use build::internals;
#[doc(inline)]
pub use build::{build, build_shaped, BuildOptions, Geometry, Mode, Shape, UnknownMode};
#[doc(inline)]
pub use geom::{signed_area2, Bridged, Outlines, Point, Polygon, PolygonRef};
#[doc(inline)]
pub use grid::{Grid, GridError};
#[doc(inline)]
pub use live::{
    edge_cell, Chain, Changes, ChunkColliders, Colliders, Edit, LiveMap, LiveOptions, Memory,
    PolygonId, Rect, WorldChanges, WorldChunk, DEFAULT_CHUNK_SIZE, MAX_PENDING,
};
#[doc(inline)]
pub use outline::{bridged, outlines, Connectivity, OutlineOptions, Tracer};
#[doc(inline)]
pub use pieces::{Mesh, Meshes, Pieces};
#[doc(inline)]
pub use shapes::{
    shaped_outlines, BuiltinShape, Corner, ShapeError, ShapedGrid, TileShape, MAX_SHAPED_SIDE,
    MAX_SHAPE_REACH, SUBTILE, SUBTILE_BITS,
};
#[doc(inline)]
pub use transform::{Transform, WorldRing};
