//! The row sweep: lattice rows top to bottom, a word of cells at a time.
//!
//! For lattice row `y` the sweep looks at the cell rows above (`y - 1`) and below
//! (`y`). At lattice point x the four cells around it are a = (x-1, y-1),
//! b = (x, y-1), c = (x-1, y), d = (x, y). With `u = a ^ b` (a vertical edge
//! comes in from above), `v = c ^ d` (one leaves downward) and `h = a ^ c`
//! (a horizontal edge on the left), the vertices of the row are
//! `(u ^ v) | (u & v & h)`: one or three solid cells, or two diagonal ones (a
//! pinch, which makes two vertex nodes). Only those bits are visited.
//!
//! Every vertex node has one vertical and one horizontal edge. The vertical
//! one links to the node left open in `open[x]` by an earlier row; the
//! horizontal one to the node left `pending` earlier in this row. Edges are
//! oriented with the solid on their left (SPEC §2), so each link sets one
//! successor. That replaces the seed's edge list, edge cancelling and
//! collinear merge: only corners ever become nodes.

use crate::{Grid, Point};

/// No node.
pub(crate) const NONE: u32 = u32::MAX;

/// The sweep's output: vertex nodes in (y, x) order with their successors.
#[derive(Default, Debug)]
pub(crate) struct Trace {
    /// Position of each node; nodes are numbered in sweep order, so sorted by (y, x).
    pub pos: Vec<Point>,
    /// Successor of each node along its ring (solid on the left).
    pub next: Vec<u32>,
    /// Nodes of lattice row y are `row_start[y]..row_start[y + 1]`.
    pub row_start: Vec<u32>,
    /// Possible first nodes of holes, ascending, each with a witness: a node of
    /// another ring of the same solid component, reached by a ray to the left.
    pub cands: Vec<(u32, u32)>,
    /// 4-connectivity only: pinch node pairs with the sweep paths they lie on.
    pub pinches: Vec<[u32; 4]>,
    /// Union-find parents over sweep paths (4-connectivity only).
    pub paths: Vec<u32>,
    open: Vec<u32>,
    open_path: Vec<u32>,
    zero_row: Vec<u64>,
}

impl Trace {
    /// Sweeps `grid`. `FOUR` selects the pinch pairing of 4-connectivity (the
    /// pinch is first traced around each solid cell and resolved later by
    /// [`Trace::resolve_pinches`]); otherwise 8-connectivity (around each empty cell).
    pub fn scan<const FOUR: bool>(&mut self, grid: &Grid) {
        let (w, h) = (grid.width(), grid.height());
        let wpr = grid.words_per_row();
        // Lattice points 0..=w need one more bit than the cells.
        let nwords = w as usize / 64 + 1;
        self.pos.clear();
        self.next.clear();
        self.row_start.clear();
        self.cands.clear();
        self.pinches.clear();
        self.paths.clear();
        self.open.clear();
        self.open.resize(w as usize + 1, NONE);
        self.open_path.clear();
        if FOUR {
            self.open_path.resize(w as usize + 1, NONE);
        }
        let mut zero_row = std::mem::take(&mut self.zero_row);
        zero_row.clear();
        zero_row.resize(wpr, 0);

        for y in 0..=h {
            self.row_start.push(self.pos.len() as u32);
            let above: &[u64] = if y > 0 { grid.row(y - 1) } else { &zero_row };
            let below: &[u64] = if y < h { grid.row(y) } else { &zero_row };
            let mut row = Row {
                y,
                pending: NONE,
                pend_path: NONE,
            };
            let (mut carry_a, mut carry_c) = (0u64, 0u64);
            for k in 0..nwords {
                let ra = above.get(k).copied().unwrap_or(0);
                let rc = below.get(k).copied().unwrap_or(0);
                let (b, d) = (ra, rc);
                let a = ra << 1 | carry_a;
                let c = rc << 1 | carry_c;
                carry_a = ra >> 63;
                carry_c = rc >> 63;
                let (u, v, hl) = (a ^ b, c ^ d, a ^ c);
                let mut verts = (u ^ v) | (u & v & hl);
                while verts != 0 {
                    let i = verts.trailing_zeros();
                    verts &= verts - 1;
                    let code = (a >> i & 1) | (b >> i & 1) << 1 | (c >> i & 1) << 2 | (d >> i & 1) << 3;
                    let x = k as u32 * 64 + i;
                    self.vertex::<FOUR>(grid, &mut row, x, code as u8);
                }
            }
        }
        self.row_start.push(self.pos.len() as u32);
        self.zero_row = zero_row;
    }

    #[inline(always)]
    fn new_node(&mut self, x: u32, y: u32) -> u32 {
        let n = self.pos.len() as u32;
        self.pos.push(Point::new(x as i32, y as i32));
        self.next.push(NONE);
        n
    }

    /// Links node `n` to the node above it at column x (its vertical edge
    /// comes from the previous row). The edge is up-going if cell b is solid.
    #[inline(always)]
    fn link_up(&mut self, x: u32, n: u32, b_solid: bool) {
        let m = self.open[x as usize];
        debug_assert_ne!(m, NONE);
        if b_solid {
            self.next[n as usize] = m;
        } else {
            self.next[m as usize] = n;
        }
    }

    /// Links node `n` to the pending node on its left. The edge runs right if
    /// cell c (below it) is solid.
    #[inline(always)]
    fn link_left(&mut self, row: &Row, n: u32, c_solid: bool) {
        let p = row.pending;
        debug_assert_ne!(p, NONE);
        if c_solid {
            self.next[p as usize] = n;
        } else {
            self.next[n as usize] = p;
        }
    }

    /// Handles the vertex at (x, row.y) whose cells a, b, c, d are bits 0..4 of `code`.
    #[inline(always)]
    fn vertex<const FOUR: bool>(&mut self, grid: &Grid, row: &mut Row, x: u32, code: u8) {
        let (a, b, c, d) = (code & 1 != 0, code & 2 != 0, code & 4 != 0, code & 8 != 0);
        let y = row.y;
        if code == 0b1001 || code == 0b0110 {
            // A pinch: two diagonal solid cells, two nodes. Pairing X joins
            // (up, left) and (down, right); pairing Y joins (up, right) and (down, left).
            // Around the solid cells: X for a-d, Y for b-c; around the empty ones, the other.
            let pair_x = (code == 0b1001) == FOUR;
            let n1 = self.new_node(x, y);
            let n2 = self.new_node(x, y);
            let (left, right) = if pair_x { (n1, n2) } else { (n2, n1) };
            if code == 0b0110 {
                let w = self.witness(grid, row, x);
                self.cands.push((right, w));
            }
            self.link_up(x, n1, b);
            self.link_left(row, left, c);
            if FOUR {
                let up_path = self.open_path[x as usize];
                let (p1, p2) = if pair_x {
                    (self.union(up_path, row.pend_path), self.new_path())
                } else {
                    (up_path, row.pend_path)
                };
                self.pinches.push([n1, n2, p1, p2]);
                self.open_path[x as usize] = p2;
                row.pend_path = if pair_x { p2 } else { p1 };
            }
            self.open[x as usize] = n2;
            row.pending = right;
            return;
        }
        let n = self.new_node(x, y);
        let (up, down, left, right) = (a != b, c != d, a != c, b != d);
        if code == 0b0111 {
            // Three solid cells with the empty one below right: where a hole may start.
            let w = self.witness(grid, row, x);
            self.cands.push((n, w));
        }
        if up {
            self.link_up(x, n, b);
        }
        if left {
            self.link_left(row, n, c);
        }
        if FOUR {
            let path = match (up, left) {
                (true, true) => self.union(self.open_path[x as usize], row.pend_path),
                (true, false) => self.open_path[x as usize],
                (false, true) => row.pend_path,
                (false, false) => self.new_path(),
            };
            if down {
                self.open_path[x as usize] = path;
            }
            if right {
                row.pend_path = path;
            }
        }
        if down {
            self.open[x as usize] = n;
        }
        if right {
            row.pending = n;
        }
    }

    /// The witness of a possible hole starting at (x, y), where cell (x-1, y) is
    /// solid: the top node of the up-going edge on the left of that cell's run.
    /// Columns left of x are done for this row, so `open` already holds it.
    #[inline]
    fn witness(&self, grid: &Grid, row: &Row, x: u32) -> u32 {
        let start = grid.run_start(row.y, x - 1);
        let w = self.open[start as usize];
        debug_assert_ne!(w, NONE);
        w
    }

    fn new_path(&mut self) -> u32 {
        let p = self.paths.len() as u32;
        self.paths.push(p);
        p
    }

    fn find(&mut self, mut p: u32) -> u32 {
        while self.paths[p as usize] != p {
            let gp = self.paths[self.paths[p as usize] as usize];
            self.paths[p as usize] = gp;
            p = gp;
        }
        p
    }

    fn union(&mut self, p: u32, q: u32) -> u32 {
        let (rp, rq) = (self.find(p), self.find(q));
        // Keep the older root: deterministic and cheap.
        let (lo, hi) = if rp < rq { (rp, rq) } else { (rq, rp) };
        self.paths[hi as usize] = lo;
        lo
    }

    /// 4-connectivity: at each pinch whose two solid cells turned out to be one
    /// component (so both passes lie on one ring, which would touch itself), swap
    /// the successors of its two nodes. That splits the ring in two at the point
    /// (a hole touching the outer ring or another hole), as GEOS would.
    pub fn resolve_pinches(&mut self) {
        for i in 0..self.pinches.len() {
            let [n1, n2, p1, p2] = self.pinches[i];
            if self.find(p1) == self.find(p2) {
                self.next.swap(n1 as usize, n2 as usize);
            }
        }
    }
}

/// Per-row sweep state.
struct Row {
    y: u32,
    pending: u32,
    pend_path: u32,
}
