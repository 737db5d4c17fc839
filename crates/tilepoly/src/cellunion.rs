//! The union of full cells and cell-contained shapes without a general
//! boolean operation (the contract: `docs/shapes.md`, "The union").
//!
//! When every partial shape lies within its own cell's closed square (all
//! built-in shapes do, and most Tiled tile collision objects), shapes of
//! different cells, and a shape and a full cell, never overlap: their
//! interiors are disjoint and they can meet only along cell sides. So the
//! union's boundary is the edges of the touched traced polygons and of the
//! shapes, less the parts of cell sides where two of them meet with opposite
//! directions — a one-dimensional cancellation on each side, exact in
//! integers, done per shaped cell against what lies across each of its sides.
//! A traced ring is cut only where a shaped cell lies along it, at pinches
//! and at a shaped cell's corners (where rings can meet); its stretches in
//! between are kept whole (chains). The pieces are linked into rings (at a
//! point with several ways on, the first clockwise from the way in, so solid
//! that meets at a point stays apart), a ring that passes a point twice is
//! split there (a hole meeting its outer ring at a point), positive rings are
//! outer rings and each hole goes to the smallest outer ring around it. Each
//! distinct shape is first cleaned once by i_overlay (its own rings unioned),
//! so the result is what the general path (i_overlay over everything) gives
//! (`tests/shapes.rs` compares the two, ring for ring).
//!
//! Everything is kept in flat buffers (points, offsets), nothing allocated
//! per edge or per ring: a shaped map's cost is the tracer's plus about the
//! traced vertices and the shaped cells once more (`benches/shapes.rs`).
//!
//! `shaped_outlines` takes this path with 8-connectivity only (with 4 the
//! sweep of `shapesweep.rs` traces full cells and shapes at once, ring for
//! ring the same); the piece modes' labelled union (`shapes::union`), which
//! needs to know which polygons a shape touched, always does.

use crate::geom::Point;
use crate::{Grid, Outlines};

/// One polygon: outer ring, then holes.
pub(crate) type Poly = Vec<Vec<Point>>;

/// A shaped cell: column, row, index of its shape in the palette.
pub(crate) type Cell = (u32, u32, u32);

/// Rings in flat buffers, grouped into polygons (outer ring first).
#[derive(Default, Debug)]
pub(crate) struct Polys {
    /// Every ring's points, ring after ring.
    pub points: Vec<Point>,
    /// Ring `r` is `points[ring_starts[r]..ring_starts[r + 1]]`.
    pub ring_starts: Vec<u32>,
    /// Polygon `p`'s rings: `poly_rings[poly_starts[p]..poly_starts[p + 1]]`.
    pub poly_rings: Vec<u32>,
    /// Offsets into `poly_rings`.
    pub poly_starts: Vec<u32>,
}

impl Polys {
    pub(crate) fn new() -> Polys {
        Polys {
            ring_starts: vec![0],
            poly_starts: vec![0],
            ..Polys::default()
        }
    }

    pub(crate) fn num_polygons(&self) -> usize {
        self.poly_starts.len() - 1
    }

    /// No rings, the buffers kept.
    pub(crate) fn clear(&mut self) {
        self.points.clear();
        self.ring_starts.clear();
        self.ring_starts.push(0);
        self.poly_rings.clear();
        self.poly_starts.clear();
        self.poly_starts.push(0);
    }

    pub(crate) fn ring(&self, r: u32) -> &[Point] {
        &self.points
            [self.ring_starts[r as usize] as usize..self.ring_starts[r as usize + 1] as usize]
    }

    /// Polygon `p`'s ring indices, outer ring first.
    pub(crate) fn rings_of(&self, p: usize) -> &[u32] {
        &self.poly_rings[self.poly_starts[p] as usize..self.poly_starts[p + 1] as usize]
    }

    /// Polygon `p` as owned rings.
    pub(crate) fn to_poly(&self, p: usize) -> Poly {
        self.rings_of(p)
            .iter()
            .map(|&r| self.ring(r).to_vec())
            .collect()
    }
}

/// What [`union`] gives.
pub(crate) struct CellUnion {
    /// The polygons made anew, on the sub-tile lattice: every one a shape
    /// took part in (and, when `touched` was given, every touched one).
    pub made: Polys,
    /// The polygons of the traced outlines that stay as they are (on the unit lattice).
    pub kept: Vec<u32>,
}

/// A shape's edges on each side of its cell (0 left, 1 right, 2 top, 3
/// bottom) as `(lo, hi, sign)` along the side (+1 toward +x or +y), and its
/// edges off the sides.
struct Sides {
    sides: [Vec<(i32, i32, i32)>; 4],
    free: Vec<(Point, Point)>,
    /// Which of the cell's corners are a vertex of the shape ([`corner_bit`]).
    corners: u8,
    /// Per side, where along it (strictly between its ends) the shape has a
    /// vertex: a traced or neighbouring side through there is cut there,
    /// since rings may meet there (a shape touching a full cell's side at a point).
    touch: [Vec<i32>; 4],
}

fn sides_of(rings: &[Vec<Point>], u: i32) -> Sides {
    let mut sides: [Vec<(i32, i32, i32)>; 4] = Default::default();
    let mut free = Vec::new();
    let mut corners = 0;
    let mut touch: [Vec<i32>; 4] = Default::default();
    for p in rings.iter().flatten() {
        let (on_x, on_y) = (p.x == 0 || p.x == u, p.y == 0 || p.y == u);
        if on_x && on_y {
            corners |= corner_bit(((p.x == u) as u32, (p.y == u) as u32));
        } else if on_x {
            touch[(p.x == u) as usize].push(p.y);
        } else if on_y {
            touch[2 + (p.y == u) as usize].push(p.x);
        }
    }
    for r in rings {
        let n = r.len();
        for i in 0..n {
            let (a, b) = (r[i], r[if i + 1 == n { 0 } else { i + 1 }]);
            let side = if a.x == b.x && (a.x == 0 || a.x == u) {
                Some(((a.x == u) as usize, a.y, b.y))
            } else if a.y == b.y && (a.y == 0 || a.y == u) {
                Some((2 + (a.y == u) as usize, a.x, b.x))
            } else {
                None
            };
            match side {
                Some((s, p, q)) if p < q => sides[s].push((p, q, 1)),
                Some((s, p, q)) => sides[s].push((q, p, -1)),
                None => free.push((a, b)),
            }
        }
    }
    Sides {
        sides,
        free,
        corners,
        touch,
    }
}

impl Sides {
    /// The cell's corners, as (dx, dy), that are a vertex of the shape.
    fn vertex_corners(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        [(0, 0), (1, 0), (0, 1), (1, 1)]
            .into_iter()
            .filter(|&c| self.corners & corner_bit(c) != 0)
    }
}

fn corner_bit((dx, dy): (u32, u32)) -> u8 {
    1 << (dx + 2 * dy)
}

/// Pieces of boundary to link, in flat buffers: item `i` is
/// `points[starts[i]..starts[i + 1]]` (two points for an edge, more for a
/// chain of a traced ring between two places where it had to be cut).
#[derive(Debug)]
pub(crate) struct Items {
    pub points: Vec<Point>,
    pub starts: Vec<u32>,
}

impl Default for Items {
    fn default() -> Items {
        Items::new()
    }
}

impl Items {
    /// No items.
    pub(crate) fn new() -> Items {
        Items {
            points: Vec::new(),
            starts: vec![0],
        }
    }

    /// No items, the buffers kept.
    fn clear(&mut self) {
        self.points.clear();
        self.starts.clear();
        self.starts.push(0);
    }

    fn len(&self) -> usize {
        self.starts.len() - 1
    }

    fn get(&self, i: usize) -> &[Point] {
        &self.points[self.starts[i] as usize..self.starts[i + 1] as usize]
    }

    /// Ends the item begun at the last `starts` entry.
    fn finish(&mut self) {
        self.starts.push(self.points.len() as u32);
    }
}

/// A piece of a traced ring: from, to, and what it is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Piece {
    /// Along a side of a shaped cell: taken out (the side cancellation
    /// decides what of it stays).
    Local,
    /// Kept, its end a point where the chain must break (a corner of a
    /// shaped cell or a pinch).
    Break,
    /// Kept, the chain goes on.
    Through,
}

/// The grids a traced ring is cut against.
struct Ctx<'a> {
    /// The shaped cells.
    shaped: &'a Grid,
    /// Per side (0 left, 1 right, 2 top, 3 bottom), the shaped cells whose
    /// shape has edges along that side: only there does a traced side of a
    /// full cell across change (the others stay in their chains).
    sided: &'a [Grid; 4],
    /// Lattice points that are a corner of a shaped cell: a ring through one
    /// belongs to a polygon a shape may touch.
    corners: &'a Grid,
    /// Lattice points where a chain must break: a shape's vertex at a cell
    /// corner (where rings can meet), or a pinch of the full cells (two
    /// diagonal full cells, the other two not): traced rings meet there
    /// (two rings with 4-connectivity, one ring twice with 8), paired by
    /// the tracer's rule; chains are cut there so that the linking pairs
    /// them as everywhere else (solid that meets at a point apart).
    breaks: &'a Grid,
    /// log2 of the sub-tile lattice unit.
    k: u32,
}

impl Ctx<'_> {
    fn up(&self, p: Point) -> Point {
        Point::new(p.x << self.k, p.y << self.k)
    }
}

/// What [`scan`] found on a ring.
struct Found {
    /// A side of a shaped cell runs along it, or one of its vertices is a
    /// shaped cell's corner: a shape may take part in its polygon.
    contact: bool,
    /// It has to be cut (contact, or a pinch).
    cut: bool,
}

/// A traced ring (unit lattice) as pieces in ring order: its edges, each
/// split at every unit side of a shaped cell it runs along (those sides are
/// `Local`). Its edges run along cell sides with the solid on their left,
/// so the cell on their right is the one to look at.
fn scan(ring: &[Point], ctx: &Ctx, pieces: &mut Emit, bits: &mut Vec<u32>) -> Found {
    let n = ring.len();
    let (w, h) = (ctx.shaped.width() as i32, ctx.shaped.height() as i32);
    let mut found = Found {
        contact: false,
        cut: false,
    };
    // Ring points lie on the grid's lattice: (0..=w, 0..=h).
    let brk = |p: Point, found: &mut Found| {
        let (x, y) = (p.x as u32, p.y as u32);
        found.contact |= ctx.corners.get(x, y);
        let b = ctx.breaks.get(x, y);
        found.cut |= b;
        b
    };
    for i in 0..n {
        let (a, b) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
        // The shaped cells on the right, in the order the edge passes them,
        // and the unit step along each: (from, to).
        bits.clear();
        let step: (i32, i32) = ((b.x - a.x).signum(), (b.y - a.y).signum());
        match step {
            (1, 0) if a.y >= 1 => {
                ctx.shaped
                    .set_in_row(a.y as u32 - 1, a.x as u32, b.x as u32, bits)
            }
            (-1, 0) if a.y < h => {
                ctx.shaped
                    .set_in_row(a.y as u32, b.x as u32, a.x as u32, bits);
                bits.reverse();
            }
            (0, 1) if a.x < w => bits.extend(
                (a.y..b.y)
                    .filter(|&y| ctx.shaped.get(a.x as u32, y as u32))
                    .map(|y| y as u32),
            ),
            (0, -1) if a.x >= 1 => bits.extend(
                (b.y..a.y)
                    .rev()
                    .filter(|&y| ctx.shaped.get(a.x as u32 - 1, y as u32))
                    .map(|y| y as u32),
            ),
            _ => {}
        }
        // The side of the shaped cell the edge runs along.
        let side = match step {
            (1, 0) => 3,
            (-1, 0) => 2,
            (0, 1) => 0,
            _ => 1,
        };
        let mut from = a;
        for &c in bits.iter() {
            let local = match step {
                (1, 0) => ctx.sided[side].get(c, a.y as u32 - 1),
                (-1, 0) => ctx.sided[side].get(c, a.y as u32),
                (0, 1) => ctx.sided[side].get(a.x as u32, c),
                _ => ctx.sided[side].get(a.x as u32 - 1, c),
            };
            let c = c as i32;
            let (here, next) = match step {
                (1, 0) => (Point::new(c, a.y), Point::new(c + 1, a.y)),
                (-1, 0) => (Point::new(c + 1, a.y), Point::new(c, a.y)),
                (0, 1) => (Point::new(a.x, c), Point::new(a.x, c + 1)),
                _ => (Point::new(a.x, c + 1), Point::new(a.x, c)),
            };
            if !local {
                // The side stays, but the shape may touch it at a corner.
                for q in [here, next] {
                    if q != from && q != b && ctx.breaks.get(q.x as u32, q.y as u32) {
                        pieces.piece(from, q, Piece::Break);
                        from = q;
                        found.cut = true;
                    }
                }
                continue;
            }
            found.cut = true;
            if here != from {
                pieces.piece(from, here, Piece::Break);
            }
            pieces.piece(here, next, Piece::Local);
            from = next;
        }
        if !bits.is_empty() {
            found.contact = true;
        }
        if from != b {
            let kind = if brk(b, &mut found) {
                Piece::Break
            } else {
                Piece::Through
            };
            pieces.piece(from, b, kind);
        }
    }
    found
}

/// Whether no shaped cell lies along `ring` and none of its vertices is a
/// shaped cell's corner or a pinch: then [`scan`] would find nothing (most
/// rings of a large map), and this is a cheaper way to see it.
fn quiet(ring: &[Point], ctx: &Ctx) -> bool {
    let (w, h) = (ctx.shaped.width() as i32, ctx.shaped.height() as i32);
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
        let (x, y) = (b.x as u32, b.y as u32);
        if ctx.corners.get(x, y) || ctx.breaks.get(x, y) {
            return false;
        }
        let busy = match ((b.x - a.x).signum(), (b.y - a.y).signum()) {
            (1, 0) => {
                a.y >= 1
                    && ctx
                        .shaped
                        .any_in_row(a.y as u32 - 1, a.x as u32, b.x as u32)
            }
            (-1, 0) => a.y < h && ctx.shaped.any_in_row(a.y as u32, b.x as u32, a.x as u32),
            (0, 1) => a.x < w && (a.y..b.y).any(|y| ctx.shaped.get(a.x as u32, y as u32)),
            _ => a.x >= 1 && (b.y..a.y).any(|y| ctx.shaped.get(a.x as u32 - 1, y as u32)),
        };
        if busy {
            return false;
        }
    }
    true
}

/// The pieces of a ring `scan` cut as chains (each from a cut to the next,
/// in ring order), appended to `items` on the sub-tile lattice; `head` is
/// a buffer for the stretch before the first cut (kept by the caller).
pub(crate) fn chains(
    pieces: &[(Point, Point, Piece)],
    k: u32,
    head: &mut Vec<Point>,
    items: &mut Items,
) {
    let mut e = Emit::new(items, head, k);
    for &(a, b, kind) in pieces {
        e.piece(a, b, kind);
    }
    let cut = e.end();
    debug_assert!(cut, "a ring that is cut has a break");
}

/// Cuts a ring into chains as its pieces come, in one pass: the chains
/// after the ring's first cut go straight to `items`; the stretch before it
/// (`head`) waits, since the ring's last chain goes on into it.
pub(crate) struct Emit<'a> {
    items: &'a mut Items,
    head: &'a mut Vec<Point>,
    /// Before the ring's first cut.
    in_head: bool,
    /// A chain is open in `items`.
    open: bool,
    k: u32,
}

impl<'a> Emit<'a> {
    /// For a ring whose pieces follow.
    pub(crate) fn new(items: &'a mut Items, head: &'a mut Vec<Point>, k: u32) -> Emit<'a> {
        head.clear();
        Emit {
            items,
            head,
            in_head: true,
            open: false,
            k,
        }
    }

    fn up(&self, p: Point) -> Point {
        Point::new(p.x << self.k, p.y << self.k)
    }

    /// The next piece of the ring, from `a` to `b`.
    #[inline]
    pub(crate) fn piece(&mut self, a: Point, b: Point, kind: Piece) {
        let (a, b) = (self.up(a), self.up(b));
        if kind == Piece::Local {
            // Taken out: a cut at a.
            if self.in_head {
                self.in_head = false;
            } else if self.open {
                self.items.finish();
                self.open = false;
            }
            return;
        }
        if self.in_head {
            if self.head.is_empty() {
                self.head.push(a);
            }
            self.head.push(b);
            self.in_head = kind != Piece::Break;
            return;
        }
        if !self.open {
            self.items.points.push(a);
            self.open = true;
        }
        self.items.points.push(b);
        if kind == Piece::Break {
            self.items.finish();
            self.open = false;
        }
    }

    /// Ends the ring: its last chain joined with the stretch before the
    /// first cut. False (and nothing appended) if the ring had no cut.
    pub(crate) fn end(self) -> bool {
        if self.in_head {
            return false;
        }
        if self.open {
            // It ends where the ring began: the head's first point (none
            // if the ring began with a cut).
            if let Some(rest) = self.head.get(1..) {
                self.items.points.extend_from_slice(rest);
            }
            self.items.finish();
        } else if !self.head.is_empty() {
            self.items.points.extend_from_slice(self.head);
            self.items.finish();
        }
        true
    }
}

/// The buffers of [`union`], kept between calls by a [`crate::Tracer`]
/// (fresh ones cost a shaped map page faults on every trace).
#[derive(Debug)]
pub(crate) struct Scratch {
    shaped: Grid,
    sided: [Grid; 4],
    corners: Grid,
    breaks: Grid,
    linker: Linker,
    items: Items,
    fixed: Polys,
    rings: Rings,
    head: Vec<Point>,
    bits: Vec<u32>,
    ring_cut: Vec<bool>,
    /// The last union's polygons, handed back by [`Scratch::give_back`].
    made: Polys,
}

impl Default for Scratch {
    fn default() -> Scratch {
        let empty = || Grid::new(0, 0).expect("an empty grid");
        Scratch {
            shaped: empty(),
            sided: std::array::from_fn(|_| empty()),
            corners: empty(),
            breaks: empty(),
            linker: Linker::default(),
            items: Items::new(),
            fixed: Polys::new(),
            rings: Rings::new(),
            head: Vec::new(),
            bits: Vec::new(),
            ring_cut: Vec::new(),
            made: Polys::new(),
        }
    }
}

impl Scratch {
    /// Returns a [`CellUnion`]'s polygons' buffers for the next call.
    pub(crate) fn give_back(&mut self, made: Polys) {
        self.made = made;
    }
}

/// The union of the traced polygons of `full` (on the unit lattice, traced
/// from `grid`) with the shapes `cells` places (sorted by (y, x); `palette`
/// holds each shape's rings relative to the cell's top-left corner on the
/// sub-tile lattice of `unit` points per tile, within its closed square,
/// already cleaned; no cell of them is full in `grid`).
///
/// Only what meets a shaped cell is relinked: a traced ring is cut where a
/// side of a shaped cell runs along it, its stretches between those cuts
/// kept whole (chains); a polygon no shaped cell meets is kept as it is. With
/// `touched`, exactly the polygons it names are made anew (whether a shape
/// meets them or not: what the piece modes need) and the others kept;
/// without, every polygon is looked at and those a shape meets made anew.
pub(crate) fn union(
    grid: &Grid,
    full: &Outlines,
    touched: Option<&[bool]>,
    cells: &[Cell],
    palette: &[Poly],
    unit: i32,
    scratch: &mut Scratch,
) -> CellUnion {
    let (w, h) = (full.width(), full.height());
    let Scratch {
        shaped,
        sided,
        corners,
        breaks,
        linker,
        items,
        fixed,
        rings,
        head,
        bits,
        ring_cut,
        made,
    } = scratch;
    shaped.reset(w, h);
    for &(x, y, _) in cells {
        let _ = shaped.set(x, y, true);
    }
    let split: Vec<Sides> = palette.iter().map(|rings| sides_of(rings, unit)).collect();
    Grid::corner_marks(shaped, grid, corners, breaks);
    for g in sided.iter_mut() {
        g.reset(w, h);
    }
    for &(x, y, s) in cells {
        let sides = &split[s as usize];
        for (side, grid) in sided.iter_mut().enumerate() {
            if !sides.sides[side].is_empty() || !sides.touch[side].is_empty() {
                let _ = grid.set(x, y, true);
            }
        }
        for (dx, dy) in sides.vertex_corners() {
            let _ = breaks.set(x + dx, y + dy, true);
        }
    }
    let ctx = Ctx {
        shaped,
        sided,
        corners,
        breaks,
        k: unit.trailing_zeros(),
    };
    items.clear();
    // Rings of made polygons that no shape meets: kept whole.
    fixed.clear();
    let mut made = std::mem::take(made);
    made.clear();
    let mut kept = Vec::new();
    // Per ring of the polygon at hand (`ring_cut`): whether it is cut.
    for (p, poly) in full.polygons().enumerate() {
        if touched.is_some_and(|t| !t[p]) {
            kept.push(p as u32);
            continue;
        }
        // Each cut ring's chains go to `items` as it is scanned, taken back
        // if the polygon stays as it is.
        let (at_items, at_points) = (items.starts.len(), items.points.len());
        ring_cut.clear();
        let mut contact = false;
        for ring in poly.rings() {
            if quiet(ring, &ctx) {
                ring_cut.push(false);
                continue;
            }
            let mut emit = Emit::new(items, head, ctx.k);
            let f = scan(ring, &ctx, &mut emit, bits);
            let cut = emit.end();
            debug_assert_eq!(cut, f.cut);
            contact |= f.contact;
            ring_cut.push(cut);
        }
        if !contact && touched.is_none() {
            items.starts.truncate(at_items);
            items.points.truncate(at_points);
            kept.push(p as u32);
            continue;
        }
        if !ring_cut.iter().any(|&c| c) {
            // Named by `touched`, met by nothing: made as it is.
            for ring in poly.rings() {
                made.points.extend(ring.iter().map(|&q| ctx.up(q)));
                made.ring_starts.push(made.points.len() as u32);
                made.poly_rings.push(made.ring_starts.len() as u32 - 2);
            }
            made.poly_starts.push(made.poly_rings.len() as u32);
            continue;
        }
        for (ring, &cut) in poly.rings().zip(ring_cut.iter()) {
            if !cut {
                fixed.points.extend(ring.iter().map(|&q| ctx.up(q)));
                fixed.ring_starts.push(fixed.points.len() as u32);
            }
        }
    }
    side_edges(cells, &split, unit, shaped, grid, items);
    rings.clear();
    linker.link(items, false, rings);
    assign(rings, fixed, &mut made);
    CellUnion { made, kept }
}

/// The shapes' edges, their sides cancelled against what lies across: a full
/// cell (whose traced side `scan` took out), another shape (each shared side
/// once), or nothing. Appended to `items` as two-point items.
fn side_edges(
    cells: &[Cell],
    split: &[Sides],
    unit: i32,
    shaped: &Grid,
    grid_full: &Grid,
    items: &mut Items,
) {
    let u = unit;
    let (w, h) = (shaped.width() as i64, shaped.height() as i64);
    let find = |x: i64, y: i64| -> Option<usize> {
        if !shaped.get_i(x, y) {
            return None;
        }
        cells
            .binary_search_by(|c| (c.1, c.0).cmp(&(y as u32, x as u32)))
            .ok()
    };
    let mut ev: Vec<(i32, i32)> = Vec::new();
    let edge = |p: Point, q: Point, items: &mut Items| {
        items.points.push(p);
        items.points.push(q);
        items.finish();
    };
    for &(x, y, s) in cells {
        let Sides {
            sides, free, touch, ..
        } = &split[s as usize];
        let o = Point::new(
            (x as i32) << unit.trailing_zeros(),
            (y as i32) << unit.trailing_zeros(),
        );
        for &(a, b) in free {
            edge(
                Point::new(o.x + a.x, o.y + a.y),
                Point::new(o.x + b.x, o.y + b.y),
                items,
            );
        }
        let (xi, yi) = (x as i64, y as i64);
        // The neighbour across each side, and its side there.
        let across = [
            (xi - 1, yi, 1usize),
            (xi + 1, yi, 0),
            (xi, yi - 1, 3),
            (xi, yi + 1, 2),
        ];
        for (s, &(nx, ny, their)) in across.iter().enumerate() {
            ev.clear();
            for &(lo, hi, sg) in &sides[s] {
                ev.push((lo, sg));
                ev.push((hi, -sg));
            }
            ev.extend(touch[s].iter().map(|&t| (t, 0)));
            let inside = nx >= 0 && ny >= 0 && nx < w && ny < h;
            if inside && grid_full.get(nx as u32, ny as u32) {
                if sides[s].is_empty() && touch[s].is_empty() {
                    continue; // the full cell's traced side stays in its chain
                }
                // The full cell's side runs the other way along the whole side.
                let sg = sides_sign_of_full(s);
                ev.push((0, sg));
                ev.push((u, -sg));
            } else if let Some(n) = find(nx, ny) {
                if s == 0 || s == 2 {
                    continue; // the neighbour's right or bottom side: done there
                }
                let theirs = &split[cells[n].2 as usize];
                for &(lo, hi, sg) in &theirs.sides[their] {
                    ev.push((lo, sg));
                    ev.push((hi, -sg));
                }
                ev.extend(theirs.touch[their].iter().map(|&t| (t, 0)));
            }
            ev.sort_unstable();
            let mut net = 0;
            let mut i = 0;
            while i < ev.len() {
                let at = ev[i].0;
                while i < ev.len() && ev[i].0 == at {
                    net += ev[i].1;
                    i += 1;
                }
                if net != 0 && i < ev.len() {
                    let next = ev[i].0;
                    let pt = |v: i32| match s {
                        0 => Point::new(o.x, o.y + v),
                        1 => Point::new(o.x + u, o.y + v),
                        2 => Point::new(o.x + v, o.y),
                        _ => Point::new(o.x + v, o.y + u),
                    };
                    if net > 0 {
                        edge(pt(at), pt(next), items);
                    } else {
                        edge(pt(next), pt(at), items);
                    }
                }
            }
        }
    }
}

/// The sign, along side `s` of a cell (0 left, 1 right, 2 top, 3 bottom;
/// +1 toward +y for left and right, +x for top and bottom), of the traced
/// edge of a full cell across that side: solid on its left.
fn sides_sign_of_full(s: usize) -> i32 {
    match s {
        // Full cell on the left: its right side runs down (+y).
        0 => 1,
        // Full cell on the right: its left side runs up.
        1 => -1,
        // Full cell above: its bottom side runs toward −x.
        2 => -1,
        // Full cell below: its top side runs toward +x.
        _ => 1,
    }
}

/// Orders directions `a` and `b` by their clockwise angle from `r` in (0, 2π].
pub(crate) fn cw_cmp(r: (i64, i64), a: (i64, i64), b: (i64, i64)) -> std::cmp::Ordering {
    let cross =
        |p: (i64, i64), q: (i64, i64)| p.0 as i128 * q.1 as i128 - p.1 as i128 * q.0 as i128;
    let dot = |p: (i64, i64), q: (i64, i64)| p.0 as i128 * q.0 as i128 + p.1 as i128 * q.1 as i128;
    let bucket = |d| match cross(r, d).signum() {
        -1 => 0,
        1 => 2,
        _ if dot(r, d) < 0 => 1,
        _ => 3,
    };
    let (ba, bb) = (bucket(a), bucket(b));
    ba.cmp(&bb).then_with(|| {
        if ba == 0 || ba == 2 {
            cross(a, b).signum().cmp(&0)
        } else {
            std::cmp::Ordering::Equal
        }
    })
}

/// Rings in a flat buffer, each point marked if several items start there
/// (the only points where rings can meet, or a ring meet itself).
#[derive(Default, Debug)]
pub(crate) struct Rings {
    points: Vec<Point>,
    multi: Vec<bool>,
    starts: Vec<u32>,
}

impl Rings {
    /// No rings.
    pub(crate) fn new() -> Rings {
        Rings {
            starts: vec![0],
            ..Rings::default()
        }
    }

    fn len(&self) -> usize {
        self.starts.len() - 1
    }

    /// No rings, the buffers kept.
    fn clear(&mut self) {
        self.points.clear();
        self.multi.clear();
        self.starts.clear();
        self.starts.push(0);
    }

    fn range(&self, r: usize) -> std::ops::Range<usize> {
        self.starts[r] as usize..self.starts[r + 1] as usize
    }
}

/// (y, x) packed in one word, order kept: the sign bits flipped.
pub(crate) fn yx_key(p: Point) -> u64 {
    ((p.y as u32 ^ 1 << 31) as u64) << 32 | (p.x as u32 ^ 1 << 31) as u64
}

/// The items linked into rings (each once; at a point with several ways on,
/// the first clockwise from the way in, which keeps solid that meets at a
/// point apart), each ring then split where it passes a point twice (each
/// loop its own ring), appended to `out`. With `joined`, the last clockwise
/// instead, and no split: solid that meets at a point is joined there, one
/// ring passing the point twice (8-connectivity on the unit lattice, where
/// such points are the pinches).
pub(crate) fn link(items: &Items, joined: bool, out: &mut Rings) {
    Linker::default().link(items, joined, out)
}

/// The buffers of [`link`], kept between calls (a fresh table of a large
/// shaped map is a megabyte of page faults).
#[derive(Default, Debug)]
pub(crate) struct Linker {
    table: Vec<Slot>,
    next: Vec<u32>,
    used: Vec<bool>,
    ring: Rings,
    keys: Vec<u64>,
}

/// A slot of [`Linker`]'s table: a point and the first item starting there.
#[derive(Clone, Copy, Debug)]
struct Slot {
    key: u64,
    head: u32,
}

impl Linker {
    /// As [`link`], with these buffers.
    pub(crate) fn link(&mut self, items: &Items, joined: bool, out: &mut Rings) {
        let n = items.len();
        let first = |i: usize| items.points[items.starts[i] as usize];
        let second = |i: usize| items.points[items.starts[i] as usize + 1];
        // The items starting at each point: an open-addressing table from the
        // point to the first of them, the rest listed through `next`. Filled
        // to at most 3/4 (a smaller table stays in cache).
        let bits = (n.max(1) * 4 / 3 + 1).next_power_of_two().trailing_zeros();
        let mask = (1usize << bits) - 1;
        let slot_of = |k: u64| {
            // splitmix64's finaliser: lattice points have many zero low bits.
            let mut z = k;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> (64 - bits)) as usize
        };
        const NONE: u32 = u32::MAX;
        let table = &mut self.table;
        table.clear();
        table.resize(mask + 1, Slot { key: 0, head: NONE });
        let find = |table: &[Slot], k: u64| {
            let mut h = slot_of(k);
            while table[h].head != NONE && table[h].key != k {
                h = (h + 1) & mask;
            }
            h
        };
        let next = &mut self.next;
        next.clear();
        next.resize(n, NONE);
        for (i, nx) in next.iter_mut().enumerate() {
            let k = yx_key(first(i));
            let h = find(table, k);
            let s = &mut table[h];
            s.key = k;
            *nx = s.head;
            s.head = i as u32;
        }
        let (table, next) = (&*table, &*next);
        let dir = |a: Point, b: Point| ((b.x - a.x) as i64, (b.y - a.y) as i64);
        let used = &mut self.used;
        used.clear();
        used.resize(n, false);
        let ring = &mut self.ring;
        let keys = &mut self.keys;
        for start in 0..n {
            if used[start] {
                continue;
            }
            let at = out.points.len();
            let mut e = start;
            // Whether several items start where item e does.
            // (Several start there if the first one's `next` is another.)
            let mut m = next[table[find(table, yx_key(first(e)))].head as usize] != NONE;
            let mut any_multi = 0;
            loop {
                used[e] = true;
                let it = items.get(e);
                out.points.extend_from_slice(&it[..it.len() - 1]);
                out.multi.push(m);
                out.multi.extend(std::iter::repeat_n(false, it.len() - 2));
                any_multi += m as usize;
                let (u, v) = (it[it.len() - 2], it[it.len() - 1]);
                let slot = table[find(table, yx_key(v))];
                let mut j = slot.head;
                let mut best = j as usize;
                m = j != NONE && next[best] != NONE;
                if m {
                    // Every way on counts, used or not: the rule pairs each way
                    // in with one way out (solid and empty wedges alternate
                    // around a point), so the ring closes where it picks its
                    // first item. (Two ways on in one direction do not occur;
                    // were they to, the smaller (next point, item) would be taken.)
                    let back = dir(v, u);
                    j = next[best];
                    while j != NONE {
                        let c = j as usize;
                        let o =
                            cw_cmp(back, dir(v, second(c)), dir(v, second(best))).then_with(|| {
                                (yx_key(second(c)), c).cmp(&(yx_key(second(best)), best))
                            });
                        if if joined { o.is_gt() } else { o.is_lt() } {
                            best = c;
                        }
                        j = next[c];
                    }
                }
                if best == start {
                    break;
                }
                if best != NONE as usize && !used[best] {
                    e = best;
                } else {
                    debug_assert!(
                        false,
                        "a boundary's pieces pair up at every point: at {v:?}"
                    );
                    break;
                }
            }
            if !joined && any_multi >= 2 {
                // Whether a marked point repeats: then the ring is split.
                keys.clear();
                keys.extend(
                    out.points[at..]
                        .iter()
                        .zip(&out.multi[at..])
                        .filter(|t| *t.1)
                        .map(|t| yx_key(*t.0)),
                );
                keys.sort_unstable();
                // The repeated ones, once each (sorted).
                let mut w = 0;
                for j in 1..keys.len() {
                    if keys[j] == keys[j - 1] && (w == 0 || keys[w - 1] != keys[j]) {
                        keys[w] = keys[j];
                        w += 1;
                    }
                }
                keys.truncate(w);
                if !keys.is_empty() {
                    ring.points.clear();
                    ring.points.extend_from_slice(&out.points[at..]);
                    ring.multi.clear();
                    ring.multi.extend_from_slice(&out.multi[at..]);
                    out.points.truncate(at);
                    out.multi.truncate(at);
                    split(&ring.points, &ring.multi, keys, out);
                    continue;
                }
            }
            out.starts.push(out.points.len() as u32);
        }
    }
}

/// A ring cut where it passes a point twice: each loop its own ring,
/// appended to `out`. Only points marked `multi` can repeat; `twice` are
/// those that do (their `yx_key`s, sorted), found by the caller.
fn split(ring: &[Point], multi: &[bool], twice: &[u64], out: &mut Rings) {
    let push = |pts: &[(Point, bool)], out: &mut Rings| {
        out.points.extend(pts.iter().map(|t| t.0));
        out.multi.extend(pts.iter().map(|t| t.1));
        out.starts.push(out.points.len() as u32);
    };
    let mut stack: Vec<(Point, bool)> = Vec::with_capacity(ring.len());
    // Where each watched point on the stack is (a few per ring).
    let mut at: Vec<(Point, usize)> = Vec::new();
    for (&p, &m) in ring.iter().zip(multi) {
        let watch = m && twice.binary_search(&yx_key(p)).is_ok();
        if watch {
            if let Some(&(_, i)) = at.iter().find(|e| e.0 == p) {
                push(&stack[i..], out);
                stack.truncate(i);
                at.retain(|e| e.1 < i);
            }
            at.push((p, stack.len()));
        }
        stack.push((p, m));
    }
    if !stack.is_empty() {
        push(&stack, out);
    }
}

/// Rings into polygons, appended to `out`: positive rings are outer rings,
/// each hole (negative) goes to the outer ring of least area around it.
/// `fixed` are rings kept whole (no point of them is marked). Collinear
/// points are dropped except where two rings of one polygon touch (a
/// vertex of both, as the tracer's pinches are). Each ring starts at its
/// smallest vertex by (y, x) (the first of them if it passes it twice), as
/// canonical order wants.
pub(crate) fn assign(rings: &Rings, fixed: &Polys, out: &mut Polys) {
    let nl = rings.len();
    let total = nl + fixed.ring_starts.len() - 1;
    let pts = |r: usize| -> &[Point] {
        if r < nl {
            &rings.points[rings.range(r)]
        } else {
            fixed.ring((r - nl) as u32)
        }
    };
    let marked = |r: usize| -> &[bool] {
        if r < nl {
            &rings.multi[rings.range(r)]
        } else {
            &[]
        }
    };
    let (mut outers, mut holes) = (Vec::new(), Vec::new());
    for r in 0..total {
        let a = crate::signed_area2(pts(r));
        match a.signum() {
            1 => outers.push((a, r)),
            -1 => holes.push(r),
            _ => {}
        }
    }
    let boxes: Vec<(Point, Point)> = outers.iter().map(|&(_, r)| bounds(pts(r))).collect();
    // Outer rings by the buckets (squares of `2^shift` lattice units) their
    // boxes cover; a hole asks the bucket of its first vertex. The size
    // follows the rings, not the lattice: about as many buckets as outer
    // rings, and larger while the boxes would fill more than 16 slots per
    // ring (rings nested many deep each cover most buckets). A fixed size
    // put every ring of a live map's splice (unit lattice) in one bucket, so
    // each hole looked at every outer ring.
    let shift = if holes.is_empty() || boxes.is_empty() {
        0
    } else {
        bucket_shift(&boxes)
    };
    let key = |p: Point| ((p.x as i64) >> shift, (p.y as i64) >> shift);
    // The buckets over the boxes' range, as one list per bucket in a flat
    // buffer (counted, then filled): no hashing, nothing allocated per bucket.
    // (None are needed without holes or outer rings: the range is then empty.)
    let (mut kx0, mut ky0, mut kx1, mut ky1) = (0, 0, -1, -1);
    if !holes.is_empty() && !boxes.is_empty() {
        (kx0, ky0, kx1, ky1) = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
        for &(lo, hi) in &boxes {
            let ((x0, y0), (x1, y1)) = (key(lo), key(hi));
            (kx0, ky0, kx1, ky1) = (kx0.min(x0), ky0.min(y0), kx1.max(x1), ky1.max(y1));
        }
    }
    let nbx = (kx1 - kx0 + 1).max(0) as usize;
    let nby = (ky1 - ky0 + 1).max(0) as usize;
    let bucket_of = |bx: i64, by: i64| (by - ky0) as usize * nbx + (bx - kx0) as usize;
    let mut bucket_starts = vec![0u32; nbx * nby + 1];
    let mut bucket_items: Vec<u32> = Vec::new();
    if nbx * nby > 0 {
        for &(lo, hi) in &boxes {
            let ((x0, y0), (x1, y1)) = (key(lo), key(hi));
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    bucket_starts[bucket_of(bx, by) + 1] += 1;
                }
            }
        }
        for b in 1..bucket_starts.len() {
            bucket_starts[b] += bucket_starts[b - 1];
        }
        let mut fill = bucket_starts.clone();
        bucket_items.resize(bucket_starts[nbx * nby] as usize, 0);
        for (i, &(lo, hi)) in boxes.iter().enumerate() {
            let ((x0, y0), (x1, y1)) = (key(lo), key(hi));
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    let b = bucket_of(bx, by);
                    bucket_items[fill[b] as usize] = i as u32;
                    fill[b] += 1;
                }
            }
        }
    }
    let bucket = |p: Point| -> &[u32] {
        let (bx, by) = key(p);
        if bx < kx0 || bx > kx1 || by < ky0 || by > ky1 {
            return &[];
        }
        let b = bucket_of(bx, by);
        &bucket_items[bucket_starts[b] as usize..bucket_starts[b + 1] as usize]
    };
    let mut index: Vec<Option<Rows>> = (0..outers.len()).map(|_| None).collect();
    // Each hole's outer ring, as (outer, hole) pairs.
    let mut owner: Vec<(u32, u32)> = Vec::with_capacity(holes.len());
    for &hr in &holes {
        let h = pts(hr);
        let (lo, hi) = bounds(h);
        let mut best: Option<(i128, usize)> = None;
        for &i in bucket(h[0]) {
            let i = i as usize;
            let (olo, ohi) = boxes[i];
            let a = outers[i].0;
            if olo.x > lo.x || olo.y > lo.y || ohi.x < hi.x || ohi.y < hi.y {
                continue;
            }
            if best.is_some_and(|(ba, _)| ba <= a) {
                continue;
            }
            let ring = pts(outers[i].1);
            let rows = index[i].get_or_insert_with(|| Rows::new(ring));
            if rows.contains_ring(ring, h) {
                best = Some((a, i));
            }
        }
        if let Some((_, i)) = best {
            owner.push((i as u32, hr as u32));
        } else {
            debug_assert!(false, "every hole lies in an outer ring");
        }
    }
    owner.sort_unstable();
    let mut o = 0;
    let mut touch: Vec<u64> = Vec::new();
    for (i, &(_, r)) in outers.iter().enumerate() {
        let from = o;
        while o < owner.len() && owner[o].0 as usize == i {
            o += 1;
        }
        let members = std::iter::once(r).chain(owner[from..o].iter().map(|t| t.1 as usize));
        // Marked points that occur more than once in the polygon.
        touch.clear();
        for m in members.clone() {
            touch.extend(
                pts(m)
                    .iter()
                    .zip(marked(m))
                    .filter(|(_, &k)| k)
                    .map(|(&p, _)| yx_key(p)),
            );
        }
        touch.sort_unstable();
        let (mut w, mut j) = (0, 0);
        while j < touch.len() {
            let mut e = j;
            while e < touch.len() && touch[e] == touch[j] {
                e += 1;
            }
            if e - j > 1 {
                touch[w] = touch[j];
                w += 1;
            }
            j = e;
        }
        touch.truncate(w);
        for m in members {
            let at = out.points.len();
            corners(
                pts(m),
                |p| touch.binary_search(&yx_key(p)).is_ok(),
                &mut out.points,
            );
            let ring = &mut out.points[at..];
            if let Some(first) = (0..ring.len()).min_by_key(|&j| ring[j].yx()) {
                ring.rotate_left(first);
            }
            out.ring_starts.push(out.points.len() as u32);
            out.poly_rings.push(out.ring_starts.len() as u32 - 2);
        }
        out.poly_starts.push(out.poly_rings.len() as u32);
    }
}

/// The bucket size (log2, in lattice units) for [`assign`]'s outer rings:
/// the smallest that gives at most about twice as many buckets over the
/// boxes' range as there are boxes, and at most 16 bucket slots per box in
/// all (plus a floor).
fn bucket_shift(boxes: &[(Point, Point)]) -> u32 {
    let (mut lo, mut hi) = (boxes[0].0, boxes[0].1);
    for &(l, h) in boxes {
        lo = Point::new(lo.x.min(l.x), lo.y.min(l.y));
        hi = Point::new(hi.x.max(h.x), hi.y.max(h.y));
    }
    let n = boxes.len() as i64;
    let span = |shift: u32, a: i32, b: i32| ((b as i64) >> shift) - ((a as i64) >> shift) + 1;
    let mut shift = 0;
    while shift < 32 && span(shift, lo.x, hi.x) * span(shift, lo.y, hi.y) > 2 * n {
        shift += 1;
    }
    while shift < 32 {
        let slots: i64 = boxes
            .iter()
            .map(|&(l, h)| span(shift, l.x, h.x) * span(shift, l.y, h.y))
            .sum();
        if slots <= 16 * n + 1024 {
            break;
        }
        shift += 1;
    }
    shift
}

/// Whether `b` lies on the way straight on from `a` to `c` (in line, not
/// turning back).
pub(crate) fn straight(a: Point, b: Point, c: Point) -> bool {
    let (ux, uy) = (b.x as i64 - a.x as i64, b.y as i64 - a.y as i64);
    let (vx, vy) = (c.x as i64 - b.x as i64, c.y as i64 - b.y as i64);
    ux * vy == uy * vx && ux * vx + uy * vy > 0
}

/// The ring without its collinear points, except those `keep` says (where
/// it touches another ring of its polygon, or itself), appended to `out`.
/// Dropping a straight point leaves its neighbours as straight as they were,
/// so one pass finds them all.
pub(crate) fn corners(ring: &[Point], keep: impl Fn(Point) -> bool, out: &mut Vec<Point>) {
    let n = ring.len();
    if n < 3 {
        out.extend_from_slice(ring);
        return;
    }
    let mut a = ring[n - 1];
    for i in 0..n {
        let (b, c) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
        if !straight(a, b, c) || keep(b) {
            out.push(b);
        }
        a = b;
    }
}

fn bounds(r: &[Point]) -> (Point, Point) {
    r.iter().fold((r[0], r[0]), |(lo, hi), p| {
        (
            Point::new(lo.x.min(p.x), lo.y.min(p.y)),
            Point::new(hi.x.max(p.x), hi.y.max(p.y)),
        )
    })
}

/// A ring's edges bucketed by the band of y they span, for point tests
/// that look only at the edges a horizontal line can cross.
struct Rows {
    y0: i64,
    band: i64,
    /// Band `k`'s edges: `edges[starts[k]..starts[k + 1]]`.
    starts: Vec<u32>,
    edges: Vec<u32>,
}

impl Rows {
    fn new(r: &[Point]) -> Rows {
        let (lo, hi) = bounds(r);
        let span = (hi.y as i64 - lo.y as i64).max(1);
        let nb = (r.len() / 8).clamp(1, 4096) as i64;
        let band = (span + nb - 1) / nb;
        let n = r.len();
        let range = |i: usize| {
            let (a, b) = (r[i], r[if i + 1 == n { 0 } else { i + 1 }]);
            let (y0, y1) = (a.y.min(b.y) as i64, a.y.max(b.y) as i64);
            ((y0 - lo.y as i64) / band, (y1 - lo.y as i64) / band)
        };
        // Counted, then filled: two passes, no list per band.
        let mut starts = vec![0u32; nb as usize + 2];
        for i in 0..n {
            let (b0, b1) = range(i);
            for bk in b0..=b1 {
                starts[bk as usize + 1] += 1;
            }
        }
        for k in 1..starts.len() {
            starts[k] += starts[k - 1];
        }
        let mut fill = starts.clone();
        let mut edges = vec![0u32; starts[starts.len() - 1] as usize];
        for i in 0..n {
            let (b0, b1) = range(i);
            for bk in b0..=b1 {
                edges[fill[bk as usize] as usize] = i as u32;
                fill[bk as usize] += 1;
            }
        }
        Rows {
            y0: lo.y as i64,
            band,
            starts,
            edges,
        }
    }

    /// Where `(px, py) / 2` lies against `ring`: `Some(inside)`, `None` on it.
    fn locate(&self, ring: &[Point], px: i64, py: i64) -> Option<bool> {
        let bk = ((py / 2 - self.y0).max(0) / self.band) as usize;
        if bk + 1 >= self.starts.len() {
            return Some(false);
        }
        let list = &self.edges[self.starts[bk] as usize..self.starts[bk + 1] as usize];
        let n = ring.len();
        let mut wind = 0;
        for &i in list {
            let j = i as usize + 1;
            let (a, b) = (ring[i as usize], ring[if j == n { 0 } else { j }]);
            let (ax, ay, bx, by) = (
                2 * a.x as i64,
                2 * a.y as i64,
                2 * b.x as i64,
                2 * b.y as i64,
            );
            let cross =
                (bx - ax) as i128 * (py - ay) as i128 - (by - ay) as i128 * (px - ax) as i128;
            if cross == 0
                && px >= ax.min(bx)
                && px <= ax.max(bx)
                && py >= ay.min(by)
                && py <= ay.max(by)
            {
                return None;
            }
            if ay <= py && by > py && cross > 0 {
                wind += 1;
            } else if by <= py && ay > py && cross < 0 {
                wind -= 1;
            }
        }
        Some(wind != 0)
    }

    /// Whether `hole` (which crosses no ring) lies inside `ring`: the first
    /// midpoint of its edges that is not on `ring` says.
    fn contains_ring(&self, ring: &[Point], hole: &[Point]) -> bool {
        let n = hole.len();
        for i in 0..n {
            let (a, b) = (hole[i], hole[if i + 1 == n { 0 } else { i + 1 }]);
            let (px, py) = (a.x as i64 + b.x as i64, a.y as i64 + b.y as i64);
            if let Some(inside) = self.locate(ring, px, py) {
                return inside;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slots(boxes: &[(Point, Point)], shift: u32) -> i64 {
        let span = |a: i32, b: i32| ((b as i64) >> shift) - ((a as i64) >> shift) + 1;
        boxes
            .iter()
            .map(|&(l, h)| span(l.x, h.x) * span(l.y, h.y))
            .sum()
    }

    #[test]
    fn buckets_follow_the_rings_not_the_lattice() {
        // 400 unit squares spread over a 400 × 400 unit-lattice map (a live
        // map's splice): buckets of a few cells, not one for everything.
        let squares: Vec<(Point, Point)> = (0..400)
            .map(|i| {
                let p = Point::new(i % 20 * 20, i / 20 * 20);
                (p, Point::new(p.x + 1, p.y + 1))
            })
            .collect();
        let shift = bucket_shift(&squares);
        let buckets = ((399 >> shift) + 1) * ((399 >> shift) + 1);
        assert!(
            buckets > 100 && buckets <= 800,
            "{shift}: {buckets} buckets"
        );
        // 2,000 rings nested around one point, each as wide as the map:
        // larger buckets, so that the slots stay bounded.
        let nested: Vec<(Point, Point)> = (0..2000)
            .map(|i| (Point::new(-i, -i), Point::new(i + 1, i + 1)))
            .collect();
        let shift = bucket_shift(&nested);
        assert!(slots(&nested, shift) <= 16 * 2000 + 1024);
    }
}
