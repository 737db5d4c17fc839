//! Floor-safe rectangles ("slabs"): each row's runs of solid cells, merged
//! down while the next row has exactly the same run.
//!
//! No two slabs share a vertical edge, so no seam between two pieces ends on
//! a surface that faces up (a floor, in a y-up world: solid below, empty
//! above): every floor is the top edge of one slab that spans its whole run,
//! and a body sliding along it meets no seam, whatever the engine does at the
//! junction of two colliders. The only seams are horizontal, between a slab
//! and the one above or below it. The cost is walls: a staircase wall becomes
//! one slab per step where the fewest rectangles would cut it vertically.

use super::Pieces;
use crate::geom::FlatRings;
use crate::{Grid, Mode, Outlines, Point};

/// The slabs of `grid` (whose outlines are `outlines`, for the size and
/// connectivity they record): O(cells / 64 + runs).
pub(crate) fn slabs(grid: &Grid, outlines: &Outlines) -> Pieces {
    Pieces::from_flat(slab_rings(grid), Vec::new(), Mode::Slabs, outlines.source)
}

/// The slabs as rings, in the order they close.
fn slab_rings(grid: &Grid) -> FlatRings {
    let mut rings = FlatRings::empty();
    // Open slabs: run [x0, x1) and the row where it started, left to right.
    let mut open: Vec<(u32, u32, u32)> = Vec::new();
    let mut next: Vec<(u32, u32, u32)> = Vec::new();
    let close = |rings: &mut FlatRings, (x0, x1, y0): (u32, u32, u32), y1: u32| {
        let (x0, x1, y0, y1) = (x0 as i32, x1 as i32, y0 as i32, y1 as i32);
        rings.push_ring([
            Point::new(x0, y0),
            Point::new(x1, y0),
            Point::new(x1, y1),
            Point::new(x0, y1),
        ]);
    };
    for y in 0..grid.height() {
        next.clear();
        let mut above = open.iter().copied().peekable();
        for (x0, x1) in grid.runs(y) {
            // Slabs above that end before this run cannot continue.
            while let Some(&s) = above
                .peek()
                .filter(|s| s.0 < x0 || (s.0 == x0 && s.1 != x1))
            {
                close(&mut rings, s, y);
                above.next();
            }
            match above.peek() {
                Some(&(a0, a1, y0)) if (a0, a1) == (x0, x1) => {
                    next.push((x0, x1, y0));
                    above.next();
                }
                _ => next.push((x0, x1, y)),
            }
        }
        for s in above {
            close(&mut rings, s, y);
        }
        std::mem::swap(&mut open, &mut next);
    }
    for &s in &open {
        close(&mut rings, s, grid.height());
    }
    rings
}

#[cfg(test)]
mod tests {
    use crate::{build, BuildOptions, Geometry, Grid, Mode};

    fn grid(picture: &str) -> Grid {
        let rows: Vec<&str> = picture.split_whitespace().collect();
        let w = rows.first().map_or(0, |r| r.len()) as u32;
        Grid::from_fn(w, rows.len() as u32, |x, y| {
            rows[y as usize].as_bytes()[x as usize] == b'#'
        })
        .unwrap()
    }

    fn slabs(picture: &str) -> Vec<[i32; 4]> {
        let Geometry::Pieces(p) = build(
            &grid(picture),
            &BuildOptions::default().with_mode(Mode::Slabs),
        ) else {
            unreachable!()
        };
        p.pieces()
            .map(|r| [r[0].x, r[0].y, r[2].x, r[2].y])
            .collect()
    }

    #[test]
    fn a_floor_stepping_down_is_one_slab_per_run() {
        // Flat top, stepped underside: the top row is one slab across the
        // whole floor, and no piece has a vertical seam under it.
        let pic = "
            ########
            ######..
            ####....
        ";
        assert_eq!(slabs(pic), [[0, 0, 8, 1], [0, 1, 6, 2], [0, 2, 4, 3]]);
        // The fewest rectangles are as many here, but cut vertically.
        let rects = build(&grid(pic), &BuildOptions::default().with_mode(Mode::Rects));
        assert_eq!(rects.counts().0, 3);
    }

    #[test]
    fn identical_runs_merge_down_and_others_close() {
        let pic = "
            ##..##
            ##..##
            ######
            .####.
        ";
        assert_eq!(
            slabs(pic),
            [[0, 0, 2, 2], [4, 0, 6, 2], [0, 2, 6, 3], [1, 3, 5, 4]]
        );
        assert!(slabs("...... ......").is_empty());
        assert_eq!(slabs("#"), [[0, 0, 1, 1]]);
    }
}
