//! Options shared by the readers.

use super::{Class, ClassSpec, Map, ReadError, ShapeSpec, Shaped, SolidRule};
use tilepoly::Grid;

/// The most classes one read takes (a cell's class fits a byte).
pub(crate) const MAX_CLASSES: usize = 250;

/// Options shared by the readers.
///
/// # Examples
///
/// ```
/// use tilepoly_formats::{ReadOptions, SolidRule};
/// let opts = ReadOptions::default()
///     .with_layers(["Walls", "Platforms"])
///     .with_solid("property:collides".parse()?);
/// assert_eq!(opts.layers, ["Walls", "Platforms"]);
/// assert_eq!(opts.classes[0].name, "solid");
/// # Ok::<(), tilepoly_formats::RuleError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ReadOptions {
    /// The classes to read, in output order. Default: one class `solid`
    /// with [`SolidRule::Any`].
    pub classes: Vec<ClassSpec>,
    /// Tiled and LDtk: the layers to read (a name matches at any group
    /// depth; the solid set is the union). Empty: every tile layer whose name
    /// or class contains collision, collide, wall or solid (any case).
    /// Default: empty.
    pub layers: Vec<String>,
    /// LDtk: read only the level with this identifier. Default: every level.
    pub level: Option<String>,
    /// Refuse maps with more cells than this, before allocating them.
    /// Default: 2^30 (also the core's [`Grid::MAX_CELLS`]).
    pub max_cells: u64,
    /// Built-in shapes by value (`--shape VALUE=KIND`): CSV and LDtk IntGrid
    /// values, Tiled global tile ids. Default: none (every solid cell full).
    pub shapes: Vec<ShapeSpec>,
    /// How far, in pixels, the polygon of a Tiled ellipse or capsule
    /// collision object may stray inside the curve (its vertices lie on it).
    /// Default: [`ReadOptions::DEFAULT_MAX_DEVIATION`].
    pub max_deviation: f64,
    /// Tiled object layers to read (`--objects`; `*`: all). Default: none
    /// named, so those whose name or class looks like collision.
    pub objects: Vec<String>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            classes: vec![ClassSpec::new("solid", SolidRule::Any)],
            layers: Vec::new(),
            level: None,
            max_cells: Grid::MAX_CELLS,
            shapes: Vec::new(),
            max_deviation: ReadOptions::DEFAULT_MAX_DEVIATION,
            objects: Vec::new(),
        }
    }
}

impl ReadOptions {
    /// One class `solid` with this rule (the CLI's `--solid`).
    pub fn with_solid(mut self, rule: SolidRule) -> Self {
        self.classes = vec![ClassSpec::new("solid", rule)];
        self
    }

    /// Sets [`ReadOptions::classes`] (the CLI's `--class`, repeated).
    pub fn with_classes(mut self, classes: impl IntoIterator<Item = ClassSpec>) -> Self {
        self.classes = classes.into_iter().collect();
        self
    }

    /// Sets [`ReadOptions::layers`].
    pub fn with_layers<S: Into<String>>(mut self, layers: impl IntoIterator<Item = S>) -> Self {
        self.layers = layers.into_iter().map(Into::into).collect();
        self
    }

    /// Sets [`ReadOptions::level`].
    pub fn with_level(mut self, level: Option<String>) -> Self {
        self.level = level;
        self
    }

    /// Sets [`ReadOptions::max_cells`].
    pub fn with_max_cells(mut self, max_cells: u64) -> Self {
        self.max_cells = max_cells;
        self
    }

    /// The default [`ReadOptions::max_deviation`]: 1/16 pixel.
    pub const DEFAULT_MAX_DEVIATION: f64 = 0.0625;

    /// Sets [`ReadOptions::max_deviation`] (pixels, above 0).
    pub fn with_max_deviation(mut self, pixels: f64) -> Self {
        self.max_deviation = pixels;
        self
    }

    /// Sets [`ReadOptions::objects`].
    pub fn with_objects<S: Into<String>>(mut self, layers: impl IntoIterator<Item = S>) -> Self {
        self.objects = layers.into_iter().map(Into::into).collect();
        self
    }

    /// Sets [`ReadOptions::shapes`].
    pub fn with_shapes(mut self, shapes: impl IntoIterator<Item = ShapeSpec>) -> Self {
        self.shapes = shapes.into_iter().collect();
        self
    }

    /// The shape `--shape` gives cells of `value` (the first that names it).
    pub(crate) fn value_shape(&self, value: i64) -> Option<tilepoly::BuiltinShape> {
        self.shapes
            .iter()
            .find(|s| s.value == value)
            .map(|s| s.shape)
    }

    /// The map of these class grids and shaped cells.
    pub(crate) fn map_shaped(&self, grids: Vec<Grid>, shaped: Shaped) -> Result<Map, ReadError> {
        let mut map = self.map(grids);
        shaped.finish(&mut map.classes)?;
        Ok(map)
    }

    /// Refuses `--shape` for a format without values.
    pub(crate) fn check_shapes(&self, format: super::InputFormat) -> Result<(), ReadError> {
        use super::InputFormat as F;
        if self.shapes.is_empty() || matches!(format, F::Csv | F::Ldtk | F::Tiled | F::TiledJson) {
            return Ok(());
        }
        Err(ReadError::Invalid(format!(
            "--shape gives shapes to values: CSV, LDtk IntGrid or Tiled gids, not {format} cells"
        )))
    }

    pub(crate) fn check_size(&self, width: u64, height: u64) -> Result<(), ReadError> {
        let cells = width.saturating_mul(height);
        if cells > self.max_cells {
            return Err(ReadError::TooLarge {
                width,
                height,
                max_cells: self.max_cells,
            });
        }
        Grid::check_size(width, height).map_err(ReadError::Grid)
    }

    /// Empty grids, one per class, after checking the size.
    pub(crate) fn grids(&self, width: u64, height: u64) -> Result<Vec<Grid>, ReadError> {
        self.check_classes()?;
        self.check_size(width, height)?;
        self.classes
            .iter()
            .map(|_| Grid::new(width as u32, height as u32).map_err(ReadError::Grid))
            .collect()
    }

    /// The classes with these grids (from [`ReadOptions::grids`]), as a map.
    pub(crate) fn map(&self, grids: Vec<Grid>) -> Map {
        let classes = self
            .classes
            .iter()
            .zip(grids)
            .map(|(c, grid)| Class::new(c.name.clone(), grid))
            .collect();
        Map::new(classes).expect("at least one class, all the same size")
    }

    /// Refuses an empty class list or a repeated class name (checked by
    /// [`ReadOptions::grids`], which every reader goes through).
    fn check_classes(&self) -> Result<(), ReadError> {
        if self.classes.is_empty() {
            return Err(ReadError::Invalid("no class to read".into()));
        }
        if self.classes.len() > MAX_CLASSES {
            return Err(ReadError::Invalid(format!(
                "{} classes, more than the {MAX_CLASSES} tilepoly reads at once",
                self.classes.len()
            )));
        }
        for (i, c) in self.classes.iter().enumerate() {
            if self.classes[..i].iter().any(|d| d.name == c.name) {
                return Err(ReadError::Invalid(format!(
                    "class '{}' is given twice",
                    c.name
                )));
            }
        }
        Ok(())
    }
}
