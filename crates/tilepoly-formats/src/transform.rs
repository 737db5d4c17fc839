//! Lattice coordinates to world units (SPEC §3).

use tilepoly::Point;

/// How lattice points become output coordinates: `(x + ox) × tile_width + origin_x`,
/// and `(y + oy) × tile_height + origin_y`, or with `y_up`,
/// `(oy + height − y) × tile_height + origin_y`, where (ox, oy) is the map's
/// own [`Transform::offset`] (the tile coordinates of its cell (0, 0); zero
/// but for infinite Tiled maps). With `y_up` the map is mirrored within its
/// own extent, so for offset 0 its bottom edge lies at y = 0.
///
/// Flipping y mirrors the plane, which would turn every ring's orientation
/// around; so with `y_up` rings are written in reverse, and the solid stays on
/// the left of every edge (outer rings positive, holes negative). `reverse`
/// turns them all around once more, for engines that want the opposite. A
/// reversed ring keeps its first vertex.
///
/// # Examples
///
/// ```
/// use tilepoly::Point;
/// use tilepoly_formats::Transform;
/// let t = Transform::default().with_tile_size(16.0, 16.0).with_y_up(10);
/// assert_eq!(t.apply(Point::new(1, 2)), (16.0, 128.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Transform {
    /// World width of a tile. Default: 1.
    pub tile_width: f64,
    /// World height of a tile. Default: 1.
    pub tile_height: f64,
    /// World x of lattice x = 0. Default: 0.
    pub origin_x: f64,
    /// World y of lattice y = 0 (of y = H with `y_up`). Default: 0.
    pub origin_y: f64,
    /// Flip y so it grows up. Default: false.
    pub y_up: bool,
    /// Map height in cells (used by `y_up`). Default: 0.
    pub map_height: u32,
    /// Tile coordinates of lattice point (0, 0). Default: (0, 0).
    pub offset: (i64, i64),
    /// Reverse every ring. Default: false.
    pub reverse: bool,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            tile_width: 1.0,
            tile_height: 1.0,
            origin_x: 0.0,
            origin_y: 0.0,
            y_up: false,
            map_height: 0,
            offset: (0, 0),
            reverse: false,
        }
    }
}

impl Transform {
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

    /// Flips y for a map `map_height` cells high ([`Transform::y_up`]).
    pub fn with_y_up(mut self, map_height: u32) -> Self {
        self.y_up = true;
        self.map_height = map_height;
        self
    }

    /// This transform for a map whose cell (0, 0) is tile `offset`, `height` cells high.
    pub fn for_map(mut self, offset: (i64, i64), height: u32) -> Self {
        self.offset = offset;
        self.map_height = height;
        self
    }

    /// Sets [`Transform::reverse`].
    pub fn with_reverse(mut self, reverse: bool) -> Self {
        self.reverse = reverse;
        self
    }

    /// World coordinates of a lattice point.
    pub fn apply(&self, p: Point) -> (f64, f64) {
        let (x, y) = self.tile(p);
        (
            x as f64 * self.tile_width + self.origin_x,
            y as f64 * self.tile_height + self.origin_y,
        )
    }

    /// Tile coordinates of a lattice point: the offset added, y flipped if `y_up`.
    fn tile(&self, p: Point) -> (i64, i64) {
        let y = if self.y_up {
            self.offset.1 + self.map_height as i64 - p.y as i64
        } else {
            self.offset.1 + p.y as i64
        };
        (self.offset.0 + p.x as i64, y)
    }

    /// Whether all four parameters are integers small enough that world
    /// coordinates are exact integers (then writers print integers).
    pub fn is_integral(&self) -> bool {
        [
            self.tile_width,
            self.tile_height,
            self.origin_x,
            self.origin_y,
        ]
        .iter()
        .all(|v| v.fract() == 0.0 && v.abs() < (1u64 << 28) as f64)
            && self.offset.0.abs() < 1 << 31
            && self.offset.1.abs() < 1 << 31
    }

    /// World coordinates as integers, when [`Transform::is_integral`].
    pub fn apply_int(&self, p: Point) -> (i64, i64) {
        let (x, y) = self.tile(p);
        (
            x * self.tile_width as i64 + self.origin_x as i64,
            y * self.tile_height as i64 + self.origin_y as i64,
        )
    }

    /// Whether rings are written in reverse.
    pub fn reverses(&self) -> bool {
        self.y_up != self.reverse
    }

    /// The points of `ring` in output order: as is, or reversed keeping the first vertex.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly::Point;
    /// use tilepoly_formats::Transform;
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
