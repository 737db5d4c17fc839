//! Built-in tile shapes by value (`--shape VALUE=KIND`): which values take
//! which shape, and what a reader gathers of the shaped cells.

use super::{Class, ReadError, RuleError};
use std::collections::HashMap;
use std::str::FromStr;
use tilepoly::{BuiltinShape, Grid, TileShape, MAX_SHAPED_SIDE};

/// The shape of the cells of one value: a CSV or LDtk IntGrid value or a
/// Tiled global tile id (`--shape VALUE=KIND`; a Tiled tile's flip flags
/// flip the shape). A shaped cell is still solid only where the class
/// rules make it so; the shape says which part of it.
///
/// # Examples
///
/// ```
/// use tilepoly::{BuiltinShape, Corner};
/// use tilepoly_formats::ShapeSpec;
/// let s: ShapeSpec = "3=slope45-br".parse()?;
/// assert_eq!((s.value, s.shape), (3, BuiltinShape::Slope45(Corner::BottomRight)));
/// assert!("3=ramp".parse::<ShapeSpec>().is_err());
/// # Ok::<(), tilepoly_formats::RuleError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct ShapeSpec {
    /// The value (or gid).
    pub value: i64,
    /// Its shape.
    pub shape: BuiltinShape,
}

impl ShapeSpec {
    /// Cells of `value` take `shape`.
    pub fn new(value: i64, shape: BuiltinShape) -> ShapeSpec {
        ShapeSpec { value, shape }
    }
}

impl FromStr for ShapeSpec {
    type Err = RuleError;

    /// Parses `VALUE=KIND`, KIND one of [`BuiltinShape::ALL`]'s names.
    fn from_str(s: &str) -> Result<ShapeSpec, RuleError> {
        let bad = || RuleError::NotAShape(s.to_string());
        let (v, k) = s.split_once('=').ok_or_else(bad)?;
        let value = v.trim().parse::<i64>().map_err(|_| bad())?;
        let shape = k.parse::<BuiltinShape>().map_err(|_| bad())?;
        Ok(ShapeSpec { value, shape })
    }
}

/// The shaped cells a reader meets, beside its class grids (which say which
/// class owns each cell, shaped or not).
#[derive(Default)]
pub(crate) struct Shaped {
    /// Once a shape is met: per class, the cells some full tile covers.
    full: Option<Vec<Grid>>,
    /// (class, x, y, shape) of every shaped tile.
    cells: Vec<(u32, u32, u32, u32)>,
    palette: Vec<TileShape>,
    index: HashMap<TileShape, u32>,
    /// Shape by key (a value, or a raw gid with its flags); `None`: full.
    cache: HashMap<u64, Option<u32>>,
    /// Shapes placed on the map (object layers): class, rings in sub-tile
    /// units from the map's top-left corner.
    free: Vec<(u32, Vec<Vec<tilepoly::Point>>)>,
}

impl Shaped {
    /// The shape id of cells of `key` (`make` gives their shape the first
    /// time); `None` for a full tile.
    pub fn id(&mut self, key: u64, make: impl FnOnce() -> Option<TileShape>) -> Option<u32> {
        self.try_id(key, || Ok::<_, ()>(make())).unwrap_or(None)
    }

    /// As [`Shaped::id`], for a `make` that can fail.
    pub fn try_id<E>(
        &mut self,
        key: u64,
        make: impl FnOnce() -> Result<Option<TileShape>, E>,
    ) -> Result<Option<u32>, E> {
        if let Some(&id) = self.cache.get(&key) {
            return Ok(id);
        }
        let id = make()?.filter(|s| !s.is_full()).map(|s| {
            let next = self.palette.len() as u32;
            *self.index.entry(s.clone()).or_insert_with(|| {
                self.palette.push(s);
                next
            })
        });
        self.cache.insert(key, id);
        Ok(id)
    }

    /// Notes that a tile of class `k` with shape `id` (`None`: full) lies
    /// at (x, y); call before the class grids take the cell.
    pub fn note(&mut self, grids: &[Grid], k: usize, x: u32, y: u32, id: Option<u32>) {
        match id {
            Some(id) => {
                if self.full.is_none() {
                    self.full = Some(grids.to_vec());
                }
                self.cells.push((k as u32, x, y, id));
            }
            None => {
                if let Some(full) = &mut self.full {
                    // In the grid (the reader checked): cannot fail.
                    let _ = full[k].set(x, y, true);
                }
            }
        }
    }

    /// Adds a shape placed on the map to class `k`.
    pub fn place(&mut self, k: usize, rings: Vec<Vec<tilepoly::Point>>) {
        self.free.push((k as u32, rings));
    }

    /// The classes with their shapes: a cell a class owns is full if a full
    /// tile of that class covers it, and holds the shapes of its shaped tiles.
    pub fn finish(self, classes: &mut [Class]) -> Result<(), ReadError> {
        if self.full.is_none() && self.free.is_empty() {
            return Ok(());
        }
        if let Some(c) = classes.first() {
            let (w, h) = (c.grid.width(), c.grid.height());
            if w > MAX_SHAPED_SIDE || h > MAX_SHAPED_SIDE {
                return Err(ReadError::Invalid(format!(
                    "a map with tile shapes is at most {MAX_SHAPED_SIDE} cells wide and high, this one is {w} × {h}"
                )));
            }
        }
        for (k, rings) in self.free {
            classes[k as usize].free.push(rings);
        }
        let Some(full) = self.full else {
            return Ok(());
        };
        let mut shaped: Vec<Vec<(u32, u32, u32)>> = vec![Vec::new(); classes.len()];
        for &(k, x, y, id) in &self.cells {
            if classes[k as usize].grid.get(x, y) {
                shaped[k as usize].push((x, y, id));
            }
        }
        for ((class, full), cells) in classes.iter_mut().zip(full).zip(shaped) {
            let mut row = Vec::new();
            for y in 0..class.grid.height() {
                row.clear();
                row.extend(
                    class
                        .grid
                        .row(y)
                        .iter()
                        .zip(full.row(y))
                        .map(|(a, b)| a & b),
                );
                class.grid.set_row_bits(y, &row).map_err(ReadError::Grid)?;
            }
            if !cells.is_empty() {
                class.palette = self.palette.clone();
                class.shaped = cells;
            }
        }
        Ok(())
    }
}
