//! Lattice coordinates to world units (the contract: `docs/coordinates.md`).

use crate::Point;

/// One ring in world units, without a closing point.
pub type WorldRing = Vec<[f64; 2]>;

/// How lattice points become world coordinates.
///
/// A point's tile coordinates are `(offset.0 + x, offset.1 + y)`, or with
/// `y_up`, `(offset.0 + x, offset.1 + height − y)`, where `offset` is the tile
/// of the map's cell (0, 0) (non-zero for infinite Tiled maps) and `height`
/// the map's height in cells; so with `y_up` the map is mirrored within its
/// own extent and, for offset 0, its bottom edge lies at y = 0. World
/// coordinates are then `tile_x × tile_width + origin_x` and
/// `tile_y × tile_height + origin_y`.
///
/// Flipping y mirrors the plane, which would turn every ring's orientation
/// around; so with `y_up` rings come out reversed, and the solid stays on the
/// left of every edge (outer rings positive, holes negative, counterclockwise
/// outer rings in a y-up frame). `reverse` turns them all around once more,
/// for engines that want the opposite. A reversed ring keeps its first vertex.
///
/// The extent (offset and height) is set by [`Transform::for_map`] or
/// [`Transform::for_grid`]; without one, [`crate::Geometry::to_world`] uses
/// the geometry's own grid, and [`Transform::apply`] offset 0 and height 0.
///
/// # Examples
///
/// ```
/// use tilepoly::{Grid, Point, Transform};
/// let grid = Grid::new(4, 10)?;
/// let t = Transform::for_grid(&grid).with_tile_size(16.0, 16.0).with_y_up();
/// assert_eq!(t.apply(Point::new(1, 2)), [16.0, 128.0]);
/// assert_eq!(t.apply_f32(Point::new(0, 10)), [0.0, 0.0]);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Transform {
    /// World width of a tile. Default: 1.
    pub tile_width: f64,
    /// World height of a tile. Default: 1.
    pub tile_height: f64,
    /// World x of tile x = 0. Default: 0.
    pub origin_x: f64,
    /// World y of tile y = 0. Default: 0.
    pub origin_y: f64,
    /// Flip y so it grows up. Default: false.
    pub y_up: bool,
    /// Reverse every ring. Default: false.
    pub reverse: bool,
    /// The map's extent: the tile of its cell (0, 0) and its height in
    /// cells. Default: none (see the type's docs).
    pub extent: Option<((i64, i64), u32)>,
    /// log2 of the lattice points per tile side of the points it is applied
    /// to: 0 for whole cells, [`crate::SUBTILE_BITS`] for the geometry of a
    /// map with tile shapes. Default: 0; [`crate::Geometry::to_world`] and
    /// the writers set it from the geometry ([`Transform::with_unit_of`]).
    pub unit_bits: u8,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            tile_width: 1.0,
            tile_height: 1.0,
            origin_x: 0.0,
            origin_y: 0.0,
            y_up: false,
            reverse: false,
            extent: None,
            unit_bits: 0,
        }
    }
}

impl Transform {
    /// The identity, with the extent of `grid` (offset 0, its height).
    pub fn for_grid(grid: &crate::Grid) -> Transform {
        Transform::default().for_map((0, 0), grid.height())
    }

    /// Sets the extent: the map's cell (0, 0) is tile `offset`, and it is `height` cells high.
    pub fn for_map(mut self, offset: (i64, i64), height: u32) -> Self {
        self.extent = Some((offset, height));
        self
    }

    /// This transform, with this extent if it has none.
    pub fn or_extent(self, offset: (i64, i64), height: u32) -> Self {
        match self.extent {
            Some(_) => self,
            None => self.for_map(offset, height),
        }
    }

    /// Sets the tile size ([`Transform::tile_width`], [`Transform::tile_height`]).
    pub fn with_tile_size(mut self, width: f64, height: f64) -> Self {
        self.tile_width = width;
        self.tile_height = height;
        self
    }

    /// Sets [`Transform::origin_x`] and [`Transform::origin_y`].
    pub fn with_origin(mut self, x: f64, y: f64) -> Self {
        self.origin_x = x;
        self.origin_y = y;
        self
    }

    /// Flips y within the map's extent ([`Transform::y_up`]).
    pub fn with_y_up(mut self) -> Self {
        self.y_up = true;
        self
    }

    /// Sets [`Transform::unit_bits`] to that of a geometry with `unit`
    /// lattice points per tile side (a power of two, as `Outlines::unit` is;
    /// another number is taken as the power of two below it, 0 as 1).
    pub fn with_unit_of(mut self, unit: u32) -> Self {
        self.unit_bits = unit.max(1).ilog2() as u8;
        self
    }

    /// Sets [`Transform::reverse`].
    pub fn with_reverse(mut self, reverse: bool) -> Self {
        self.reverse = reverse;
        self
    }

    /// World coordinates of a lattice point.
    pub fn apply(&self, p: Point) -> [f64; 2] {
        let (x, y) = self.tile(p);
        // Sub-tile points: x / 2^k exactly (a power of two), then one rounding.
        let scale = 1.0 / (1u64 << self.unit_bits) as f64;
        [
            x as f64 * (self.tile_width * scale) + self.origin_x,
            y as f64 * (self.tile_height * scale) + self.origin_y,
        ]
    }

    /// World coordinates of a lattice point in `f32`, for engines (computed
    /// in `f64`, then rounded once).
    pub fn apply_f32(&self, p: Point) -> [f32; 2] {
        self.apply(p).map(|v| v as f32)
    }

    /// `ring` in world units, in output order ([`Transform::ring_order`]).
    pub fn ring(&self, ring: &[Point]) -> WorldRing {
        self.ring_order(ring).map(|p| self.apply(p)).collect()
    }

    /// A point on the map's lattice with the offset added (scaled to the
    /// lattice), y flipped if `y_up`. In `i128`, where no offset, height and
    /// point can overflow.
    fn tile(&self, p: Point) -> (i128, i128) {
        let (offset, height) = self.extent.unwrap_or(((0, 0), 0));
        let k = self.unit_bits;
        let (ox, oy, h) = (
            (offset.0 as i128) << k,
            (offset.1 as i128) << k,
            (height as i128) << k,
        );
        let y = if self.y_up {
            oy + h - p.y as i128
        } else {
            oy + p.y as i128
        };
        (ox + p.x as i128, y)
    }

    /// Whether world coordinates are exact integers that [`Transform::apply_int`]
    /// gives: whole-cell points ([`Transform::unit_bits`] 0), integral tile
    /// size and origin below 2^28, offset below 2^31.
    pub fn is_integral(&self) -> bool {
        let (offset, _) = self.extent.unwrap_or(((0, 0), 0));
        self.unit_bits == 0
            && [
                self.tile_width,
                self.tile_height,
                self.origin_x,
                self.origin_y,
            ]
            .iter()
            .all(|v| v.fract() == 0.0 && v.abs() < (1u64 << 28) as f64)
            && offset.0.unsigned_abs() < 1 << 31
            && offset.1.unsigned_abs() < 1 << 31
    }

    /// World coordinates as integers, when [`Transform::is_integral`]; `None` otherwise.
    pub fn apply_int(&self, p: Point) -> Option<[i64; 2]> {
        if !self.is_integral() {
            return None;
        }
        let (x, y) = self.tile(p);
        // Below 2^(31 + 1) × 2^28 + 2^28: fits i64.
        Some([
            (x * self.tile_width as i128 + self.origin_x as i128) as i64,
            (y * self.tile_height as i128 + self.origin_y as i128) as i64,
        ])
    }

    /// Whether rings come out reversed (y up, or `reverse`, not both).
    pub fn reverses(&self) -> bool {
        self.y_up != self.reverse
    }

    /// The points of `ring` in output order: as is, or reversed keeping the first vertex.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly::{Point, Transform};
    /// let ring = [Point::new(0, 0), Point::new(1, 0), Point::new(1, 1)];
    /// let t = Transform::default().with_reverse(true);
    /// let out: Vec<Point> = t.ring_order(&ring).collect();
    /// assert_eq!(out, [Point::new(0, 0), Point::new(1, 1), Point::new(1, 0)]);
    /// ```
    pub fn ring_order<'a>(&self, ring: &'a [Point]) -> impl Iterator<Item = Point> + 'a {
        let rev = self.reverses();
        let n = ring.len();
        (0..n).map(move |i| if rev && i > 0 { ring[n - i] } else { ring[i] })
    }
}
