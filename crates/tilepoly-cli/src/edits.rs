//! `--edits SCRIPT`: replay an edit script on a live map and write each
//! update's changes as a line of JSON (the contract: `docs/cli.md`, "Edit
//! scripts", and `docs/schema.md`, "Edit replays").

use crate::args::{Args, ModeArg};
use crate::run::{check_corners, world_transform, write_output};
use anyhow::{bail, Context, Result};
use std::io::{self, Write};
use std::path::Path;
use tilepoly::{Colliders, Edit, GridError, LiveMap, LiveOptions, Rect};
use tilepoly_formats::output::write_changes;
use tilepoly_formats::Loaded;

/// The most a script may be: it is read whole.
const MAX_SCRIPT_BYTES: u64 = 256 << 20;

/// One line of a script.
enum Step {
    Edit(Edit),
    Class(String),
    Update,
}

/// Replays `script` on the one map of `loaded`: update 0 is every collider of
/// every class, then one line per `update` (and one at the end if edits are
/// left over) for each class whose colliders changed.
pub fn replay(args: &Args, name: &str, script: &Path, loaded: &Loaded) -> Result<()> {
    let [map] = loaded.maps.as_slice() else {
        bail!(
            "{name}: --edits works on one map, and this file holds {}; choose one with --level",
            loaded.maps.len()
        );
    };
    let sname = script.display().to_string();
    let meta = std::fs::metadata(script).with_context(|| format!("{sname}: cannot read"))?;
    if !meta.is_file() {
        bail!("{sname}: not a regular file");
    }
    if meta.len() > MAX_SCRIPT_BYTES {
        bail!(
            "{sname}: {} bytes, more than an edit script may hold ({MAX_SCRIPT_BYTES})",
            meta.len()
        );
    }
    let text = std::fs::read_to_string(script).with_context(|| format!("{sname}: cannot read"))?;
    let steps = parse(&sname, text.strip_prefix('\u{feff}').unwrap_or(&text))?;
    let colliders = match (args.chunk_size, args.mode) {
        (None, _) => Colliders::Polygons,
        (Some(_), ModeArg::Outlines) => Colliders::ChunkChains,
        (Some(_), m) => Colliders::ChunkPieces(m.mode()),
    };
    let mut options = LiveOptions::default()
        .with_connectivity(args.connectivity())
        .with_colliders(colliders);
    if let Some(n) = args.chunk_size {
        options = options.with_chunk_size(n);
    }
    let transform = world_transform(args).for_map(map.origin, map.height);
    // Everything that can go wrong with the script is found before anything
    // is written: class names, cells outside the map, world coordinates.
    let names: Vec<&str> = map.classes.iter().map(|c| c.name.as_str()).collect();
    for (line, step) in &steps {
        match step {
            Step::Class(c) if !names.contains(&c.as_str()) => bail!(
                "{sname}:{line}: no class '{c}' (the classes are: {})",
                names.join(", ")
            ),
            Step::Edit(e) => check(e, map.width, map.height)
                .map_err(|err| anyhow::anyhow!("{sname}:{line}: {err}"))?,
            _ => {}
        }
    }
    check_corners(&transform, &world_transform(args), map.width, map.height)?;
    let mut lives: Vec<(String, LiveMap)> = map
        .classes
        .iter()
        .map(|c| (c.name.clone(), LiveMap::new(c.grid.clone(), &options)))
        .collect();
    // Replays the script, writing as it goes (to a temporary file renamed
    // into place at the end, or to standard output).
    let replay = |w: &mut dyn Write| -> io::Result<()> {
        let mut w = w;
        // Update 0: what each class starts with.
        for (class, live) in &lives {
            write_changes(&mut w, 0, class, &live.snapshot(), &transform)?;
        }
        let mut current = 0usize;
        let mut update = 0u64;
        let mut flush = |lives: &mut Vec<(String, LiveMap)>, w: &mut dyn Write| -> io::Result<()> {
            let mut w = w;
            update += 1;
            for (class, live) in lives.iter_mut() {
                let changes = live.update();
                if !changes.is_empty() {
                    write_changes(&mut w, update, class, &changes, &transform)?;
                }
            }
            Ok(())
        };
        for (_, step) in &steps {
            match step {
                Step::Class(c) => {
                    current = lives.iter().position(|(n, _)| n == c).unwrap_or(current);
                }
                Step::Edit(e) => {
                    // Checked above: inside the map.
                    let _ = lives[current].1.apply([*e]);
                }
                Step::Update => flush(&mut lives, w)?,
            }
        }
        if lives.iter().any(|(_, l)| l.has_pending()) {
            flush(&mut lives, w)?;
        }
        Ok(())
    };
    write_output(args, replay)
}

/// Whether an edit lies inside a `width × height` map.
fn check(e: &Edit, width: u32, height: u32) -> Result<(), GridError> {
    let r = match *e {
        Edit::Set { x, y, .. } => Rect::new(x, y, 1, 1),
        Edit::Fill { rect, .. } => rect,
    };
    let fits = r.x as u64 + r.width as u64 <= width as u64
        && r.y as u64 + r.height as u64 <= height as u64;
    if fits {
        return Ok(());
    }
    Err(GridError::OutOfBounds {
        x: r.x.saturating_add(r.width.saturating_sub(1)),
        y: r.y.saturating_add(r.height.saturating_sub(1)),
        width,
        height,
    })
}

/// Parses a script: one step per line, `#` starts a comment.
fn parse(name: &str, text: &str) -> Result<Vec<(usize, Step)>> {
    let mut steps = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let words: Vec<&str> = raw
            .split('#')
            .next()
            .unwrap_or("")
            .split_whitespace()
            .collect();
        let Some(&cmd) = words.first() else {
            continue;
        };
        let num = |k: usize| -> Result<u32> {
            let w = words.get(k).with_context(|| {
                format!("{name}:{line}: '{cmd}' needs more numbers (see docs/cli.md, Edit scripts)")
            })?;
            w.parse::<u32>().with_context(|| {
                format!(
                    "{name}:{line}: '{}' is not a cell coordinate or size (0 to 4294967295)",
                    w.escape_debug()
                )
            })
        };
        let solid = |k: usize| -> Result<bool> {
            match words.get(k).copied() {
                Some("1") => Ok(true),
                Some("0") => Ok(false),
                Some(w) => bail!(
                    "{name}:{line}: '{}' is not 0 (empty) or 1 (solid)",
                    w.escape_debug()
                ),
                None => bail!("{name}:{line}: '{cmd}' needs 0 (empty) or 1 (solid) last"),
            }
        };
        let arity = |n: usize| -> Result<()> {
            if words.len() != n {
                bail!(
                    "{name}:{line}: '{cmd}' takes {} values, not {}",
                    n - 1,
                    words.len() - 1
                );
            }
            Ok(())
        };
        let step = match cmd {
            "set" => {
                arity(4)?;
                Step::Edit(Edit::Set {
                    x: num(1)?,
                    y: num(2)?,
                    solid: solid(3)?,
                })
            }
            "fill" => {
                arity(6)?;
                Step::Edit(Edit::Fill {
                    rect: Rect::new(num(1)?, num(2)?, num(3)?, num(4)?),
                    solid: solid(5)?,
                })
            }
            "class" => {
                arity(2)?;
                Step::Class(words[1].to_string())
            }
            "update" => {
                arity(1)?;
                Step::Update
            }
            other => bail!(
                "{name}:{line}: unknown step '{}' (set, fill, class, update)",
                other.escape_debug()
            ),
        };
        steps.push((line, step));
    }
    Ok(steps)
}
