//! Live maps: edit cells, [`LiveMap::update`], get only what changed (the
//! contract: `docs/live.md`).
//!
//! Two ways to keep colliders, chosen by [`LiveOptions::colliders`]:
//!
//! - **whole polygons** ([`Colliders::Polygons`], the default): the live
//!   polygons are always those a fresh [`crate::outlines`] of the grid gives;
//!   an update re-traces only the polygons an edit touched (a window around
//!   them), and a polygon no edit touched keeps its [`PolygonId`];
//! - **per chunk** ([`Colliders::ChunkChains`], [`Colliders::ChunkPieces`]):
//!   the map is cut into `chunk_size²` chunks and each chunk has its own
//!   colliders, so an edit rebuilds only the chunks it touches however large
//!   the polygon. Chains keep only the outline's own edges (the cut along a
//!   chunk's border is left out), so nothing snags where chunks meet.

use crate::chunkchains::{runs, FlatChains};
use crate::geom::FlatRings;
use crate::splice::{self, Windows};
use crate::{
    BuildOptions, Connectivity, Grid, GridError, Mode, OutlineOptions, Point, Polygon, PolygonRef,
    Tracer, Transform, WorldRing,
};
use std::collections::hash_map::Entry;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt;

/// A hash map with a fast fixed-seed hasher (foldhash): keys are cells and
/// ids, and the same input gives the same map.
type FastMap<K, V> = HashMap<K, V, foldhash::fast::FixedState>;

/// A live polygon's name: stable while no edit touches the polygon, never
/// reused within one [`LiveMap`]'s life.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PolygonId(u64);

impl PolygonId {
    /// The id as a number (ids count up from 0 in the order polygons appear).
    pub fn get(self) -> u64 {
        self.0
    }
}

impl fmt::Display for PolygonId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The most edited cells any live map remembers one by one between updates
/// (about 40 bytes each); a map remembers at most one per 64 cells of its
/// own (at least 4,096), so that stays under a byte per cell. Past its
/// limit, the next update traces the whole grid and compares (`docs/live.md`).
pub const MAX_PENDING: usize = 1 << 20;

/// How many edited cells a `width × height` live map remembers one by one.
fn pending_limit(width: u32, height: u32) -> usize {
    let cells = width as usize * height as usize;
    (cells / 64).clamp(4096, MAX_PENDING)
}

/// An update whose windows cover at least 1 / `WHOLE_TRACE_SHARE` of the
/// map traces the whole grid and compares instead (`docs/live.md`).
const WHOLE_TRACE_SHARE: u64 = 4;

/// A group of edits whose window (the box of what they touch) has at least
/// this many cells, and `SPLICE_SHARE` times its edits' own windows, is
/// re-made around its edits only (`splice.rs`).
const SPLICE_MIN_AREA: u64 = 1 << 16;
const SPLICE_SHARE: u64 = 8;

/// A polygon whose box meets more buckets than this is listed in
/// `LiveMap::wide`, not in its buckets.
const WIDE: u32 = 64;

/// Whether a box of cells meets more than `limit` buckets.
fn wide(bbox: [u32; 4], limit: u32) -> bool {
    let [x0, y0, x1, y1] = bbox;
    ((x1 - 1) / BUCKET - x0 / BUCKET + 1) * ((y1 - 1) / BUCKET - y0 / BUCKET + 1) > limit
}

/// Where a live map switches paths; measured ([`Tuning::MEASURED`]), or
/// every path taken at once on small test maps.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tuning {
    /// [`SPLICE_MIN_AREA`].
    pub splice_min_area: u64,
    /// [`SPLICE_SHARE`].
    pub splice_share: u64,
    /// [`WIDE`].
    pub wide: u32,
}

impl Tuning {
    pub(crate) const MEASURED: Tuning = Tuning {
        splice_min_area: SPLICE_MIN_AREA,
        splice_share: SPLICE_SHARE,
        wide: WIDE,
    };
    /// Every group spliced, every polygon listed wide.
    #[cfg(any(test, feature = "internals"))]
    pub(crate) const EVERY_PATH: Tuning = Tuning {
        splice_min_area: 0,
        splice_share: 0,
        wide: 0,
    };
}

/// Side of the buckets that find a cell's polygon, in cells.
const BUCKET: u32 = 32;

/// The chunk size a [`LiveOptions::default`] has, in cells, chosen with
/// `benches/live.rs` (`docs/live.md`, "Measured"): 1,000 random edits and one
/// update on caves 4096² take 1.5 ms in chunks of 8, 2.3 ms in 16, 5.0 ms in
/// 32 and 13.0 ms in 64 (a full re-trace: 47 ms); 16 keeps a 4096² map at
/// 65,536 chunk colliders (chunks of 8 would be four times as many) while a
/// single toggle stays at a few µs.
pub const DEFAULT_CHUNK_SIZE: u32 = 16;

/// Which colliders a [`LiveMap`] keeps (`docs/live.md`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Colliders {
    /// Whole polygons with holes, equal to a fresh [`crate::outlines`] trace
    /// (see [`LiveMap::polygons`], [`Changes::added`]).
    #[default]
    Polygons,
    /// Per chunk, the outline's own edges inside the chunk as oriented
    /// chains (solid on the left; open where the outline leaves the chunk,
    /// closed when a ring lies inside it). The cut along the chunk's border
    /// is not an edge, so bodies cross chunk borders without snagging.
    ChunkChains,
    /// Per chunk, what [`build`](crate::build) makes of the chunk's cells in
    /// this mode: pieces ([`ChunkColliders::pieces`]) for the piece modes;
    /// for [`Mode::Outlines`] and [`Mode::Bridged`], the chunk's clipped
    /// rings as closed chains. Closed shapes end at every chunk border, so
    /// bodies can bump there (see `docs/live.md` for what was measured);
    /// [`Mode::Slabs`] is the floor-safe choice inside a chunk.
    ChunkPieces(Mode),
}

impl Colliders {
    /// Whether colliders are kept per chunk.
    pub fn is_chunked(self) -> bool {
        !matches!(self, Colliders::Polygons)
    }
}

/// Options of a [`LiveMap`].
///
/// # Examples
///
/// ```
/// use tilepoly::{Colliders, Connectivity, LiveOptions};
/// let opts = LiveOptions::default()
///     .with_connectivity(Connectivity::Eight)
///     .with_chunk_size(16)
///     .with_colliders(Colliders::ChunkChains);
/// assert_eq!(opts.chunk_size, 16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct LiveOptions {
    /// Which cells form one polygon. Default: [`Connectivity::Four`].
    pub connectivity: Connectivity,
    /// Side of a chunk in cells, at least 1. Default: [`DEFAULT_CHUNK_SIZE`].
    pub chunk_size: u32,
    /// Which colliders are kept. Default: [`Colliders::Polygons`].
    pub colliders: Colliders,
}

impl Default for LiveOptions {
    fn default() -> Self {
        LiveOptions {
            connectivity: Connectivity::Four,
            chunk_size: DEFAULT_CHUNK_SIZE,
            colliders: Colliders::Polygons,
        }
    }
}

impl LiveOptions {
    /// Sets [`LiveOptions::connectivity`].
    pub fn with_connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }

    /// Sets [`LiveOptions::chunk_size`] (0 is taken as 1).
    pub fn with_chunk_size(mut self, chunk_size: u32) -> Self {
        self.chunk_size = chunk_size.max(1);
        self
    }

    /// Sets [`LiveOptions::colliders`].
    pub fn with_colliders(mut self, colliders: Colliders) -> Self {
        self.colliders = colliders;
        self
    }
}

/// A rectangle of cells: `width × height` cells from cell (x, y).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Rect {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width in cells.
    pub width: u32,
    /// Height in cells.
    pub height: u32,
}

impl Rect {
    /// The rectangle of `width × height` cells from cell (x, y).
    pub fn new(x: u32, y: u32, width: u32, height: u32) -> Rect {
        Rect {
            x,
            y,
            width,
            height,
        }
    }

    /// Whether it lies inside a `width × height` grid.
    fn fits(&self, width: u32, height: u32) -> bool {
        self.x as u64 + self.width as u64 <= width as u64
            && self.y as u64 + self.height as u64 <= height as u64
    }
}

/// One edit of a [`LiveMap`], for [`LiveMap::apply`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Edit {
    /// Cell (x, y) becomes solid or empty.
    Set {
        /// Column.
        x: u32,
        /// Row.
        y: u32,
        /// Solid or empty.
        solid: bool,
    },
    /// Every cell of `rect` becomes solid or empty.
    Fill {
        /// The cells.
        rect: Rect,
        /// Solid or empty.
        solid: bool,
    },
}

/// An oriented chain of lattice points: solid on the left of every edge, as
/// in rings. Open chains start and end on a chunk's border. A view into the
/// buffers of a [`Changes`] or a [`LiveMap`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Chain<'a> {
    /// The points, at least 2; a closed chain does not repeat its first point.
    pub points: &'a [Point],
    /// Whether the last point joins the first.
    pub closed: bool,
}

impl Chain<'_> {
    /// The points in world units, in an order that keeps the solid on the
    /// left in the world (reversed when the transform reverses rings; a
    /// closed chain keeps its first point, as [`Transform::ring_order`]).
    pub fn to_world(&self, transform: &Transform) -> Vec<[f64; 2]> {
        if self.closed {
            return transform.ring(self.points);
        }
        let mut out: Vec<[f64; 2]> = self.points.iter().map(|&p| transform.apply(p)).collect();
        if transform.reverses() {
            out.reverse();
        }
        out
    }
}

/// The colliders of one chunk: chains ([`Colliders::ChunkChains`]) or
/// pieces ([`Colliders::ChunkPieces`]) in map lattice coordinates. A chunk
/// with neither has no collider. A view into the flat buffers of a
/// [`Changes`] or a [`LiveMap`] (an update allocates nothing per chunk or
/// per chain: `docs/live.md`, "Measured").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ChunkColliders<'a> {
    /// The chunk's column and row (cells `chunk.0 × size …`, `chunk.1 × size …`).
    pub chunk: (u32, u32),
    /// The cells it covers.
    pub cells: Rect,
    /// The points of its chains or pieces, one after another.
    points: &'a [Point],
    /// Per chain or piece: where its points end in `points`, and whether
    /// it is a closed chain.
    ends: &'a [(u32, bool)],
    /// Whether `ends` are pieces, not chains.
    pieces: bool,
}

impl<'a> ChunkColliders<'a> {
    /// Its chains, in the order they were traced (none for pieces).
    pub fn chains(&self) -> impl ExactSizeIterator<Item = Chain<'a>> + 'a {
        let ends = if self.pieces { &[][..] } else { self.ends };
        runs(self.points, ends).map(|(points, closed)| Chain { points, closed })
    }

    /// Its pieces, each a ring as [`crate::Geometry::rings`] gives them
    /// (none for chains).
    pub fn pieces(&self) -> impl ExactSizeIterator<Item = &'a [Point]> + 'a {
        let ends = if self.pieces { self.ends } else { &[][..] };
        runs(self.points, ends).map(|(points, _)| points)
    }

    /// Whether the chunk has no collider.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }
}

/// One chunk's chains or pieces, owned (`Colliders::ChunkPieces`' store):
/// the flat buffers a chunk's chains are built in, and which of the two
/// they hold.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct ChunkBuf {
    runs: FlatChains,
    pieces: bool,
}

impl ChunkBuf {
    fn view(&self, chunk: (u32, u32), cells: Rect) -> ChunkColliders<'_> {
        ChunkColliders {
            chunk,
            cells,
            points: &self.runs.points,
            ends: &self.runs.ends,
            pieces: self.pieces,
        }
    }

    fn is_empty(&self) -> bool {
        self.runs.ends.is_empty()
    }
}

/// Chunks' colliders in shared buffers, in the order they were listed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
struct ChunkList {
    heads: Vec<Head>,
    points: Vec<Point>,
    ends: Vec<(u32, bool)>,
}

/// One chunk of a [`ChunkList`]: its runs start at `points` and `ends`
/// and reach the next chunk's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Head {
    chunk: (u32, u32),
    cells: Rect,
    points: usize,
    ends: usize,
    pieces: bool,
}

impl ChunkList {
    fn len(&self) -> usize {
        self.heads.len()
    }

    /// Appends a chunk whose runs are `points` cut at `ends` (from its
    /// first point).
    fn push(&mut self, c: ChunkColliders<'_>) {
        self.heads.push(Head {
            chunk: c.chunk,
            cells: c.cells,
            points: self.points.len(),
            ends: self.ends.len(),
            pieces: c.pieces,
        });
        let used = c.ends.last().map_or(0, |e| e.0 as usize);
        self.points.extend_from_slice(&c.points[..used]);
        self.ends.extend_from_slice(c.ends);
    }

    fn get(&self, i: usize) -> ChunkColliders<'_> {
        let h = self.heads[i];
        let (p1, e1) = self
            .heads
            .get(i + 1)
            .map_or((self.points.len(), self.ends.len()), |n| (n.points, n.ends));
        ChunkColliders {
            chunk: h.chunk,
            cells: h.cells,
            points: &self.points[h.points..p1],
            ends: &self.ends[h.ends..e1],
            pieces: h.pieces,
        }
    }
}

/// What one [`LiveMap::update`] changed.
///
/// With [`Colliders::Polygons`], `removed` and `added`: remove the colliders
/// of the removed ids, then add the new polygons. With chunked colliders,
/// [`Changes::chunks`]: each listed chunk's colliders replace all that chunk
/// had (an empty one means remove them).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Changes {
    /// Polygons that no longer exist, by id, ascending.
    pub removed: Vec<PolygonId>,
    /// New polygons, in canonical order (by first vertex, as [`crate::Outlines`]).
    pub added: Vec<(PolygonId, Polygon)>,
    /// Rebuilt chunks, by row then column ([`Changes::chunks`]).
    chunks: ChunkList,
    /// The map's size in cells (the extent [`Changes::to_world`] uses when
    /// the transform has none).
    pub size: (u32, u32),
}

/// [`Changes`] in world units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldChanges {
    /// As [`Changes::removed`].
    pub removed: Vec<PolygonId>,
    /// As [`Changes::added`]: each polygon's rings, outer first.
    pub added: Vec<(PolygonId, Vec<WorldRing>)>,
    /// As [`Changes::chunks`]: per chunk, its chains (points, closed) and pieces.
    pub chunks: Vec<WorldChunk>,
}

/// One chunk's colliders in world units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldChunk {
    /// As [`ChunkColliders::chunk`].
    pub chunk: (u32, u32),
    /// Each chain's points and whether it is closed.
    pub chains: Vec<(Vec<[f64; 2]>, bool)>,
    /// Each piece's ring.
    pub pieces: Vec<WorldRing>,
}

impl Changes {
    /// Whether nothing changed.
    pub fn is_empty(&self) -> bool {
        self.removed.is_empty() && self.added.is_empty() && self.chunks.len() == 0
    }

    /// The rebuilt chunks (chunked colliders), by row then column: each
    /// listed chunk's colliders replace all that chunk had (an empty one
    /// means remove them).
    pub fn chunks(&self) -> impl ExactSizeIterator<Item = ChunkColliders<'_>> + '_ {
        (0..self.chunks.len()).map(|i| self.chunks.get(i))
    }

    /// The changes in world units by `transform` (its extent, or the map's
    /// own when it has none), wound as [`Transform::ring`] winds rings.
    pub fn to_world(&self, transform: &Transform) -> WorldChanges {
        let t = transform.or_extent((0, 0), self.size.1);
        WorldChanges {
            removed: self.removed.clone(),
            added: self
                .added
                .iter()
                .map(|(id, p)| (*id, polygon_to_world(p, &t)))
                .collect(),
            chunks: self.chunks().map(|c| chunk_to_world(&c, &t)).collect(),
        }
    }
}

/// A polygon's rings in world units, outer first.
pub(crate) fn polygon_to_world(p: &Polygon, t: &Transform) -> Vec<WorldRing> {
    std::iter::once(&p.outer)
        .chain(&p.holes)
        .map(|r| t.ring(r))
        .collect()
}

/// A chunk's colliders in world units.
fn chunk_to_world(c: &ChunkColliders, t: &Transform) -> WorldChunk {
    WorldChunk {
        chunk: c.chunk,
        chains: c.chains().map(|ch| (ch.to_world(t), ch.closed)).collect(),
        pieces: c.pieces().map(|r| t.ring(r)).collect(),
    }
}

/// The solid cell on the left of edge `edge` of `ring` (from `ring[edge]` to
/// the next point, the last joining the first) at `distance` along it, in
/// lattice units from its start: what a game needs to find which tile a body
/// touched from a contact on that edge. `None` if there is no such edge, the
/// edge is not axis-aligned, or the distance is outside `[0, length]` (the
/// end is counted in the last cell). Works for [`Chain`]s too (edges
/// `0..points.len() - 1` of an open chain).
///
/// # Examples
///
/// ```
/// use tilepoly::{edge_cell, outlines, Grid, OutlineOptions};
/// let grid = Grid::from_fn(4, 2, |x, y| y == 1 || x == 3)?;
/// let out = outlines(&grid, &OutlineOptions::default());
/// let ring = out.polygon(0).unwrap().outer();
/// // Edge 0 runs along the top of (3, 0); the floor's top is edge 4.
/// assert_eq!(edge_cell(ring, 0, 0.5), Some((3, 0)));
/// assert_eq!(ring[4], tilepoly::Point::new(0, 1));
/// assert_eq!(edge_cell(ring, 4, 2.25), Some((2, 1)));
/// # Ok::<(), tilepoly::GridError>(())
/// ```
pub fn edge_cell(ring: &[Point], edge: usize, distance: f64) -> Option<(u32, u32)> {
    let a = *ring.get(edge)?;
    let b = ring[(edge + 1) % ring.len()];
    let (dx, dy) = ((b.x - a.x).signum(), (b.y - a.y).signum());
    if (dx != 0) == (dy != 0) {
        return None;
    }
    let len = (b.x - a.x).abs().max((b.y - a.y).abs()) as f64;
    if !(0.0..=len).contains(&distance) {
        return None;
    }
    let k = (distance.floor() as i64).min(len as i64 - 1);
    let p = (a.x as i64 + dx as i64 * k, a.y as i64 + dy as i64 * k);
    let q = (p.0 + dx as i64, p.1 + dy as i64);
    // The solid is on the left: the unit square spanned by p, q and p + (−dy, dx).
    let n = (p.0 - dy as i64, p.1 + dx as i64);
    let x = p.0.min(q.0).min(n.0);
    let y = p.1.min(q.1).min(n.1);
    Some((u32::try_from(x).ok()?, u32::try_from(y).ok()?))
}

/// What a [`LiveMap`] holds, in bytes ([`LiveMap::memory`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct Memory {
    /// The grid: one bit per cell.
    pub grid: usize,
    /// What finds a cell's polygon: a list per 32 × 32 cells, 4 bytes per
    /// polygon in each list whose cells its bounding box meets.
    pub index: usize,
    /// The colliders themselves (polygons or chunks) with what orders and
    /// names them (about 56 bytes per polygon) and edits not yet updated.
    pub output: usize,
}

/// Edited cells whose new polygons are traced in one window.
struct Group {
    /// x0, y0, x1, y1 (ends exclusive).
    window: [u32; 4],
    /// The slots of the polygons its cells touch.
    touched: BTreeSet<u32>,
    /// Its cells, (y, x).
    cells: BTreeSet<(u32, u32)>,
}

/// One live polygon.
#[derive(Clone, Debug)]
struct Live {
    id: PolygonId,
    flat: FlatRings,
    /// `0..number of rings`, for [`PolygonRef`]; empty for one ring (most
    /// polygons: no allocation).
    rings: Vec<u32>,
    /// Cells it spans: x0, y0, x1, y1 (ends exclusive).
    bbox: [u32; 4],
}

impl Live {
    fn view(&self) -> PolygonRef<'_> {
        let rings: &[u32] = if self.rings.is_empty() {
            &[0]
        } else {
            &self.rings
        };
        PolygonRef::new(&self.flat, rings)
    }

    fn first(&self) -> (i32, i32) {
        self.flat.points[0].yx()
    }

    /// Whether its rings are exactly `rings` (outer first).
    fn same_rings<'r>(&self, rings: impl ExactSizeIterator<Item = &'r [Point]>) -> bool {
        self.flat.len() == rings.len() && self.flat.rings().zip(rings).all(|(a, b)| a == b)
    }
}

/// A tile grid you edit while the game runs, keeping its collision geometry
/// up to date by re-tracing only what changed (`docs/live.md`).
///
/// One collision class per live map: for several classes, keep one live
/// map per class.
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Grid, LiveMap, LiveOptions, OutlineOptions, Rect};
/// let grid = Grid::from_fn(8, 4, |x, y| y == 3 || x == 0)?;
/// let mut live = LiveMap::new(grid, &LiveOptions::default());
/// let floor = live.polygon_at(4, 3).unwrap();
/// live.fill(Rect::new(5, 0, 2, 2), true)?; // a new block in the air
/// let changes = live.update();
/// assert!(changes.removed.is_empty() && changes.added.len() == 1);
/// assert_eq!(live.polygon_at(4, 3), Some(floor)); // untouched: same id
/// live.set(4, 3, false)?; // dig a hole in the floor
/// let changes = live.update();
/// assert_eq!(changes.removed, [floor]);
/// // Always what a fresh trace gives.
/// let fresh = outlines(live.grid(), &OutlineOptions::default()).to_polygons();
/// let now: Vec<_> = live.polygons().map(|(_, p)| p.to_polygon()).collect();
/// assert_eq!(now, fresh);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Debug)]
pub struct LiveMap {
    grid: Grid,
    options: LiveOptions,
    /// Cells changed since the last update: (y, x) → value at the last update.
    pending: FastMap<(u32, u32), bool>,
    next_id: u64,
    /// More cells edited since the last update than it remembers one by one.
    overflow: bool,
    // Whole polygons.
    slots: Vec<Option<Live>>,
    free: Vec<u32>,
    /// First vertex (y, x) → slot (a polygon's first vertex is its own).
    order: FastMap<(i32, i32), u32>,
    /// The slots in canonical order (by first vertex), sorted when first
    /// asked for after a change: an update's inserts and removals then
    /// cost a hash lookup each, not a walk down a tree.
    sorted: std::sync::OnceLock<Vec<u32>>,
    /// Id → slot.
    by_id: FastMap<PolygonId, u32>,
    /// Per bucket of `BUCKET²` cells (row-major), the slots of the polygons
    /// whose bounding box meets it.
    buckets: Vec<Vec<u32>>,
    /// The polygons whose boxes meet more than [`WIDE`] buckets, listed
    /// here instead (a polygon spanning the map would be in every bucket).
    wide: Vec<u32>,
    buckets_x: u32,
    // Chunks.
    /// `Colliders::ChunkPieces`: every chunk's colliders, by row then column.
    chunks: Vec<ChunkBuf>,
    /// `Colliders::ChunkChains`: every chunk's chains, an arena per row of
    /// chunks (so that growing or compacting one, in an update, copies a
    /// row's chains, not the map's).
    arena: Vec<crate::chunkchains::Arena>,
    chunks_x: u32,
    tracer: Tracer,
    /// A traced window (polygons' windows, chunk pieces).
    traced: crate::Outlines,
    /// The buffers of a chunk's chains.
    chain_scratch: crate::chunkchains::Scratch,
    splice_scratch: crate::splice::Scratch,
    tuning: Tuning,
    /// A chunk's chains as an update builds them.
    flat: FlatChains,
    /// A chunk's cells, cropped for its trace (its words reused).
    window: Grid,
}

impl LiveMap {
    /// A live map of `grid`, its colliders built at once.
    pub fn new(grid: Grid, options: &LiveOptions) -> LiveMap {
        Self::tuned(grid, options, Tuning::MEASURED)
    }

    /// [`LiveMap::new`] with the given paths' thresholds.
    pub(crate) fn tuned(grid: Grid, options: &LiveOptions, tuning: Tuning) -> LiveMap {
        let options = options.with_chunk_size(options.chunk_size);
        let cs = options.chunk_size;
        let chunks_x = grid.width().div_ceil(cs);
        let mut live = LiveMap {
            buckets: vec![
                Vec::new();
                (grid.width().div_ceil(BUCKET) * grid.height().div_ceil(BUCKET)) as usize
            ],
            buckets_x: grid.width().div_ceil(BUCKET),
            wide: Vec::new(),
            grid,
            options,
            pending: FastMap::default(),
            next_id: 0,
            overflow: false,
            slots: Vec::new(),
            free: Vec::new(),
            order: FastMap::default(),
            sorted: std::sync::OnceLock::new(),
            by_id: FastMap::default(),
            chunks: Vec::new(),
            arena: Vec::new(),
            chunks_x,
            tracer: Tracer::new(),
            traced: Default::default(),
            chain_scratch: Default::default(),
            window: Grid::new(0, 0).expect("an empty grid"),
            flat: FlatChains::default(),
            splice_scratch: Default::default(),
            tuning,
        };
        if options.colliders == Colliders::ChunkChains {
            let chunks_y = live.grid.height().div_ceil(cs);
            for cy in 0..chunks_y {
                let mut row = crate::chunkchains::Arena::new(chunks_x as usize);
                for cx in 0..chunks_x {
                    live.chains_into(cx, cy);
                    row.set(cx as usize, &live.flat);
                }
                row.shrink_to_fit();
                live.arena.push(row);
            }
        } else if options.colliders.is_chunked() {
            let chunks_y = live.grid.height().div_ceil(cs);
            for cy in 0..chunks_y {
                for cx in 0..chunks_x {
                    let chunk = live.chunk(cx, cy);
                    live.chunks.push(chunk);
                }
            }
        } else {
            let opts = live.outline_options();
            let traced = live.tracer.outlines(&live.grid, &opts);
            for p in traced.polygons() {
                let points = p.rings().map(<[Point]>::len).sum();
                let mut flat = FlatRings::with_capacity(points, p.rings().len());
                for ring in p.rings() {
                    flat.push_ring(ring.iter().copied());
                }
                live.insert(flat);
            }
        }
        live
    }

    fn outline_options(&self) -> OutlineOptions {
        OutlineOptions::default().with_connectivity(self.options.connectivity)
    }

    /// The options it was made with.
    pub fn options(&self) -> &LiveOptions {
        &self.options
    }

    /// The grid as edited so far (edits since the last [`LiveMap::update`] included).
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Whether there are edits that the next [`LiveMap::update`] will trace.
    pub fn has_pending(&self) -> bool {
        self.overflow || !self.pending.is_empty()
    }

    /// Sets cell (x, y); takes effect in the colliders at the next [`LiveMap::update`].
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] outside the grid (nothing changes).
    pub fn set(&mut self, x: u32, y: u32, solid: bool) -> Result<(), GridError> {
        let was = self.grid.get(x, y);
        self.grid.set(x, y, solid)?;
        if was != solid && !self.overflow {
            if self.pending.len() >= pending_limit(self.grid.width(), self.grid.height()) {
                // Too many edited cells to remember one by one: the next
                // update compares everything instead (memory stays bounded).
                self.overflow = true;
                self.pending.clear();
                return Ok(());
            }
            match self.pending.entry((y, x)) {
                // Back to what the colliders show: nothing to do any more.
                Entry::Occupied(e) if *e.get() == solid => {
                    e.remove();
                }
                Entry::Occupied(_) => {}
                Entry::Vacant(e) => {
                    e.insert(was);
                }
            }
        }
        Ok(())
    }

    /// Sets every cell of `rect`.
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] if `rect` does not fit in the grid (nothing changes).
    pub fn fill(&mut self, rect: Rect, solid: bool) -> Result<(), GridError> {
        self.check(&rect)?;
        for y in rect.y..rect.y + rect.height {
            for x in rect.x..rect.x + rect.width {
                self.set(x, y, solid)?;
            }
        }
        Ok(())
    }

    fn check(&self, rect: &Rect) -> Result<(), GridError> {
        if rect.fits(self.grid.width(), self.grid.height()) {
            return Ok(());
        }
        Err(GridError::OutOfBounds {
            x: rect.x.saturating_add(rect.width.saturating_sub(1)),
            y: rect.y.saturating_add(rect.height.saturating_sub(1)),
            width: self.grid.width(),
            height: self.grid.height(),
        })
    }

    /// Applies `edits` in order.
    ///
    /// # Errors
    ///
    /// [`GridError::OutOfBounds`] if any edit falls outside the grid; then
    /// none is applied.
    pub fn apply(&mut self, edits: impl IntoIterator<Item = Edit>) -> Result<(), GridError> {
        let edits: Vec<Edit> = edits.into_iter().collect();
        for e in &edits {
            match *e {
                Edit::Set { x, y, .. } => self.check(&Rect::new(x, y, 1, 1))?,
                Edit::Fill { rect, .. } => self.check(&rect)?,
            }
        }
        for e in edits {
            match e {
                Edit::Set { x, y, solid } => self.set(x, y, solid)?,
                Edit::Fill { rect, solid } => self.fill(rect, solid)?,
            }
        }
        Ok(())
    }

    /// Brings the colliders up to date with the edits since the last update
    /// and says what changed.
    pub fn update(&mut self) -> Changes {
        let mut changes = Changes {
            size: (self.grid.width(), self.grid.height()),
            ..Changes::default()
        };
        if self.overflow {
            self.rebuild(&mut changes);
            self.overflow = false;
            return changes;
        }
        if self.pending.is_empty() {
            return changes;
        }
        if self.options.colliders.is_chunked() {
            self.update_chunks(&mut changes);
        } else {
            self.update_polygons(&mut changes);
        }
        self.pending.clear();
        changes
    }

    /// Everything it has as of the last update, as the changes from an empty
    /// map: every polygon added (canonical order), every chunk with
    /// colliders listed. What an engine applies first.
    pub fn snapshot(&self) -> Changes {
        let mut chunks = ChunkList::default();
        for c in self.chunks() {
            chunks.push(c);
        }
        Changes {
            added: self
                .polygons()
                .map(|(id, p)| (id, p.to_polygon()))
                .collect(),
            chunks,
            size: (self.grid.width(), self.grid.height()),
            ..Changes::default()
        }
    }

    /// The live polygons in canonical order (by first vertex, as a fresh
    /// [`crate::outlines`] lists them) as of the last update; none with
    /// chunked colliders. The first call after an update that changed
    /// polygons sorts them (n log n; later calls reuse that order): an
    /// engine applying [`Changes`] needs no call at all.
    pub fn polygons(&self) -> impl Iterator<Item = (PolygonId, PolygonRef<'_>)> + '_ {
        self.canonical().iter().map(move |&s| {
            let live = self.slots[s as usize]
                .as_ref()
                .expect("ordered slots are live");
            (live.id, live.view())
        })
    }

    /// The live polygons' slots in canonical order.
    fn canonical(&self) -> &[u32] {
        self.sorted.get_or_init(|| {
            let mut by_first: Vec<((i32, i32), u32)> =
                self.order.iter().map(|(&k, &s)| (k, s)).collect();
            by_first.sort_unstable();
            by_first.into_iter().map(|(_, s)| s).collect()
        })
    }

    /// Number of live polygons.
    pub fn num_polygons(&self) -> usize {
        self.order.len()
    }

    /// The live polygon `id`, if it still exists.
    pub fn polygon(&self, id: PolygonId) -> Option<PolygonRef<'_>> {
        let s = *self.by_id.get(&id)?;
        self.slots[s as usize].as_ref().map(Live::view)
    }

    /// The polygon solid cell (x, y) belongs to, as of the last update;
    /// `None` for an empty cell, outside the grid, or with chunked colliders.
    pub fn polygon_at(&self, x: u32, y: u32) -> Option<PolygonId> {
        if self.options.colliders.is_chunked() || self.overflow || !self.old_get(x as i64, y as i64)
        {
            return None;
        }
        let s = self.old_slot(x, y);
        Some(self.slots[s as usize].as_ref()?.id)
    }

    /// Every chunk's colliders (chunked colliders only), by row then column;
    /// chunks without colliders left out. (Each is made from the live map's
    /// own buffers as it is met: `snapshot` collects them.)
    pub fn chunks(&self) -> impl Iterator<Item = ChunkColliders<'_>> + '_ {
        (0..self.num_chunks())
            .filter(|&i| !self.chunk_is_empty(i))
            .map(|i| self.colliders_of(i))
    }

    /// The colliders of the chunk holding cell (x, y) (chunked colliders only).
    pub fn chunk_at(&self, x: u32, y: u32) -> Option<ChunkColliders<'_>> {
        let cs = self.options.chunk_size;
        if x >= self.grid.width() || y >= self.grid.height() || self.num_chunks() == 0 {
            return None;
        }
        Some(self.colliders_of(((y / cs) * self.chunks_x + x / cs) as usize))
    }

    /// Number of chunks (0 without chunked colliders).
    fn num_chunks(&self) -> usize {
        match self.options.colliders {
            Colliders::Polygons => 0,
            _ => {
                self.chunks_x as usize
                    * self.grid.height().div_ceil(self.options.chunk_size) as usize
            }
        }
    }

    fn chunk_is_empty(&self, i: usize) -> bool {
        if self.options.colliders == Colliders::ChunkChains {
            let cx = self.chunks_x as usize;
            self.arena[i / cx].is_empty(i % cx)
        } else {
            self.chunks[i].is_empty()
        }
    }

    /// Chunk `i`'s colliders.
    fn colliders_of(&self, i: usize) -> ChunkColliders<'_> {
        let (cx, cy) = (i as u32 % self.chunks_x, i as u32 / self.chunks_x);
        let cells = self.chunk_cells(cx, cy);
        if self.options.colliders != Colliders::ChunkChains {
            return self.chunks[i].view((cx, cy), cells);
        }
        let (points, ends) = self.arena[cy as usize].runs(cx as usize);
        ChunkColliders {
            chunk: (cx, cy),
            cells,
            points,
            ends,
            pieces: false,
        }
    }

    /// The cells of chunk (cx, cy).
    fn chunk_cells(&self, cx: u32, cy: u32) -> Rect {
        let cs = self.options.chunk_size;
        let (x0, y0) = (cx * cs, cy * cs);
        Rect::new(
            x0,
            y0,
            cs.min(self.grid.width() - x0),
            cs.min(self.grid.height() - y0),
        )
    }

    /// What it holds on the heap, in bytes, from its buffers' capacities.
    pub fn memory(&self) -> Memory {
        use std::mem::size_of;
        let grid = self.grid.words_len() * 8;
        let buckets = self.buckets.capacity() * size_of::<Vec<u32>>()
            + self.buckets.iter().map(|b| b.capacity() * 4).sum::<usize>()
            + self.wide.capacity() * 4;
        // Hash map entries with their keys, values and overhead, and the sorted slots.
        let maps = self.order.capacity() * 16
            + self.sorted.get().map_or(0, Vec::capacity) * 4
            + self.by_id.capacity() * 24
            + self.pending.len() * 32;
        let mut output =
            self.slots.capacity() * size_of::<Option<Live>>() + self.free.capacity() * 4;
        for live in self.slots.iter().flatten() {
            output += live.flat.points.capacity() * 8
                + live.flat.ring_starts.capacity() * 4
                + live.rings.capacity() * 4;
        }
        output += self.arena.iter().map(|a| a.memory()).sum::<usize>()
            + self.chunks.capacity() * size_of::<ChunkBuf>();
        for c in &self.chunks {
            output += c.runs.points.capacity() * size_of::<Point>()
                + c.runs.ends.capacity() * size_of::<(u32, bool)>();
        }
        Memory {
            grid,
            index: buckets,
            output: output + maps,
        }
    }

    // --- whole polygons -------------------------------------------------

    /// Cell (x, y) as of the last update; outside is empty.
    fn old_get(&self, x: i64, y: i64) -> bool {
        if x < 0 || y < 0 || x >= self.grid.width() as i64 || y >= self.grid.height() as i64 {
            return false;
        }
        let (x, y) = (x as u32, y as u32);
        match self.pending.get(&(y, x)) {
            Some(&old) => old,
            None => self.grid.get(x, y),
        }
    }

    /// The slot of the polygon holding cell (x, y), solid as of the last
    /// update: of the polygons whose bounding box holds the cell, the one
    /// whose rings enclose its centre; the largest needs no test, since
    /// exactly one holds a solid cell.
    fn old_slot(&self, x: u32, y: u32) -> u32 {
        let bucket = self.buckets[((y / BUCKET) * self.buckets_x + x / BUCKET) as usize]
            .iter()
            .chain(&self.wide);
        let live = |s: u32| {
            self.slots[s as usize]
                .as_ref()
                .expect("bucketed slots are live")
        };
        let holds = |s: &u32| {
            let b = live(*s).bbox;
            b[0] <= x && x < b[2] && b[1] <= y && y < b[3]
        };
        // The candidate with the most vertices (ties: the lowest slot).
        let largest = bucket
            .clone()
            .filter(|s| holds(s))
            .max_by_key(|&&s| (live(s).flat.points.len(), std::cmp::Reverse(s)))
            .copied()
            .expect("a solid cell lies in some polygon's box");
        bucket
            .filter(|s| holds(s))
            .copied()
            .find(|&s| s != largest && encloses(&live(s).flat, x, y))
            .unwrap_or(largest)
    }

    /// Adds a polygon (its rings, outer first, in map coordinates).
    fn insert(&mut self, flat: FlatRings) -> PolygonId {
        let (mut x0, mut y0, mut x1, mut y1) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
        for q in &flat.points {
            (x0, y0, x1, y1) = (x0.min(q.x), y0.min(q.y), x1.max(q.x), y1.max(q.y));
        }
        let id = PolygonId(self.next_id);
        self.next_id += 1;
        let live = Live {
            id,
            rings: if flat.len() > 1 {
                (0..flat.len() as u32).collect()
            } else {
                Vec::new()
            },
            flat,
            bbox: [x0 as u32, y0 as u32, x1 as u32, y1 as u32],
        };
        let slot = match self.free.pop() {
            Some(s) => s,
            None => {
                self.slots.push(None);
                self.slots.len() as u32 - 1
            }
        };
        if wide(live.bbox, self.tuning.wide) {
            self.wide.push(slot);
        } else {
            for b in self.buckets_of(live.bbox) {
                self.buckets[b].push(slot);
            }
        }
        self.order.insert(live.first(), slot);
        self.sorted.take();
        self.by_id.insert(id, slot);
        self.slots[slot as usize] = Some(live);
        id
    }

    /// The buckets a bounding box meets.
    fn buckets_of(&self, bbox: [u32; 4]) -> impl Iterator<Item = usize> + use<> {
        let bx = self.buckets_x;
        let [x0, y0, x1, y1] = bbox;
        (y0 / BUCKET..=(y1 - 1) / BUCKET).flat_map(move |by| {
            (x0 / BUCKET..=(x1 - 1) / BUCKET).map(move |b| (by * bx + b) as usize)
        })
    }

    /// Adds an owned polygon (in map coordinates).
    fn insert_owned(&mut self, polygon: &Polygon) -> PolygonId {
        let points = polygon.outer.len() + polygon.holes.iter().map(Vec::len).sum::<usize>();
        let mut flat = FlatRings::with_capacity(points, 1 + polygon.holes.len());
        for ring in std::iter::once(&polygon.outer).chain(&polygon.holes) {
            flat.push_ring(ring.iter().copied());
        }
        self.insert(flat)
    }

    /// Removes the polygon in `slot`.
    fn remove(&mut self, slot: u32) -> PolygonId {
        let live = self.slots[slot as usize]
            .take()
            .expect("removed slots are live");
        if wide(live.bbox, self.tuning.wide) {
            if let Some(k) = self.wide.iter().position(|&s| s == slot) {
                self.wide.swap_remove(k);
            }
        } else {
            for b in self.buckets_of(live.bbox) {
                let list = &mut self.buckets[b];
                if let Some(k) = list.iter().position(|&s| s == slot) {
                    list.swap_remove(k);
                }
            }
        }
        self.order.remove(&live.first());
        self.sorted.take();
        self.by_id.remove(&live.id);
        self.free.push(slot);
        live.id
    }

    fn update_polygons(&mut self, changes: &mut Changes) {
        let neighbours: &[(i64, i64)] = match self.options.connectivity {
            Connectivity::Four => &[(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)],
            Connectivity::Eight => &[
                (0, 0),
                (-1, 0),
                (1, 0),
                (0, -1),
                (0, 1),
                (-1, -1),
                (1, -1),
                (-1, 1),
                (1, 1),
            ],
        };
        let mut cells: Vec<(u32, u32)> = self.pending.keys().copied().collect();
        cells.sort_unstable();
        // A lone cell (none of its neighbours by the connectivity solid or
        // edited) is a polygon of its own, the unit square, before or after
        // its edit: it is added or removed without a trace, and taken out of
        // the edits first, so that what follows sees it as done (as if an
        // update of it alone had come before). A block placed in the air or
        // knocked out of it, and most of a batch of random edits on an open map.
        let mut lone_removed: Vec<PolygonId> = Vec::new();
        let mut lone_added: Vec<(PolygonId, Polygon)> = Vec::new();
        cells.retain(|&(y, x)| {
            let lone = neighbours[1..].iter().all(|&(dx, dy)| {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                let edited =
                    || nx >= 0 && ny >= 0 && self.pending.contains_key(&(ny as u32, nx as u32));
                !self.grid.get_i(nx, ny) && !edited()
            });
            if !lone {
                return true;
            }
            // No neighbour of a lone cell is edited, so no other cell's test
            // looks it up: it leaves the edits at once.
            self.pending.remove(&(y, x));
            if self.grid.get(x, y) {
                let (x, y) = (x as i32, y as i32);
                let square = Polygon {
                    outer: vec![
                        Point::new(x, y),
                        Point::new(x + 1, y),
                        Point::new(x + 1, y + 1),
                        Point::new(x, y + 1),
                    ],
                    holes: Vec::new(),
                };
                let id = self.insert_owned(&square);
                lone_added.push((id, square));
            } else {
                // Its polygon was the square, whose first vertex is the cell's corner.
                let slot = *self
                    .order
                    .get(&(y as i32, x as i32))
                    .expect("a lone solid cell is a polygon");
                lone_removed.push(self.remove(slot));
            }
            false
        });
        if cells.is_empty() {
            merge_lone(changes, lone_removed, lone_added);
            return;
        }
        // Per edited cell, the polygons it touches: those holding it or a cell
        // next to it (by the connectivity), as of the last update.
        let mut touches: Vec<Vec<u32>> = Vec::with_capacity(cells.len());
        for &(y, x) in &cells {
            let mut t = Vec::new();
            if self.old_get(x as i64, y as i64) {
                // Its solid neighbours (by the connectivity) were in its own polygon.
                touches.push(vec![self.old_slot(x, y)]);
                continue;
            }
            for &(dx, dy) in &neighbours[1..] {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                if self.old_get(nx, ny) {
                    let s = self.old_slot(nx as u32, ny as u32);
                    if !t.contains(&s) {
                        t.push(s);
                    }
                }
            }
            touches.push(t);
        }
        // A group whose window is much larger than its edits is re-made
        // around its edits only (`splice`). Its windows (merged boxes) reach
        // further than a cell from its edits: a window, or the ring of cells
        // around it, that holds another group's edited cell puts the two
        // groups in one (the splice takes every cell in its windows as its
        // own edits' result, and the old rings outside them as unchanged).
        let mut joins: Vec<(usize, usize)> = Vec::new();
        let (groups, local) = loop {
            let groups = self.groups(&cells, &touches, &joins);
            let local: Vec<Option<Windows>> = groups
                .iter()
                .map(|g| {
                    let area = cells_in(g.window);
                    if area < self.tuning.splice_min_area {
                        return None;
                    }
                    let windows = Windows::around(g.cells.iter().map(|&(y, x)| (x, y)));
                    (windows.area() * self.tuning.splice_share <= area).then_some(windows)
                })
                .collect();
            let before = joins.len();
            for (g, windows) in groups.iter().zip(&local) {
                let Some(windows) = windows else { continue };
                let own = g.cells.first().expect("a group has a cell");
                let own = cells
                    .binary_search(own)
                    .expect("a group's cells are edited");
                for r in &windows.rects {
                    let [x0, y0, x1, y1] = r.map(|v| v.max(0) as u32);
                    let (x0, y0) = (x0.saturating_sub(1), y0.saturating_sub(1));
                    let from = cells.partition_point(|&(y, _)| y < y0);
                    for (i, &(y, x)) in cells.iter().enumerate().skip(from) {
                        if y > y1 {
                            break;
                        }
                        if x0 <= x && x <= x1 && !g.cells.contains(&(y, x)) {
                            joins.push((own, i));
                        }
                    }
                }
            }
            if joins.len() == before {
                break (groups, local);
            }
        };
        let covered: u64 = groups
            .iter()
            .zip(&local)
            .map(|(g, l)| l.as_ref().map_or(cells_in(g.window), Windows::area))
            .sum();
        if whole_trace_pays(covered, self.grid.width(), self.grid.height()) {
            // The lone squares are live already: the comparison keeps them.
            self.rebuild(changes);
            merge_lone(changes, lone_removed, lone_added);
            return;
        }
        // Every polygon of the new grid made of a group's touched polygons'
        // cells or edited cells lies inside the group's window, and is one of
        // the window's own polygons: trace the window, keep those.
        let opts = self.outline_options();
        let mut fresh: Vec<((i32, i32), Polygon)> = Vec::new();
        let mut touched_all: BTreeSet<u32> = BTreeSet::new();
        for (group, local) in groups.iter().zip(&local) {
            if let Some(windows) = local {
                self.splice_group(windows, &group.touched, &mut fresh, &mut touched_all);
                continue;
            }
            let [x0, y0, x1, y1] = group.window;
            self.window.reset(x1 - x0, y1 - y0);
            self.grid.crop_into(x0, y0, &mut self.window);
            let mut traced = std::mem::take(&mut self.traced);
            self.tracer.outlines_into(&self.window, &opts, &mut traced);
            for p in traced.polygons() {
                // Its first vertex is the top-left corner of one of its cells.
                let v = p.outer()[0];
                let (cx, cy) = (v.x as u32 + x0, v.y as u32 + y0);
                // A live polygon with that first vertex: an untouched one is
                // this polygon (untouched polygons stay as they are, perhaps
                // cut by the window's edge), and a touched one held its
                // first cell, which is unedited (or it would be in `cells`).
                let known = self.order.get(&(cy as i32, cx as i32));
                let ours = group.cells.contains(&(cy, cx))
                    || match known {
                        Some(s) => group.touched.contains(s),
                        None => {
                            !self.pending.contains_key(&(cy, cx))
                                && group.touched.contains(&self.old_slot(cx, cy))
                        }
                    };
                if ours {
                    let (dx, dy) = (x0 as i32, y0 as i32);
                    let moved = |r: &[Point]| -> Vec<Point> {
                        r.iter().map(|q| Point::new(q.x + dx, q.y + dy)).collect()
                    };
                    let polygon = Polygon {
                        outer: moved(p.outer()),
                        holes: p.holes().map(moved).collect(),
                    };
                    fresh.push((polygon.outer[0].yx(), polygon));
                }
            }
            self.traced = traced;
            touched_all.extend(group.touched.iter().copied());
        }
        let mut removed: Vec<PolygonId> = touched_all.iter().map(|&s| self.remove(s)).collect();
        removed.sort_unstable();
        changes.removed = removed;
        fresh.sort_by_key(|(first, _)| *first);
        for (_, polygon) in fresh {
            let id = self.insert_owned(&polygon);
            changes.added.push((id, polygon));
        }
        merge_lone(changes, lone_removed, lone_added);
    }

    /// Re-makes the polygons with a cell in `windows` and the `touched` ones
    /// (`splice`): those that changed go to `gone`, their new forms to `fresh`;
    /// the others keep their ids.
    fn splice_group(
        &mut self,
        windows: &Windows,
        touched: &BTreeSet<u32>,
        fresh: &mut Vec<((i32, i32), Polygon)>,
        gone: &mut BTreeSet<u32>,
    ) {
        // The polygons with a cell in a window (by their boxes: more is only slower).
        let mut old: BTreeSet<u32> = touched.clone();
        let (w, h) = (self.grid.width() as i32, self.grid.height() as i32);
        for r in &windows.rects {
            let c = [r[0].max(0), r[1].max(0), r[2].min(w), r[3].min(h)];
            if c[0] >= c[2] || c[1] >= c[3] {
                continue;
            }
            let cells = [c[0] as u32, c[1] as u32, c[2] as u32, c[3] as u32];
            let bucketed = self.buckets_of(cells).flat_map(|b| &self.buckets[b]);
            for &slot in bucketed.chain(&self.wide) {
                let bb = self.slots[slot as usize].as_ref().expect("live").bbox;
                if bb[0] < cells[2] && cells[0] < bb[2] && bb[1] < cells[3] && cells[1] < bb[3] {
                    old.insert(slot);
                }
            }
        }
        let made = splice::splice(
            &self.grid,
            old.iter()
                .map(|&s| &self.slots[s as usize].as_ref().expect("live").flat),
            windows,
            self.options.connectivity,
            &mut self.tracer,
            &mut self.splice_scratch,
        );
        let mut kept: BTreeSet<u32> = BTreeSet::new();
        for p in 0..made.num_polygons() {
            let rings = made.rings_of(p);
            let first = made.ring(rings[0])[0].yx();
            let same = self.order.get(&first).copied().filter(|s| {
                old.contains(s)
                    && self.slots[*s as usize]
                        .as_ref()
                        .expect("live")
                        .same_rings(rings.iter().map(|&r| made.ring(r)))
            });
            match same {
                Some(s) => {
                    kept.insert(s);
                }
                None => {
                    let polygon = Polygon {
                        outer: made.ring(rings[0]).to_vec(),
                        holes: rings[1..].iter().map(|&r| made.ring(r).to_vec()).collect(),
                    };
                    fresh.push((first, polygon));
                }
            }
        }
        gone.extend(old.difference(&kept).copied());
    }

    /// Groups edited cells whose new polygons may meet: cells touching the
    /// same polygon, and cells a cell apart (diagonals included). A new
    /// polygon is made of its group's edited cells and the cells of the
    /// polygons they touch (any other polygon next to it would be touched,
    /// and another group's edited cell next to it would be in the group), so
    /// it never reaches past its group's window: the box of those cells.
    /// Windows of different groups may overlap; each group keeps only the
    /// polygons that are its own (`update_polygons`, by their first cells).
    /// `joins`: pairs of cells put in one group besides.
    fn groups(
        &self,
        cells: &[(u32, u32)],
        touches: &[Vec<u32>],
        joins: &[(usize, usize)],
    ) -> Vec<Group> {
        use crate::splice::{find, union};
        let n = cells.len();
        let mut parent: Vec<usize> = (0..n).collect();
        // Cells touching the same polygon: (slot, cell) pairs, sorted.
        let mut by_slot: Vec<(u32, usize)> = touches
            .iter()
            .enumerate()
            .flat_map(|(i, t)| t.iter().map(move |&s| (s, i)))
            .collect();
        by_slot.sort_unstable();
        for w in by_slot.windows(2) {
            if w[0].0 == w[1].0 {
                union(&mut parent, w[0].1, w[1].1);
            }
        }
        for &(a, b) in joins {
            union(&mut parent, a, b);
        }
        // Cells a cell apart, from `cells` sorted by (y, x): the next cell in
        // the row, and the three below.
        for (i, &(y, x)) in cells.iter().enumerate() {
            if cells.get(i + 1) == Some(&(y, x + 1)) {
                union(&mut parent, i, i + 1);
            }
            let from = cells.partition_point(|&c| c < (y + 1, x.saturating_sub(1)));
            for (j, &(cy, cx)) in cells.iter().enumerate().skip(from) {
                if cy != y + 1 || cx > x + 1 {
                    break;
                }
                union(&mut parent, i, j);
            }
        }
        let mut groups: BTreeMap<usize, Group> = BTreeMap::new();
        for i in 0..n {
            let r = find(&mut parent, i);
            let (y, x) = cells[i];
            let mut b = [x, y, x + 1, y + 1];
            for &s in &touches[i] {
                let bb = self.slots[s as usize].as_ref().expect("live").bbox;
                b = [
                    b[0].min(bb[0]),
                    b[1].min(bb[1]),
                    b[2].max(bb[2]),
                    b[3].max(bb[3]),
                ];
            }
            let g = groups.entry(r).or_insert_with(|| Group {
                window: b,
                touched: BTreeSet::new(),
                cells: BTreeSet::new(),
            });
            let e = &mut g.window;
            *e = [
                e[0].min(b[0]),
                e[1].min(b[1]),
                e[2].max(b[2]),
                e[3].max(b[3]),
            ];
            g.cells.insert(cells[i]);
            g.touched.extend(touches[i].iter().copied());
        }
        groups.into_values().collect()
    }

    // --- chunks ---------------------------------------------------------

    /// An update after more edited cells than it remembers: everything
    /// traced again and compared, so what did not change keeps its id (or
    /// is not listed, for chunks).
    fn rebuild(&mut self, changes: &mut Changes) {
        if self.options.colliders.is_chunked() {
            let (cw, ch) = (
                self.chunks_x,
                self.grid.height().div_ceil(self.options.chunk_size),
            );
            for cy in 0..ch {
                for cx in 0..cw {
                    self.refresh_chunk(cx, cy, changes);
                }
            }
            return;
        }
        let opts = self.outline_options();
        let traced = self.tracer.outlines(&self.grid, &opts);
        // Both lists are in canonical order (by first vertex, and no two
        // polygons share one): walk them side by side.
        let mut gone: Vec<u32> = Vec::new();
        let mut fresh: Vec<usize> = Vec::new();
        let mut ordered: Vec<((i32, i32), u32)> =
            self.order.iter().map(|(&k, &s)| (k, s)).collect();
        ordered.sort_unstable();
        let mut old = ordered.into_iter().peekable();
        for (i, p) in traced.polygons().enumerate() {
            let first = p.outer()[0].yx();
            while let Some(&(k, s)) = old.peek() {
                if k >= first {
                    break;
                }
                gone.push(s);
                old.next();
            }
            let same = match old.peek() {
                Some(&(k, s)) if k == first => {
                    old.next();
                    let same = self.slots[s as usize]
                        .as_ref()
                        .expect("ordered slots are live")
                        .same_rings(p.rings());
                    if !same {
                        gone.push(s);
                    }
                    same
                }
                _ => false,
            };
            if !same {
                fresh.push(i);
            }
        }
        gone.extend(old.map(|(_, s)| s));
        let mut removed: Vec<PolygonId> = gone.into_iter().map(|s| self.remove(s)).collect();
        removed.sort_unstable();
        changes.removed = removed;
        for i in fresh {
            let p = traced.polygon(i).expect("traced").to_polygon();
            let id = self.insert_owned(&p);
            changes.added.push((id, p));
        }
    }

    fn update_chunks(&mut self, changes: &mut Changes) {
        let cs = self.options.chunk_size;
        let (cw, ch) = (self.chunks_x, self.grid.height().div_ceil(cs));
        // A cell's own chunk, and with chains the chunk across a border it
        // lies on if that chunk's cell facing it is solid: whether the unit
        // edge between them is outline there depends on both cells. (That
        // chunk's chains depend on no other outside cell, and pieces on none:
        // each chunk is traced with what lies outside it empty.)
        // (Listed, then sorted: a set's insertions cost more than the sort.)
        let chains = self.options.colliders == Colliders::ChunkChains;
        let solid = |x: u32, y: u32| chains && self.grid.get(x, y);
        let mut dirty: Vec<(u32, u32)> = Vec::with_capacity(self.pending.len() * 2);
        for &(y, x) in self.pending.keys() {
            let (cx, cy) = (x / cs, y / cs);
            dirty.push((cy, cx));
            if x % cs == 0 && cx > 0 && solid(x - 1, y) {
                dirty.push((cy, cx - 1));
            }
            if x % cs == cs - 1 && cx + 1 < cw && solid(x + 1, y) {
                dirty.push((cy, cx + 1));
            }
            if y % cs == 0 && cy > 0 && solid(x, y - 1) {
                dirty.push((cy - 1, cx));
            }
            if y % cs == cs - 1 && cy + 1 < ch && solid(x, y + 1) {
                dirty.push((cy + 1, cx));
            }
        }
        dirty.sort_unstable();
        dirty.dedup();
        for (cy, cx) in dirty {
            self.refresh_chunk(cx, cy, changes);
        }
    }

    /// Rebuilds chunk (cx, cy) and lists it in `changes` if it differs.
    fn refresh_chunk(&mut self, cx: u32, cy: u32, changes: &mut Changes) {
        let i = (cy * self.chunks_x + cx) as usize;
        if self.options.colliders == Colliders::ChunkChains {
            // Built in the flat buffers first: an unchanged chunk allocates nothing.
            self.chains_into(cx, cy);
            let row = &mut self.arena[cy as usize];
            if row.same_as(cx as usize, &self.flat) {
                return;
            }
            row.set(cx as usize, &self.flat);
            // Copied into the changes' shared buffers: nothing allocated
            // per chunk or per chain (that was a third of a 1,000-edit
            // batch on the 4096² platformer in chunks of 16).
            changes.chunks.push(ChunkColliders {
                chunk: (cx, cy),
                cells: self.chunk_cells(cx, cy),
                points: &self.flat.points,
                ends: &self.flat.ends,
                pieces: false,
            });
            return;
        }
        let new = self.chunk(cx, cy);
        if self.chunks[i] != new {
            self.chunks[i] = new;
            changes
                .chunks
                .push(self.chunks[i].view((cx, cy), self.chunk_cells(cx, cy)));
        }
    }

    /// Chunk (cx, cy)'s chains from the current grid, into `self.flat`.
    fn chains_into(&mut self, cx: u32, cy: u32) {
        let Rect {
            x: x0,
            y: y0,
            width: w,
            height: h,
        } = self.chunk_cells(cx, cy);
        let four = self.options.connectivity == Connectivity::Four;
        let (s, out) = (&mut self.chain_scratch, &mut self.flat);
        crate::chunkchains::chunk_chains(&self.grid, [x0, y0, w, h], four, s, out);
    }

    /// Chunk (cx, cy)'s colliders (`Colliders::ChunkPieces`) from the current grid.
    fn chunk(&mut self, cx: u32, cy: u32) -> ChunkBuf {
        let cells = self.chunk_cells(cx, cy);
        let (x0, y0, w, h) = (cells.x, cells.y, cells.width, cells.height);
        let mut out = ChunkBuf::default();
        if !self.grid.any_in_rect(x0, y0, w, h) {
            return out;
        }
        let mut window =
            std::mem::replace(&mut self.window, Grid::new(0, 0).expect("an empty grid"));
        window.reset(w, h);
        self.grid.crop_into(x0, y0, &mut window);
        let off = Point::new(x0 as i32, y0 as i32);
        match self.options.colliders {
            // Chains are kept in the arena; polygons have no chunks.
            Colliders::Polygons | Colliders::ChunkChains => {}
            Colliders::ChunkPieces(mode) => {
                let opts = BuildOptions::default()
                    .with_mode(mode)
                    .with_connectivity(self.options.connectivity);
                let geometry = self.tracer.build(&window, &opts);
                // Pieces, or for outlines and bridged rings the rings clipped
                // to the chunk as closed chains.
                out.pieces = mode.is_pieces();
                for r in geometry.rings() {
                    let ring = r.iter().map(|&p| Point::new(p.x + off.x, p.y + off.y));
                    out.runs.points.extend(ring);
                    out.runs.end(!out.pieces);
                }
            }
        }
        self.window = window;
        out
    }
}

/// Adds the lone cells' changes ([`LiveMap::update_polygons`]) to `changes`,
/// keeping `removed` sorted and `added` in canonical order.
fn merge_lone(changes: &mut Changes, removed: Vec<PolygonId>, added: Vec<(PolygonId, Polygon)>) {
    if !removed.is_empty() {
        changes.removed.extend(removed);
        changes.removed.sort_unstable();
    }
    if added.is_empty() {
        return;
    }
    if changes.added.is_empty() {
        changes.added = added;
        return;
    }
    let first = |p: &(PolygonId, Polygon)| p.1.outer[0].yx();
    let old = std::mem::take(&mut changes.added);
    let mut lone = added.into_iter().peekable();
    for p in old {
        while lone.peek().is_some_and(|q| first(q) < first(&p)) {
            changes.added.extend(lone.next());
        }
        changes.added.push(p);
    }
    changes.added.extend(lone);
}

/// The number of cells in a box `[x0, y0, x1, y1]` (ends exclusive).
fn cells_in([x0, y0, x1, y1]: [u32; 4]) -> u64 {
    (x1 - x0) as u64 * (y1 - y0) as u64
}

/// Whether the groups' windows together cover so much of a `width ×
/// height` map that tracing it whole and comparing costs less than tracing
/// them one by one and sorting out their polygons (a polygon spanning the
/// map makes its group's window the whole map).
fn whole_trace_pays(covered: u64, width: u32, height: u32) -> bool {
    covered * WHOLE_TRACE_SHARE >= width as u64 * height as u64
}

/// Whether the rings of a polygon enclose the centre of cell (x, y): an
/// odd number of its vertical edges cross the ray from the centre to the left.
fn encloses(flat: &FlatRings, x: u32, y: u32) -> bool {
    let (x, y) = (x as i32, y as i32);
    let mut inside = false;
    for ring in flat.rings() {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if a.x == b.x && a.x <= x && a.y.min(b.y) <= y && y < a.y.max(b.y) {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chunk's colliders as owned values (a view borrows its live map).
    type Owned = (Rect, Vec<(Vec<Point>, bool)>, Vec<Vec<Point>>);
    fn owned(c: ChunkColliders<'_>) -> Owned {
        (
            c.cells,
            c.chains()
                .map(|ch| (ch.points.to_vec(), ch.closed))
                .collect(),
            c.pieces().map(<[Point]>::to_vec).collect(),
        )
    }
    use crate::outlines;

    fn fresh(grid: &Grid, c: Connectivity) -> Vec<Polygon> {
        outlines(grid, &OutlineOptions::default().with_connectivity(c)).to_polygons()
    }

    fn now(live: &LiveMap) -> Vec<Polygon> {
        live.polygons().map(|(_, p)| p.to_polygon()).collect()
    }

    #[test]
    fn merging_and_splitting_keep_untouched_ids() {
        // Two blocks, and a third far away.
        let grid = Grid::from_fn(12, 3, |x, _| x < 2 || (3..5).contains(&x) || x >= 10).unwrap();
        let mut live = LiveMap::new(grid, &LiveOptions::default());
        let far = live.polygon_at(11, 1).unwrap();
        live.set(2, 1, true).unwrap(); // joins the first two
        let c = live.update();
        assert_eq!((c.removed.len(), c.added.len()), (2, 1));
        assert_eq!(live.polygon_at(11, 1), Some(far));
        assert_eq!(now(&live), fresh(live.grid(), Connectivity::Four));
        live.set(2, 1, false).unwrap(); // splits them again
        let c = live.update();
        assert_eq!((c.removed.len(), c.added.len()), (1, 2));
        // New ids, never reused.
        assert!(c.added.iter().all(|(id, _)| id.get() >= 4));
        assert_eq!(now(&live), fresh(live.grid(), Connectivity::Four));
    }

    #[test]
    fn an_edit_of_a_polygon_spanning_the_map_keeps_the_others() {
        // A frame around a 64 × 64 map, two blocks inside it. An edit beside
        // the frame makes its group's window the whole map, so the frame is
        // re-made around the edit (`splice`) in either connectivity.
        let grid = Grid::from_fn(64, 64, |x, y| {
            x == 0
                || y == 0
                || x == 63
                || y == 63
                || (30..33).contains(&x) && (30..33).contains(&y)
                || (x, y) == (10, 10)
        })
        .unwrap();
        for c in [Connectivity::Four, Connectivity::Eight] {
            let mut live = LiveMap::new(grid.clone(), &LiveOptions::default().with_connectivity(c));
            let frame = live.polygon_at(0, 0).unwrap();
            let inner = [
                live.polygon_at(31, 31).unwrap(),
                live.polygon_at(10, 10).unwrap(),
            ];
            live.set(1, 1, true).unwrap();
            let changes = live.update();
            assert_eq!(changes.removed, vec![frame]);
            assert_eq!(changes.added.len(), 1);
            let now_inner = [
                live.polygon_at(31, 31).unwrap(),
                live.polygon_at(10, 10).unwrap(),
            ];
            assert_eq!(now_inner, inner);
            assert_eq!(now(&live), fresh(live.grid(), c));
            // The frame cut through, then joined to the block: one polygon.
            live.set(0, 20, false).unwrap();
            live.fill(Rect::new(1, 31, 29, 1), true).unwrap();
            let changes = live.update();
            assert_eq!(changes.added.len(), 1);
            assert_eq!(changes.removed.len(), 2);
            assert_eq!(now(&live), fresh(live.grid(), c));
            assert_eq!(live.polygon_at(10, 10).unwrap(), inner[1]);
        }
    }

    /// The groups an update of `live`'s pending edits would make: their cells.
    fn groups_of(live: &LiveMap) -> Vec<Vec<(u32, u32)>> {
        let mut cells: Vec<(u32, u32)> = live.pending.keys().copied().collect();
        cells.sort_unstable();
        let touches: Vec<Vec<u32>> = cells
            .iter()
            .map(|&(y, x)| {
                let mut t: Vec<u32> = [(0i64, 0i64), (-1, 0), (1, 0), (0, -1), (0, 1)]
                    .iter()
                    .map(|&(dx, dy)| (x as i64 + dx, y as i64 + dy))
                    .filter(|&(nx, ny)| live.old_get(nx, ny))
                    .map(|(nx, ny)| live.old_slot(nx as u32, ny as u32))
                    .collect();
                t.dedup();
                t
            })
            .collect();
        let groups = live.groups(&cells, &touches, &[]);
        groups
            .into_iter()
            .map(|g| g.cells.into_iter().collect())
            .collect()
    }

    #[test]
    fn edits_apart_are_grouped_apart_inside_a_large_polygons_box() {
        // A frame spanning the map; inside it two blocks far apart. Edits
        // beside each block and one beside the frame touch different
        // polygons and lie apart: a group each, though the frame's box holds
        // them all; two edits a cell apart diagonally, in the open, are one
        // group.
        let grid = Grid::from_fn(64, 64, |x, y| {
            x == 0
                || y == 0
                || x == 63
                || y == 63
                || (10..13).contains(&x) && (10..13).contains(&y)
                || (40..43).contains(&x) && (40..43).contains(&y)
        })
        .unwrap();
        let mut live = LiveMap::new(grid, &LiveOptions::default());
        live.set(13, 11, true).unwrap();
        live.set(43, 41, true).unwrap();
        live.set(1, 30, true).unwrap();
        live.set(30, 20, true).unwrap(); // lone, but kept for the grouping
        live.set(31, 21, true).unwrap();
        let groups = groups_of(&live);
        assert_eq!(
            groups,
            vec![
                vec![(11, 13)],
                vec![(20, 30), (21, 31)],
                vec![(30, 1)],
                vec![(41, 43)],
            ]
        );
        live.update();
        assert_eq!(now(&live), fresh(live.grid(), Connectivity::Four));
    }

    #[test]
    fn a_spliced_groups_windows_take_in_the_edits_they_reach() {
        // Found by the property test (`tests/live.rs`): with every group
        // spliced, the windows of one group (the cells around its three
        // edits, merged into their box) reach a cell edited by another group
        // (0, 5); the two are made one group, or the block at (1, 5) comes
        // out twice.
        let rows = [
            "........", "........", "........", "........", "........", ".#......", "........",
            "........", ".#..#...", "..#..#..", "...##...", "........", "........", "........",
            "........", "........", ".#......", "........",
        ];
        let grid = Grid::from_fn(8, rows.len() as u32, |x, y| {
            rows[y as usize].as_bytes()[x as usize] == b'#'
        })
        .unwrap();
        for c in [Connectivity::Four, Connectivity::Eight] {
            let opts = LiveOptions::default().with_connectivity(c);
            let mut live = LiveMap::tuned(grid.clone(), &opts, Tuning::EVERY_PATH);
            live.set(0, 5, true).unwrap();
            live.fill(Rect::new(3, 6, 1, 2), true).unwrap();
            live.set(1, 8, false).unwrap();
            live.update();
            assert_eq!(now(&live), fresh(live.grid(), c), "{c:?}");
        }
    }

    #[test]
    fn a_batch_past_the_pending_limit_is_traced_whole_and_compared() {
        // A polygon far right, and a fill of more cells than the map remembers left of it.
        let (w, h) = (1100u32, 1000u32);
        let grid = Grid::from_fn(w, h, |x, y| x >= 1090 && y < 5 || x < 3 && y < 3).unwrap();
        for opts in [
            LiveOptions::default(),
            LiveOptions::default().with_colliders(Colliders::ChunkChains),
        ] {
            let mut live = LiveMap::new(grid.clone(), &opts);
            let far = live.polygon_at(1095, 2);
            let before = live.chunk_at(1095, 2).map(owned);
            live.fill(Rect::new(0, 0, 1050, 1000), true).unwrap();
            assert!(
                live.has_pending() && live.pending.is_empty(),
                "past the limit"
            );
            let c = live.update();
            assert!(!live.has_pending());
            if opts.colliders.is_chunked() {
                assert_eq!(live.chunk_at(1095, 2).map(owned), before);
                let fresh = LiveMap::new(live.grid().clone(), &opts);
                assert!(live.chunks().eq(fresh.chunks()));
                assert!(c.chunks().all(|ch| ch.cells.x < 1088));
            } else {
                assert_eq!(live.polygon_at(1095, 2), far, "untouched: same id");
                assert_eq!(now(&live), fresh(live.grid(), Connectivity::Four));
                assert_eq!((c.removed.len(), c.added.len()), (1, 1));
            }
        }
    }

    #[test]
    fn an_edit_undone_before_the_update_changes_nothing() {
        let grid = Grid::from_fn(4, 4, |x, _| x == 1).unwrap();
        let mut live = LiveMap::new(grid, &LiveOptions::default());
        live.set(2, 2, true).unwrap();
        live.set(2, 2, false).unwrap();
        assert!(!live.has_pending());
        assert!(live.update().is_empty());
    }

    #[test]
    fn edge_cells_lie_left_of_every_edge() {
        let grid = Grid::from_fn(5, 4, |x, y| (x + y) % 3 != 0).unwrap();
        for c in [Connectivity::Four, Connectivity::Eight] {
            let out = outlines(&grid, &OutlineOptions::default().with_connectivity(c));
            for ring in out.rings() {
                for e in 0..ring.len() {
                    let (a, b) = (ring[e], ring[(e + 1) % ring.len()]);
                    let len = (b.x - a.x).abs() + (b.y - a.y).abs();
                    for k in 0..len {
                        let (x, y) = edge_cell(ring, e, k as f64 + 0.5).unwrap();
                        assert!(grid.get(x, y), "{ring:?} edge {e} at {k}");
                    }
                    assert_eq!(
                        edge_cell(ring, e, len as f64),
                        edge_cell(ring, e, len as f64 - 0.5)
                    );
                    assert_eq!(edge_cell(ring, e, -0.1), None);
                }
            }
        }
    }

    #[test]
    fn chains_leave_out_the_cuts_between_chunks() {
        // A floor one tile thick across 3 chunks of 4.
        let grid = Grid::from_fn(12, 4, |_, y| y == 3).unwrap();
        let opts = LiveOptions::default()
            .with_chunk_size(4)
            .with_colliders(Colliders::ChunkChains);
        let live = LiveMap::new(grid, &opts);
        let chunks: Vec<_> = live.chunks().collect();
        assert_eq!(chunks.len(), 3);
        let p = |x, y| Point::new(x, y);
        // Solid on the left: the bottom runs right to left, up the map's
        // edge, the top left to right; the cut at x = 4 is left out.
        assert_eq!(
            chunks[0].chains().collect::<Vec<_>>(),
            [Chain {
                points: &[p(4, 4), p(0, 4), p(0, 3), p(4, 3)],
                closed: false
            }]
        );
        assert_eq!(
            chunks[1].chains().collect::<Vec<_>>(),
            [
                Chain {
                    points: &[p(8, 4), p(4, 4)],
                    closed: false
                },
                Chain {
                    points: &[p(4, 3), p(8, 3)],
                    closed: false
                }
            ]
        );
        assert_eq!(
            chunks[2].chains().collect::<Vec<_>>(),
            [Chain {
                points: &[p(8, 3), p(12, 3), p(12, 4), p(8, 4)],
                closed: false
            }]
        );
    }

    #[test]
    fn a_chunk_edit_rebuilds_its_chunk_and_the_neighbour_across_a_border() {
        let grid = Grid::from_fn(8, 8, |_, y| y >= 6).unwrap();
        let opts = LiveOptions::default()
            .with_chunk_size(4)
            .with_colliders(Colliders::ChunkChains);
        let mut live = LiveMap::new(grid, &opts);
        live.set(1, 5, true).unwrap(); // inside chunk (0, 1), not on a vertical border
        let c = live.update();
        assert_eq!(c.chunks().map(|c| c.chunk).collect::<Vec<_>>(), [(0, 1)]);
        live.set(3, 4, true).unwrap(); // on the border with (1, 1) and with (0, 0)
        let c = live.update();
        // (0, 0) has no solid next to it across y = 4, so only (0, 1) changes.
        assert_eq!(c.chunks().map(|c| c.chunk).collect::<Vec<_>>(), [(0, 1)]);
        live.set(4, 4, true).unwrap(); // across from (3, 4): both chunks change
        let c = live.update();
        assert_eq!(
            c.chunks().map(|c| c.chunk).collect::<Vec<_>>(),
            [(0, 1), (1, 1)]
        );
    }
}
