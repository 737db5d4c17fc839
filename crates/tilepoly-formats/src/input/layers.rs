//! Layer selection and cell claims shared by the Tiled and LDtk readers.

use super::ReadError;
use tilepoly::Grid;

/// Names quoted and joined for an error message (`'a', 'b'`), or `none`.
pub(crate) fn quoted<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let v: Vec<String> = names.into_iter().map(|n| format!("'{n}'")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// The layers `wanted` names, in that order and each once (a name matches
/// every layer of that name; `*` matches all). With none wanted, the layers
/// whose name or class looks like a collision layer. `label` gives a layer's
/// name and class; `what` says what a layer is, for the errors, which list
/// the names there are, and `unread` (say `object layers 'Collisions'`,
/// empty if none) the layers of kinds tilepoly does not read.
pub(crate) fn select_layers<'a, T>(
    layers: &[&'a T],
    label: impl Fn(&T) -> (&str, &str),
    wanted: &[String],
    what: &'static str,
    unread: &str,
) -> Result<Vec<&'a T>, ReadError> {
    let available = || {
        let names = quoted(layers.iter().map(|l| label(l).0));
        if unread.is_empty() {
            names
        } else {
            format!("{names}; not read: {unread}")
        }
    };
    if wanted.is_empty() {
        let found: Vec<&'a T> = layers
            .iter()
            .copied()
            .filter(|l| {
                let (name, class) = label(l);
                looks_like_collision(name) || looks_like_collision(class)
            })
            .collect();
        if found.is_empty() {
            return Err(ReadError::NoCollisionLayer {
                what,
                available: available(),
            });
        }
        return Ok(found);
    }
    let mut out: Vec<&'a T> = Vec::new();
    for want in wanted {
        let mut matched = false;
        for &l in layers.iter().filter(|l| want == "*" || label(l).0 == want) {
            matched = true;
            if !out.iter().any(|o| std::ptr::eq(*o, l)) {
                out.push(l);
            }
        }
        if !matched && want != "*" {
            return Err(ReadError::UnknownName {
                what,
                name: want.clone(),
                available: available(),
            });
        }
    }
    Ok(out)
}

/// Gives cell (x, y) to class `k`, unless an earlier class already has it,
/// taking it from any later one: with several layers, a cell belongs to the
/// first class any of its tiles matches.
pub(crate) fn claim(grids: &mut [Grid], k: usize, x: u32, y: u32) -> Result<(), ReadError> {
    if !grids[..k].iter().any(|g| g.get(x, y)) {
        grids[k].set(x, y, true)?;
        for g in &mut grids[k + 1..] {
            g.set(x, y, false)?;
        }
    }
    Ok(())
}

/// Whether a layer name or class reads like a collision layer.
pub(crate) fn looks_like_collision(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    ["collision", "collide", "wall", "solid"]
        .iter()
        .any(|w| n.contains(w))
}
