//! Shaped maps in one sweep: the union of full cells and cell-contained
//! shapes traced the way the tracer traces whole cells (the contract:
//! `docs/shapes.md`, "The union"), for 4-connectivity.
//!
//! The sweep goes down the lattice rows as `outline/scan.rs` does, a word of
//! cells at a time, and makes the vertices of the whole cells from their bits.
//! The lattice points that are a corner of a shaped cell, the points of a
//! shape on a cell's top or bottom side, and (between two lattice rows) the
//! points of a shape on a cell's left or right side or inside it, are
//! resolved from the cells around them instead: along each of the point's
//! sides the boundary is where exactly one of the two cells covers the side
//! next to the point (a full cell all of it, a shape its edges on that side),
//! and a shape's other edges at the point are boundary too. Each way in is
//! paired with the first way out clockwise from it (solid that meets at a
//! point stays apart, as the tracer's 4-connected pinches do), one node per
//! pair. Nodes link as the tracer's do: an edge along a lattice row to the
//! node left open in that row, one along a lattice column to the node left
//! open in that column, and a shape's own edge to the node at its other end
//! once both are made. Nodes are made in (y, x) order, so the walk meets
//! every ring first at its smallest vertex, and rings come out in canonical
//! order; a ring that passes a point twice is split there, as the tracer's
//! walk splits its pinches. A hole's polygon is that of the first boundary
//! a ray to the left from its first vertex meets (its witness, found during
//! the sweep, through the shaped cells too). Collinear points are dropped
//! last, except where two rings of one polygon touch.
//!
//! It gives what the splice of `cellunion.rs` gives, ring for ring (the
//! shape tests run both, and i_overlay), without tracing the full cells
//! first and cutting and relinking their rings. Whatever it cannot vouch for
//! (an inconsistency that would be a bug) makes it return `None`, and the
//! caller takes the splice.

use crate::cellunion::{cw_cmp, straight, Cell, Poly};
use crate::geom::{FlatRings, Source};
use crate::grid::run_start_in;
use crate::{Grid, Outlines, Point};

/// A hash map with a fast fixed-seed hasher (foldhash).
type FastMap<K, V> = std::collections::HashMap<K, V, foldhash::fast::FixedState>;

const NONE: u32 = u32::MAX;
/// A node of a point with several.
const MULTI: u8 = 1;
/// A node of one way in and one out in line: no vertex.
const STRAIGHT: u8 = 2;

/// A shape's edge at one of its vertices that does not lie along a side of
/// its cell: the direction to its other end, whether it leaves the vertex,
/// and its index among the shape's free edges.
#[derive(Clone, Copy, Debug)]
struct Arm {
    dx: i32,
    dy: i32,
    out: bool,
    edge: u32,
}

/// One palette shape, taken apart for the sweep (local coordinates, 0..=u).
#[derive(Default, Debug)]
struct Kit {
    /// Per side (0 left, 1 right, 2 top, 3 bottom), the spans `(lo, hi)`
    /// along it (y for left and right, x for top and bottom) of the shape's
    /// edges on it.
    cov: [Vec<(i32, i32)>; 4],
    /// Bit `2s`: side s covered just after its start; `2s + 1`: just before its end.
    ends: u8,
    /// Per corner (`dx + 2dy`: top-left, top-right, bottom-left, bottom-right), its arms.
    corner: [Vec<Arm>; 4],
    /// Per corner, what the shape is there to the boundary: [`EMPTY_LIKE`]
    /// or [`FULL_LIKE`] (no edge of its own there, and neither or both of
    /// the sides covered next to the corner), else [`SPECIAL`].
    class: [u8; 4],
    /// What a lattice row's sweep marks for the shape as the cell above
    /// it (0) and below it (1), a bit per slot of [`ROLE_SLOTS`]: its two
    /// corners on the row like a full cell's, its own there, and points on
    /// its side along the row.
    roles: [u8; 2],
    /// Per side, its vertices strictly between its ends, by position, with their arms.
    side: [Vec<(i32, Vec<Arm>)>; 4],
    /// Vertices strictly inside the cell, by (y, x), with their arms.
    inner: Vec<(Point, Vec<Arm>)>,
    /// The free edges: from, to.
    free: Vec<(Point, Point)>,
}

fn covers_before(spans: &[(i32, i32)], t: i32) -> bool {
    spans.iter().any(|&(lo, hi)| lo < t && t <= hi)
}

fn covers_after(spans: &[(i32, i32)], t: i32) -> bool {
    spans.iter().any(|&(lo, hi)| lo <= t && t < hi)
}

impl Kit {
    fn new(rings: &[Vec<Point>], u: i32) -> Kit {
        let mut kit = Kit::default();
        // Where each vertex is: 0..4 a corner, 4 + side, or 8 inside; with
        // its position along the side, or its point.
        let place = |p: Point| -> (u8, i32) {
            let (on_x, on_y) = (p.x == 0 || p.x == u, p.y == 0 || p.y == u);
            if on_x && on_y {
                ((p.x == u) as u8 + 2 * (p.y == u) as u8, 0)
            } else if on_x {
                (4 + (p.x == u) as u8, p.y)
            } else if on_y {
                (6 + (p.y == u) as u8, p.x)
            } else {
                (8, 0)
            }
        };
        let mut at: Vec<(Point, Option<Arm>)> = Vec::new();
        for ring in rings {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
                at.push((a, None));
                let side = if a.x == b.x && (a.x == 0 || a.x == u) {
                    Some(((a.x == u) as usize, a.y.min(b.y), a.y.max(b.y)))
                } else if a.y == b.y && (a.y == 0 || a.y == u) {
                    Some((2 + (a.y == u) as usize, a.x.min(b.x), a.x.max(b.x)))
                } else {
                    None
                };
                if let Some((s, lo, hi)) = side {
                    kit.cov[s].push((lo, hi));
                    continue;
                }
                let edge = kit.free.len() as u32;
                kit.free.push((a, b));
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                at.push((
                    a,
                    Some(Arm {
                        dx,
                        dy,
                        out: true,
                        edge,
                    }),
                ));
                at.push((
                    b,
                    Some(Arm {
                        dx: -dx,
                        dy: -dy,
                        out: false,
                        edge,
                    }),
                ));
            }
        }
        at.sort_by_key(|t| t.0.yx());
        for (p, arm) in at {
            let (k, t) = place(p);
            let arms: &mut Vec<Arm> = match k {
                0..=3 => &mut kit.corner[k as usize],
                4..=7 => {
                    let list = &mut kit.side[k as usize - 4];
                    if list.last().map(|e| e.0) != Some(t) {
                        list.push((t, Vec::new()));
                    }
                    &mut list.last_mut().expect("just pushed").1
                }
                _ => {
                    if kit.inner.last().map(|e| e.0) != Some(p) {
                        kit.inner.push((p, Vec::new()));
                    }
                    &mut kit.inner.last_mut().expect("just pushed").1
                }
            };
            arms.extend(arm);
        }
        // Sides 0 and 1 run along y, sorted above by (y, x): in order of t.
        // Sides 2 and 3 run along x at one y: sorted too.
        for s in 0..4 {
            if covers_after(&kit.cov[s], 0) {
                kit.ends |= 1 << (2 * s);
            }
            if covers_before(&kit.cov[s], u) {
                kit.ends |= 1 << (2 * s + 1);
            }
        }
        // The two sides at each corner, and which end of them it is.
        const AT: [[(usize, u32); 2]; 4] = [
            [(2, 0), (0, 0)],
            [(2, 1), (1, 0)],
            [(0, 1), (3, 0)],
            [(1, 1), (3, 1)],
        ];
        for (c, sides) in AT.iter().enumerate() {
            let covered = sides.map(|(s, hi)| kit.ends >> (2 * s as u32 + hi) & 1 == 1);
            kit.class[c] = match (kit.corner[c].is_empty(), covered) {
                (true, [false, false]) => EMPTY_LIKE,
                (true, [true, true]) => FULL_LIKE,
                _ => SPECIAL,
            };
        }
        for (r, (corners, side)) in [([3, 2], 3), ([1, 0], 2)].into_iter().enumerate() {
            let mut m = 0u8;
            for (j, c) in corners.into_iter().enumerate() {
                m |= ((kit.class[c] == FULL_LIKE) as u8) << j;
                m |= ((kit.class[c] == SPECIAL) as u8) << (2 + j);
            }
            m |= (!kit.side[side].is_empty() as u8) << 4;
            kit.roles[r] = m;
        }
        kit
    }
}

/// The slots of a word of [`Words`] a shape marks as the cell above a
/// lattice row (its bottom-right and bottom-left corners like a full
/// cell's: a, b; its own: a, b; points on its bottom side) and below it
/// (top-right, top-left: c, d; the same; its top side).
const ROLE_SLOTS: [[usize; 5]; 2] = [[0, 1, 4, 5, 8], [2, 3, 6, 7, 8]];

/// A shape's corner that is, to the boundary, an empty cell's.
const EMPTY_LIKE: u8 = 0;
/// A shape's corner that is, to the boundary, a full cell's.
const FULL_LIKE: u8 = 1;
/// A shape's corner with an edge of its own, or one side covered.
const SPECIAL: u8 = 2;

/// The sweep's nodes, a field to an array, as `outline/scan.rs` keeps
/// them: the walk follows `next` alone. (Measured only together with two
/// other changes: 1–6 % faster; `docs/shapes.md`.)
#[derive(Default, Debug)]
pub(crate) struct Nodes {
    p: Vec<Point>,
    next: Vec<u32>,
    /// [`MULTI`] and [`STRAIGHT`].
    flags: Vec<u8>,
}

impl Nodes {
    fn len(&self) -> usize {
        self.next.len()
    }

    fn clear(&mut self) {
        self.p.clear();
        self.next.clear();
        self.flags.clear();
    }

    /// A new node at `p`, without a successor yet.
    #[inline(always)]
    fn push(&mut self, p: Point, flags: u8) -> u32 {
        let n = self.next.len() as u32;
        self.p.push(p);
        self.next.push(NONE);
        self.flags.push(flags);
        n
    }
}

/// A shape's point between two lattice rows: on a column (`tag` NONE,
/// with the cells left and right of it) or inside its cell (`tag`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BandPt {
    p: Point,
    tag: u32,
    l: Kind,
    r: Kind,
}

/// Per lattice row, bit words of the shapes around its points (`Sweep::row`).
/// Per word: the quadrants' full-like corners (0..4), their own corners
/// (4..8), the sides with points (8). Only the words set are cleared.
#[derive(Default, Debug)]
pub(crate) struct Words {
    w: Vec<[u64; 9]>,
    touched: Vec<usize>,
}

impl Words {
    fn clear(&mut self, n: usize) {
        if self.w.len() < n {
            self.w.resize(n, [0; 9]);
        }
        for &t in &self.touched {
            self.w[t] = [0; 9];
        }
        self.touched.clear();
    }

    /// Marks column x in the slots `ROLE_SLOTS[role]` that `bits` names.
    #[inline(always)]
    fn mark(&mut self, role: usize, bits: u8, x: u32) {
        if bits == 0 {
            return;
        }
        let wd = x as usize / 64;
        let b = 1u64 << (x % 64);
        let w = &mut self.w[wd];
        for (j, &slot) in ROLE_SLOTS[role].iter().enumerate() {
            w[slot] |= 0u64.wrapping_sub((bits >> j & 1) as u64) & b;
        }
        self.touched.push(wd);
    }
}

/// The sweep's buffers, kept between calls by a [`crate::Tracer`].
#[derive(Debug)]
pub(crate) struct Scratch {
    shaped: Grid,
    nodes: Nodes,
    /// (node, witness) of the holes' possible first nodes of one way out, by node.
    cand: Vec<(u32, u32)>,
    mcand: Vec<(u32, i64, i64, u32)>,
    open: Vec<u32>,
    slots: Vec<u32>,
    slot_base: Vec<u32>,
    row_start: Vec<u32>,
    band: Vec<BandPt>,
    words: Words,
    seen: Vec<u32>,
    points: Vec<Point>,
    starts: Vec<u32>,
    first: Vec<u32>,
    /// Plans by arrangement (`Sweep::memo`), for the palette and unit they
    /// were made with.
    memo: FastMap<u64, u32>,
    plans: Vec<Plan>,
    memo_palette: Vec<Poly>,
    memo_unit: i32,
    /// `memo_palette` taken apart.
    kits: Vec<Kit>,
}

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch {
            shaped: Grid::new(0, 0).expect("an empty grid"),
            nodes: Nodes::default(),
            cand: Vec::new(),
            mcand: Vec::new(),
            open: Vec::new(),
            slots: Vec::new(),
            slot_base: Vec::new(),
            row_start: Vec::new(),
            band: Vec::new(),
            words: Words::default(),
            seen: Vec::new(),
            points: Vec::new(),
            starts: Vec::new(),
            first: Vec::new(),
            memo: FastMap::default(),
            plans: Vec::new(),
            memo_palette: Vec::new(),
            memo_unit: 0,
            kits: Vec::new(),
        }
    }
}

/// What a cell is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Kind {
    Empty,
    Full,
    /// Index into the shaped cells.
    Shape(u32),
}

/// A shaped cell's index, or NONE.
fn cell_of(k: Kind) -> u32 {
    match k {
        Kind::Shape(i) => i,
        _ => NONE,
    }
}

/// How an arm of a point links.
#[derive(Clone, Copy, Debug)]
enum Via {
    /// Along the lattice row, to the left: the row's open node.
    Left,
    /// Along the row, to the right: leaves the point open in the row.
    Right,
    /// Along the lattice column, up: the column's open node.
    Up,
    /// Down the column: leaves the point open in the column.
    Down,
    /// A shape's own edge: the point's cell it belongs to (an index into
    /// `Sweep::quad`) and the edge's index among that shape's free edges.
    Free(u8, u32),
}

#[derive(Clone, Copy, Debug)]
struct A {
    dx: i32,
    dy: i32,
    out: bool,
    via: Via,
}

/// The arms of the point at hand, in place (no allocation); more than fit
/// make the trace give up (`over`), which no cell-contained map needs.
#[derive(Clone, Copy, Debug)]
struct Arms {
    a: [A; 12],
    n: u8,
    over: bool,
}

impl Arms {
    const NO: A = A {
        dx: 0,
        dy: 0,
        out: false,
        via: Via::Left,
    };

    fn new() -> Arms {
        Arms {
            a: [Arms::NO; 12],
            n: 0,
            over: false,
        }
    }

    #[inline(always)]
    fn push(&mut self, a: A) {
        if (self.n as usize) < self.a.len() {
            self.a[self.n as usize] = a;
            self.n += 1;
        } else {
            self.over = true;
        }
    }

    fn clear(&mut self) {
        self.n = 0;
        self.over = false;
    }

    fn len(&self) -> usize {
        self.n as usize
    }

    fn as_slice(&self) -> &[A] {
        &self.a[..self.n as usize]
    }
}

/// Where a hole's witness comes from, in a [`Plan`].
#[derive(Clone, Copy, Debug)]
enum Wit {
    /// A node of the point itself (the plan's own index).
    Node(u8),
    /// Nowhere: the trace gives up.
    Fail,
    /// The ray to the left from the point.
    Ray,
}

/// What a point's arms make, worked out once per arrangement of the cells
/// around it ([`plan`]) and replayed at every point alike ([`Sweep::apply`]):
/// the arms depend only on the kinds of those cells (empty, full, or which
/// palette shape) and the point's place on them, never on where the point is.
#[derive(Clone, Copy, Debug)]
struct Plan {
    /// The arms are inconsistent: the trace gives up.
    fail: bool,
    /// Nodes to make (none where the boundary runs straight through along
    /// the row or column), with these flags.
    nodes: u8,
    flags: u8,
    /// Links in order: the plan's node, the arm's way and whether it leaves.
    links: [(u8, Via, bool); 12],
    nlinks: u8,
    /// One node: it may be a hole's first vertex (a witness for `cand`).
    cand: bool,
    /// Several nodes: per way out that may close a hole, its direction and
    /// where its witness comes from (for `mcand`).
    mc: [(i32, i32, Wit); 12],
    nmc: u8,
}

impl Plan {
    const NOTHING: Plan = Plan {
        fail: false,
        nodes: 0,
        flags: 0,
        links: [(0, Via::Left, false); 12],
        nlinks: 0,
        cand: false,
        mc: [(0, 0, Wit::Fail); 12],
        nmc: 0,
    };

    const FAIL: Plan = Plan {
        fail: true,
        ..Plan::NOTHING
    };

    fn link(&mut self, n: u8, a: A) {
        self.links[self.nlinks as usize] = (n, a.via, a.out);
        self.nlinks += 1;
    }
}

/// Pairs the arms gathered at a point into nodes: each way in with the first
/// way out clockwise from it (one node for one way in and one out), the
/// links that read the row's or column's open node before those that set
/// it, and where the holes that may start at the point find their witness.
fn plan(all: &Arms) -> Plan {
    let after = |d: (i64, i64)| d.1 > 0 || (d.1 == 0 && d.0 > 0);
    let dir = |a: &A| (a.dx as i64, a.dy as i64);
    if all.len() == 2 {
        // One way in, one out (most points): one node.
        let (a0, a1) = (all.a[0], all.a[1]);
        if a0.out == a1.out {
            return Plan::FAIL;
        }
        let (i, o) = if a0.out { (a1, a0) } else { (a0, a1) };
        // Straight on along the row or the column: no vertex, the open
        // node stays open.
        if matches!(
            (i.via, o.via),
            (Via::Left, Via::Right)
                | (Via::Right, Via::Left)
                | (Via::Up, Via::Down)
                | (Via::Down, Via::Up)
        ) {
            return Plan::NOTHING;
        }
        let mut pl = Plan {
            nodes: 1,
            ..Plan::NOTHING
        };
        if i.dx as i128 * o.dy as i128 == i.dy as i128 * o.dx as i128 {
            // Straight on (a shape's edges in line across a side): the
            // walk leaves it out.
            pl.flags = STRAIGHT;
        }
        // What reads the row's or column's open node before what sets it.
        let sets = |a: &A| matches!(a.via, Via::Right | Via::Down);
        let (first, second) = if sets(&i) { (o, i) } else { (i, o) };
        pl.link(0, first);
        pl.link(0, second);
        let (pd, nd) = (dir(&i), dir(&o));
        pl.cand = after(pd) && after(nd) && pd.0 * nd.1 > pd.1 * nd.0;
        return pl;
    }
    if all.over {
        return Plan::FAIL;
    }
    let arms = all.as_slice();
    let ins = arms.iter().filter(|a| !a.out).count();
    if ins * 2 != arms.len() {
        return Plan::FAIL;
    }
    // Two arms took the way above: here there are two ways in or more
    // (or none: nothing to make).
    if ins < 2 {
        return Plan::NOTHING;
    }
    // Per arm, the node of its pair; pairs made (at most eight: more makes
    // the trace give up).
    let mut made = [u8::MAX; 12];
    let mut np = 0u8;
    for (i, a) in arms.iter().enumerate() {
        if a.out {
            continue;
        }
        let mut o = usize::MAX;
        for (j, b) in arms.iter().enumerate() {
            if b.out && (o == usize::MAX || cw_cmp(dir(a), dir(b), dir(&arms[o])).is_lt()) {
                o = j;
            }
        }
        if made[o] != u8::MAX || np == 8 {
            return Plan::FAIL;
        }
        made[i] = np;
        made[o] = np;
        np += 1;
    }
    let mut pl = Plan {
        nodes: np,
        flags: MULTI,
        ..Plan::NOTHING
    };
    // Links that read the open nodes first, then those that set them.
    for pass in 0..2 {
        for (j, &a) in arms.iter().enumerate() {
            if matches!(a.via, Via::Right | Via::Down) == (pass == 1) {
                pl.link(made[j], a);
            }
        }
    }
    // Hole candidates: both ways lead after p in (y, x) order, the empty
    // side between them (a hole's first vertex, if it is its ring's). At a
    // point of several nodes the walk may give a node another's way out, so
    // there each way out that can close a hole gets its witness.
    let cross =
        |a: (i64, i64), b: (i64, i64)| a.0 as i128 * b.1 as i128 - a.1 as i128 * b.0 as i128;
    for b in arms.iter() {
        let nd = dir(b);
        if !b.out || !after(nd) {
            continue;
        }
        let hole = arms
            .iter()
            .any(|a| !a.out && after(dir(a)) && cross(dir(a), nd) > 0);
        if !hole {
            continue;
        }
        // The ray to the left meets another arm here first, if one lies
        // between the way out and the left (a way in: ways in and out
        // alternate around a point, and ways in stay with their nodes).
        let mut first: Option<usize> = None;
        for (j, c) in arms.iter().enumerate() {
            let d = dir(c);
            if d.1 > 0 && cross(nd, d) > 0 && first.is_none_or(|f| cross(d, dir(&arms[f])) > 0) {
                first = Some(j);
            }
        }
        let w = match first {
            Some(j) if !arms[j].out => Wit::Node(made[j]),
            Some(_) => Wit::Fail,
            None => Wit::Ray,
        };
        pl.mc[pl.nmc as usize] = (b.dx, b.dy, w);
        pl.nmc += 1;
    }
    pl
}

/// Where the ray to the left from a point starts: entering cell `cx` from
/// its right side, or inside it at local `x`; at local height `h` of the
/// cell row.
#[derive(Clone, Copy)]
struct Ray {
    cx: i64,
    from: Option<i32>,
    h: i32,
}

impl Ray {
    /// From lattice point `x` of the lattice row, into cell x - 1 by its
    /// right side.
    fn left_of(x: i64) -> Ray {
        Ray {
            cx: x - 1,
            from: None,
            h: 0,
        }
    }
}

struct Sweep<'a> {
    grid: &'a Grid,
    shaped: &'a Grid,
    cells: &'a [Cell],
    row_start: &'a [u32],
    kits: &'a [Kit],
    slot_base: &'a [u32],
    u: i32,
    k: u32,
    y: u32,
    pending: u32,
    ok: bool,
    nodes: &'a mut Nodes,
    cand: &'a mut Vec<(u32, u32)>,
    /// At points of several nodes, where the walk may swap their ways out
    /// to split a ring: (the point's first node, a way out, the witness of
    /// a hole leaving by it).
    mcand: &'a mut Vec<(u32, i64, i64, u32)>,
    open: &'a mut [u32],
    slots: &'a mut [u32],
    arms: Arms,
    /// The cells of the point at hand that its arms' `Via::Free` name.
    quad: [u32; 4],
    /// Plans by the arrangement of cells around a point, and whether
    /// arrangements have keys (a palette under 2^15 - 2 shapes).
    memo: &'a mut FastMap<u64, u32>,
    plans: &'a mut Vec<Plan>,
    memo_on: bool,
    /// The first shaped cell of the cell row above (0) and below (1) this
    /// lattice row not left of the point at hand.
    cur: [usize; 2],
}

impl<'a> Sweep<'a> {
    fn kind(&self, x: i64, y: i64) -> Kind {
        if self.grid.get_i(x, y) {
            return Kind::Full;
        }
        if !self.shaped.get_i(x, y) {
            return Kind::Empty;
        }
        let (a, b) = (
            self.row_start[y as usize] as usize,
            self.row_start[y as usize + 1] as usize,
        );
        let row = &self.cells[a..b];
        let i = row.partition_point(|c| (c.0 as i64) < x);
        debug_assert_eq!(row[i].0 as i64, x);
        Kind::Shape((a + i) as u32)
    }

    /// The cells at columns x - 1 and x of the cell row above (`which` 0)
    /// or below (1) this lattice row, from their bits (bit 0 the cell at
    /// x - 1, bit 1 the one at x); the shaped ones found by one walk of the
    /// row's cursor.
    #[inline(always)]
    fn pair_at(&mut self, which: usize, x: i64, full: u64, shaped: u64) -> [Kind; 2] {
        let mut out = [Kind::Empty; 2];
        if shaped != 0 {
            let from = if shaped & 1 != 0 { x - 1 } else { x };
            let mut c = self.cur[which];
            while (self.cells[c].0 as i64) < from {
                c += 1;
            }
            self.cur[which] = c;
            if shaped & 1 != 0 {
                debug_assert_eq!(self.cells[c].0 as i64, x - 1);
                out[0] = Kind::Shape(c as u32);
                c += 1;
            }
            if shaped & 2 != 0 {
                debug_assert_eq!(self.cells[c].0 as i64, x);
                out[1] = Kind::Shape(c as u32);
            }
        }
        if full & 1 != 0 {
            out[0] = Kind::Full;
        }
        if full & 2 != 0 {
            out[1] = Kind::Full;
        }
        out
    }

    fn kit(&self, i: u32) -> &Kit {
        &self.kits[self.cells[i as usize].2 as usize]
    }

    fn ends(&self, k: Kind) -> u8 {
        match k {
            Kind::Empty => 0,
            Kind::Full => 0xFF,
            Kind::Shape(i) => self.kit(i).ends,
        }
    }

    /// Whether cell `k` covers its side `s` just before (or after) `t`.
    fn covers(&self, k: Kind, s: usize, t: i32, after: bool) -> bool {
        match k {
            Kind::Empty => false,
            Kind::Full => true,
            Kind::Shape(i) => {
                let spans = &self.kit(i).cov[s];
                if after {
                    covers_after(spans, t)
                } else {
                    covers_before(spans, t)
                }
            }
        }
    }

    fn node(&mut self, p: Point, multi: bool) -> u32 {
        let flags = if multi { MULTI } else { 0 };
        self.nodes.push(p, flags)
    }

    fn set_next(&mut self, src: u32, dst: u32) {
        if src == NONE || dst == NONE {
            self.ok = false;
            return;
        }
        self.nodes.next[src as usize] = dst;
    }

    /// The arm along a side of the point where exactly one of its two cells
    /// covers it next to the point (`covers`); it leaves the point if that
    /// one is the first and `leaves_if_first`, or the second and not.
    #[inline(always)]
    fn along(&mut self, covers: [bool; 2], leaves_if_first: bool, dx: i32, dy: i32, via: Via) {
        if covers[0] != covers[1] {
            self.arms.push(A {
                dx,
                dy,
                out: covers[0] == leaves_if_first,
                via,
            });
        }
    }

    /// The free arms of shaped cell `k` (if shaped) in `arms`, as `A`s;
    /// the cell is the point's `c`-th (`self.quad[c]`).
    fn push_free(&mut self, c: u8, k: Kind, arms: &[Arm]) {
        if let Kind::Shape(_) = k {
            for a in arms {
                self.arms.push(A {
                    dx: a.dx,
                    dy: a.dy,
                    out: a.out,
                    via: Via::Free(c, a.edge),
                });
            }
        }
    }

    /// Links node `n` by an arm's way `via` (leaving it if `out`; `col`:
    /// the point's lattice column).
    #[inline(always)]
    fn link_arm(&mut self, n: u32, via: Via, out: bool, col: u32) {
        match via {
            Via::Left => {
                let q = self.pending;
                if out {
                    self.set_next(n, q)
                } else {
                    self.set_next(q, n)
                }
            }
            Via::Up => {
                let q = self.open[col as usize];
                if out {
                    self.set_next(n, q)
                } else {
                    self.set_next(q, n)
                }
            }
            Via::Free(c, e) => {
                let s = (self.slot_base[self.quad[c as usize] as usize] + e) as usize;
                let q = self.slots[s];
                if q == NONE {
                    self.slots[s] = n;
                } else if out {
                    self.set_next(n, q)
                } else {
                    self.set_next(q, n)
                }
            }
            Via::Right => self.pending = n,
            Via::Down => self.open[col as usize] = n,
        }
    }

    /// The point at `p` whose cells' arrangement is `key` ([`Sweep::key`]),
    /// its cells in `self.quad`: the plan remembered for that arrangement,
    /// else the one of the arms `gather` puts in `self.arms`; then applied
    /// (`col`: the point's lattice column; `ray`: where a hole's witness ray
    /// starts from it).
    #[inline(always)]
    fn resolve(
        &mut self,
        key: Option<u64>,
        p: Point,
        col: u32,
        ray: Ray,
        gather: impl FnOnce(&mut Self),
    ) {
        if let Some(&i) = key.and_then(|k| self.memo.get(&k)) {
            // Applied from the list taken out for the while (not copied).
            let plans = std::mem::take(self.plans);
            self.apply(&plans[i as usize], p, col, ray);
            *self.plans = plans;
            return;
        }
        gather(self);
        let pl = plan(&self.arms);
        self.arms.clear();
        self.apply(&pl, p, col, ray);
        if let Some(k) = key {
            self.memo.insert(k, self.plans.len() as u32);
            self.plans.push(pl);
        }
    }

    /// The key of an arrangement of cells around a point: `tag` (0 a
    /// lattice point, 1 a point on a row's cell side, 2 one on a column's,
    /// 3 one inside a cell) and three or four numbers under 2^15 (cell
    /// kinds, [`Sweep::id`]) or 2^20 (positions along a side); `None` if
    /// the palette is too large for keys.
    #[inline(always)]
    fn key(&self, tag: u64, parts: [u64; 4]) -> Option<u64> {
        if !self.memo_on {
            return None;
        }
        Some(if tag == 0 {
            parts[0] | parts[1] << 15 | parts[2] << 30 | parts[3] << 45
        } else {
            tag << 60 | parts[0] | parts[1] << 20 | parts[2] << 40
        })
    }

    /// A cell's kind as a number: 0 empty, 1 full, 2 + its palette shape.
    #[inline(always)]
    fn id(&self, k: Kind) -> u64 {
        match k {
            Kind::Empty => 0,
            Kind::Full => 1,
            Kind::Shape(i) => 2 + self.cells[i as usize].2 as u64,
        }
    }

    /// Makes the nodes of plan `pl` at `p` and links them (`col`: the
    /// point's lattice column; `ray`: where a hole's witness ray starts).
    fn apply(&mut self, pl: &Plan, p: Point, col: u32, ray: Ray) {
        if pl.fail {
            self.ok = false;
            return;
        }
        if pl.nodes == 0 {
            return;
        }
        let base = self.nodes.len() as u32;
        for _ in 0..pl.nodes {
            self.nodes.push(p, pl.flags);
        }
        for &(j, via, out) in &pl.links[..pl.nlinks as usize] {
            self.link_arm(base + j as u32, via, out, col);
        }
        if pl.cand {
            self.candidate(base, ray, p);
        }
        for &(dx, dy, w) in &pl.mc[..pl.nmc as usize] {
            let w = match w {
                Wit::Node(j) => base + j as u32,
                Wit::Fail => NONE,
                Wit::Ray => self.witness(ray, p),
            };
            self.multi_candidate(base, dx as i64, dy as i64, w);
        }
    }

    /// Node `n` at `p` may be a hole's first vertex: with the witness the
    /// ray finds (none makes the trace give up).
    fn candidate(&mut self, n: u32, ray: Ray, p: Point) {
        let w = self.witness(ray, p);
        self.ok &= w != NONE;
        self.cand.push((n, w));
    }

    /// The point whose first node is `n` may close a hole by its way out
    /// (dx, dy), whose witness is `w` (none makes the trace give up).
    fn multi_candidate(&mut self, n: u32, dx: i64, dy: i64, w: u32) {
        self.ok &= w != NONE;
        self.mcand.push((n, dx, dy, w));
    }

    /// The node of the first boundary a ray to the left meets, at height
    /// `ray.h` (just below) of cell row `self.y` or the band's row, from
    /// where `ray` says; `v` is the point it leaves from (its own edges are
    /// not crossings).
    fn witness(&self, ray: Ray, v: Point) -> u32 {
        let (u, cy) = (self.u, self.y as i64);
        let Ray {
            mut cx,
            mut from,
            h,
        } = ray;
        loop {
            if cx < 0 {
                return NONE;
            }
            match self.kind(cx, cy) {
                Kind::Empty => return NONE,
                Kind::Full => {
                    let col = run_start_in(self.grid.row(cy as u32), cx as u32, true) as i64;
                    if col > 0 {
                        if let Kind::Shape(i) = self.kind(col - 1, cy) {
                            if covers_after(&self.kit(i).cov[1], h) {
                                cx = col - 1;
                                from = None;
                                continue;
                            }
                        }
                    }
                    return self.open[col as usize];
                }
                Kind::Shape(i) => {
                    let kit = self.kit(i);
                    let o = Point::new((cx as i32) << self.k, (cy as i32) << self.k);
                    let limit = from.unwrap_or(u) as i128;
                    // The crossing furthest right left of the limit, as
                    // (x numerator, slope, denominator).
                    let mut best: Option<(i128, i128, i128, usize)> = None;
                    for (e, &(a, b)) in kit.free.iter().enumerate() {
                        let (p, q) = if a.y <= b.y { (a, b) } else { (b, a) };
                        if !(p.y <= h && h < q.y) {
                            continue;
                        }
                        let (ga, gb) = (
                            Point::new(o.x + a.x, o.y + a.y),
                            Point::new(o.x + b.x, o.y + b.y),
                        );
                        if ga == v || gb == v {
                            continue;
                        }
                        let den = (q.y - p.y) as i128;
                        let num = p.x as i128 * den + (q.x - p.x) as i128 * (h - p.y) as i128;
                        let slope = (q.x - p.x) as i128;
                        let left = num < limit * den || (num == limit * den && slope < 0);
                        if !left {
                            continue;
                        }
                        let further = best.is_none_or(|(bn, bs, bd, _)| {
                            let (l, r) = (num * bd, bn * den);
                            l > r || (l == r && slope * bd > bs * den)
                        });
                        if further {
                            best = Some((num, slope, den, e));
                        }
                    }
                    if let Some((.., e)) = best {
                        return self.slots[(self.slot_base[i as usize] + e as u32) as usize];
                    }
                    if cx == 0 {
                        return self.open[0];
                    }
                    let covered = match self.kind(cx - 1, cy) {
                        Kind::Empty => false,
                        Kind::Full => true,
                        Kind::Shape(j) => covers_after(&self.kit(j).cov[1], h),
                    };
                    if !covered {
                        return self.open[cx as usize];
                    }
                    cx -= 1;
                    from = None;
                }
            }
        }
    }

    /// A lattice point of row `self.y` that is a corner of a shaped cell,
    /// then the shapes' points along the row up to the next lattice point.
    /// `code`: the cells' full bits (a = 1, b = 2, c = 4, d = 8), `shp`
    /// their shaped bits.
    fn special(&mut self, x: u32, code: u64, shp: u64) {
        let xi = x as i64;
        let [ka, kb] = self.pair_at(0, xi, code & 3, shp & 3);
        let [kc, kd] = self.pair_at(1, xi, code >> 2 & 3, shp >> 2 & 3);
        self.quad = [ka, kb, kc, kd].map(cell_of);
        let key = self.key(0, [ka, kb, kc, kd].map(|k| self.id(k)));
        let p = Point::new((x as i32) << self.k, (self.y as i32) << self.k);
        let ray = Ray::left_of(xi);
        self.resolve(key, p, x, ray, |sw| {
            let (ea, eb, ec, ed) = (sw.ends(ka), sw.ends(kb), sw.ends(kc), sw.ends(kd));
            let bit = |e: u8, s: u32, hi: u32| e >> (2 * s + hi) & 1 == 1;
            let (a, c) = (bit(ea, 3, 1), bit(ec, 2, 1));
            sw.along([a, c], true, -1, 0, Via::Left);
            let (b, d) = (bit(eb, 3, 0), bit(ed, 2, 0));
            sw.along([b, d], false, 1, 0, Via::Right);
            let (au, bu) = (bit(ea, 1, 1), bit(eb, 0, 1));
            sw.along([au, bu], false, 0, -1, Via::Up);
            let (cd, dd) = (bit(ec, 1, 0), bit(ed, 0, 0));
            sw.along([cd, dd], true, 0, 1, Via::Down);
            let kits = sw.kits;
            let cells = sw.cells;
            let corner_arms = |k: Kind, c: usize| -> &[Arm] {
                match k {
                    Kind::Shape(i) => &kits[cells[i as usize].2 as usize].corner[c],
                    _ => &[],
                }
            };
            for (q, (k, c)) in [(ka, 3), (kb, 2), (kc, 1), (kd, 0)].into_iter().enumerate() {
                sw.push_free(q as u8, k, corner_arms(k, c));
            }
        });
    }

    /// The shapes' points on the side from x to x + 1 of this row: of the
    /// cell above (`kb`) on its bottom side, of the one below (`kd`) on its top.
    fn row_points(&mut self, x: u32, kb: Kind, kd: Kind, shp: u64) {
        if shp & 10 == 0 {
            return;
        }
        let xi = x as i64;
        let kits = self.kits;
        let cells = self.cells;
        let side_pts = |k: Kind, s: usize| -> &[(i32, Vec<Arm>)] {
            match k {
                Kind::Shape(i) => &kits[cells[i as usize].2 as usize].side[s],
                _ => &[],
            }
        };
        let (above, below) = (side_pts(kb, 3), side_pts(kd, 2));
        let (mut i, mut j) = (0, 0);
        while i < above.len() || j < below.len() {
            let t = match (above.get(i), below.get(j)) {
                (Some(p), Some(q)) => p.0.min(q.0),
                (Some(p), None) => p.0,
                (None, Some(q)) => q.0,
                (None, None) => unreachable!(),
            };
            let at_above = above.get(i).filter(|e| e.0 == t);
            let at_below = below.get(j).filter(|e| e.0 == t);
            i += at_above.is_some() as usize;
            j += at_below.is_some() as usize;
            self.quad = [cell_of(kb), cell_of(kd), NONE, NONE];
            let key = self.key(1, [self.id(kb), self.id(kd), t as u64, 0]);
            let p = Point::new(((x as i32) << self.k) + t, (self.y as i32) << self.k);
            let ray = Ray {
                cx: xi,
                from: Some(t),
                h: 0,
            };
            self.resolve(key, p, x, ray, |sw| {
                let (a, c) = (sw.covers(kb, 3, t, false), sw.covers(kd, 2, t, false));
                sw.along([a, c], true, -1, 0, Via::Left);
                let (b, d) = (sw.covers(kb, 3, t, true), sw.covers(kd, 2, t, true));
                sw.along([b, d], false, 1, 0, Via::Right);
                if let Some(e) = at_above {
                    sw.push_free(0, kb, &e.1);
                }
                if let Some(e) = at_below {
                    sw.push_free(1, kd, &e.1);
                }
            });
        }
    }

    /// A lattice point of no shaped cell, from the four cells' bits (`code`:
    /// a = 1, b = 2, c = 4, d = 8), as the tracer's sweep makes it: a jump
    /// per code to its corner's links, as `outline/scan.rs` does.
    #[inline(always)]
    fn plain(&mut self, x: u32, code: u64) {
        //                                UP     UP_OUT LEFT   LEFT_IN CAND
        match code {
            0b0001 => self.corner::<true, false, true, false, false>(x),
            0b0010 => self.corner::<true, true, false, false, false>(x),
            0b0100 => self.corner::<false, false, true, true, false>(x),
            0b1000 => self.corner::<false, false, false, false, false>(x),
            0b0111 => self.corner::<false, false, false, false, true>(x),
            0b1011 => self.corner::<false, false, true, false, false>(x),
            0b1101 => self.corner::<true, false, false, false, false>(x),
            0b1110 => self.corner::<true, true, true, true, false>(x),
            0b1001 | 0b0110 => self.pinch(x, code),
            // Not a vertex: never asked for.
            _ => self.ok = false,
        }
    }

    /// A corner of one or three solid cells: its edge up (running up if
    /// `UP_OUT`) or down, and its edge on the left (running right if
    /// `LEFT_IN`) or on the right; `CAND`: three solid cells, where a hole
    /// may start.
    #[inline(always)]
    fn corner<
        const UP: bool,
        const UP_OUT: bool,
        const LEFT: bool,
        const LEFT_IN: bool,
        const CAND: bool,
    >(
        &mut self,
        x: u32,
    ) {
        let p = Point::new((x as i32) << self.k, (self.y as i32) << self.k);
        let n = self.node(p, false);
        if CAND {
            self.candidate(n, Ray::left_of(x as i64), p);
        }
        if UP {
            let m = self.open[x as usize];
            if UP_OUT {
                self.set_next(n, m);
            } else {
                self.set_next(m, n);
            }
        } else {
            self.open[x as usize] = n;
        }
        if LEFT {
            let q = self.pending;
            if LEFT_IN {
                self.set_next(q, n);
            } else {
                self.set_next(n, q);
            }
        } else {
            self.pending = n;
        }
    }

    /// Two diagonal solid cells (`code` 0b1001 or 0b0110): two nodes.
    fn pinch(&mut self, x: u32, code: u64) {
        let p = Point::new((x as i32) << self.k, (self.y as i32) << self.k);
        // A pinch, paired around the solid cells: (up, left) and
        // (down, right) for a-d; (up, right) and (down, left) for b-c.
        let ad = code == 0b1001;
        let n1 = self.node(p, true);
        let n2 = self.node(p, true);
        let (left, right) = if ad { (n1, n2) } else { (n2, n1) };
        if !ad {
            // The hole below and right leaves downward (by n2's way
            // out, which the walk gives n1 if it splits a ring here).
            let w = self.witness(Ray::left_of(x as i64), p);
            self.multi_candidate(n1, 0, 1, w);
        }
        let m = self.open[x as usize];
        if ad {
            self.set_next(m, n1);
        } else {
            self.set_next(n1, m);
        }
        let q = self.pending;
        if ad {
            self.set_next(left, q);
        } else {
            self.set_next(q, left);
        }
        self.open[x as usize] = n2;
        self.pending = right;
    }

    /// Lattice row `self.y`.
    fn row(&mut self, zero: &'a [u64], words: &mut Words) {
        let (w, h) = (self.grid.width(), self.grid.height());
        let y = self.y;
        let (grid, shaped) = (self.grid, self.shaped);
        let row = |g: &'a Grid, r: i64| -> &'a [u64] {
            if r >= 0 && r < h as i64 {
                g.row(r as u32)
            } else {
                zero
            }
        };
        let (above, below) = (row(grid, y as i64 - 1), row(grid, y as i64));
        let (sa, sb) = (row(shaped, y as i64 - 1), row(shaped, y as i64));
        let nwords = w as usize / 64 + 1;
        self.pending = NONE;
        let rs = |r: i64| {
            if r >= 0 && r < h as i64 {
                (
                    self.row_start[r as usize] as usize,
                    self.row_start[r as usize + 1] as usize,
                )
            } else {
                (0, 0)
            }
        };
        let (up, down) = (rs(y as i64 - 1), rs(y as i64));
        self.cur = [up.0, down.0];
        // Per quadrant of a point, the shapes whose corner there is like a
        // full cell's (`full`) or its own (`own`), and the sides with points
        // of a shape on them (`sub`): a: the cell up and left of the point,
        // at its bottom-right corner; b: up and right, bottom-left; c: down
        // and left, top-right; d: down and right, top-left.
        let busy = up.0 != up.1 || down.0 != down.1;
        words.clear(nwords);
        if busy {
            for (role, cells) in [up, down].into_iter().enumerate() {
                for &(cx, _, sh) in &self.cells[cells.0..cells.1] {
                    words.mark(role, self.kits[sh as usize].roles[role], cx);
                }
            }
        }
        let at = |v: &[u64], k: usize| v.get(k).copied().unwrap_or(0);
        let bit = |v: u64, i: u32| v >> i & 1;
        let (mut carry_a, mut carry_c) = (0u64, 0u64);
        let (mut carry_ao, mut carry_co) = (0u64, 0u64);
        let (mut carry_sa, mut carry_sc) = (0u64, 0u64);
        let (mut carry_ra, mut carry_rc) = (0u64, 0u64);
        for kw in 0..nwords {
            let (ra, rc) = (at(above, kw), at(below, kw));
            // The cells as they are, left of each point (for `raw`).
            let (ra_l, rc_l) = (ra << 1 | carry_ra, rc << 1 | carry_rc);
            carry_ra = ra >> 63;
            carry_rc = rc >> 63;
            let raw = |i: u32| bit(ra_l, i) | bit(ra, i) << 1 | bit(rc_l, i) << 2 | bit(rc, i) << 3;
            let [xa, xb, xc, xd, oa, ob, oc, od, sub] = if busy { words.w[kw] } else { [0; 9] };
            // Effective cells: whole cells and the shapes' corners like them.
            let (left_a, left_c) = (ra | xa, rc | xc);
            let a = left_a << 1 | carry_a;
            let b = ra | xb;
            let c = left_c << 1 | carry_c;
            let d = rc | xd;
            carry_a = left_a >> 63;
            carry_c = left_c >> 63;
            let own = (oa << 1 | carry_ao) | ob | (oc << 1 | carry_co) | od;
            carry_ao = oa >> 63;
            carry_co = oc >> 63;
            let (uu, vv, hl) = (a ^ b, c ^ d, a ^ c);
            let verts = (uu ^ vv) | (uu & vv & hl);
            let mut all = verts | own | sub;
            if all == 0 {
                carry_sa = at(sa, kw) >> 63;
                carry_sc = at(sb, kw) >> 63;
                continue;
            }
            let (sbw, sdw) = (at(sa, kw), at(sb, kw));
            let (s_a, s_c) = (sbw << 1 | carry_sa, sdw << 1 | carry_sc);
            carry_sa = sbw >> 63;
            carry_sc = sdw >> 63;
            while all != 0 {
                let i = all.trailing_zeros();
                all &= all - 1;
                let x = kw as u32 * 64 + i;
                if x > w {
                    break;
                }
                if own >> i & 1 == 1 {
                    // The cells as they are (whole, shaped or empty).
                    let code = raw(i);
                    let shp = bit(s_a, i) | bit(sbw, i) << 1 | bit(s_c, i) << 2 | bit(sdw, i) << 3;
                    self.special(x, code, shp);
                } else if verts >> i & 1 == 1 {
                    let code = bit(a, i) | bit(b, i) << 1 | bit(c, i) << 2 | bit(d, i) << 3;
                    self.plain(x, code);
                }
                if sub >> i & 1 == 1 {
                    let code = raw(i);
                    let shp = bit(s_a, i) | bit(sbw, i) << 1 | bit(s_c, i) << 2 | bit(sdw, i) << 3;
                    let kb = self.pair_at(0, x as i64, code & 2, shp & 2)[1];
                    let kd = self.pair_at(1, x as i64, code >> 2 & 2, shp >> 2 & 2)[1];
                    self.row_points(x, kb, kd, shp);
                }
            }
        }
    }

    /// The points of the shapes of cell row `self.y` between its lattice
    /// rows, in (y, x) order: on their left and right sides, and inside.
    fn band(&mut self, band: &mut Vec<BandPt>) {
        let y = self.y as usize;
        let (from, to) = (self.row_start[y] as usize, self.row_start[y + 1] as usize);
        band.clear();
        let (u, k) = (self.u, self.k);
        let yi = y as i64;
        for i in from..to {
            let (cx, cy, s) = self.cells[i];
            let kit = &self.kits[s as usize];
            let o = Point::new((cx as i32) << k, (cy as i32) << k);
            let xi = cx as i64;
            // The cells beside it: shaped ones are its neighbours in the row.
            let beside = |x: i64, j: usize| {
                if self.grid.get_i(x, yi) {
                    Kind::Full
                } else if j >= from && j < to && self.cells[j].0 as i64 == x {
                    Kind::Shape(j as u32)
                } else {
                    Kind::Empty
                }
            };
            if !kit.side[0].is_empty() {
                let l = beside(xi - 1, i.wrapping_sub(1));
                band.extend(kit.side[0].iter().map(|e| BandPt {
                    p: Point::new(o.x, o.y + e.0),
                    tag: NONE,
                    l,
                    r: Kind::Shape(i as u32),
                }));
            }
            if !kit.side[1].is_empty() {
                let r = beside(xi + 1, i + 1);
                band.extend(kit.side[1].iter().map(|e| BandPt {
                    p: Point::new(o.x + u, o.y + e.0),
                    tag: NONE,
                    l: Kind::Shape(i as u32),
                    r,
                }));
            }
            band.extend(kit.inner.iter().map(|e| BandPt {
                p: Point::new(o.x + e.0.x, o.y + e.0.y),
                tag: i as u32,
                l: Kind::Empty,
                r: Kind::Empty,
            }));
        }
        if band.is_empty() {
            return;
        }
        band.sort_unstable_by_key(|e| (e.p.y, e.p.x, e.tag));
        // A point on the side between two shaped cells comes from both.
        band.dedup_by(|a, b| a.p == b.p && a.tag == b.tag);
        let kits = self.kits;
        let cells = self.cells;
        for &BandPt { p, tag, l, r } in band.iter() {
            let t = p.y - ((self.y as i32) << k);
            if tag != NONE {
                let (cx, _, s) = cells[tag as usize];
                let kit = &kits[s as usize];
                let local = Point::new(p.x - ((cx as i32) << k), t);
                self.quad = [tag, NONE, NONE, NONE];
                let key = self.key(3, [2 + s as u64, local.x as u64, t as u64, 0]);
                let ray = Ray {
                    cx: cx as i64,
                    from: Some(local.x),
                    h: t,
                };
                self.resolve(key, p, 0, ray, |sw| {
                    let e = kit
                        .inner
                        .binary_search_by_key(&local.yx(), |e| e.0.yx())
                        .expect("an inner point");
                    sw.push_free(0, Kind::Shape(tag), &kit.inner[e].1);
                });
                continue;
            }
            let col = (p.x >> k) as u32;
            self.quad = [cell_of(l), cell_of(r), NONE, NONE];
            let key = self.key(2, [self.id(l), self.id(r), t as u64, 0]);
            let ray = Ray {
                cx: col as i64 - 1,
                from: None,
                h: t,
            };
            self.resolve(key, p, col, ray, |sw| {
                let (lc, rc) = (sw.covers(l, 1, t, false), sw.covers(r, 0, t, false));
                sw.along([lc, rc], false, 0, -1, Via::Up);
                let (lc, rc) = (sw.covers(l, 1, t, true), sw.covers(r, 0, t, true));
                sw.along([lc, rc], true, 0, 1, Via::Down);
                let side_arms = |kd: Kind, s: usize| -> &[Arm] {
                    match kd {
                        Kind::Shape(i) => {
                            let list = &kits[cells[i as usize].2 as usize].side[s];
                            match list.binary_search_by_key(&t, |e| e.0) {
                                Ok(j) => &list[j].1,
                                Err(_) => &[],
                            }
                        }
                        _ => &[],
                    }
                };
                sw.push_free(0, l, side_arms(l, 1));
                sw.push_free(1, r, side_arms(r, 0));
            });
        }
    }
}

/// The union of the full cells of `grid` and the shapes `cells` places
/// ((x, y, shape), sorted by (y, x); `palette` holds each shape's cleaned
/// rings relative to its cell's top-left corner, within its closed square,
/// on a lattice of `unit` points per tile; no cell of them is full in
/// `grid`), 4-connected, in canonical order; `None` if it finds the input
/// is not what it can trace (the caller then takes the splice).
pub(crate) fn trace(
    grid: &Grid,
    cells: &[Cell],
    palette: &[Poly],
    unit: i32,
    scratch: &mut Scratch,
    remember: bool,
) -> Option<Outlines> {
    let (w, h) = (grid.width(), grid.height());
    let k = unit.trailing_zeros();
    let Scratch {
        shaped,
        nodes,
        cand,
        mcand,
        open,
        slots,
        slot_base,
        row_start,
        band,
        words,
        seen,
        points,
        starts,
        first,
        memo,
        plans,
        memo_palette,
        memo_unit,
        kits,
    } = scratch;
    // The palette taken apart, and the plans (which hold palette indices):
    // kept while the palette is the same (an engine re-tracing a level with
    // one tileset), else made afresh.
    if memo_palette.as_slice() != palette || *memo_unit != unit {
        memo.clear();
        plans.clear();
        memo_palette.clear();
        memo_palette.extend_from_slice(palette);
        *memo_unit = unit;
        kits.clear();
        kits.extend(palette.iter().map(|r| Kit::new(r, unit)));
    }
    let kits = &kits[..];
    shaped.reset(w, h);
    row_start.clear();
    row_start.resize(h as usize + 2, 0);
    slot_base.clear();
    let mut total = 0u32;
    for &(x, y, s) in cells {
        let _ = shaped.set(x, y, true);
        row_start[y as usize + 1] += 1;
        slot_base.push(total);
        total += kits[s as usize].free.len() as u32;
    }
    for r in 0..=h as usize {
        row_start[r + 1] += row_start[r];
    }
    slots.clear();
    slots.resize(total as usize, NONE);
    open.clear();
    open.resize(w as usize + 1, NONE);
    nodes.clear();
    cand.clear();
    mcand.clear();
    let zero = vec![0u64; grid.words_per_row()];
    let mut sw = Sweep {
        grid,
        shaped,
        cells,
        row_start,
        kits,
        slot_base,
        u: unit,
        k,
        y: 0,
        pending: NONE,
        ok: true,
        nodes,
        cand,
        mcand,
        open,
        slots,
        arms: Arms::new(),
        quad: [NONE; 4],
        memo_on: remember && kits.len() + 2 < 1 << 15 && unit <= 1 << 19,
        memo,
        plans,
        cur: [0; 2],
    };
    for y in 0..=h {
        sw.y = y;
        let busy = |r: i64| {
            r >= 0 && r < h as i64 && sw.row_start[r as usize] != sw.row_start[r as usize + 1]
        };
        // Two equal cell rows without shapes have nothing between them.
        let quiet = y > 0
            && y < h
            && !busy(y as i64 - 1)
            && !busy(y as i64)
            && grid.row(y - 1) == grid.row(y);
        if !quiet {
            sw.row(&zero, words);
        }
        if y < h && busy(y as i64) {
            sw.band(band);
        }
        if !sw.ok {
            return None;
        }
    }
    assemble(grid, k, nodes, cand, mcand, seen, points, starts, first)
}

/// The swept nodes walked into rings, the holes put in their polygons, the
/// straight points dropped and the rings in canonical order.
#[allow(clippy::too_many_arguments)]
fn assemble(
    grid: &Grid,
    k: u32,
    nodes: &mut Nodes,
    cand: &[(u32, u32)],
    mcand: &[(u32, i64, i64, u32)],
    seen: &mut Vec<u32>,
    points: &mut Vec<Point>,
    starts: &mut Vec<u32>,
    first: &mut Vec<u32>,
) -> Option<Outlines> {
    let len = nodes.len();
    let (pos, next, flags) = (&nodes.p[..], &mut nodes.next[..], &nodes.flags[..]);
    // The walk: every ring from its smallest node, split where it passes a
    // point twice (the stretch since the first pass handed back, met again
    // at its own smallest node), its straight nodes left out (a node of a
    // point of several nodes only once its polygon is known, below).
    // `seen[n]`: the index of n's point in `points` (of the point before it
    // if n is left out), or NONE.
    seen.clear();
    seen.resize(len, NONE);
    // At most a point a node: written by index, cut to length after.
    points.clear();
    points.resize(len, Point::default());
    starts.clear();
    starts.push(0);
    first.clear();
    // Straight points of several nodes: (point, node, ring); this ring's
    // points of several nodes: (point, node).
    let mut mstraight: Vec<(u32, u32, u32)> = Vec::new();
    let mut mwritten: Vec<(u32, u32)> = Vec::new();
    let mut kk = 0usize;
    let mut steps = 0usize;
    // Slices, so the walk keeps their pointers in registers.
    let (seen, pts) = (&mut seen[..], &mut points[..]);
    for f in 0..len {
        if seen[f] != NONE {
            continue;
        }
        let ring_start = kk;
        mwritten.clear();
        let mut i = f;
        loop {
            let ni = next[i];
            if ni == NONE {
                return None;
            }
            let fl = flags[i];
            if fl & MULTI != 0 {
                let p = pos[i];
                let mut g = i;
                while g > 0 && pos[g - 1] == p {
                    g -= 1;
                }
                let mut split = None;
                while g < len && pos[g] == p {
                    if g != i && seen[g] != NONE && seen[g] as usize >= ring_start {
                        split = Some(g);
                    }
                    g += 1;
                }
                if let Some(j) = split {
                    // Second pass through this point: the stretch since the
                    // first (j's successor on to i) becomes a ring of its
                    // own, handed back unvisited; the ring goes on from j
                    // by i's way out.
                    let at = seen[j] as usize;
                    let nj = next[j];
                    next[i] = nj;
                    next[j] = ni;
                    let rest = next[j];
                    let mut q = next[i] as usize;
                    while q != i {
                        seen[q] = NONE;
                        q = next[q] as usize;
                        steps += 1;
                        if steps > 4 * len + 4 {
                            return None;
                        }
                    }
                    kk = at + 1;
                    while mwritten.last().is_some_and(|m| m.0 as usize >= kk) {
                        mwritten.pop();
                    }
                    i = rest as usize;
                    if i == f {
                        break;
                    }
                    continue;
                }
            }
            let n = ni as usize;
            if fl == STRAIGHT && i != f {
                // Straight on: not a vertex (a ring's first node, its
                // smallest, never is).
                seen[i] = (kk - 1) as u32;
            } else {
                pts[kk] = pos[i];
                if fl & MULTI != 0 {
                    mwritten.push((kk as u32, i as u32));
                }
                seen[i] = kk as u32;
                kk += 1;
            }
            if n == f {
                break;
            }
            if seen[n] != NONE {
                return None;
            }
            i = n;
        }
        if kk - ring_start < 3 {
            return None;
        }
        let r = first.len() as u32;
        for &(j, n) in &mwritten {
            let j = j as usize;
            let a = if j == ring_start { kk - 1 } else { j - 1 };
            let c = if j + 1 == kk { ring_start } else { j + 1 };
            if straight(pts[a], pts[j], pts[c]) {
                mstraight.push((j as u32, n, r));
            }
        }
        starts.push(kk as u32);
        first.push(f as u32);
    }
    points.truncate(kk);
    let nr = first.len();
    let ring_of = |slot: u32| (starts.partition_point(|&s| s <= slot) - 1) as u32;
    // Outer rings turn one way at their first vertex, holes the other; a
    // hole's polygon is its witness's.
    let turn = |r: usize| {
        let (a, b) = (starts[r] as usize, starts[r + 1] as usize);
        let (p0, p1, pl) = (points[a], points[a + 1], points[b - 1]);
        let (pv, nv) = (
            (pl.x as i64 - p0.x as i64, pl.y as i64 - p0.y as i64),
            (p1.x as i64 - p0.x as i64, p1.y as i64 - p0.y as i64),
        );
        (
            pv.0 as i128 * nv.1 as i128 - pv.1 as i128 * nv.0 as i128,
            nv,
        )
    };
    // Each ring's polygon: an outer ring's own, numbered in ring order; a
    // hole's that of its witness's ring, known already where that ring
    // came first, else once the witnesses are followed to a ring whose
    // polygon is known (below).
    let mut outer = vec![false; nr];
    let mut poly = vec![NONE; nr];
    let mut npoly = 0u32;
    // Where a hole's witness's ring came later: each hole's witness ring
    // from the first such hole on.
    let mut wit: Vec<u32> = Vec::new();
    let mut later: Vec<u32> = Vec::new();
    for r in 0..nr {
        let (c, nv) = turn(r);
        if c < 0 {
            outer[r] = true;
            poly[r] = npoly;
            npoly += 1;
            continue;
        }
        let f = first[r] as usize;
        let w = if flags[f] & MULTI != 0 {
            // The point's first node, and the way out the ring leaves by.
            let mut g = f;
            while g > 0 && pos[g - 1] == pos[f] {
                g -= 1;
            }
            let from = mcand.partition_point(|e| (e.0 as usize) < g);
            mcand[from..]
                .iter()
                .take_while(|e| e.0 as usize == g)
                .find(|e| {
                    e.1 as i128 * nv.1 as i128 == e.2 as i128 * nv.0 as i128
                        && e.1 * nv.0 + e.2 * nv.1 > 0
                })
                .map_or(NONE, |e| e.3)
        } else {
            cand.binary_search_by_key(&(f as u32), |e| e.0)
                .map_or(NONE, |i| cand[i].1)
        };
        if c == 0 || w == NONE || seen[w as usize] == NONE {
            return None;
        }
        let wr = ring_of(seen[w as usize]);
        poly[r] = poly[wr as usize];
        if poly[r] == NONE {
            if wit.is_empty() {
                wit.resize(nr, NONE);
            }
            later.push(r as u32);
        }
        if !wit.is_empty() {
            wit[r] = wr;
        }
    }
    for &r in &later {
        // Followed to a ring whose polygon is known (an outer ring, or a
        // hole that has one); a cycle of holes is not a map's.
        let (mut x, mut steps) = (r, 0);
        while poly[x as usize] == NONE {
            x = wit[x as usize];
            steps += 1;
            if x == NONE || steps > nr {
                return None;
            }
        }
        let p = poly[x as usize];
        let mut y = r;
        while poly[y as usize] == NONE {
            poly[y as usize] = p;
            y = wit[y as usize];
        }
    }
    // A straight point of several nodes stays where another ring of its
    // polygon passes it too (rings touching there), else it goes.
    let mut drop: Vec<u32> = Vec::new();
    for &(j, n, r) in &mstraight {
        let n = n as usize;
        let mut g = n;
        while g > 0 && pos[g - 1] == pos[n] {
            g -= 1;
        }
        let mut touched = false;
        while g < len && pos[g] == pos[n] {
            if g != n {
                let rg = ring_of(seen[g]);
                touched |= poly[rg as usize] == poly[r as usize];
            }
            g += 1;
        }
        if !touched {
            drop.push(j);
        }
    }
    if !drop.is_empty() {
        // Closed up in place: the stretches between dropped points moved
        // down, and each ring's start by the drops before it.
        drop.sort_unstable();
        for (d, &j) in drop.iter().enumerate() {
            let end = drop.get(d + 1).map_or(kk, |&e| e as usize);
            // `d` points dropped before this one.
            points.copy_within(j as usize + 1..end, j as usize - d);
        }
        let mut d = 0;
        for st in starts.iter_mut().skip(1) {
            while d < drop.len() && drop[d] < *st {
                d += 1;
            }
            *st -= d as u32;
        }
        kk -= drop.len();
    }
    points.truncate(kk);
    // Rings that start at one point: ordered by their whole rings
    // (canonical order), rewritten in place.
    let mut i = 0;
    let mut tmp: Vec<Point> = Vec::new();
    let mut order: Vec<u32> = Vec::new();
    let mut reordered = false;
    while i < nr {
        let mut j = i + 1;
        while j < nr && points[starts[j] as usize] == points[starts[i] as usize] {
            j += 1;
        }
        if j - i > 1 {
            reordered = true;
            let ring =
                |r: u32| &points[starts[r as usize] as usize..starts[r as usize + 1] as usize];
            order.clear();
            order.extend(i as u32..j as u32);
            order.sort_by(|&a, &b| {
                ring(a)
                    .iter()
                    .map(|p| p.yx())
                    .cmp(ring(b).iter().map(|p| p.yx()))
            });
            tmp.clear();
            let mut ends = Vec::with_capacity(j - i);
            for &r in &order {
                tmp.extend_from_slice(ring(r));
                ends.push(tmp.len() as u32);
            }
            let base = starts[i] as usize;
            points[base..base + tmp.len()].copy_from_slice(&tmp);
            let (po, pp): (Vec<bool>, Vec<u32>) = order
                .iter()
                .map(|&r| (outer[r as usize], poly[r as usize]))
                .unzip();
            for (t, r) in (i..j).enumerate() {
                starts[r + 1] = base as u32 + ends[t];
                outer[r] = po[t];
                poly[r] = pp[t];
            }
        }
        i = j;
    }
    // Polygons numbered by their outer rings' places; rings grouped by
    // polygon, outer ring first, holes in order (a stable counting sort).
    // (Polygons are numbered so already unless rings were reordered.)
    let mut renum = Vec::new();
    if reordered {
        renum = vec![NONE; npoly as usize];
        let mut n = 0u32;
        for r in 0..nr {
            if outer[r] {
                renum[poly[r] as usize] = n;
                n += 1;
            }
        }
    }
    let renum = |p: u32| if reordered { renum[p as usize] } else { p };
    let holes = nr != npoly as usize;
    let (mut polygon_starts, mut polygon_rings) = (Vec::new(), Vec::new());
    if holes {
        polygon_starts = vec![0u32; npoly as usize + 1];
        for r in 0..nr {
            polygon_starts[renum(poly[r]) as usize + 1] += 1;
        }
        for p in 0..npoly as usize {
            polygon_starts[p + 1] += polygon_starts[p];
        }
        // Each polygon's outer ring first (a hole can start where its outer
        // ring does, and come before it), then its holes.
        let mut fill = polygon_starts.clone();
        polygon_rings = vec![0u32; nr];
        for r in 0..nr {
            if outer[r] {
                let p = renum(poly[r]) as usize;
                polygon_rings[fill[p] as usize] = r as u32;
                fill[p] += 1;
            }
        }
        for r in 0..nr {
            if !outer[r] {
                let p = renum(poly[r]) as usize;
                polygon_rings[fill[p] as usize] = r as u32;
                fill[p] += 1;
            }
        }
    }
    let mut out = Outlines {
        flat: FlatRings {
            points: std::mem::take(points),
            ring_starts: std::mem::take(starts),
        },
        polygon_rings,
        polygon_starts,
        source: Source {
            shift: k as u8,
            ..Source::of(grid, crate::Connectivity::Four)
        },
    };
    out.drop_identity();
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BuiltinShape, Corner, SUBTILE};

    fn classes(b: BuiltinShape) -> [u8; 4] {
        Kit::new(b.shape().rings(), SUBTILE).class
    }

    #[test]
    fn corners_without_an_edge_of_their_own_are_whole_cells_to_the_boundary() {
        // Corners: top-left, top-right, bottom-left, bottom-right.
        // A floor rising to the left: its diagonal leaves the top-left and
        // bottom-right corners; the top-right is outside it, the bottom-left
        // inside both sides.
        assert_eq!(
            classes(BuiltinShape::Slope45(Corner::BottomLeft)),
            [SPECIAL, EMPTY_LIKE, FULL_LIKE, SPECIAL]
        );
        // A top half covers both sides at its top corners and neither at
        // the bottom ones; its edge across the cell ends in mid-side.
        assert_eq!(
            classes(BuiltinShape::HalfTop),
            [FULL_LIKE, FULL_LIKE, EMPTY_LIKE, EMPTY_LIKE]
        );
        assert_eq!(classes(BuiltinShape::Full), [FULL_LIKE; 4]);
        let kit = Kit::new(BuiltinShape::HalfTop.shape().rings(), SUBTILE);
        assert_eq!(
            kit.side[0].len() + kit.side[1].len(),
            2,
            "a point on each side"
        );
        assert_eq!(kit.free.len(), 1, "one edge across the cell");
    }
}
