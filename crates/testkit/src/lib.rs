//! tilepoly's test kit: map generators, the classic method as a reference,
//! the invariants every output must meet, and a golden-file harness.
//!
//! The reference ([`reference_outlines`]) is the classic method (docs/modes.md) written plainly,
//! one step after another, with sets and maps, so that it is easy to believe;
//! property tests compare the fast tracer against it.

mod baselines;
mod check;
mod gen;
mod golden;
mod pieces;
mod reference;

pub use baselines::{earclip, earclip_hm, greedy_rows, hertel_mehlhorn};
pub use check::{
    check_bridged, check_bridged_rings, check_outlines, corner_vertex_count, rasterize, CheckError,
};
pub use gen::{caves, checker, noise, platformer, solid, MapKind, Rng};
pub use golden::golden_dir;
pub use pieces::{
    brute_min_rects, check_floor_safe, check_piece_modes, check_pieces, concave_vertices,
    interiors_disjoint, polygon_counts, PieceKind,
};
pub use reference::{components, reference_bridged, reference_outlines};

use tilepoly::Grid;

/// A grid from an ASCII picture: `#` solid, anything else empty. Leading and
/// trailing blank lines and the indentation of each line are ignored; every
/// row must have the same width.
///
/// # Examples
///
/// ```
/// let g = testkit::grid("
///     #.
///     .#
///     .#
/// ");
/// assert_eq!((g.width(), g.height(), g.count_solid()), (2, 3, 3));
/// ```
pub fn grid(picture: &str) -> Grid {
    let rows: Vec<&str> = picture
        .lines()
        .map(str::trim)
        .skip_while(|l| l.is_empty())
        .collect();
    let mut rows: Vec<&str> = rows
        .into_iter()
        .rev()
        .skip_while(|l| l.is_empty())
        .collect();
    rows.reverse();
    let h = rows.len() as u32;
    let w = rows.first().map_or(0, |r| r.len()) as u32;
    assert!(rows.iter().all(|r| r.len() == w as usize), "ragged picture");
    Grid::from_fn(w, h, |x, y| rows[y as usize].as_bytes()[x as usize] == b'#').unwrap()
}

/// The grid as a picture, one row per line (`#` solid, `.` empty).
pub fn picture(grid: &Grid) -> String {
    let mut s = String::new();
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            s.push(if grid.get(x, y) { '#' } else { '.' });
        }
        s.push('\n');
    }
    s
}
