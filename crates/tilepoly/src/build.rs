//! One build step: a grid and [`BuildOptions`] in, a [`Geometry`] of the chosen [`Mode`] out.

use crate::pieces::{self, Pieces};
use crate::{Bridged, Connectivity, Grid, OutlineOptions, Outlines, Point, PolygonRef, Tracer};
use crate::{Transform, WorldRing};
use std::fmt;
use std::str::FromStr;

/// What [`build`] makes of the solid cells (the contract: `docs/modes.md`).
///
/// # Examples
///
/// ```
/// use tilepoly::Mode;
/// assert_eq!("convex".parse::<Mode>(), Ok(Mode::Convex));
/// assert_eq!(Mode::Rects.name(), "rects");
/// assert!(Mode::Triangles.is_pieces() && !Mode::Bridged.is_pieces());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Mode {
    /// Polygons with holes: one outer ring and its holes per polygon.
    #[default]
    Outlines,
    /// One ring per polygon, its holes joined by zero-width channels.
    Bridged,
    /// Constrained Delaunay triangles over the outline vertices.
    Triangles,
    /// Convex pieces of at most [`BuildOptions::max_vertices`] corners.
    Convex,
    /// The fewest axis-aligned rectangles.
    Rects,
    /// Floor-safe rectangles: each row's runs of solid cells merged down while
    /// the next row has the same run, so no seam between two pieces ends on a
    /// floor (a surface facing up in a y-up world) and nothing bumps there.
    Slabs,
}

impl Mode {
    /// Every mode, in the order above.
    pub const ALL: [Mode; 6] = [
        Mode::Outlines,
        Mode::Bridged,
        Mode::Triangles,
        Mode::Convex,
        Mode::Rects,
        Mode::Slabs,
    ];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Outlines => "outlines",
            Mode::Bridged => "bridged",
            Mode::Triangles => "triangles",
            Mode::Convex => "convex",
            Mode::Rects => "rects",
            Mode::Slabs => "slabs",
        }
    }

    /// Whether the mode cuts the solid into pieces (triangles, convex, rects, slabs).
    pub fn is_pieces(self) -> bool {
        matches!(
            self,
            Mode::Triangles | Mode::Convex | Mode::Rects | Mode::Slabs
        )
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A mode name that is not one of [`Mode::ALL`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownMode(pub String);

impl fmt::Display for UnknownMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "'{}' is not a mode (expected outlines, bridged, triangles, convex, rects or slabs)",
            self.0
        )
    }
}

impl std::error::Error for UnknownMode {}

impl FromStr for Mode {
    type Err = UnknownMode;

    fn from_str(s: &str) -> Result<Mode, UnknownMode> {
        Mode::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownMode(s.to_string()))
    }
}

/// Options of [`build`].
///
/// # Examples
///
/// ```
/// use tilepoly::{BuildOptions, Connectivity, Mode};
/// let opts = BuildOptions::default()
///     .with_mode(Mode::Convex)
///     .with_connectivity(Connectivity::Eight)
///     .with_max_vertices(6);
/// assert_eq!((opts.mode, opts.max_vertices), (Mode::Convex, 6));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct BuildOptions {
    /// What to make. Default: [`Mode::Outlines`].
    pub mode: Mode,
    /// Which cells form one polygon. Default: [`Connectivity::Four`].
    pub connectivity: Connectivity,
    /// [`Mode::Convex`]: the most corners a piece may have (Box2D's limit is
    /// 8); values below 3 count as 3. Other modes ignore it. Default: 8.
    pub max_vertices: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            mode: Mode::Outlines,
            connectivity: Connectivity::Four,
            max_vertices: 8,
        }
    }
}

impl BuildOptions {
    /// Sets [`BuildOptions::mode`].
    pub fn with_mode(mut self, mode: Mode) -> Self {
        self.mode = mode;
        self
    }

    /// Sets [`BuildOptions::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }

    /// Sets [`BuildOptions::max_vertices`].
    pub fn with_max_vertices(mut self, max_vertices: usize) -> Self {
        self.max_vertices = max_vertices;
        self
    }

    /// The tracing part of these options.
    fn outline_options(&self) -> OutlineOptions {
        OutlineOptions::default().with_connectivity(self.connectivity)
    }
}

/// The geometry of one grid in one [`Mode`], as [`build`] makes it. Each
/// variant records the connectivity and the grid size it was made with, and
/// a [`Pieces`] value records which piece mode made it, so a `Geometry`
/// cannot hold a combination that [`build`] would not make.
///
/// # Examples
///
/// ```
/// use tilepoly::{build, BuildOptions, Grid, Mode};
/// let grid = Grid::from_fn(3, 3, |x, y| (x, y) != (1, 1))?; // a frame
/// let outlines = build(&grid, &BuildOptions::default());
/// assert_eq!(outlines.rings().count(), 2); // the outer ring, then its hole
/// let bridged = build(&grid, &BuildOptions::default().with_mode(Mode::Bridged));
/// assert_eq!(bridged.rings().count(), 1);
/// let rects = build(&grid, &BuildOptions::default().with_mode(Mode::Rects));
/// assert_eq!((rects.mode(), rects.rings().count()), (Mode::Rects, 4));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Geometry {
    /// [`Mode::Outlines`]: polygons with holes.
    Outlines(Outlines),
    /// [`Mode::Bridged`]: one ring per polygon.
    Bridged(Bridged),
    /// [`Mode::Triangles`], [`Mode::Convex`], [`Mode::Rects`] or [`Mode::Slabs`] ([`Pieces::mode`] says which).
    Pieces(Pieces),
}

/// One shape of a [`Geometry`]: a polygon with its holes (outlines), or a
/// single ring (a bridged ring, a piece). Writers put one shape per feature.
#[derive(Clone, Copy, Debug)]
pub struct Shape<'a>(ShapeKind<'a>);

#[derive(Clone, Copy, Debug)]
enum ShapeKind<'a> {
    Polygon(PolygonRef<'a>),
    Ring(&'a [Point]),
}

impl<'a> Shape<'a> {
    /// The outer ring (the only ring of a bridged ring or a piece).
    pub fn outer(&self) -> &'a [Point] {
        match self.0 {
            ShapeKind::Polygon(p) => p.outer(),
            ShapeKind::Ring(r) => r,
        }
    }

    /// The holes (none but in [`Mode::Outlines`]).
    pub fn holes(&self) -> impl Iterator<Item = &'a [Point]> + 'a {
        let polygon = match self.0 {
            ShapeKind::Polygon(p) => Some(p),
            ShapeKind::Ring(_) => None,
        };
        polygon.into_iter().flat_map(|p| p.holes())
    }

    /// The outer ring, then the holes.
    pub fn rings(&self) -> impl Iterator<Item = &'a [Point]> + 'a {
        std::iter::once(self.outer()).chain(self.holes())
    }
}

impl Geometry {
    /// Its mode.
    pub fn mode(&self) -> Mode {
        match self {
            Geometry::Outlines(_) => Mode::Outlines,
            Geometry::Bridged(_) => Mode::Bridged,
            Geometry::Pieces(p) => p.mode(),
        }
    }

    /// The connectivity it was traced with.
    pub fn connectivity(&self) -> Connectivity {
        match self {
            Geometry::Outlines(o) => o.connectivity(),
            Geometry::Bridged(b) => b.connectivity(),
            Geometry::Pieces(p) => p.connectivity(),
        }
    }

    /// Width and height in cells of the grid it was made from.
    pub fn size(&self) -> (u32, u32) {
        match self {
            Geometry::Outlines(o) => (o.width(), o.height()),
            Geometry::Bridged(b) => (b.width(), b.height()),
            Geometry::Pieces(p) => (p.width(), p.height()),
        }
    }

    /// The shapes in order: each polygon with its holes (outlines), each
    /// ring (bridged), each piece.
    pub fn shapes(&self) -> Box<dyn ExactSizeIterator<Item = Shape<'_>> + '_> {
        match self {
            Geometry::Outlines(o) => Box::new(o.polygons().map(|p| Shape(ShapeKind::Polygon(p)))),
            Geometry::Bridged(b) => Box::new(b.rings().map(|r| Shape(ShapeKind::Ring(r)))),
            Geometry::Pieces(p) => Box::new(p.pieces().map(|r| Shape(ShapeKind::Ring(r)))),
        }
    }

    /// Every ring as lattice points, without a closing point: in
    /// [`Mode::Outlines`] each outer ring followed by its holes; in
    /// [`Mode::Bridged`] one ring per polygon; in the piece modes one ring per piece.
    pub fn rings(&self) -> Box<dyn Iterator<Item = &[Point]> + '_> {
        match self {
            Geometry::Outlines(o) => Box::new(o.polygons().flat_map(|p| p.rings())),
            Geometry::Bridged(b) => Box::new(b.rings()),
            Geometry::Pieces(p) => Box::new(p.pieces()),
        }
    }

    /// Every vertex, shape after shape (bridged channel ends counted each time they occur).
    pub fn points(&self) -> &[Point] {
        match self {
            Geometry::Outlines(o) => o.points(),
            Geometry::Bridged(b) => b.points(),
            Geometry::Pieces(p) => p.points(),
        }
    }

    /// Lattice points per tile side of its coordinates: 1 for a grid of whole
    /// cells, [`crate::SUBTILE`] for a map with tile shapes (`docs/shapes.md`).
    pub fn unit(&self) -> u32 {
        match self {
            Geometry::Outlines(o) => o.unit(),
            Geometry::Bridged(b) => b.unit(),
            Geometry::Pieces(p) => p.unit(),
        }
    }

    /// Shapes (polygons, bridged rings or pieces), holes, and vertices.
    pub fn counts(&self) -> (usize, usize, usize) {
        match self {
            Geometry::Outlines(o) => (o.num_polygons(), o.num_holes(), o.num_vertices()),
            Geometry::Bridged(b) => (b.num_rings(), b.num_holes(), b.num_vertices()),
            Geometry::Pieces(p) => (p.num_pieces(), 0, p.num_vertices()),
        }
    }

    /// Every ring of [`Geometry::rings`] in world units, in the order and
    /// orientation `transform` promises (with y up, rings are reversed so the
    /// solid stays on the left). A transform without an extent of its own
    /// ([`Transform::for_map`]) flips y within this geometry's grid.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly::{build, BuildOptions, Grid, Transform};
    /// let grid = Grid::from_fn(2, 1, |_, _| true)?;
    /// let world = build(&grid, &BuildOptions::default())
    ///     .to_world(&Transform::default().with_tile_size(16.0, 16.0).with_y_up());
    /// assert_eq!(world, [vec![[0.0, 16.0], [0.0, 0.0], [32.0, 0.0], [32.0, 16.0]]]);
    /// # Ok::<(), tilepoly::GridError>(())
    /// ```
    pub fn to_world(&self, transform: &Transform) -> Vec<WorldRing> {
        let t = transform
            .or_extent((0, 0), self.size().1)
            .with_unit_of(self.unit());
        self.rings().map(|r| t.ring(r)).collect()
    }
}

/// The solid cells of `grid` as a [`Geometry`] of `options.mode`.
///
/// Every piece mode starts from the same outlines, traced here from `grid`
/// with `options.connectivity`, so the inputs of each step always agree.
///
/// # Complexity
///
/// Outlines and bridged: see [`crate::outlines`] and [`crate::bridged`].
/// Pieces: about linear in the outline vertices (triangles, convex) or the
/// cells plus the chords (rects).
///
/// # Examples
///
/// ```
/// use tilepoly::{build, BuildOptions, Connectivity, Grid, Mode};
/// // A plus sign: concave, so more than one convex piece.
/// let grid = Grid::from_fn(3, 3, |x, y| x == 1 || y == 1)?;
/// let convex = build(&grid, &BuildOptions::default().with_mode(Mode::Convex));
/// assert_eq!((convex.mode(), convex.counts().0), (Mode::Convex, 3));
/// let eight = build(&grid, &BuildOptions::default().with_connectivity(Connectivity::Eight));
/// assert_eq!(eight.connectivity(), Connectivity::Eight);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn build(grid: &Grid, options: &BuildOptions) -> Geometry {
    Tracer::new().build(grid, options)
}

impl Tracer {
    /// As [`build`], reusing this tracer's buffers.
    pub fn build(&mut self, grid: &Grid, options: &BuildOptions) -> Geometry {
        let opts = options.outline_options();
        match options.mode {
            Mode::Outlines => Geometry::Outlines(self.outlines(grid, &opts)),
            Mode::Bridged => Geometry::Bridged(self.bridged(grid, &opts)),
            Mode::Triangles => Geometry::Pieces(pieces::triangles(&self.outlines(grid, &opts))),
            Mode::Convex => Geometry::Pieces(pieces::convex(
                grid,
                &self.outlines(grid, &opts),
                options.max_vertices,
            )),
            Mode::Rects => Geometry::Pieces(pieces::rects(grid, &self.outlines(grid, &opts)).0),
            Mode::Slabs => Geometry::Pieces(pieces::slabs(grid, &self.outlines(grid, &opts))),
        }
    }
}

impl Tracer {
    /// As [`Tracer::build`], handing the geometry to `part` in parts, in
    /// order, so that a large map's output need not be held whole (a writer
    /// writes each part and lets it go). Put end to end the parts are
    /// [`build`]'s geometry: the same shapes in the same order, every part
    /// of `options.mode`, with the grid's size and connectivity, in the
    /// grid's coordinates.
    ///
    /// Outlines of a large grid cut into strips at rows no polygon crosses
    /// (see [`Tracer::with_threads`]; a checkerboard's) come a batch of
    /// strips at a time; everything else comes as one part, the whole. The
    /// first error `part` returns stops the trace and is returned.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly::{BuildOptions, Grid, Tracer};
    /// let grid = Grid::from_fn(4, 3, |x, y| y != 1 && x != 2)?;
    /// let mut shapes = 0;
    /// Tracer::new().build_in_parts(&grid, &BuildOptions::default(), |part| {
    ///     shapes += part.counts().0;
    ///     Ok::<(), std::io::Error>(())
    /// })?;
    /// assert_eq!(shapes, 4);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn build_in_parts<E>(
        &mut self,
        grid: &Grid,
        options: &BuildOptions,
        mut part: impl FnMut(&Geometry) -> Result<(), E>,
    ) -> Result<(), E> {
        if options.mode != Mode::Outlines {
            return part(&self.build(grid, options));
        }
        let mut error = None;
        let mut give = |o: &mut Outlines| {
            let g = Geometry::Outlines(std::mem::take(o));
            let taken = part(&g);
            if let Geometry::Outlines(back) = g {
                *o = back;
            }
            match taken {
                Ok(()) => true,
                Err(e) => {
                    error = Some(e);
                    false
                }
            }
        };
        self.outlines_in_parts(grid, &options.outline_options(), &mut give);
        error.map_or(Ok(()), Err)
    }
}

/// The solid of a shaped map (full cells and [`crate::TileShape`]s) as a
/// [`Geometry`] of `options.mode` (the contract: `docs/shapes.md`).
///
/// Without partial shapes it is exactly [`build`] of the grid. Otherwise
/// every mode starts from [`crate::shaped_outlines`], on the sub-tile
/// lattice ([`Geometry::unit`] = [`crate::SUBTILE`]):
///
/// - outlines: that union;
/// - bridged: holes joined along triangulation edges (visible, inside the solid);
/// - triangles: constrained Delaunay over its vertices (no point added);
/// - convex: Hertel–Mehlhorn under `options.max_vertices` (at least 3), on every polygon;
/// - rects and slabs: the polygons of whole cells that no shape touches as
///   [`build`] cuts them; every polygon a shape takes part in is cut into
///   convex pieces (Hertel–Mehlhorn under `options.max_vertices`), because
///   a slope is not a union of rectangles. [`Pieces::polygon_of`] is `None`
///   for the rectangles and names the polygon for those convex pieces.
///
/// # Examples
///
/// ```
/// use tilepoly::{build_shaped, BuildOptions, BuiltinShape, Corner, Grid, Mode, ShapedGrid};
/// let mut map = ShapedGrid::new(Grid::from_fn(4, 2, |_, y| y == 1)?)?;
/// map.add(3, 0, &BuiltinShape::Slope45(Corner::BottomRight).shape())?;
/// let tris = build_shaped(&map, &BuildOptions::default().with_mode(Mode::Triangles));
/// assert_eq!(tris.counts().0, 3); // 5 vertices, no holes
/// let rects = build_shaped(&map, &BuildOptions::default().with_mode(Mode::Rects));
/// assert_eq!(rects.mode(), Mode::Rects); // one polygon with a slope: convex pieces
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn build_shaped(shaped: &crate::ShapedGrid, options: &BuildOptions) -> Geometry {
    Tracer::new().build_shaped(shaped, options)
}

impl Tracer {
    /// As [`build_shaped`], reusing this tracer's buffers.
    pub fn build_shaped(&mut self, shaped: &crate::ShapedGrid, options: &BuildOptions) -> Geometry {
        if shaped.num_shaped() == 0 {
            return self.build(shaped.grid(), options);
        }
        let opts = options.outline_options();
        // The piece modes' union also says which polygon each came from,
        // and which cells no shape touched; outlines need neither (half the
        // time on a platformer with slopes).
        let labelled = |tracer: &mut Tracer| {
            let full = tracer.outlines(shaped.grid(), &opts);
            crate::shapes::union(shaped, &full, options.connectivity)
        };
        match options.mode {
            Mode::Outlines => Geometry::Outlines(self.shaped_outlines(shaped, &opts)),
            Mode::Bridged => {
                let u = labelled(self);
                let plain = self.bridged(shaped.grid(), &opts);
                Geometry::Bridged(crate::shapes::bridge_general(&u, &plain))
            }
            Mode::Triangles => Geometry::Pieces(pieces::triangles(&labelled(self).outlines)),
            Mode::Convex => Geometry::Pieces(pieces::hertel_mehlhorn(
                &labelled(self).outlines,
                options.max_vertices,
            )),
            Mode::Rects | Mode::Slabs => {
                let u = labelled(self);
                let o = &u.outlines;
                let whole = self.outlines(&u.whole, &opts);
                let cut = match options.mode {
                    Mode::Rects => pieces::rects(&u.whole, &whole).0,
                    _ => pieces::slabs(&u.whole, &whole),
                };
                let hm = pieces::hertel_mehlhorn(o, options.max_vertices);
                let mut flat = crate::geom::FlatRings::empty();
                let k = crate::SUBTILE_BITS;
                for r in cut.pieces() {
                    flat.push_ring(r.iter().map(|p| Point::new(p.x << k, p.y << k)));
                }
                let mut polygons = vec![u32::MAX; flat.len()];
                for (i, r) in hm.pieces().enumerate() {
                    let p = hm.polygons[i];
                    if u.origin[p as usize] == crate::shapes::SHAPED {
                        flat.push_ring(r.iter().copied());
                        polygons.push(p);
                    }
                }
                let mut out = Pieces::from_flat(flat, polygons, options.mode, o.source);
                if out.polygons.iter().all(|&p| p == u32::MAX) {
                    out.polygons.clear();
                }
                Geometry::Pieces(out)
            }
        }
    }
}

/// Entry points for tilepoly's own test kit and examples (cargo feature
/// `internals`): not part of the API, and they may change in any release.
#[cfg(feature = "internals")]
#[doc(hidden)]
pub mod internals {
    use super::*;
    pub use crate::pieces::rects::RectStats;

    /// A live map that re-makes every group of edits around its edits only
    /// (`splice.rs`) and lists every polygon as wide, whatever their sizes,
    /// so that small test maps take the paths large maps take.
    pub fn live_map_on_every_path(grid: Grid, options: &crate::LiveOptions) -> crate::LiveMap {
        crate::LiveMap::tuned(grid, options, crate::live::Tuning::EVERY_PATH)
    }

    /// Hertel–Mehlhorn alone on every polygon, under a cap of `cap` corners.
    pub fn hertel_mehlhorn(grid: &Grid, connectivity: Connectivity, cap: usize) -> Pieces {
        let o = crate::outlines(
            grid,
            &OutlineOptions::default().with_connectivity(connectivity),
        );
        pieces::hertel_mehlhorn(&o, cap)
    }

    /// The fewest rectangles and what their construction found.
    pub fn rects_with_stats(grid: &Grid, connectivity: Connectivity) -> (Pieces, RectStats) {
        let o = crate::outlines(
            grid,
            &OutlineOptions::default().with_connectivity(connectivity),
        );
        pieces::rects(grid, &o)
    }

    pub use crate::pieces::triangulate::HM_MAX_VERTICES;

    /// The union the piece modes of `build_shaped` cut (cell by cell where
    /// the shapes lie in their cells), whose rings must be `shaped_outlines`'.
    pub fn shaped_union(shaped: &crate::ShapedGrid, connectivity: Connectivity) -> Outlines {
        let opts = OutlineOptions::default().with_connectivity(connectivity);
        let full = crate::outlines(shaped.grid(), &opts);
        if shaped.num_shaped() == 0 {
            return full;
        }
        crate::shapes::union(shaped, &full, connectivity).outlines
    }

    /// [`crate::shaped_outlines`] by its one sweep alone (`shapesweep.rs`),
    /// or `None` where it leaves the map to the splice.
    pub fn shaped_outlines_swept(shaped: &crate::ShapedGrid) -> Option<Outlines> {
        shaped_outlines_swept_by(&mut crate::Tracer::new(), shaped)
    }

    /// [`shaped_outlines_swept`] by `tracer`, whose sweep keeps the plans
    /// it made for points while the palette stays the same.
    pub fn shaped_outlines_swept_by(
        tracer: &mut crate::Tracer,
        shaped: &crate::ShapedGrid,
    ) -> Option<Outlines> {
        if shaped.num_shaped() == 0 {
            return None;
        }
        tracer.shaped_swept(shaped, true)
    }

    /// [`shaped_outlines_swept`] with every point's arms paired afresh
    /// instead of by the plan remembered for its cells' arrangement (which
    /// palettes of 2^15 - 2 shapes or more always take).
    pub fn shaped_outlines_swept_afresh(shaped: &crate::ShapedGrid) -> Option<Outlines> {
        if shaped.num_shaped() == 0 {
            return None;
        }
        crate::Tracer::new().shaped_swept(shaped, false)
    }

    /// [`crate::Tracer::shaped_outlines`] without its one sweep: the splice
    /// of the full cells' outlines (`cellunion.rs`), or the general union.
    pub fn shaped_outlines_spliced(
        tracer: &mut crate::Tracer,
        shaped: &crate::ShapedGrid,
        options: &OutlineOptions,
    ) -> Outlines {
        tracer.shaped_spliced(shaped, options)
    }

    /// [`crate::shaped_outlines`] through i_overlay over every touched
    /// polygon and shape, never cell by cell (the differential reference).
    pub fn shaped_outlines_general(
        shaped: &crate::ShapedGrid,
        options: &OutlineOptions,
    ) -> Outlines {
        let full = crate::outlines(shaped.grid(), options);
        if shaped.num_shaped() == 0 {
            return full;
        }
        crate::shapes::union_by(shaped, &full, options.connectivity, true).outlines
    }
}
