//! The one-thread trace of large grids: rings walked while their nodes are
//! still in cache.
//!
//! The plain walk ([`super::assemble::walk`]) runs after the whole sweep and
//! follows successors through nodes written long before, so on a large map
//! about every step misses the cache. Here the sweep is cut into bands of
//! about [`WINDOW_NODES`] nodes, and once band k is swept the rings whose
//! first node is in band k - [`LAG`] are walked, from that band's tops (the
//! nodes a ring can start at, ascending) as the plain walk would meet them. A walk
//! that reaches a node outside `t..end` (t its top, `end` the nodes swept
//! so far) stops and puts the links back: either the ring reaches rows not
//! swept yet (an edge not linked yet is [`NONE`]), or t is not the ring's
//! smallest node (whose own walk stopped). Such tops are left to one join
//! walk over the whole graph at the end, which meets each left ring at its
//! smallest node.
//!
//! The bands' rings are written straight into the output, in canonical
//! order; the join's rings are merged in afterwards (moving the band rings
//! after each up), and polygons numbered in the merged order. The output is
//! the plain walk's, byte for byte: the same rings, split at the same pinch
//! points (a split swaps two successors, whichever node a walk started at),
//! in the same order.

use super::assemble::{group_by_polygon, ring_of, Rings, VISITED};
use super::scan::{sample_nodes, Trace, NONE};
use crate::{Grid, Outlines, Point};

/// A band ends once it holds this many nodes (12 bytes each: about 0.8 MB,
/// so the bands walked over stay in the core's L2 and the shared L3 cache).
/// Measured on 4096² caves and noise against 2^14, 2^15 and 2^17 (with
/// [`LAG`] 1–3, one run each): 2^16 with a lag of 2 was the fastest on
/// noise and within that run's noise of the fastest on caves.
#[cfg(not(test))]
pub(super) const WINDOW_NODES: u32 = 1 << 16;
/// Tests cut every grid into many bands.
#[cfg(test)]
pub(super) const WINDOW_NODES: u32 = 5;

/// Nor fewer lattice rows than this: on a wide map a band of
/// [`WINDOW_NODES`] would be a few rows, and most rings would reach past
/// LAG bands (16384² noise: 5 rows, and windows measured 13 % slower than
/// the plain walk, one run of each; with this minimum, 1.06× faster,
/// alternating with the plain walk in one process).
#[cfg(not(test))]
pub(super) const MIN_ROWS: u32 = 16;
#[cfg(test)]
pub(super) const MIN_ROWS: u32 = 1;

/// Band k - LAG is walked once band k is swept: its rings may reach LAG
/// bands down. On 4096² noise in bands of 2^16 nodes, a lag of 1 left 2.4 %
/// of the vertices to the join, 2 left 0.13 % (and was 5 % faster), 3 left
/// almost none but walked colder nodes.
pub(super) const LAG: usize = 2;

/// Where the sweep's windows stand: when a band ends, and which tops are
/// walked then (shared by the one-thread trace and `par.rs`' bands).
pub(super) struct Windows {
    /// The first top of each of the last LAG bands and of the band being
    /// swept (0 for bands before the first).
    firsts: [usize; LAG + 1],
    bands: usize,
    /// The first node and lattice row of the band being swept.
    start: (u32, u32),
}

impl Windows {
    /// Windows from node `base` and row `y0` on.
    pub fn new(base: u32, y0: u32) -> Windows {
        Windows {
            firsts: [0; LAG + 1],
            bands: 0,
            start: (base, y0),
        }
    }

    /// After lattice row y is swept, with `len` nodes and `tops` tops so
    /// far: the tops to walk now, if a band just ended ([`WINDOW_NODES`]
    /// nodes and [`MIN_ROWS`] rows) and the band LAG before it exists.
    pub fn after_row(&mut self, len: u32, y: u32, tops: usize) -> Option<(usize, usize)> {
        if len - self.start.0 < WINDOW_NODES || y - self.start.1 < MIN_ROWS {
            return None;
        }
        self.start = (len, y);
        self.bands += 1;
        let walk = (self.bands > LAG).then(|| (self.firsts[0], self.firsts[1]));
        self.firsts.copy_within(1.., 0);
        self.firsts[LAG] = tops;
        walk
    }

    /// The first top not walked yet (once the sweep is done, every top
    /// from it on is walked).
    pub fn rest(&self) -> usize {
        self.firsts[0]
    }
}

/// Marks a node walked by the join (its slot is in the join's buffer).
pub(super) const JOINED: u32 = 1 << 30;

/// The rings one walk made, in the order it met them (ascending first node).
/// (Aligned to its own cache lines: each band of `par.rs` pushes to its
/// own on its thread.)
#[derive(Default, Debug)]
#[repr(align(128))]
pub(super) struct Walked {
    pub points: Vec<Point>,
    pub ring_starts: Vec<u32>,
    /// Each ring's first node.
    pub start: Vec<u32>,
    /// [`NONE`] for an outer ring; for a hole, its witness node.
    pub witness: Vec<u32>,
    /// For a hole whose witness this walk met first, the witness's ring
    /// (an index into this walk's rings), else [`NONE`]: found on the
    /// walk's own thread, so the merge (on one thread) need not look the
    /// witness up.
    pub witness_ring: Vec<u32>,
    /// The polygon of each ring (filled by the merge).
    pub polygon: Vec<u32>,
    /// The nodes of the ring being walked.
    pub stack: Vec<u32>,
    /// A band's walk: the tops it left to the join (on a ring that leaves
    /// the band), ascending. Every top of a ring the join must walk is here.
    pub left: Vec<u32>,
}

impl Walked {
    pub fn clear(&mut self) {
        self.points.clear();
        self.ring_starts.clear();
        self.start.clear();
        self.witness.clear();
        self.witness_ring.clear();
        self.polygon.clear();
        self.left.clear();
    }
}

/// The buffers of a windowed trace, kept by the tracer between calls.
#[derive(Default, Debug)]
pub(crate) struct Scratch {
    /// The bands' rings (their points and ends go straight to the output)
    /// and the tops they left.
    bands: Walked,
    join: Walked,
    /// The merge: the bands' ring ends while the join's are merged in.
    band_starts: Vec<u32>,
    /// Where the merge moved the bands' points: (first point of a run of
    /// band rings in the bands' buffer, its first point in the output),
    /// ascending; and the first point of each join ring in the output.
    runs: Vec<(u32, u32)>,
    join_at: Vec<u32>,
    /// Whether the tracer's last walk was this one (see [`point_of`]).
    pub used: bool,
}

/// The outlines of `grid` into `out`, as the plain sweep and walk give them.
/// Returns false (doing nothing) if the grid could make more nodes than
/// [`JOINED`] leaves room for.
pub(crate) fn outlines<const FOUR: bool>(
    grid: &Grid,
    trace: &mut Trace,
    rings: &mut Rings,
    s: &mut Scratch,
    out: &mut Outlines,
) -> bool {
    // At most two nodes per lattice point.
    let points = (grid.width() as u64 + 1) * (grid.height() as u64 + 1);
    if 2 * points >= JOINED as u64 {
        return false;
    }
    s.used = true;
    s.bands.clear();
    s.join.clear();
    let flat = &mut out.flat;
    flat.ring_starts.clear();
    flat.ring_starts.push(0);
    let mut k = 0usize;
    let mut cand = 0usize;
    let mut walk_band = |t: &mut Trace, from: usize, to: usize| {
        let len = t.len;
        if flat.points.len() < len {
            // As far as the sweep's own buffers (which grow to the exact
            // count on large grids): a point per node.
            flat.points.resize(t.pos.len(), Point::default());
        }
        // A pinch's partner test reads the node after the last one.
        t.pos[len] = Point::new(-1, -1);
        let mut view = View {
            base: 0,
            pos: &t.pos,
            next: &mut t.next,
            pinch: &t.pinch,
            cands: &t.cands,
        };
        let mut sink = Sink {
            points: &mut flat.points,
            ring_starts: &mut flat.ring_starts,
            start: &mut s.bands.start,
            witness: &mut s.bands.witness,
            witness_ring: &mut s.bands.witness_ring,
            left: &mut s.bands.left,
            stack: &mut s.bands.stack,
        };
        for &top in &t.links.tops[from..to] {
            k = walk_top::<FOUR>(&mut view, top, len as u32, k, &mut cand, &mut sink);
        }
    };
    let mut windows = Windows::new(0, 0);
    trace.scan_rows::<FOUR, true>(grid, |t, y| {
        if let Some((from, to)) = windows.after_row(t.len as u32, y, t.links.tops.len()) {
            walk_band(t, from, to);
        }
    });
    // The bands not walked yet.
    let tops = trace.links.tops.len();
    walk_band(trace, windows.rest(), tops);
    flat.points.truncate(k);
    join::<FOUR>(trace, s);
    merge(trace, s, rings, out);
    true
}

/// Grids smaller than this are traced by the plain sweep and walk: their
/// nodes fit the last-level cache (about), and windows measured 4–6 %
/// slower on 2048² caves and noise, 16–31 % faster at 4096² (alternating
/// with the plain walk in one process).
const MIN_CELLS: u64 = 1 << 24;

/// Whether windows pay on `grid`: a large grid, not [`dense`].
pub(crate) fn pays(grid: &Grid) -> bool {
    grid.width() as u64 * grid.height() as u64 >= MIN_CELLS && !dense(grid)
}

/// Whether `grid` looks to have more nodes than cells, from a count of
/// a few lattice rows spread over it ([`sample_nodes`]). There the plain walk does as
/// well or better: rings are small and meet few rows (a checkerboard's
/// take two), so its steps hit the cache anyway, and the bands' bookkeeping
/// only costs (a 4096² checkerboard measured 20–28 % slower in windows).
fn dense(grid: &Grid) -> bool {
    let (n, samples) = sample_nodes(grid);
    n > samples as u64 * grid.width() as u64
}

/// The nodes a window walk sees: node `base + i` at `i` of `pos`, `next`
/// and `pinch` (bit i; `base` a multiple of 64), and the hole candidates
/// from the first one at or after the window's tops.
pub(super) struct View<'a> {
    pub base: u32,
    pub pos: &'a [Point],
    pub next: &'a mut [u32],
    pub pinch: &'a [u64],
    pub cands: &'a [(u32, u32)],
}

/// Where a window walk puts its rings (as [`super::par`]'s bands do).
pub(super) struct Sink<'a> {
    /// Written by index; long enough for every node.
    pub points: &'a mut [Point],
    pub ring_starts: &'a mut Vec<u32>,
    /// Each ring's first node.
    pub start: &'a mut Vec<u32>,
    /// [`NONE`] for an outer ring; for a hole, its witness node.
    pub witness: &'a mut Vec<u32>,
    /// For a hole whose witness ring this walk met before, that ring (an
    /// index into its rings), else [`NONE`].
    pub witness_ring: &'a mut Vec<u32>,
    /// Tops whose walk stopped, ascending.
    pub left: &'a mut Vec<u32>,
    /// The nodes of the ring being walked.
    pub stack: &'a mut Vec<u32>,
}

/// Walks the ring of `top` into `sink` from point k if it lies in
/// `top..end` (with its witness known, for a hole); else puts its links
/// back and leaves `top` to the join. `cand` is a cursor into the view's
/// candidates (tops come ascending). Returns the point index after the ring.
#[inline(always)]
pub(super) fn walk_top<const FOUR: bool>(
    v: &mut View,
    top: u32,
    end: u32,
    mut k: usize,
    cand: &mut usize,
    sink: &mut Sink,
) -> usize {
    let (base, pos, pinch) = (v.base, v.pos, v.pinch);
    let next = &mut *v.next;
    let lt = (top - base) as usize;
    let nt = next[lt];
    if nt == NONE {
        // Its edge down is not linked yet.
        sink.left.push(top);
        return k;
    }
    if nt & VISITED != 0 {
        return k;
    }
    // An outer ring leaves its first node to the right (a node of the same
    // lattice row, in the view); a hole leaves it downward.
    let ln = nt.wrapping_sub(base) as usize;
    let is_outer = ln < pos.len() && pos[ln].y == pos[lt].y;
    let witness = if is_outer {
        NONE
    } else {
        let cands = v.cands;
        while cands[*cand].0 < top {
            *cand += 1;
        }
        debug_assert_eq!(cands[*cand].0, top, "a hole starts at a candidate");
        cands[*cand].1
    };
    if !is_outer && witness == NONE {
        // A band's hole whose witness is in an earlier band, found by the join.
        sink.left.push(top);
        return k;
    }
    let ring_start = k;
    let stack = &mut *sink.stack;
    stack.clear();
    let span = end - top;
    let points = &mut *sink.points;
    let mut i = top;
    let left = loop {
        // Outside the swept nodes (NONE included) or before the top.
        if i.wrapping_sub(top) >= span {
            break true;
        }
        let li = (i - base) as usize;
        if FOUR && pinch[li / 64] >> (li % 64) & 1 == 1 {
            // The other node of i's pinch: its neighbour at the same point.
            let partner = if pos[li + 1] == pos[li] {
                li + 1
            } else {
                li - 1
            };
            let np = next[partner];
            if np != NONE && np & VISITED != 0 && (np & !VISITED) as usize >= ring_start {
                // Second pass through this point on this ring: split it
                // here, unless i's edge out is not linked yet (the sweep
                // will link it from i, not from the partner the split
                // would give it to).
                let rest = next[li];
                if rest == NONE {
                    break true;
                }
                let at = (np & !VISITED) as usize;
                let stretch = &stack[at + 1 - ring_start..];
                for w in stretch.windows(2) {
                    next[(w[0] - base) as usize] = w[1];
                }
                next[(*stretch.last().expect("a stretch") - base) as usize] = i;
                next[li] = stretch[0];
                k = at + 1;
                stack.truncate(k - ring_start);
                i = rest;
                if i == top {
                    break false;
                }
                continue;
            }
        }
        stack.push(i);
        points[k] = pos[li];
        let n = next[li];
        next[li] = VISITED | k as u32;
        k += 1;
        i = n;
        if i == top {
            break false;
        }
    };
    if left {
        // Links back as they were (with any split made).
        for (j, &n) in stack.iter().enumerate() {
            next[(n - base) as usize] = stack.get(j + 1).copied().unwrap_or(i);
        }
        sink.left.push(top);
        return ring_start;
    }
    // The witness's ring, if this walk has walked it: most often a ring met
    // a little before (its node is still in cache), so searched from the
    // last ring back.
    let witness_ring = match next.get(witness.wrapping_sub(base) as usize) {
        Some(&w) if w != NONE && w & VISITED != 0 => recent_ring_of(sink.ring_starts, w & !VISITED),
        _ => NONE,
    };
    sink.ring_starts.push(k as u32);
    sink.start.push(top);
    sink.witness.push(witness);
    sink.witness_ring.push(witness_ring);
    k
}

/// The index in `out` of node n's point after a windowed trace into `out`
/// (its link holds where the point went in the bands' or the join's buffer,
/// which the merge moved): the bridge stage finds channel ends by it.
pub(crate) fn point_of(s: &Scratch, next: &[u32], out: &Outlines, n: usize) -> u32 {
    let v = next[n];
    debug_assert!(v & VISITED != 0, "a walked node");
    let slot = v & !(VISITED | JOINED);
    if s.join.start.is_empty() {
        return slot;
    }
    // A search among the join's few rings, or the runs between them.
    let at = if v & JOINED != 0 {
        let r = ring_of(&s.join.ring_starts, slot) as usize;
        s.join_at[r] + (slot - s.join.ring_starts[r])
    } else {
        let (from, to) = s.runs[s.runs.partition_point(|r| r.0 <= slot) - 1];
        to + (slot - from)
    };
    debug_assert!((at as usize) < out.flat.points.len());
    at
}

/// As [`ring_of`], searching from the last ring back (doubling steps).
fn recent_ring_of(ring_starts: &[u32], slot: u32) -> u32 {
    let n = ring_starts.len();
    let mut step = 1;
    let mut hi = n;
    // Find lo with ring_starts[lo] <= slot, doubling the step back.
    let lo = loop {
        let lo = n.saturating_sub(step);
        if ring_starts[lo] <= slot {
            break lo;
        }
        hi = lo;
        step *= 2;
    };
    (lo + ring_starts[lo..hi].partition_point(|&s| s <= slot) - 1) as u32
}

/// Walks the rings of the tops the bands left, over the whole graph (their
/// points are all linked now), into the join's buffer.
fn join<const FOUR: bool>(t: &mut Trace, s: &mut Scratch) {
    s.join.clear();
    join_walk::<FOUR>(
        &s.bands.left,
        &t.cands,
        &t.pos,
        &mut t.next,
        &t.pinch,
        &mut s.join,
    );
}

/// The join: walks the rings starting at `tops` (ascending: the tops the
/// bands left) over the whole node graph into `walked`, marking nodes
/// `VISITED | JOINED | slot`, as the plain walk does.
pub(super) fn join_walk<const FOUR: bool>(
    tops: &[u32],
    cands: &[(u32, u32)],
    pos: &[Point],
    next: &mut [u32],
    pinch: &[u64],
    walked: &mut Walked,
) {
    let bit = |bits: &[u64], i: usize| bits[i / 64] >> (i % 64) & 1 == 1;
    walked.ring_starts.push(0);
    let mut stack = std::mem::take(&mut walked.stack);
    for &t in tops {
        let lt = t as usize;
        if next[lt] & VISITED != 0 {
            continue;
        }
        let first = pos[lt];
        let is_outer = pos[next[lt] as usize].y == first.y;
        let witness = if is_outer {
            NONE
        } else {
            // The join meets few rings: a search each.
            let cand = cands.partition_point(|c| c.0 < t);
            debug_assert_eq!(cands[cand].0, t, "a hole starts at a candidate");
            cands[cand].1
        };
        let ring_start = walked.points.len();
        stack.clear();
        let mut i = t;
        loop {
            let li = i as usize;
            if FOUR && bit(pinch, li) {
                // The other node of i's pinch: its neighbour at the same point.
                let partner = if pos[li + 1] == pos[li] {
                    li + 1
                } else {
                    li - 1
                };
                let np = next[partner];
                let slot = (np & !(VISITED | JOINED)) as usize;
                if np & VISITED != 0 && np & JOINED != 0 && slot >= ring_start {
                    // Second pass through this point on this ring: split it here.
                    let at = slot - ring_start;
                    let rest = next[li];
                    let stretch = &stack[at + 1..];
                    for s in stretch.windows(2) {
                        next[s[0] as usize] = s[1];
                    }
                    next[*stretch.last().expect("a stretch") as usize] = i;
                    next[li] = stretch[0];
                    stack.truncate(at + 1);
                    walked.points.truncate(ring_start + at + 1);
                    i = rest;
                    if i == t {
                        break;
                    }
                    continue;
                }
            }
            let k = walked.points.len() as u32;
            stack.push(i);
            walked.points.push(pos[li]);
            let n = next[li];
            next[li] = VISITED | JOINED | k;
            i = n;
            if i == t {
                break;
            }
        }
        // The witness's ring, if the join has walked it (rings are met in
        // order, so the witness's ring, earlier, is done).
        let witness_ring = match next.get(witness as usize) {
            Some(&v) if witness != NONE && v & VISITED != 0 && v & JOINED != 0 => {
                ring_of(&walked.ring_starts, v & !(VISITED | JOINED))
            }
            _ => NONE,
        };
        walked.ring_starts.push(walked.points.len() as u32);
        walked.start.push(t);
        walked.witness.push(witness);
        walked.witness_ring.push(witness_ring);
    }
    walked.stack = stack;
}

/// Merges the join's rings into the bands' (already in `out`) by first
/// node, and numbers polygons in that order, each hole taking its
/// witness's (a ring earlier in that order).
fn merge(t: &Trace, s: &mut Scratch, rings: &mut Rings, out: &mut Outlines) {
    let next = &t.next;
    let flat = &mut out.flat;
    let (nb, nj) = (s.bands.start.len(), s.join.start.len());
    rings.polygon.clear();
    rings.holes.clear();
    rings.num_polygons = 0;
    // Polygons, in the merged order.
    let (mut b, mut j) = (0usize, 0usize);
    while b < nb || j < nj {
        let from_join = j < nj && (b == nb || s.join.start[j] < s.bands.start[b]);
        let (walk, i) = if from_join {
            (&s.join, j)
        } else {
            (&s.bands, b)
        };
        let witness = walk.witness[i];
        let polygon = if witness == NONE {
            rings.num_polygons += 1;
            rings.num_polygons - 1
        } else {
            rings.holes.push(rings.polygon.len() as u32);
            let known = walk.witness_ring[i];
            let v = if known != NONE {
                VISITED
            } else {
                next[witness as usize]
            };
            debug_assert!(v & VISITED != 0, "the witness ring was walked");
            let slot = v & !(VISITED | JOINED);
            let (src, r) = if known != NONE {
                (walk, known as usize)
            } else if v & JOINED != 0 {
                (&s.join, ring_of(&s.join.ring_starts, slot) as usize)
            } else {
                (&s.bands, ring_of(&flat.ring_starts, slot) as usize)
            };
            debug_assert!(r < src.polygon.len(), "the witness ring comes first");
            src.polygon[r]
        };
        rings.polygon.push(polygon);
        if from_join {
            s.join.polygon.push(polygon);
            j += 1;
        } else {
            s.bands.polygon.push(polygon);
            b += 1;
        }
    }
    if nj > 0 {
        // Points and ring ends, from the back: each run of band rings moves
        // up by the join points merged in before it.
        let band_points = flat.points.len();
        let total = band_points + s.join.points.len();
        flat.points.resize(total, Point::default());
        // The bands' ring ends move to the scratch (and its old buffer,
        // reused, becomes the merged ends).
        std::mem::swap(&mut flat.ring_starts, &mut s.band_starts);
        let band_starts = &s.band_starts;
        flat.ring_starts.clear();
        flat.ring_starts.resize(nb + nj + 1, 0);
        s.runs.clear();
        s.join_at.clear();
        s.join_at.resize(nj, 0);
        let (mut b, mut j, mut at) = (nb, nj, total);
        while b > 0 || j > 0 {
            let from_join = j > 0 && (b == 0 || s.join.start[j - 1] > s.bands.start[b - 1]);
            if from_join {
                let (a, e) = (
                    s.join.ring_starts[j - 1] as usize,
                    s.join.ring_starts[j] as usize,
                );
                at -= e - a;
                flat.points[at..at + e - a].copy_from_slice(&s.join.points[a..e]);
                j -= 1;
                s.join_at[j] = at as u32;
            } else {
                // The band rings after the next join ring, at once.
                let bound = if j > 0 { s.join.start[j - 1] } else { 0 };
                let first = if j > 0 {
                    s.bands.start[..b].partition_point(|&f| f < bound)
                } else {
                    0
                };
                let (a, e) = (band_starts[first] as usize, band_starts[b] as usize);
                at -= e - a;
                flat.points.copy_within(a..e, at);
                s.runs.push((a as u32, at as u32));
                for r in first..b {
                    flat.ring_starts[r + j + 1] = band_starts[r + 1] - a as u32 + at as u32;
                }
                b = first;
            }
            if from_join {
                flat.ring_starts[b + j + 1] = (at + s.join.ring_starts[j + 1] as usize
                    - s.join.ring_starts[j] as usize)
                    as u32;
            }
        }
        flat.ring_starts[0] = 0;
        s.runs.reverse();
    }
    group_by_polygon(rings, out);
}
