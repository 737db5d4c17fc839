//! What other tools do, for the piece-count comparisons in the README:
//! - [`earclip_hm`]: ear clipping over the bridged ring (one ring per
//!   polygon, holes joined by channels), then plain Hertel–Mehlhorn in
//!   triangle order, every ring vertex counted (the approach of Godot's
//!   `decompose_polygon_in_convex`);
//! - [`greedy_rows`]: runs of solid cells per row, merged down while the
//!   next row has the same run (the bevy_ecs_ldtk walls example).

use crate::pieces::turn;
use std::collections::HashMap;
use tilepoly::{Bridged, Grid, Point};

/// Whether `p` lies in triangle `a b c` (counterclockwise), boundary included.
fn in_triangle(a: Point, b: Point, c: Point, p: Point) -> bool {
    turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0
}

/// Ear clipping of one (weakly simple, counterclockwise) ring; triangles as
/// indices into `ring`. O(n²): for comparison tables, not production.
pub fn earclip(ring: &[Point]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..ring.len()).collect();
    let mut out = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 && guard < 4 * ring.len() * ring.len() + 8 {
        guard += 1;
        let n = idx.len();
        let mut clipped = false;
        for i in 0..n {
            let (ia, ib, ic) = (idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]);
            let (a, b, c) = (ring[ia], ring[ib], ring[ic]);
            let t = turn(a, b, c);
            if t < 0 {
                continue;
            }
            if t == 0 {
                // A straight (or folded-back channel) vertex: drop it without a triangle
                // only if it is truly straight on; a channel tip (a == c) is clipped.
                if a == c {
                    idx.remove(i);
                    clipped = true;
                    break;
                }
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                let p = ring[j];
                p != a && p != b && p != c && in_triangle(a, b, c, p)
            });
            if !blocked {
                out.push([ia, ib, ic]);
                idx.remove(i);
                clipped = true;
                break;
            }
        }
        if !clipped {
            // Only straight vertices left to remove.
            if let Some(i) = (0..idx.len()).find(|&i| {
                let n = idx.len();
                turn(
                    ring[idx[(i + n - 1) % n]],
                    ring[idx[i]],
                    ring[idx[(i + 1) % n]],
                ) == 0
            }) {
                idx.remove(i);
            } else {
                break;
            }
        }
    }
    if idx.len() == 3 && turn(ring[idx[0]], ring[idx[1]], ring[idx[2]]) > 0 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// Plain Hertel–Mehlhorn over `tris` (indices into `pts`), diagonals in
/// triangle order, a piece kept while convex with at most `cap` vertices
/// (straight-on vertices counted). Returns the number of pieces.
pub fn hertel_mehlhorn(pts: &[Point], tris: &[[usize; 3]], cap: usize) -> usize {
    let mut piece: Vec<Vec<usize>> = tris.iter().map(|t| t.to_vec()).collect();
    let mut owner: Vec<usize> = (0..tris.len()).collect();
    fn find(o: &mut [usize], mut x: usize) -> usize {
        while o[x] != x {
            o[x] = o[o[x]];
            x = o[x];
        }
        x
    }
    let mut edge: HashMap<(Point, Point), usize> = HashMap::new();
    for (i, t) in tris.iter().enumerate() {
        for k in 0..3 {
            edge.insert((pts[t[k]], pts[t[(k + 1) % 3]]), i);
        }
    }
    for (i, t) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (pts[t[k]], pts[t[(k + 1) % 3]]);
            let Some(&j) = edge.get(&(b, a)) else {
                continue;
            };
            if j < i {
                continue;
            }
            let (pi, pj) = (find(&mut owner, i), find(&mut owner, j));
            if pi == pj {
                continue;
            }
            let (pa, pb) = (&piece[pi], &piece[pj]);
            let fa = (0..pa.len()).find(|&q| pts[pa[q]] == a && pts[pa[(q + 1) % pa.len()]] == b);
            let fb = (0..pb.len()).find(|&q| pts[pb[q]] == b && pts[pb[(q + 1) % pb.len()]] == a);
            let (Some(ia), Some(ib)) = (fa, fb) else {
                continue;
            };
            let ra: Vec<usize> = (0..pa.len()).map(|q| pa[(ia + q) % pa.len()]).collect();
            let rb: Vec<usize> = (0..pb.len()).map(|q| pb[(ib + q) % pb.len()]).collect();
            if ra.len() + rb.len() - 2 > cap
                || turn(pts[*ra.last().unwrap()], a, pts[rb[2]]) < 0
                || turn(pts[*rb.last().unwrap()], b, pts[ra[2]]) < 0
            {
                continue;
            }
            let mut merged = vec![ra[0]];
            merged.extend_from_slice(&rb[2..]);
            merged.push(rb[0]);
            merged.extend_from_slice(&ra[2..]);
            owner[pj] = pi;
            piece[pi] = merged;
        }
    }
    (0..tris.len())
        .filter(|&i| find(&mut owner, i) == i)
        .count()
}

/// Pieces of the ear-clipping + plain Hertel–Mehlhorn baseline, summed over
/// the bridged rings.
pub fn earclip_hm(bridged: &Bridged, cap: usize) -> usize {
    bridged
        .rings()
        .map(|ring| hertel_mehlhorn(ring, &earclip(ring), cap))
        .sum()
}

/// Rectangles of greedy row merging: each row's runs of solid cells, each
/// merged into the rectangle above when that one has exactly the same run.
pub fn greedy_rows(grid: &Grid) -> usize {
    let mut count = 0;
    let mut above: Vec<(u32, u32)> = Vec::new();
    for y in 0..grid.height() {
        let mut runs = Vec::new();
        let mut x = 0;
        while x < grid.width() {
            if grid.get(x, y) {
                let s = x;
                while x < grid.width() && grid.get(x, y) {
                    x += 1;
                }
                runs.push((s, x));
            } else {
                x += 1;
            }
        }
        count += runs.iter().filter(|r| !above.contains(r)).count();
        above = runs;
    }
    count
}
