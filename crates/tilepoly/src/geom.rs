//! Geometry types: lattice points, rings, polygons, and the flat output buffers.

use crate::{Connectivity, Grid};

/// A point on the integer lattice (x grows right, y grows down).
///
/// # Examples
///
/// ```
/// let p = tilepoly::Point::new(3, 4);
/// assert_eq!((p.x, p.y), (3, 4));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
#[repr(C)]
pub struct Point {
    /// Column of the lattice line.
    pub x: i32,
    /// Row of the lattice line.
    pub y: i32,
}

impl Point {
    /// The point (x, y).
    #[inline]
    pub const fn new(x: i32, y: i32) -> Point {
        Point { x, y }
    }

    /// The key of the canonical order: by y, then x.
    #[inline]
    pub fn yx(self) -> (i32, i32) {
        (self.y, self.x)
    }
}

impl From<(i32, i32)> for Point {
    fn from((x, y): (i32, i32)) -> Point {
        Point { x, y }
    }
}

/// Twice the signed (shoelace) area of a closed ring given without its closing point.
///
/// Positive for an outer ring, negative for a hole (solid on the left, see
/// the crate docs). Exact for any points: summed in `i128`, where no `i32`
/// coordinates can overflow it.
///
/// # Examples
///
/// ```
/// use tilepoly::{signed_area2, Point};
/// let square = [Point::new(0, 0), Point::new(2, 0), Point::new(2, 2), Point::new(0, 2)];
/// assert_eq!(signed_area2(&square), 8);
/// ```
pub fn signed_area2(ring: &[Point]) -> i128 {
    let Some(&last) = ring.last() else {
        return 0;
    };
    let mut sum = 0i128;
    let mut p = last;
    for &q in ring {
        sum += p.x as i128 * q.y as i128 - q.x as i128 * p.y as i128;
        p = q;
    }
    sum
}

/// An owned polygon: one outer ring and its holes, each without a closing point.
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Grid, OutlineOptions};
/// let grid = Grid::from_fn(3, 3, |x, y| !(x == 1 && y == 1))?;
/// let polygons = outlines(&grid, &OutlineOptions::default()).to_polygons();
/// assert_eq!(polygons[0].holes.len(), 1);
/// assert_eq!(polygons[0].area(), 8);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Polygon {
    /// The outer ring (positive signed area).
    pub outer: Vec<Point>,
    /// The holes (negative signed area), sorted by first vertex.
    pub holes: Vec<Vec<Point>>,
}

impl Polygon {
    /// The area in cells: outer area minus the holes (exact for any points).
    pub fn area(&self) -> i128 {
        (signed_area2(&self.outer) + self.holes.iter().map(|h| signed_area2(h)).sum::<i128>()) / 2
    }
}

/// Polygons with holes in flat buffers: one point buffer, ring offsets and
/// polygon offsets. Nothing is allocated per ring.
///
/// Rings are stored in canonical order (by first vertex, (y, x)); each ring
/// starts at its smallest vertex. Polygon `p` is the rings listed at
/// `polygon_rings[polygon_starts[p]..polygon_starts[p + 1]]`, outer ring first,
/// then its holes in order; with no hole anywhere both lists are empty and
/// polygon `p` is ring `p` (a 4096² checkerboard's polygons then cost no
/// memory past their rings: 67 MB less). Polygons are sorted by their
/// first vertex.
///
/// # Examples
///
/// ```
/// use tilepoly::{outlines, Grid, OutlineOptions, Point};
/// let grid = Grid::from_fn(2, 1, |_, _| true)?;
/// let out = outlines(&grid, &OutlineOptions::default());
/// let poly = out.polygon(0).unwrap();
/// assert_eq!(poly.outer(), &[Point::new(0, 0), Point::new(2, 0), Point::new(2, 1), Point::new(0, 1)]);
/// assert_eq!((out.width(), out.height()), (2, 1));
/// assert_eq!(poly.holes().count(), 0);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Outlines {
    pub(crate) flat: FlatRings,
    pub(crate) polygon_rings: Vec<u32>,
    pub(crate) polygon_starts: Vec<u32>,
    pub(crate) source: Source,
}

impl Outlines {
    /// Polygon `p`'s rings: its outer ring and its holes, as indices in the
    /// flat buffer.
    pub(crate) fn ring_ids(&self, p: usize) -> (u32, &[u32]) {
        if self.polygon_starts.is_empty() {
            return (p as u32, &[]);
        }
        let rings = &self.polygon_rings
            [self.polygon_starts[p] as usize..self.polygon_starts[p + 1] as usize];
        (rings[0], &rings[1..])
    }

    /// Empties the polygon lists where they say that every polygon is one
    /// ring, polygon p ring p (the form without holes, above).
    pub(crate) fn drop_identity(&mut self) {
        let n = self.flat.len();
        if self.polygon_starts.len() == n + 1
            && self.polygon_rings.len() == n
            && self
                .polygon_rings
                .iter()
                .enumerate()
                .all(|(i, &r)| r as usize == i)
        {
            self.polygon_rings.clear();
            self.polygon_starts.clear();
        }
    }
}

/// What a geometry was made from: the grid's size, the connectivity, and
/// the lattice (`shift`: log2 of the lattice points per tile side, 0 for
/// plain grids, [`crate::SUBTILE_BITS`] for maps with tile shapes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) struct Source {
    pub connectivity: Connectivity,
    pub width: u32,
    pub height: u32,
    pub shift: u8,
}

impl Source {
    pub(crate) fn of(grid: &Grid, connectivity: Connectivity) -> Source {
        Source {
            connectivity,
            width: grid.width(),
            height: grid.height(),
            shift: 0,
        }
    }
}

/// `connectivity()`, `width()` and `height()` for a type with a `source: Source` field.
macro_rules! source_accessors {
    ($ty:ty, $made:literal) => {
        impl $ty {
            #[doc = concat!("The connectivity ", $made, " with.")]
            pub fn connectivity(&self) -> crate::Connectivity {
                self.source.connectivity
            }

            #[doc = concat!("Width in cells of the grid ", $made, " from.")]
            pub fn width(&self) -> u32 {
                self.source.width
            }

            #[doc = concat!("Height in cells of the grid ", $made, " from.")]
            pub fn height(&self) -> u32 {
                self.source.height
            }

            #[doc = concat!("Lattice points per tile side of the geometry ", $made, " on: 1 for a grid of whole cells, [`crate::SUBTILE`] (2^16) for a map with tile shapes (`docs/shapes.md`).")]
            pub fn unit(&self) -> u32 {
                1 << self.source.shift
            }
        }
    };
}
pub(crate) use source_accessors;

source_accessors!(Outlines, "it was traced");
source_accessors!(Bridged, "it was traced");

/// Rings in one point buffer with offsets: ring `i` is
/// `points[ring_starts[i]..ring_starts[i + 1]]`. Shared by [`Outlines`] and [`Bridged`].
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub(crate) struct FlatRings {
    pub points: Vec<Point>,
    pub ring_starts: Vec<u32>,
}

impl FlatRings {
    /// An empty buffer, ready for [`FlatRings::push_ring`].
    pub(crate) fn empty() -> FlatRings {
        FlatRings {
            points: Vec::new(),
            ring_starts: vec![0],
        }
    }

    /// An empty buffer with room for `points` points in `rings` rings (one
    /// allocation each, for a live map's polygons).
    pub(crate) fn with_capacity(points: usize, rings: usize) -> FlatRings {
        let mut ring_starts = Vec::with_capacity(rings + 1);
        ring_starts.push(0);
        FlatRings {
            points: Vec::with_capacity(points),
            ring_starts,
        }
    }

    /// Appends a ring.
    pub(crate) fn push_ring(&mut self, ring: impl IntoIterator<Item = Point>) {
        self.points.extend(ring);
        self.ring_starts.push(self.points.len() as u32);
    }

    /// Number of rings.
    pub(crate) fn len(&self) -> usize {
        self.ring_starts.len().saturating_sub(1)
    }

    /// Ring `i`.
    pub(crate) fn ring(&self, i: usize) -> &[Point] {
        &self.points[self.ring_starts[i] as usize..self.ring_starts[i + 1] as usize]
    }

    /// The rings in order.
    pub(crate) fn rings(&self) -> impl ExactSizeIterator<Item = &[Point]> + '_ {
        (0..self.len()).map(|i| self.ring(i))
    }
}

impl Outlines {
    /// Number of polygons.
    pub fn num_polygons(&self) -> usize {
        if self.polygon_starts.is_empty() {
            return self.flat.len();
        }
        self.polygon_starts.len() - 1
    }

    /// Number of rings (outer rings and holes).
    pub fn num_rings(&self) -> usize {
        self.flat.len()
    }

    /// Number of holes.
    pub fn num_holes(&self) -> usize {
        self.num_rings() - self.num_polygons()
    }

    /// Number of vertices over all rings.
    pub fn num_vertices(&self) -> usize {
        self.flat.points.len()
    }

    /// Every vertex, ring after ring in canonical ring order.
    pub fn points(&self) -> &[Point] {
        &self.flat.points
    }

    /// Ring `i` in canonical ring order (without its closing point); `None`
    /// past the last ring.
    pub fn ring(&self, i: usize) -> Option<&[Point]> {
        (i < self.flat.len()).then(|| self.flat.ring(i))
    }

    /// All rings in canonical ring order (outer rings and holes interleaved by first vertex).
    pub fn rings(&self) -> impl ExactSizeIterator<Item = &[Point]> + '_ {
        self.flat.rings()
    }

    /// Polygon `p`, as a view; `None` past the last polygon.
    pub fn polygon(&self, p: usize) -> Option<PolygonRef<'_>> {
        (p < self.num_polygons()).then(|| self.polygon_at(p))
    }

    /// Polygon `p`, which exists.
    fn polygon_at(&self, p: usize) -> PolygonRef<'_> {
        let (outer, holes) = self.ring_ids(p);
        PolygonRef {
            flat: &self.flat,
            outer,
            holes,
        }
    }

    /// All polygons, as views, sorted by first vertex.
    pub fn polygons(&self) -> impl ExactSizeIterator<Item = PolygonRef<'_>> + '_ {
        (0..self.num_polygons()).map(|p| self.polygon_at(p))
    }

    /// Owned copies of all polygons.
    pub fn to_polygons(&self) -> Vec<Polygon> {
        self.polygons().map(|p| p.to_polygon()).collect()
    }
}

/// A view of one polygon of an [`Outlines`].
#[derive(Clone, Copy, Debug)]
pub struct PolygonRef<'a> {
    flat: &'a FlatRings,
    /// Index of its outer ring in the flat buffer.
    outer: u32,
    /// Indices of its holes.
    holes: &'a [u32],
}

impl<'a> PolygonRef<'a> {
    /// A view of `rings` (outer first, never empty) of `flat`.
    pub(crate) fn new(flat: &'a FlatRings, rings: &'a [u32]) -> PolygonRef<'a> {
        PolygonRef {
            flat,
            outer: rings[0],
            holes: &rings[1..],
        }
    }

    /// The outer ring.
    pub fn outer(&self) -> &'a [Point] {
        self.flat.ring(self.outer as usize)
    }

    /// The holes, sorted by first vertex.
    pub fn holes(&self) -> impl ExactSizeIterator<Item = &'a [Point]> + 'a {
        let flat = self.flat;
        self.holes.iter().map(move |&r| flat.ring(r as usize))
    }

    /// The outer ring then the holes.
    pub fn rings(&self) -> impl ExactSizeIterator<Item = &'a [Point]> + 'a {
        let (flat, outer, holes) = (self.flat, self.outer, self.holes);
        (0..holes.len() + 1).map(move |k| {
            let r = if k == 0 { outer } else { holes[k - 1] };
            flat.ring(r as usize)
        })
    }

    /// The area in lattice units: cells, or on a shaped map
    /// ([`Outlines::unit`] > 1) cells × unit².
    pub fn area(&self) -> i64 {
        // A traced grid's area is at most 2^30 cells, a shaped one's
        // 16,000² × 2^32 lattice units: both fit i64.
        (self.rings().map(signed_area2).sum::<i128>() / 2) as i64
    }

    /// An owned copy.
    pub fn to_polygon(&self) -> Polygon {
        Polygon {
            outer: self.outer().to_vec(),
            holes: self.holes().map(<[Point]>::to_vec).collect(),
        }
    }
}

/// One closed ring per polygon, holes joined by zero-width channels, in flat buffers.
///
/// Ring `i` is polygon `i` of the [`Outlines`] of the same grid and options,
/// starting at that polygon's first vertex. Its signed area equals the polygon's area.
///
/// # Examples
///
/// ```
/// use tilepoly::{bridged, signed_area2, Grid, OutlineOptions};
/// let grid = Grid::from_fn(3, 3, |x, y| !(x == 1 && y == 1))?;
/// let rings = bridged(&grid, &OutlineOptions::default());
/// assert_eq!(rings.num_rings(), 1);
/// let ring = rings.ring(0).unwrap();
/// assert_eq!(ring.len(), 10); // 4 + 4 corners, 2 channel ends repeated
/// assert_eq!(signed_area2(ring), 2 * 8);
/// # Ok::<(), tilepoly::GridError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Bridged {
    pub(crate) flat: FlatRings,
    pub(crate) holes: usize,
    pub(crate) source: Source,
}

impl Bridged {
    /// Number of rings (= polygons).
    pub fn num_rings(&self) -> usize {
        self.flat.len()
    }

    /// Number of holes joined (one channel each).
    pub fn num_holes(&self) -> usize {
        self.holes
    }

    /// Number of points over all rings, channel ends counted each time they occur.
    pub fn num_vertices(&self) -> usize {
        self.flat.points.len()
    }

    /// Every point, ring after ring.
    pub fn points(&self) -> &[Point] {
        &self.flat.points
    }

    /// Ring `i` (without its closing point); `None` past the last ring.
    pub fn ring(&self, i: usize) -> Option<&[Point]> {
        (i < self.flat.len()).then(|| self.flat.ring(i))
    }

    /// All rings, sorted by first vertex.
    pub fn rings(&self) -> impl ExactSizeIterator<Item = &[Point]> + '_ {
        self.flat.rings()
    }
}
