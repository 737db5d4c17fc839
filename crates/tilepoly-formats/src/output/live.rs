//! Live-map changes as JSON lines (the contract: `docs/schema.md`, "Edit
//! replays"): one object per update, for engines outside Rust.

use super::{json_str, Coords};
use std::io::{self, Write};
use tilepoly::{Changes, Point, Transform};

/// Writes one update's changes as one line of JSON (ending in `\n`):
/// `{"update":N,"class":NAME,"removed":[ids],"added":[{"id":I,"outer":ring,"holes":[rings]}],"chunks":[…]}`,
/// coordinates in world units by `transform` (integers when it keeps them
/// integral, else the shortest decimal that reads back), rings not closed,
/// wound as the JSON output's.
///
/// # Errors
///
/// The writer's, or [`io::ErrorKind::InvalidData`] if a world coordinate is not finite.
///
/// # Examples
///
/// ```
/// use tilepoly::{Grid, LiveMap, LiveOptions, Transform};
/// use tilepoly_formats::output::write_changes;
/// let mut live = LiveMap::new(Grid::new(3, 1)?, &LiveOptions::default());
/// live.set(1, 0, true)?;
/// let mut out = Vec::new();
/// write_changes(&mut out, 1, "solid", &live.update(), &Transform::default())?;
/// assert_eq!(
///     String::from_utf8(out)?,
///     "{\"update\":1,\"class\":\"solid\",\"removed\":[],\"added\":[{\"id\":0,\"outer\":[[1,0],[2,0],[2,1],[1,1]],\"holes\":[]}],\"chunks\":[]}\n"
/// );
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_changes(
    out: &mut impl Write,
    update: u64,
    class: &str,
    changes: &Changes,
    transform: &Transform,
) -> io::Result<()> {
    let t = transform.or_extent((0, 0), changes.size.1);
    let c = Coords::new(t);
    write!(out, "{{\"update\":{update},\"class\":")?;
    json_str(out, class)?;
    out.write_all(b",\"removed\":[")?;
    for (i, id) in changes.removed.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        write!(out, "{id}")?;
    }
    out.write_all(b"],\"added\":[")?;
    for (i, (id, p)) in changes.added.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        write!(out, "{{\"id\":{id},\"outer\":")?;
        c.ring(out, &p.outer, false)?;
        out.write_all(b",\"holes\":[")?;
        for (k, h) in p.holes.iter().enumerate() {
            if k > 0 {
                out.write_all(b",")?;
            }
            c.ring(out, h, false)?;
        }
        out.write_all(b"]}")?;
    }
    out.write_all(b"],\"chunks\":[")?;
    for (i, chunk) in changes.chunks().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        let r = chunk.cells;
        write!(
            out,
            "{{\"chunk\":[{},{}],\"cells\":[{},{},{},{}],\"chains\":[",
            chunk.chunk.0, chunk.chunk.1, r.x, r.y, r.width, r.height
        )?;
        for (k, chain) in chunk.chains().enumerate() {
            if k > 0 {
                out.write_all(b",")?;
            }
            write!(out, "{{\"closed\":{},\"points\":", chain.closed)?;
            if chain.closed {
                c.ring(out, chain.points, false)?;
            } else {
                open_chain(&c, &t, out, chain.points)?;
            }
            out.write_all(b"}")?;
        }
        out.write_all(b"],\"pieces\":[")?;
        for (k, piece) in chunk.pieces().enumerate() {
            if k > 0 {
                out.write_all(b",")?;
            }
            c.ring(out, piece, false)?;
        }
        out.write_all(b"]}")?;
    }
    out.write_all(b"]}\n")
}

/// An open chain's points, reversed when the transform reverses rings (so
/// the solid stays on the left, as in rings).
fn open_chain(c: &Coords, t: &Transform, out: &mut impl Write, points: &[Point]) -> io::Result<()> {
    out.write_all(b"[")?;
    let n = points.len();
    for i in 0..n {
        if i > 0 {
            out.write_all(b",")?;
        }
        let p = if t.reverses() {
            points[n - 1 - i]
        } else {
            points[i]
        };
        c.pair(out, p)?;
    }
    out.write_all(b"]")
}
