//! Whole polygons re-made around edited cells only (`docs/live.md`, "Whole
//! polygons", "How"): what a live map does when a group of edits touches a
//! polygon much larger than the edits (a polygon spanning the map, whose
//! bounding box would otherwise be traced whole).
//!
//! Each edited cell gets the 3 × 3 window of cells around it; windows that
//! overlap are merged (their bounding box) until none do. Every unit edge of
//! the new outlines either has both its cells in one window, or none of its
//! cells changed: the edges of a window's border have an unedited cell on
//! each side (an edited cell lies a cell away from its window's border), and
//! so do the edges outside every window. So the new outlines are
//!
//! - the old rings of the polygons that have a cell in a window, less their
//!   edges with both cells in a window, and
//! - each window's own trace (its cells cropped), less the edges along the
//!   window's border (where the crop cut),
//!
//! linked where the pieces meet (on window borders, and at pinches, where the
//! rule keeps solid that meets at a point apart with 4-connectivity, and
//! joins it with 8, as the tracer pairs them), then grouped into polygons
//! (`cellunion::assign`) and put in canonical order. With 4-connectivity a
//! ring that passes a point twice is split there, as the tracer's walk
//! splits it; with 8 it stays one ring, as the tracer leaves it.
//!
//! A window reaches a cell past the map where an edited cell lies on its
//! edge: there the crop stops at the map, and the map's border edges are
//! inside the window.

use crate::cellunion::{self, Items, Piece, Polys, Rings};
use crate::geom::FlatRings;
use crate::{Connectivity, Grid, OutlineOptions, Point, Tracer};

/// Cells per side of the buckets that find the windows along an edge.
const WB: i32 = 16;

/// Rects of cells, `[x0, y0, x1, y1]` (ends exclusive, possibly a cell past
/// the map), with a bucket index. A splice's windows are disjoint
/// ([`Windows::around`]); the live map's grouping indexes any rects.
pub(crate) struct Windows {
    /// The rects, in the order given (after merging, for a splice).
    pub rects: Vec<[i32; 4]>,
    /// Cells per side of a bucket.
    side: i32,
    /// The buckets over the windows' bounding box: bucket column and row of
    /// its corner, and how many columns and rows.
    bx0: i32,
    by0: i32,
    nbx: i32,
    nby: i32,
    /// Bucket `b`'s windows: `lists[starts[b]..starts[b + 1]]` (row-major).
    starts: Vec<u32>,
    lists: Vec<u32>,
    /// The rects' bounding box (empty when there are none): most edges of a
    /// long ring lie outside it, and are told so without a division.
    bbox: [i32; 4],
}

fn overlap(a: &[i32; 4], b: &[i32; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn buckets_of(r: &[i32; 4], side: i32) -> impl Iterator<Item = (i32, i32)> {
    let (bx0, bx1) = (r[0].div_euclid(side), (r[2] - 1).div_euclid(side));
    let (by0, by1) = (r[1].div_euclid(side), (r[3] - 1).div_euclid(side));
    (by0..=by1).flat_map(move |by| (bx0..=bx1).map(move |bx| (bx, by)))
}

impl Windows {
    /// The 3 × 3 windows around `cells`, merged until none overlap.
    pub(crate) fn around(cells: impl Iterator<Item = (u32, u32)>) -> Windows {
        let mut rects: Vec<[i32; 4]> = cells
            .map(|(x, y)| {
                let (x, y) = (x as i32, y as i32);
                [x - 1, y - 1, x + 2, y + 2]
            })
            .collect();
        loop {
            // Buckets of at least WB cells, about four per window.
            let (mut lo, mut hi) = ((i32::MAX, i32::MAX), (i32::MIN, i32::MIN));
            for r in &rects {
                lo = (lo.0.min(r[0]), lo.1.min(r[1]));
                hi = (hi.0.max(r[2]), hi.1.max(r[3]));
            }
            let span = (hi.0 as i64 - lo.0 as i64) * (hi.1 as i64 - lo.1 as i64);
            let per = (span / (4 * rects.len().max(1) as i64)).max(1);
            let side = (per.isqrt() as i32).max(WB);
            let windows = Windows::index(rects, side);
            let mut parent: Vec<usize> = (0..windows.rects.len()).collect();
            let mut merged = false;
            windows.pairs(|i, j| {
                if overlap(&windows.rects[i], &windows.rects[j]) && union(&mut parent, i, j) {
                    merged = true;
                }
            });
            if !merged {
                return windows;
            }
            let mut boxes: Vec<Option<[i32; 4]>> = vec![None; windows.rects.len()];
            for (i, &a) in windows.rects.iter().enumerate() {
                let r = find(&mut parent, i);
                boxes[r] = Some(match boxes[r] {
                    None => a,
                    Some(b) => [
                        a[0].min(b[0]),
                        a[1].min(b[1]),
                        a[2].max(b[2]),
                        a[3].max(b[3]),
                    ],
                });
            }
            rects = boxes.into_iter().flatten().collect();
        }
    }

    /// Calls `f(i, j)` for every two rects (i < j) that share a bucket,
    /// once per bucket they share.
    pub(crate) fn pairs(&self, mut f: impl FnMut(usize, usize)) {
        for b in 0..self.starts.len() - 1 {
            let list = &self.lists[self.starts[b] as usize..self.starts[b + 1] as usize];
            for (k, &i) in list.iter().enumerate() {
                for &j in &list[k + 1..] {
                    f(i as usize, j as usize);
                }
            }
        }
    }

    /// `rects` (any, overlapping or not) in buckets of `side` cells over
    /// their bounding box, counted then filled.
    pub(crate) fn index(rects: Vec<[i32; 4]>, side: i32) -> Windows {
        let bbox = rects
            .iter()
            .fold([i32::MAX, i32::MAX, i32::MIN, i32::MIN], |b, r| {
                [
                    b[0].min(r[0]),
                    b[1].min(r[1]),
                    b[2].max(r[2]),
                    b[3].max(r[3]),
                ]
            });
        // The buckets over the box (flooring is monotone: the buckets of the
        // box's corners are the extreme buckets of the rects'); none without rects.
        let (lo, nbx, nby) = if rects.is_empty() {
            ((0, 0), 0, 0)
        } else {
            let lo = (bbox[0].div_euclid(side), bbox[1].div_euclid(side));
            let hi = (
                (bbox[2] - 1).div_euclid(side),
                (bbox[3] - 1).div_euclid(side),
            );
            (lo, hi.0 - lo.0 + 1, hi.1 - lo.1 + 1)
        };
        let at = |(bx, by): (i32, i32)| ((by - lo.1) * nbx + (bx - lo.0)) as usize;
        let mut starts = vec![0u32; (nbx * nby) as usize + 1];
        for r in &rects {
            for b in buckets_of(r, side) {
                starts[at(b) + 1] += 1;
            }
        }
        for k in 1..starts.len() {
            starts[k] += starts[k - 1];
        }
        let mut fill = starts.clone();
        let mut lists = vec![0u32; *starts.last().unwrap_or(&0) as usize];
        for (i, r) in rects.iter().enumerate() {
            for b in buckets_of(r, side) {
                let f = &mut fill[at(b)];
                lists[*f as usize] = i as u32;
                *f += 1;
            }
        }
        Windows {
            rects,
            bbox,
            side,
            bx0: lo.0,
            by0: lo.1,
            nbx,
            nby,
            starts,
            lists,
        }
    }

    /// Total cells of the windows.
    pub(crate) fn area(&self) -> u64 {
        self.rects
            .iter()
            .map(|r| (r[2] - r[0]) as u64 * (r[3] - r[1]) as u64)
            .sum()
    }

    /// The windows with a cell in `[x0, x1) × [y0, y1)`, ascending, each once.
    fn near(&self, x0: i32, y0: i32, x1: i32, y1: i32, out: &mut Vec<u32>) {
        out.clear();
        let b = self.bbox;
        if x1 <= b[0] || b[2] <= x0 || y1 <= b[1] || b[3] <= y0 {
            return;
        }
        let side = self.side;
        let bx0 = (x0.div_euclid(side) - self.bx0).max(0);
        let bx1 = ((x1 - 1).div_euclid(side) - self.bx0).min(self.nbx - 1);
        let by0 = (y0.div_euclid(side) - self.by0).max(0);
        let by1 = ((y1 - 1).div_euclid(side) - self.by0).min(self.nby - 1);
        if bx0 > bx1 || by0 > by1 {
            return;
        }
        for by in by0..=by1 {
            let row = (by * self.nbx) as usize;
            let (a, b) = (
                self.starts[row + bx0 as usize] as usize,
                self.starts[row + bx1 as usize + 1] as usize,
            );
            out.extend_from_slice(&self.lists[a..b]);
        }
        if out.len() > 1 {
            out.sort_unstable();
            out.dedup();
        }
    }
}

/// Union-find: the root of `i`, halving the path.
pub(crate) fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Union-find: joins the sets of `a` and `b` under the smaller root;
/// whether they were apart.
pub(crate) fn union(parent: &mut [usize], a: usize, b: usize) -> bool {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
    ra != rb
}

/// Whether lattice point `p` is a pinch of `grid`: two diagonal cells
/// solid, the other two not.
fn pinch(grid: &Grid, p: Point) -> bool {
    let (x, y) = (p.x as i64, p.y as i64);
    let a = grid.get_i(x - 1, y - 1);
    let b = grid.get_i(x, y - 1);
    let c = grid.get_i(x - 1, y);
    let d = grid.get_i(x, y);
    a == d && b == c && a != b
}

/// Scratch buffers, kept by the live map between updates.
#[derive(Default, Debug)]
pub(crate) struct Scratch {
    pieces: Vec<(Point, Point, Piece)>,
    /// A ring's stretch before its first cut (`cellunion::chains`).
    head: Vec<Point>,
    near: Vec<u32>,
    cuts: Vec<(i32, i32)>,
    moved: Vec<Point>,
    /// A window's cells and trace, their buffers reused window to window.
    crop: Option<Grid>,
    traced: crate::Outlines,
}

/// An old ring's pieces: its edges, the parts with both cells in a window
/// `Local` (left out), breaking at pinches. Whether anything cut it.
fn old_pieces(ring: &[Point], windows: &Windows, grid: &Grid, s: &mut Scratch) -> bool {
    let Scratch {
        pieces, near, cuts, ..
    } = s;
    pieces.clear();
    let n = ring.len();
    let mut cut = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
        cuts.clear();
        // Along the edge: t in [lo, hi) at line c. Across it, the cells on
        // its two sides (c - 1 and c); a window holds both when c is
        // strictly inside its span across. Rects are x0, y0, x1, y1.
        let horizontal = a.y == b.y;
        let (lo, hi, c) = if horizontal {
            (a.x.min(b.x), a.x.max(b.x), a.y)
        } else {
            (a.y.min(b.y), a.y.max(b.y), a.x)
        };
        let (along, across) = if horizontal { (0, 1) } else { (1, 0) };
        if horizontal {
            windows.near(lo, c - 1, hi, c + 1, near);
        } else {
            windows.near(c - 1, lo, c + 1, hi, near);
        }
        for &w in near.iter() {
            let r = windows.rects[w as usize];
            if r[across] < c && c < r[across + 2] {
                let (p, q) = (lo.max(r[along]), hi.min(r[along + 2]));
                if p < q {
                    cuts.push((p, q));
                }
            }
        }
        // In the direction of travel.
        let forward = if horizontal { b.x > a.x } else { b.y > a.y };
        cuts.sort_unstable();
        if !forward {
            cuts.reverse();
        }
        let at = |t: i32| {
            if horizontal {
                Point::new(t, a.y)
            } else {
                Point::new(a.x, t)
            }
        };
        let mut from = a;
        for &(p, q) in cuts.iter() {
            let (s, e) = if forward {
                (at(p), at(q))
            } else {
                (at(q), at(p))
            };
            if s != from {
                pieces.push((from, s, Piece::Through));
            }
            pieces.push((s, e, Piece::Local));
            from = e;
            cut = true;
        }
        if from != b {
            let kind = if pinch(grid, b) {
                cut = true;
                Piece::Break
            } else {
                Piece::Through
            };
            pieces.push((from, b, kind));
        }
    }
    cut
}

/// A window's traced ring (in map coordinates): its edges along the
/// window's border `Local`, breaking at pinches. Whether anything cut it.
fn window_pieces(
    ring: &[Point],
    r: [i32; 4],
    grid: &Grid,
    pieces: &mut Vec<(Point, Point, Piece)>,
) -> bool {
    pieces.clear();
    let n = ring.len();
    let mut cut = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
        let border = if a.y == b.y {
            a.y == r[1] || a.y == r[3]
        } else {
            a.x == r[0] || a.x == r[2]
        };
        let kind = if border {
            Piece::Local
        } else if pinch(grid, b) {
            Piece::Break
        } else {
            Piece::Through
        };
        cut |= kind != Piece::Through;
        pieces.push((a, b, kind));
    }
    cut
}

/// The polygons made anew from the `old` polygons (their rings, outer first,
/// map coordinates, unit lattice) and the windows traced from `grid` (the
/// map after the edits), each in canonical order (rings from their smallest
/// vertex, holes by theirs), the polygons in no particular order.
pub(crate) fn splice<'a>(
    grid: &Grid,
    old: impl Iterator<Item = &'a FlatRings>,
    windows: &Windows,
    connectivity: Connectivity,
    tracer: &mut Tracer,
    s: &mut Scratch,
) -> Polys {
    let mut items = Items::new();
    let mut fixed = Polys::new();
    for flat in old {
        for ring in flat.rings() {
            if old_pieces(ring, windows, grid, s) {
                cellunion::chains(&s.pieces, 0, &mut s.head, &mut items);
            } else {
                fixed.points.extend_from_slice(ring);
                fixed.ring_starts.push(fixed.points.len() as u32);
            }
        }
    }
    let (w, h) = (grid.width() as i32, grid.height() as i32);
    let opts = OutlineOptions::default().with_connectivity(connectivity);
    for &r in &windows.rects {
        let (x0, y0) = (r[0].max(0), r[1].max(0));
        let (x1, y1) = (r[2].min(w), r[3].min(h));
        if x0 >= x1 || y0 >= y1 {
            continue;
        }
        let crop = s
            .crop
            .get_or_insert_with(|| Grid::new(0, 0).expect("an empty grid"));
        crop.reset((x1 - x0) as u32, (y1 - y0) as u32);
        grid.crop_into(x0 as u32, y0 as u32, crop);
        let mut traced = std::mem::take(&mut s.traced);
        tracer.outlines_into(crop, &opts, &mut traced);
        for ring in traced.rings() {
            s.moved.clear();
            s.moved
                .extend(ring.iter().map(|q| Point::new(q.x + x0, q.y + y0)));
            if window_pieces(&s.moved, r, grid, &mut s.pieces) {
                cellunion::chains(&s.pieces, 0, &mut s.head, &mut items);
            } else {
                fixed.points.extend_from_slice(&s.moved);
                fixed.ring_starts.push(fixed.points.len() as u32);
            }
        }
        s.traced = traced;
    }
    let mut rings = Rings::new();
    cellunion::link(&items, connectivity == Connectivity::Eight, &mut rings);
    let mut polys = Polys::new();
    cellunion::assign(&rings, &fixed, &mut polys);
    // Canonical: each ring from its smallest vertex (as `assign` gives
    // them), holes by theirs.
    let mut made = Polys::new();
    let mut order: Vec<u32> = Vec::new();
    for p in 0..polys.num_polygons() {
        let rs = polys.rings_of(p);
        let yx = |r: u32| polys.ring(r).iter().map(|q| q.yx());
        order.clear();
        order.extend_from_slice(&rs[1..]);
        order.sort_by(|&a, &b| yx(a).cmp(yx(b)));
        for &r in std::iter::once(&rs[0]).chain(&order) {
            made.points.extend_from_slice(polys.ring(r));
            made.ring_starts.push(made.points.len() as u32);
            made.poly_rings.push(made.ring_starts.len() as u32 - 2);
        }
        made.poly_starts.push(made.poly_rings.len() as u32);
    }
    made
}
