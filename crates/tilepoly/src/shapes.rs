//! Per-tile collision shapes (slopes, half tiles, drawn polygons), unioned
//! exactly with the full tiles (the contract: `docs/shapes.md`).
//!
//! A shaped map is a [`Grid`] of full cells plus, for some cells, a
//! [`TileShape`]: polygons on the sub-tile lattice of [`SUBTILE`] points per
//! tile side. The full cells are traced by the one-pass tracer as always;
//! only the polygons a shape touches, and the shapes, go through an exact
//! integer boolean union (i_overlay's, in `i32`), and the result is merged
//! with the untouched polygons and put in canonical order.

use crate::geom::{FlatRings, Source};
use crate::pieces::rects::CellPolygons;
use crate::{Connectivity, Grid, OutlineOptions, Outlines, Point, Tracer};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay::{IntOverlayOptions, Overlay, ShapeType};
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::core::solver::Solver;
use i_overlay::i_float::int::point::IntPoint;
use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;

/// Bits of the sub-tile lattice: a shaped map's coordinates are in units of
/// 2^-16 of a tile.
pub const SUBTILE_BITS: u32 = 16;

/// Lattice points per tile side on a shaped map (2^16): what
/// [`Outlines::unit`] is for geometry that holds a shape.
pub const SUBTILE: i32 = 1 << SUBTILE_BITS;

/// The largest width or height, in cells, of a [`ShapedGrid`]: with shapes
/// reaching [`MAX_SHAPE_REACH`] tiles past their cell, every coordinate stays
/// below 2^30, the range of i_overlay's and i_triangle's exact `i32` arithmetic.
pub const MAX_SHAPED_SIDE: u32 = 16_000;

/// How many tiles past its own cell a [`TileShape`] may reach (Tiled's
/// larger-than-grid tiles and offset collision objects).
pub const MAX_SHAPE_REACH: i32 = 64;

/// Why a shape or a shaped grid is refused.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ShapeError {
    /// The grid is wider or higher than [`MAX_SHAPED_SIDE`].
    TooLarge {
        /// Width in cells.
        width: u32,
        /// Height in cells.
        height: u32,
    },
    /// A cell outside the grid.
    OutOfBounds {
        /// Column.
        x: u32,
        /// Row.
        y: u32,
    },
    /// A ring point further than [`MAX_SHAPE_REACH`] tiles from its cell.
    TooFar(Point),
    /// A shape name that is not one of [`BuiltinShape::ALL`].
    UnknownShape(String),
    /// An index into a palette of shapes that holds no such shape.
    NoSuchShape(u32),
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeError::TooLarge { width, height } => write!(
                f,
                "a map with tile shapes is at most {MAX_SHAPED_SIDE} cells wide and high, this one is {width} × {height}"
            ),
            ShapeError::OutOfBounds { x, y } => write!(f, "cell ({x}, {y}) is outside the grid"),
            ShapeError::TooFar(p) => write!(
                f,
                "shape point ({}, {}) is more than {MAX_SHAPE_REACH} tiles from its cell",
                p.x as f64 / SUBTILE as f64,
                p.y as f64 / SUBTILE as f64
            ),
            ShapeError::NoSuchShape(k) => write!(f, "there is no shape {k} in the palette"),
            ShapeError::UnknownShape(s) => write!(
                f,
                "'{s}' is not a shape (expected one of {})",
                BuiltinShape::ALL.map(BuiltinShape::name).join(", ")
            ),
        }
    }
}

impl std::error::Error for ShapeError {}

/// The corner of a tile where a slope's right angle sits (its deepest solid):
/// a floor slope has it at the bottom, a ceiling slope at the top.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Corner {
    /// Top left.
    TopLeft,
    /// Top right.
    TopRight,
    /// Bottom left: a floor rising to the left.
    BottomLeft,
    /// Bottom right: a floor rising to the right.
    BottomRight,
}

impl Corner {
    const ALL: [Corner; 4] = [
        Corner::BottomLeft,
        Corner::BottomRight,
        Corner::TopLeft,
        Corner::TopRight,
    ];

    fn name(self) -> &'static str {
        match self {
            Corner::TopLeft => "tl",
            Corner::TopRight => "tr",
            Corner::BottomLeft => "bl",
            Corner::BottomRight => "br",
        }
    }

    /// (mirror x, mirror y) that takes a bottom-right shape to this corner.
    fn mirrors(self) -> (bool, bool) {
        match self {
            Corner::BottomRight => (false, false),
            Corner::BottomLeft => (true, false),
            Corner::TopRight => (false, true),
            Corner::TopLeft => (true, true),
        }
    }
}

/// The usual platformer tile shapes, by value (`--shape VALUE=KIND`; drawn
/// in the README and `docs/shapes.md`).
///
/// # Examples
///
/// ```
/// use tilepoly::{BuiltinShape, Corner};
/// let s: BuiltinShape = "slope45-br".parse()?;
/// assert_eq!(s, BuiltinShape::Slope45(Corner::BottomRight));
/// assert_eq!(BuiltinShape::Slope22High(Corner::TopLeft).name(), "slope22-tl-high");
/// assert_eq!(BuiltinShape::ALL.len(), 17);
/// # Ok::<(), tilepoly::ShapeError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BuiltinShape {
    /// The whole tile (`full`).
    Full,
    /// The top half (`half-top`).
    HalfTop,
    /// The bottom half (`half-bottom`).
    HalfBottom,
    /// The left half (`half-left`).
    HalfLeft,
    /// The right half (`half-right`).
    HalfRight,
    /// A 45° slope: the triangle with its right angle at this corner
    /// (`slope45-br` and so on).
    Slope45(Corner),
    /// The low tile of a 1:2 slope (the usual "22.5°" pair, 26.6°): a
    /// triangle half a tile high at the corner (`slope22-br-low`).
    Slope22Low(Corner),
    /// The high tile of a 1:2 slope: full at the corner's side, half at the
    /// other (`slope22-br-high`).
    Slope22High(Corner),
}

impl BuiltinShape {
    /// Every built-in shape.
    pub const ALL: [BuiltinShape; 17] = {
        let c = Corner::ALL;
        [
            BuiltinShape::Full,
            BuiltinShape::HalfTop,
            BuiltinShape::HalfBottom,
            BuiltinShape::HalfLeft,
            BuiltinShape::HalfRight,
            BuiltinShape::Slope45(c[0]),
            BuiltinShape::Slope45(c[1]),
            BuiltinShape::Slope45(c[2]),
            BuiltinShape::Slope45(c[3]),
            BuiltinShape::Slope22Low(c[0]),
            BuiltinShape::Slope22Low(c[1]),
            BuiltinShape::Slope22Low(c[2]),
            BuiltinShape::Slope22Low(c[3]),
            BuiltinShape::Slope22High(c[0]),
            BuiltinShape::Slope22High(c[1]),
            BuiltinShape::Slope22High(c[2]),
            BuiltinShape::Slope22High(c[3]),
        ]
    };

    /// Its name, as `--shape` reads it.
    pub fn name(self) -> String {
        match self {
            BuiltinShape::Full => "full".into(),
            BuiltinShape::HalfTop => "half-top".into(),
            BuiltinShape::HalfBottom => "half-bottom".into(),
            BuiltinShape::HalfLeft => "half-left".into(),
            BuiltinShape::HalfRight => "half-right".into(),
            BuiltinShape::Slope45(c) => format!("slope45-{}", c.name()),
            BuiltinShape::Slope22Low(c) => format!("slope22-{}-low", c.name()),
            BuiltinShape::Slope22High(c) => format!("slope22-{}-high", c.name()),
        }
    }

    /// Its one polygon, in tile halves (0 to 2), y down.
    fn halves(self) -> (Vec<(i32, i32)>, Corner) {
        let br = Corner::BottomRight;
        match self {
            BuiltinShape::Full => (vec![(0, 0), (2, 0), (2, 2), (0, 2)], br),
            BuiltinShape::HalfTop => (vec![(0, 0), (2, 0), (2, 1), (0, 1)], br),
            BuiltinShape::HalfBottom => (vec![(0, 1), (2, 1), (2, 2), (0, 2)], br),
            BuiltinShape::HalfLeft => (vec![(0, 0), (1, 0), (1, 2), (0, 2)], br),
            BuiltinShape::HalfRight => (vec![(1, 0), (2, 0), (2, 2), (1, 2)], br),
            // Drawn for the bottom-right corner, mirrored to the others.
            BuiltinShape::Slope45(c) => (vec![(2, 0), (2, 2), (0, 2)], c),
            BuiltinShape::Slope22Low(c) => (vec![(2, 1), (2, 2), (0, 2)], c),
            BuiltinShape::Slope22High(c) => (vec![(2, 0), (2, 2), (0, 2), (0, 1)], c),
        }
    }

    /// The shape.
    pub fn shape(self) -> TileShape {
        let (pts, corner) = self.halves();
        let (mx, my) = corner.mirrors();
        let h = SUBTILE / 2;
        let ring = pts
            .into_iter()
            .map(|(x, y)| {
                let x = if mx { 2 - x } else { x };
                let y = if my { 2 - y } else { y };
                Point::new(x * h, y * h)
            })
            .collect();
        TileShape::normalised(vec![ring])
    }
}

impl FromStr for BuiltinShape {
    type Err = ShapeError;

    fn from_str(s: &str) -> Result<BuiltinShape, ShapeError> {
        let want = s.trim().to_ascii_lowercase();
        BuiltinShape::ALL
            .into_iter()
            .find(|b| b.name() == want)
            .ok_or_else(|| ShapeError::UnknownShape(s.trim().to_string()))
    }
}

impl fmt::Display for BuiltinShape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// The collision shape of one tile: simple polygons on the sub-tile lattice
/// ([`SUBTILE`] points per tile side), relative to the tile's top-left corner,
/// y down, their union being the solid. Rings are stored with the solid on
/// their left (positive signed area), without repeated points.
///
/// # Examples
///
/// ```
/// use tilepoly::{BuiltinShape, Corner, Point, TileShape, SUBTILE};
/// let slope = BuiltinShape::Slope45(Corner::BottomRight).shape();
/// // Tiled's horizontal flip mirrors it to the other floor slope.
/// assert_eq!(slope.flipped(true, false, false), BuiltinShape::Slope45(Corner::BottomLeft).shape());
/// assert_eq!(slope.area2(), SUBTILE as i128 * SUBTILE as i128); // half a tile, doubled
/// let half = TileShape::new(vec![vec![Point::new(0, 0), Point::new(SUBTILE, 0), Point::new(SUBTILE, SUBTILE / 2), Point::new(0, SUBTILE / 2)]])?;
/// assert_eq!(half, BuiltinShape::HalfTop.shape());
/// assert!(BuiltinShape::Full.shape().is_full() && !half.is_full());
/// # Ok::<(), tilepoly::ShapeError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TileShape {
    rings: Vec<Vec<Point>>,
}

impl TileShape {
    /// The whole tile.
    pub fn full() -> TileShape {
        BuiltinShape::Full.shape()
    }

    /// A shape of these rings (sub-tile units, relative to the tile's
    /// top-left corner). Repeated points are dropped, rings of zero area
    /// (fewer than three distinct points, or all on a line) left out, and
    /// every ring turned to have the solid on its left. Refused: a point
    /// further than [`MAX_SHAPE_REACH`] tiles from the tile.
    pub fn new(rings: Vec<Vec<Point>>) -> Result<TileShape, ShapeError> {
        let reach = MAX_SHAPE_REACH * SUBTILE;
        if let Some(&p) = rings
            .iter()
            .flatten()
            .find(|p| p.x.abs() > reach || p.y.abs() > reach)
        {
            return Err(ShapeError::TooFar(p));
        }
        Ok(TileShape::normalised(rings))
    }

    fn normalised(rings: Vec<Vec<Point>>) -> TileShape {
        let mut out = Vec::new();
        for mut ring in rings {
            ring.dedup();
            while ring.len() > 1 && ring.first() == ring.last() {
                ring.pop();
            }
            let a = crate::signed_area2(&ring);
            if ring.len() < 3 || a == 0 {
                continue;
            }
            if a < 0 {
                ring.reverse();
            }
            if let Some(k) = (0..ring.len()).min_by_key(|&j| ring[j].yx()) {
                ring.rotate_left(k);
            }
            out.push(ring);
        }
        TileShape { rings: out }
    }

    /// The rings.
    pub fn rings(&self) -> &[Vec<Point>] {
        &self.rings
    }

    /// Whether it has no area (a cell with it is empty).
    pub fn is_empty(&self) -> bool {
        self.rings.is_empty()
    }

    /// Whether it is one ring that is exactly the tile's square (such a cell
    /// is simply a full cell).
    pub fn is_full(&self) -> bool {
        let u = SUBTILE;
        self.rings.len() == 1
            && self.rings[0]
                == [
                    Point::new(0, 0),
                    Point::new(u, 0),
                    Point::new(u, u),
                    Point::new(0, u),
                ]
    }

    /// Twice the sum of its rings' areas, in sub-tile units (overlapping
    /// rings counted twice).
    pub fn area2(&self) -> i128 {
        self.rings.iter().map(|r| crate::signed_area2(r)).sum()
    }

    /// The shape as Tiled draws a flipped tile: first the diagonal flip
    /// (x and y swapped), then the horizontal one (x mirrored within the
    /// tile), then the vertical one (y mirrored). Tiled's rotations are
    /// these combined: 90° clockwise is diagonal + horizontal.
    pub fn flipped(&self, horizontal: bool, vertical: bool, diagonal: bool) -> TileShape {
        let u = SUBTILE;
        let rings = self
            .rings
            .iter()
            .map(|r| {
                r.iter()
                    .map(|&p| {
                        let p = if diagonal { Point::new(p.y, p.x) } else { p };
                        let x = if horizontal { u - p.x } else { p.x };
                        let y = if vertical { u - p.y } else { p.y };
                        Point::new(x, y)
                    })
                    .collect()
            })
            .collect();
        TileShape::normalised(rings)
    }

    /// The bounding box `(min, max)` of its points; `None` if empty.
    fn bounds(&self) -> Option<(Point, Point)> {
        let mut it = self.rings.iter().flatten();
        let first = *it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| {
            (
                Point::new(lo.x.min(p.x), lo.y.min(p.y)),
                Point::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        }))
    }
}

/// A grid of full cells plus per-cell [`TileShape`]s: the input of
/// [`shaped_outlines`] and [`crate::build_shaped`]. A cell may hold several
/// shapes (several layers); a full cell and a shaped one simply overlap: the
/// solid is the union of everything.
///
/// # Examples
///
/// ```
/// use tilepoly::{shaped_outlines, BuiltinShape, Corner, Grid, OutlineOptions, ShapedGrid, SUBTILE};
/// // A floor of two tiles with a 45° slope rising to the right on its right end.
/// let mut map = ShapedGrid::new(Grid::from_fn(3, 2, |_, y| y == 1)?)?;
/// map.add(2, 0, &BuiltinShape::Slope45(Corner::BottomRight).shape())?;
/// let out = shaped_outlines(&map, &OutlineOptions::default());
/// assert_eq!(out.unit(), SUBTILE as u32);
/// let u = SUBTILE;
/// let ring: Vec<(i32, i32)> = out.ring(0).unwrap().iter().map(|p| (p.x / u, p.y / u)).collect();
/// assert_eq!(ring, [(3, 0), (3, 2), (0, 2), (0, 1), (2, 1)]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct ShapedGrid {
    grid: Grid,
    shapes: Vec<TileShape>,
    index: HashMap<TileShape, u32>,
    /// (y, x, shape) of every partial cell; sorted when traced.
    cells: Vec<(u32, u32, u32)>,
    /// Shapes placed on the map's lattice itself (object layers).
    free: Vec<TileShape>,
}

impl ShapedGrid {
    /// `grid`'s full cells, no shapes yet. Refused above [`MAX_SHAPED_SIDE`].
    pub fn new(grid: Grid) -> Result<ShapedGrid, ShapeError> {
        let (width, height) = (grid.width(), grid.height());
        if width > MAX_SHAPED_SIDE || height > MAX_SHAPED_SIDE {
            return Err(ShapeError::TooLarge { width, height });
        }
        Ok(ShapedGrid {
            grid,
            shapes: Vec::new(),
            index: HashMap::new(),
            cells: Vec::new(),
            free: Vec::new(),
        })
    }

    /// The full cells.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Adds `shape` to cell (x, y): a full shape makes the cell full, an
    /// empty one does nothing.
    pub fn add(&mut self, x: u32, y: u32, shape: &TileShape) -> Result<(), ShapeError> {
        if x >= self.grid.width() || y >= self.grid.height() {
            return Err(ShapeError::OutOfBounds { x, y });
        }
        if shape.is_full() {
            self.grid
                .set(x, y, true)
                .map_err(|_| ShapeError::OutOfBounds { x, y })?;
        } else if !shape.is_empty() {
            // Looked up before cloning: a map repeats a few shapes many times.
            let id = match self.index.get(shape) {
                Some(&id) => id,
                None => {
                    let id = self.shapes.len() as u32;
                    self.index.insert(shape.clone(), id);
                    self.shapes.push(shape.clone());
                    id
                }
            };
            self.cells.push((y, x, id));
        }
        Ok(())
    }

    /// Adds a shape placed on the map itself: rings in sub-tile units from
    /// the map's top-left corner (a Tiled object layer's rectangle or
    /// polygon), anywhere within ±2^30 units (it may reach past the map).
    pub fn add_free(&mut self, rings: Vec<Vec<Point>>) -> Result<(), ShapeError> {
        let lim = 1 << 30;
        if let Some(&p) = rings
            .iter()
            .flatten()
            .find(|p| p.x <= -lim || p.x >= lim || p.y <= -lim || p.y >= lim)
        {
            return Err(ShapeError::TooFar(p));
        }
        let shape = TileShape::normalised(rings);
        if !shape.is_empty() {
            self.free.push(shape);
        }
        Ok(())
    }

    /// Number of partial shapes: (cell, shape) entries and shapes placed on the map.
    pub fn num_shaped(&self) -> usize {
        self.cells.len() + self.free.len()
    }

    /// The shapes placed on the map itself ([`ShapedGrid::add_free`]).
    pub fn free(&self) -> &[TileShape] {
        &self.free
    }

    /// Every partial shape with its cell, in the order added.
    pub fn shaped(&self) -> impl ExactSizeIterator<Item = (u32, u32, &TileShape)> + '_ {
        self.cells
            .iter()
            .map(|&(y, x, s)| (x, y, &self.shapes[s as usize]))
    }
}

/// The outlines of a shaped map: as [`crate::outlines`] of its grid when no
/// cell holds a partial shape (lattice unit 1); otherwise on the sub-tile
/// lattice ([`Outlines::unit`] = [`SUBTILE`]): the exact union of the full
/// cells and the shapes, as polygons with holes, solid on the left of every
/// edge, no repeated or collinear vertices, OGC-valid (polygons and holes
/// that meet at a point are separate rings, in either connectivity, where a
/// shape takes part), in canonical order (`docs/shapes.md`).
pub fn shaped_outlines(shaped: &ShapedGrid, options: &OutlineOptions) -> Outlines {
    Tracer::new().shaped_outlines(shaped, options)
}

impl Tracer {
    /// As [`shaped_outlines`], reusing this tracer's buffers.
    pub fn shaped_outlines(&mut self, shaped: &ShapedGrid, options: &OutlineOptions) -> Outlines {
        if shaped.num_shaped() == 0 {
            return self.outlines(&shaped.grid, options);
        }
        let contained = in_cells(shaped, &mut self.palette);
        if let (Some((palette, placed)), Connectivity::Four) = (&contained, options.connectivity) {
            // One sweep over cells and shapes (`shapesweep.rs`).
            let swept = crate::shapesweep::trace(
                &shaped.grid,
                placed,
                palette,
                SUBTILE,
                &mut self.sweep,
                true,
            );
            if let Some(out) = swept {
                return out;
            }
        }
        self.spliced(shaped, options, contained)
    }

    /// [`Tracer::shaped_outlines`] by the one sweep of `shapesweep.rs`
    /// alone: `None` where it would leave the map to the splice (shapes not
    /// all in their cells, or an inconsistency); always 4-connected.
    #[cfg(feature = "internals")]
    pub(crate) fn shaped_swept(&mut self, shaped: &ShapedGrid, remember: bool) -> Option<Outlines> {
        let (palette, placed) = in_cells(shaped, &mut self.palette)?;
        let scratch = &mut self.sweep;
        crate::shapesweep::trace(&shaped.grid, &placed, &palette, SUBTILE, scratch, remember)
    }

    /// [`Tracer::shaped_outlines`] without the one sweep: the splice of
    /// `cellunion.rs` (or the general union).
    #[cfg(feature = "internals")]
    pub(crate) fn shaped_spliced(
        &mut self,
        shaped: &ShapedGrid,
        options: &OutlineOptions,
    ) -> Outlines {
        if shaped.num_shaped() == 0 {
            return self.outlines(&shaped.grid, options);
        }
        let contained = in_cells(shaped, &mut self.palette);
        self.spliced(shaped, options, contained)
    }

    /// The splice (shapes in their cells: `contained`), else the general union.
    fn spliced(
        &mut self,
        shaped: &ShapedGrid,
        options: &OutlineOptions,
        contained: Option<(Vec<Poly>, Vec<crate::cellunion::Cell>)>,
    ) -> Outlines {
        let full = self.outlines(&shaped.grid, options);
        if let Some((local, placed)) = contained {
            // Only the outlines: no polygon labels, the polygons a shape
            // meets found along their rings.
            let cu = crate::cellunion::union(
                &shaped.grid,
                &full,
                None,
                &placed,
                &local,
                SUBTILE,
                &mut self.shapes,
            );
            let r = assemble_flat(&full, &cu);
            self.shapes.give_back(cu.made);
            return r;
        }
        union(shaped, &full, options.connectivity).outlines
    }
}

/// The union of a shaped map, and what the piece modes need to know of it.
/// [`Union::origin`] of a polygon a shape took part in.
pub(crate) const SHAPED: u32 = u32::MAX;

pub(crate) struct Union {
    /// The outlines, on the sub-tile lattice.
    pub outlines: Outlines,
    /// Per polygon of `outlines`: the polygon of the full cells' outlines it
    /// is, or [`SHAPED`] if a shape took part in it.
    pub origin: Vec<u32>,
    /// The grid's cells without the components a shape touched: exactly
    /// the polygons of `outlines` that are not `shaped`, in whole cells.
    pub whole: Grid,
}

/// A lattice point scaled to the sub-tile lattice.
fn up(p: Point) -> Point {
    Point::new(p.x << SUBTILE_BITS, p.y << SUBTILE_BITS)
}

fn int(p: Point) -> IntPoint {
    IntPoint::new(p.x, p.y)
}

use crate::cellunion::Poly;

pub(crate) fn union(shaped: &ShapedGrid, full: &Outlines, connectivity: Connectivity) -> Union {
    union_by(shaped, full, connectivity, false)
}

/// [`union`], through i_overlay over everything if `general` (the
/// differential test's reference), else cell by cell where it can be.
pub(crate) fn union_by(
    shaped: &ShapedGrid,
    full: &Outlines,
    connectivity: Connectivity,
    general: bool,
) -> Union {
    let grid = &shaped.grid;
    let mut cells = shaped.cells.clone();
    cells.sort_unstable();
    cells.dedup();
    // The polygons a shape can touch: those with a cell whose closed square
    // meets the shape's bounding box (more is harmless, only slower).
    let cp = CellPolygons::new(grid, full, connectivity == Connectivity::Eight);
    let mut touched = vec![false; full.num_polygons()];
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let u = SUBTILE as i64;
    let placed = cells
        .iter()
        .map(|&(y, x, s)| (x as i64 * u, y as i64 * u, &shaped.shapes[s as usize]))
        .chain(shaped.free.iter().map(|s| (0, 0, s)));
    for (i, (ox, oy, shape)) in placed.clone().enumerate() {
        let Some((lo, hi)) = shape.bounds() else {
            continue;
        };
        // Also the cells beside a shaped cell's own (the cell-by-cell union
        // relinks every traced side a shaped cell lies on).
        let (lo, hi) = if i >= cells.len() {
            (lo, hi) // placed on the map
        } else {
            (
                Point::new(lo.x.min(0), lo.y.min(0)),
                Point::new(hi.x.max(SUBTILE), hi.y.max(SUBTILE)),
            )
        };
        let cx0 = ((ox + lo.x as i64).div_euclid(u) - 1).max(0);
        let cy0 = ((oy + lo.y as i64).div_euclid(u) - 1).max(0);
        let cx1 = ((ox + hi.x as i64).div_euclid(u)).min(w - 1);
        let cy1 = ((oy + hi.y as i64).div_euclid(u)).min(h - 1);
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                if grid.get(cx as u32, cy as u32) {
                    touched[cp.of(cx as u32, cy as u32)] = true;
                }
            }
        }
    }
    let mut whole = grid.clone();
    for (y, x0, x1, p) in cp.runs() {
        if touched[p] {
            for x in x0..x1 {
                // In the grid: cannot fail.
                let _ = whole.set(x, y, false);
            }
        }
    }
    let mut polys: Vec<(Poly, u32)> = Vec::new();
    if let Some(local) = cell_contained(shaped, &cells).filter(|_| !general) {
        for (p, poly) in full.polygons().enumerate() {
            if !touched[p] {
                let rings = poly.rings().map(|r| r.iter().map(|&q| up(q)).collect());
                polys.push((rings.collect(), p as u32));
            }
        }
        let placed = partial_cells(grid, &cells);
        let cu = crate::cellunion::union(
            grid,
            full,
            Some(&touched),
            &placed,
            &local,
            SUBTILE,
            &mut Default::default(),
        );
        for p in 0..cu.made.num_polygons() {
            polys.push((cu.made.to_poly(p), SHAPED));
        }
        let (outlines, origin) = assemble(polys, full.source);
        return Union {
            outlines,
            origin,
            whole,
        };
    }
    let mut overlay = Overlay::new_custom(
        cells.len() * 4 + 64,
        // Collinear points kept, then removed below except where rings of
        // one polygon touch (a vertex of both, as the tracer's pinches are).
        IntOverlayOptions {
            preserve_output_collinear: true,
            ..IntOverlayOptions::ogc()
        },
        Solver::default(),
    );
    for (p, poly) in full.polygons().enumerate() {
        if touched[p] {
            for ring in poly.rings() {
                overlay.add_path_iter(ring.iter().map(|&q| int(up(q))), ShapeType::Subject);
            }
        } else {
            let rings = poly.rings().map(|r| r.iter().map(|&q| up(q)).collect());
            polys.push((rings.collect(), p as u32));
        }
    }
    for (ox, oy, shape) in placed {
        let o = Point::new(ox as i32, oy as i32);
        for ring in shape.rings() {
            overlay.add_path_iter(
                ring.iter().map(|q| IntPoint::new(o.x + q.x, o.y + q.y)),
                ShapeType::Subject,
            );
        }
    }
    let mut seen: HashMap<Point, u32> = HashMap::new();
    for shape in overlay.overlay(OverlayRule::Subject, FillRule::NonZero) {
        let mut rings: Poly = Vec::with_capacity(shape.len());
        seen.clear();
        for q in shape.iter().flatten() {
            *seen.entry(Point::new(q.x, q.y)).or_default() += 1;
        }
        for (k, contour) in shape.into_iter().enumerate() {
            let ring: Vec<Point> = contour.into_iter().map(|q| Point::new(q.x, q.y)).collect();
            let mut kept = Vec::with_capacity(ring.len());
            crate::cellunion::corners(&ring, |p| seen[&p] > 1, &mut kept);
            let mut ring = kept;
            // Outer rings positive, holes negative (docs/coordinates.md).
            let a = crate::signed_area2(&ring);
            if (k == 0) != (a > 0) {
                ring.reverse();
            }
            rings.push(ring);
        }
        polys.push((rings, SHAPED));
    }
    let (outlines, origin) = assemble(polys, full.source);
    Union {
        outlines,
        origin,
        whole,
    }
}

/// The cleaned palette of the last shaped map a [`Tracer`] traced, kept
/// while the shapes stay the same (an engine re-tracing a level after
/// edits keeps its tileset): cleaning runs i_overlay once per shape, about
/// 2 µs each.
#[derive(Debug, Default)]
pub(crate) struct PaletteCache {
    shapes: Vec<TileShape>,
    /// The shapes' cleaned rings, `None` if one is not within its cell.
    palette: Option<Vec<Poly>>,
    filled: bool,
}

/// When every partial shape lies in its own cell: the cleaned palette
/// ([`cell_contained`]) and the partial cells ([`partial_cells`]).
fn in_cells(
    shaped: &ShapedGrid,
    cache: &mut PaletteCache,
) -> Option<(Vec<Poly>, Vec<crate::cellunion::Cell>)> {
    // Cells added in (y, x) order (as a reader adds them), one shape
    // each, are taken as they are; else sorted.
    let sorted;
    let cells = if shaped.cells.windows(2).all(|w| w[0] < w[1]) {
        &shaped.cells[..]
    } else {
        let mut c = shaped.cells.clone();
        c.sort_unstable();
        c.dedup();
        sorted = c;
        &sorted[..]
    };
    if !one_shape_a_cell(shaped, cells) {
        return None;
    }
    if !cache.filled || cache.shapes != shaped.shapes {
        cache.palette = clean_palette(&shaped.shapes);
        cache.shapes.clone_from(&shaped.shapes);
        cache.filled = true;
    }
    let palette = cache.palette.clone()?;
    Some((palette, partial_cells(&shaped.grid, cells)))
}

/// The shaped cells that are not full, as (x, y, shape) in (y, x) order
/// (`cells` is (y, x, shape), sorted).
fn partial_cells(grid: &Grid, cells: &[(u32, u32, u32)]) -> Vec<crate::cellunion::Cell> {
    cells
        .iter()
        .filter(|&&(y, x, _)| !grid.get(x, y))
        .map(|&(y, x, s)| (x, y, s))
        .collect()
}

/// The indices of `keyed` ordered by (key, `tie`, index), where `tie` must
/// order by key first too: sorted by key and index (plain integers, cheap to
/// compare), then only the runs of one key sorted by `tie` (two rings rarely
/// start at one point).
fn sorted_by_key(
    keyed: impl Iterator<Item = (u64, u32)>,
    tie: impl Fn(u32, u32) -> std::cmp::Ordering,
) -> Vec<u32> {
    let mut v: Vec<(u64, u32)> = keyed.collect();
    v.sort_unstable();
    let mut i = 0;
    while i < v.len() {
        let mut j = i + 1;
        while j < v.len() && v[j].0 == v[i].0 {
            j += 1;
        }
        if j - i > 1 {
            v[i..j].sort_unstable_by(|a, b| tie(a.1, b.1).then(a.1.cmp(&b.1)));
        }
        i = j;
    }
    v.into_iter().map(|t| t.1).collect()
}

/// The outlines of a cell-by-cell union in canonical order (as
/// [`assemble`], without owned rings): the kept polygons of `full` (already
/// in canonical order) scaled to the sub-tile lattice, merged with the made
/// ones, sorted.
fn assemble_flat(full: &Outlines, cu: &crate::cellunion::CellUnion) -> Outlines {
    use crate::cellunion::yx_key;
    use std::cmp::Ordering;
    let k = SUBTILE_BITS;
    let up = |p: Point| Point::new(p.x << k, p.y << k);
    let made = &cu.made;
    let starts = &made.ring_starts;
    let nm = starts.len() - 1;
    // The made rings, each from its smallest vertex (`assign` rotates them).
    let mring = |r: u32| &made.points[starts[r as usize] as usize..starts[r as usize + 1] as usize];
    let mkey: Vec<u64> = (0..nm as u32).map(|r| yx_key(mring(r)[0])).collect();
    let oring = |r: u32| full.flat.ring(r as usize);
    let okey = |r: u32| yx_key(up(oring(r)[0]));
    let yx = |p: &Point| p.yx();
    // Made rings against each other, and an old ring against a made one.
    let by_made = |a: u32, b: u32| {
        mkey[a as usize]
            .cmp(&mkey[b as usize])
            .then_with(|| mring(a).iter().map(yx).cmp(mring(b).iter().map(yx)))
    };
    let old_made = |a: u32, b: u32| {
        okey(a).cmp(&mkey[b as usize]).then_with(|| {
            oring(a)
                .iter()
                .map(|&p| up(p).yx())
                .cmp(mring(b).iter().map(yx))
        })
    };
    // Each made polygon's rings, outer ring first, holes sorted.
    let mut mrings: Vec<u32> = made.poly_rings.clone();
    let np_made = made.num_polygons();
    for p in 0..np_made {
        let (a, b) = (
            made.poly_starts[p] as usize,
            made.poly_starts[p + 1] as usize,
        );
        mrings[a + 1..b].sort_unstable_by(|&x, &y| by_made(x, y));
    }
    let outer = |p: u32| mrings[made.poly_starts[p as usize] as usize];
    let morder = sorted_by_key(
        (0..np_made as u32).map(|p| (mkey[outer(p) as usize], p)),
        |a, b| by_made(outer(a), outer(b)),
    );
    // Output polygons: kept (in `full`'s order) and made, merged; and each
    // one's first slot among all rings (polygon by polygon).
    #[derive(Clone, Copy)]
    enum P {
        Old(u32),
        New(u32),
    }
    let old_outer = |p: u32| full.ring_ids(p as usize).0;
    let mut polys: Vec<P> = Vec::with_capacity(cu.kept.len() + np_made);
    let (mut i, mut j) = (0, 0);
    while i < cu.kept.len() || j < morder.len() {
        let take_old = j == morder.len()
            || (i < cu.kept.len()
                && old_made(old_outer(cu.kept[i]), outer(morder[j])) != Ordering::Greater);
        if take_old {
            polys.push(P::Old(cu.kept[i]));
            i += 1;
        } else {
            polys.push(P::New(morder[j]));
            j += 1;
        }
    }
    // Slots: where each ring goes in `polygon_rings`.
    let mut old_slot = vec![u32::MAX; full.num_rings()];
    let mut new_slot = vec![u32::MAX; nm];
    let mut polygon_starts = Vec::with_capacity(polys.len() + 1);
    let mut n = 0u32;
    for &p in &polys {
        polygon_starts.push(n);
        let rings = match p {
            P::Old(p) => {
                let (outer, holes) = full.ring_ids(p as usize);
                for r in std::iter::once(outer).chain(holes.iter().copied()) {
                    old_slot[r as usize] = n;
                    n += 1;
                }
                continue;
            }
            P::New(p) => {
                &mrings[made.poly_starts[p as usize] as usize
                    ..made.poly_starts[p as usize + 1] as usize]
            }
        };
        for &r in rings {
            new_slot[r as usize] = n;
            n += 1;
        }
    }
    polygon_starts.push(n);
    // All rings by first vertex (ties by the whole ring): the old ones in
    // `full`'s order, the made ones sorted, merged.
    let old_rings: Vec<u32> = (0..full.num_rings() as u32)
        .filter(|&r| old_slot[r as usize] != u32::MAX)
        .collect();
    let new_rings = sorted_by_key(
        (0..nm as u32)
            .filter(|&r| new_slot[r as usize] != u32::MAX)
            .map(|r| (mkey[r as usize], r)),
        by_made,
    );
    let mut flat = FlatRings {
        points: Vec::with_capacity(made.points.len() + full.flat.points.len()),
        ring_starts: Vec::with_capacity(n as usize + 1),
    };
    flat.ring_starts.push(0);
    let mut polygon_rings = vec![0u32; n as usize];
    let (mut i, mut j) = (0, 0);
    let mut at = 0u32;
    while i < old_rings.len() || j < new_rings.len() {
        let take_old = j == new_rings.len()
            || (i < old_rings.len() && old_made(old_rings[i], new_rings[j]) != Ordering::Greater);
        if take_old {
            let r = old_rings[i];
            flat.push_ring(oring(r).iter().map(|&p| up(p)));
            polygon_rings[old_slot[r as usize] as usize] = at;
            i += 1;
        } else {
            let r = new_rings[j];
            flat.push_ring(mring(r).iter().copied());
            polygon_rings[new_slot[r as usize] as usize] = at;
            j += 1;
        }
        at += 1;
    }
    let mut out = Outlines {
        flat,
        polygon_rings,
        polygon_starts,
        source: Source {
            shift: SUBTILE_BITS as u8,
            ..full.source
        },
    };
    out.drop_identity();
    out
}

/// Whether no shape is placed on the map itself and no cell of `cells`
/// ((y, x, shape), sorted) holds two different ones.
fn one_shape_a_cell(shaped: &ShapedGrid, cells: &[(u32, u32, u32)]) -> bool {
    shaped.free.is_empty()
        && !cells
            .windows(2)
            .any(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
}

/// When every partial shape lies in its own cell's closed square and no cell
/// holds two different ones: the cleaned palette ([`clean_palette`]).
fn cell_contained(shaped: &ShapedGrid, cells: &[(u32, u32, u32)]) -> Option<Vec<Poly>> {
    one_shape_a_cell(shaped, cells)
        .then(|| clean_palette(&shaped.shapes))
        .flatten()
}

/// When every shape lies in its cell's closed square: each one's rings,
/// cleaned (unioned by i_overlay once per shape), for the cell-by-cell
/// union of [`crate::cellunion`] and the sweep; else `None` (the general
/// union). [`in_cells`] checks that no cell holds two different ones.
fn clean_palette(shapes: &[TileShape]) -> Option<Vec<Poly>> {
    let inside = |p: &Point| (0..=SUBTILE).contains(&p.x) && (0..=SUBTILE).contains(&p.y);
    let mut out = Vec::with_capacity(shapes.len());
    for shape in shapes {
        if !shape.rings().iter().flatten().all(inside) {
            return None;
        }
        // Collinear points kept where its rings touch (a vertex of one on
        // an edge of another), so that the union can meet them there.
        let mut overlay = Overlay::new_custom(
            8,
            IntOverlayOptions {
                preserve_output_collinear: true,
                ..IntOverlayOptions::ogc()
            },
            Solver::default(),
        );
        for ring in shape.rings() {
            overlay.add_path_iter(ring.iter().map(|&q| int(q)), ShapeType::Subject);
        }
        let mut raw: Vec<(bool, Vec<Point>)> = Vec::new();
        for poly in overlay.overlay(OverlayRule::Subject, FillRule::NonZero) {
            for (k, contour) in poly.into_iter().enumerate() {
                raw.push((
                    k == 0,
                    contour.into_iter().map(|q| Point::new(q.x, q.y)).collect(),
                ));
            }
        }
        let mut seen: HashMap<Point, u32> = HashMap::new();
        for q in raw.iter().flat_map(|r| &r.1) {
            *seen.entry(*q).or_default() += 1;
        }
        let mut rings = Vec::new();
        for (outer, ring) in raw {
            let mut kept = Vec::with_capacity(ring.len());
            crate::cellunion::corners(&ring, |p| seen[&p] > 1, &mut kept);
            let a = crate::signed_area2(&kept);
            if outer != (a > 0) {
                kept.reverse();
            }
            rings.push(kept);
        }
        out.push(rings);
    }
    Some(out)
}

/// Outlines of these polygons in canonical order: each ring from its
/// smallest vertex by (y, x), holes by first vertex, polygons by their outer
/// ring's, all rings in the flat buffer by first vertex (ties by the whole ring).
/// Returns the outlines and each polygon's flag, in that order.
fn assemble(mut polys: Vec<(Poly, u32)>, source: Source) -> (Outlines, Vec<u32>) {
    let key = |r: &[Point]| r.iter().map(|p| p.yx()).collect::<Vec<_>>();
    for (poly, _) in &mut polys {
        for ring in poly.iter_mut() {
            if let Some(k) = (0..ring.len()).min_by_key(|&j| ring[j].yx()) {
                ring.rotate_left(k);
            }
        }
        poly[1..].sort_by(|a, b| a[0].yx().cmp(&b[0].yx()).then_with(|| key(a).cmp(&key(b))));
    }
    polys.sort_by(|(a, _), (b, _)| {
        a[0][0]
            .yx()
            .cmp(&b[0][0].yx())
            .then_with(|| key(&a[0]).cmp(&key(&b[0])))
    });
    // All rings by first vertex, remembering each one's polygon.
    let flags = polys.iter().map(|p| p.1).collect();
    let polys: Vec<Poly> = polys.into_iter().map(|p| p.0).collect();
    let mut order: Vec<(usize, usize)> = polys
        .iter()
        .enumerate()
        .flat_map(|(p, poly)| (0..poly.len()).map(move |k| (p, k)))
        .collect();
    order.sort_by(|&(p, k), &(q, l)| {
        let (a, b) = (&polys[p][k], &polys[q][l]);
        a[0].yx()
            .cmp(&b[0].yx())
            .then_with(|| key(a).cmp(&key(b)))
            .then((p, k).cmp(&(q, l)))
    });
    let mut slot = vec![Vec::new(); polys.len()];
    let mut flat = FlatRings::empty();
    for (i, &(p, k)) in order.iter().enumerate() {
        flat.push_ring(polys[p][k].iter().copied());
        slot[p].push((k, i as u32));
    }
    let mut polygon_rings = Vec::with_capacity(order.len());
    let mut polygon_starts = vec![0u32];
    for mut s in slot {
        s.sort_unstable();
        polygon_rings.extend(s.into_iter().map(|(_, i)| i));
        polygon_starts.push(polygon_rings.len() as u32);
    }
    let mut outlines = Outlines {
        flat,
        polygon_rings,
        polygon_starts,
        source: Source {
            shift: SUBTILE_BITS as u8,
            ..source
        },
    };
    outlines.drop_identity();
    (outlines, flags)
}

/// Bridged rings of general polygons (a shaped map's): per polygon, its
/// holes joined to the outer ring by zero-width channels along edges of a
/// triangulation of the polygon (so every channel lies inside the solid,
/// sees both its ends and crosses no other), one hole at a time until all
/// rings are one component; rings that already share a point (OGC holes
/// touching at a vertex) are joined there without a channel. The ring is then
/// the boundary walk of the solid: at every vertex the walk takes the first
/// edge clockwise from the one it came along (solid on the left), which
/// passes each channel once in each direction. It starts at the polygon's
/// first vertex; its signed area is the polygon's.
///
/// Only for polygons a shape took part in (OGC-valid: their interior is
/// connected, so this walk is one ring); the others are polygons of whole
/// cells, whose rings come from the grid's own bridged rings, `plain` (an
/// 8-connected polygon's pinches would split this walk).
pub(crate) fn bridge_general(u: &Union, plain: &crate::Bridged) -> crate::Bridged {
    use crate::pieces::triangulate::{triangulate, Triangulated};
    let outlines = &u.outlines;
    let mut flat = FlatRings::empty();
    let mut holes = 0;
    let mut t = Triangulated::default();
    let mut ring_out = Vec::new();
    for (poly, &origin) in outlines.polygons().zip(&u.origin) {
        let rings: Vec<&[Point]> = poly.rings().collect();
        holes += rings.len() - 1;
        if origin != SHAPED {
            let ring = plain.flat.ring(origin as usize);
            flat.push_ring(ring.iter().map(|&q| up(q)));
            continue;
        }
        if rings.len() == 1 {
            flat.push_ring(rings[0].iter().copied());
            continue;
        }
        // Where each point occurs: (ring, index).
        let mut at: HashMap<Point, Vec<(u32, u32)>> = HashMap::new();
        for (r, ring) in rings.iter().enumerate() {
            for (i, &p) in ring.iter().enumerate() {
                at.entry(p).or_default().push((r as u32, i as u32));
            }
        }
        let mut parent: Vec<u32> = (0..rings.len() as u32).collect();
        let mut joined = 0;
        for occ in at.values() {
            for w in occ.windows(2) {
                let (a, b) = (
                    crate::pieces::root(&mut parent, w[0].0),
                    crate::pieces::root(&mut parent, w[1].0),
                );
                if a != b {
                    parent[a.max(b) as usize] = a.min(b);
                    joined += 1;
                }
            }
        }
        // Channels: interior triangulation edges joining two components.
        let mut channels: HashMap<Point, Vec<Point>> = HashMap::new();
        if joined < rings.len() - 1 {
            triangulate(poly, &mut t, false);
            'tris: for (tri, across) in t.tris.iter().zip(&t.across) {
                for k in 0..3 {
                    if across[k] == u32::MAX {
                        continue;
                    }
                    let (p, q) = (t.verts[tri[k] as usize], t.verts[tri[(k + 1) % 3] as usize]);
                    let (Some(op), Some(oq)) = (at.get(&p), at.get(&q)) else {
                        continue;
                    };
                    let (a, b) = (
                        crate::pieces::root(&mut parent, op[0].0),
                        crate::pieces::root(&mut parent, oq[0].0),
                    );
                    if a != b {
                        parent[a.max(b) as usize] = a.min(b);
                        channels.entry(p).or_default().push(q);
                        channels.entry(q).or_default().push(p);
                        joined += 1;
                        if joined == rings.len() - 1 {
                            break 'tris;
                        }
                    }
                }
            }
        }
        debug_assert_eq!(joined, rings.len() - 1, "a triangulation joins every ring");
        // The walk: outgoing edges at a point are its ring successors and channels.
        let next_of = |p: Point| -> Vec<Point> {
            let mut out: Vec<Point> = at[&p]
                .iter()
                .map(|&(r, i)| {
                    let ring = rings[r as usize];
                    ring[(i as usize + 1) % ring.len()]
                })
                .collect();
            if let Some(c) = channels.get(&p) {
                out.extend(c);
            }
            out
        };
        let total: usize = rings.iter().map(|r| r.len()).sum::<usize>()
            + channels.values().map(Vec::len).sum::<usize>();
        ring_out.clear();
        let (start, second) = (rings[0][0], rings[0][1]);
        let (mut u, mut v) = (start, second);
        ring_out.push(start);
        let mut steps = 0;
        while (u, v) != (start, second) || steps == 0 {
            ring_out.push(v);
            let d = |p: Point| (p.x as i64 - v.x as i64, p.y as i64 - v.y as i64);
            let w = next_of(v)
                .into_iter()
                .min_by(|&a, &b| crate::cellunion::cw_cmp(d(u), d(a), d(b)))
                .expect("every vertex has an outgoing edge");
            (u, v) = (v, w);
            steps += 1;
            if steps > 2 * total + 8 {
                debug_assert!(false, "the boundary walk closes");
                break;
            }
        }
        ring_out.pop(); // the start again
        flat.push_ring(ring_out.iter().copied());
    }
    crate::Bridged {
        flat,
        holes,
        source: outlines.source,
    }
}
