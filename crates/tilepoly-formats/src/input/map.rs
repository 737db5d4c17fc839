//! What a reader returns: maps, each with its collision classes.

use tilepoly::{Grid, ShapeError, ShapedGrid, TileShape, Transform};

/// A map read from a file (one level of an LDtk project): its size, where it
/// lies, and per collision class a grid.
///
/// # Examples
///
/// ```
/// use tilepoly_formats::{input::read_text, ReadOptions};
/// let map = read_text(b"##\n#.\n", &ReadOptions::default())?;
/// assert_eq!(map.class("solid").map(|c| c.grid.count_solid()), Some(3));
/// assert!(map.class("water").is_none());
/// # Ok::<(), tilepoly_formats::ReadError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Map {
    /// The level's identifier (LDtk); empty for single-map formats.
    pub name: String,
    /// Width in cells.
    pub width: u32,
    /// Height in cells.
    pub height: u32,
    /// Tile coordinates of cell (0, 0) in the map's own frame: non-zero for
    /// infinite Tiled maps whose chunks start left of or above tile (0, 0).
    /// [`Map::transform`] and the writers add it to every point, so geometry
    /// lands where the tiles are.
    pub origin: (i64, i64),
    /// Where the level sits in its world, in tiles (LDtk's worldX/worldY
    /// divided by the grid size); (0, 0) elsewhere. Written, not applied.
    pub world: (f64, f64),
    /// The size of one cell in the file's pixels, when the file says (Tiled, LDtk).
    pub tile_pixels: Option<(u32, u32)>,
    /// The classes, each traced separately, in output order.
    pub classes: Vec<Class>,
}

/// One collision class of a [`Map`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Class {
    /// The class name written to the output (`solid` unless chosen).
    pub name: String,
    /// Its full cells.
    pub grid: Grid,
    /// Its cells with a partial shape (`--shape`): (x, y, index in
    /// [`Class::palette`]); a cell may appear several times (several layers).
    pub shaped: Vec<(u32, u32, u32)>,
    /// The shapes [`Class::shaped`] names.
    pub palette: Vec<TileShape>,
    /// Shapes placed on the map itself (Tiled object layers): rings in
    /// sub-tile units ([`tilepoly::SUBTILE`] per tile) from the map's top-left corner.
    pub free: Vec<Vec<Vec<tilepoly::Point>>>,
}

impl Class {
    /// A class.
    pub fn new(name: impl Into<String>, grid: Grid) -> Class {
        Class {
            name: name.into(),
            grid,
            shaped: Vec::new(),
            palette: Vec::new(),
            free: Vec::new(),
        }
    }

    /// Whether any of its cells holds a partial shape.
    pub fn has_shapes(&self) -> bool {
        !self.shaped.is_empty() || !self.free.is_empty()
    }

    /// Its full cells and shapes, for [`tilepoly::build_shaped`].
    pub fn to_shaped(&self) -> Result<ShapedGrid, ShapeError> {
        let mut s = ShapedGrid::new(self.grid.clone())?;
        for &(x, y, k) in &self.shaped {
            let shape = self
                .palette
                .get(k as usize)
                .ok_or(ShapeError::NoSuchShape(k))?;
            s.add(x, y, shape)?;
        }
        for rings in &self.free {
            s.add_free(rings.clone())?;
        }
        Ok(s)
    }
}

impl Map {
    /// A map of one class called `solid`.
    pub fn solid(grid: Grid) -> Map {
        let (width, height) = (grid.width(), grid.height());
        Map::at_origin(width, height, vec![Class::new("solid", grid)])
    }

    /// A map of these classes (all the same size), at the origin, unnamed;
    /// `None` if there is no class or the sizes differ.
    pub fn new(classes: Vec<Class>) -> Option<Map> {
        let first = classes.first()?;
        let (width, height) = (first.grid.width(), first.grid.height());
        if classes
            .iter()
            .any(|c| (c.grid.width(), c.grid.height()) != (width, height))
        {
            return None;
        }
        Some(Map::at_origin(width, height, classes))
    }

    fn at_origin(width: u32, height: u32, classes: Vec<Class>) -> Map {
        Map {
            name: String::new(),
            width,
            height,
            origin: (0, 0),
            world: (0.0, 0.0),
            tile_pixels: None,
            classes,
        }
    }

    /// The class called `name`.
    pub fn class(&self, name: &str) -> Option<&Class> {
        self.classes.iter().find(|c| c.name == name)
    }

    /// Lattice → the map's own pixels (one unit per cell where the file
    /// gives no tile size), its [`Map::origin`] included, y down. Add
    /// `.with_y_up()` to flip y within the map's extent.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly::Point;
    /// use tilepoly_formats::{input::read_text, ReadOptions};
    /// let map = read_text(b"##\n#.\n", &ReadOptions::default())?;
    /// assert_eq!(map.transform().apply(Point::new(1, 0)), [1.0, 0.0]);
    /// assert_eq!(map.transform().with_y_up().apply(Point::new(1, 0)), [1.0, 2.0]);
    /// # Ok::<(), tilepoly_formats::ReadError>(())
    /// ```
    pub fn transform(&self) -> Transform {
        let (w, h) = self.tile_pixels.unwrap_or((1, 1));
        Transform::default()
            .with_tile_size(w as f64, h as f64)
            .for_map(self.origin, self.height)
    }
}

/// What a reader returns: the maps (several for an LDtk project, one
/// otherwise) and warnings worth showing the user.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Loaded {
    /// The maps, in file order.
    pub maps: Vec<Map>,
    /// Things that are allowed but probably not what was meant, such as a
    /// property that no tile has or a class with no cell (the CLI's
    /// `--strict` makes them errors).
    pub warnings: Vec<String>,
    /// What the reader chose where the options left it to guess (the layers
    /// it took, the rule for an opaque image): worth telling the user, not wrong.
    pub notes: Vec<String>,
}

impl Loaded {
    /// One map, no warnings.
    pub fn one(map: Map) -> Loaded {
        Loaded {
            maps: vec![map],
            warnings: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Adds a warning for each class that came out with no solid cell, or
    /// solid everywhere (a rule that matched nothing, or everything), unless
    /// a warning names that class already.
    pub(crate) fn warn_degenerate(mut self) -> Loaded {
        for map in &self.maps {
            let cells = map.width as u64 * map.height as u64;
            if cells == 0 {
                continue;
            }
            let level = if map.name.is_empty() {
                String::new()
            } else {
                format!("level '{}': ", map.name)
            };
            for c in &map.classes {
                let named = format!("class '{}'", c.name);
                if self.warnings.iter().any(|w| w.contains(&named)) {
                    continue;
                }
                let solid = c.grid.count_solid();
                if solid == 0 && !c.has_shapes() {
                    self.warnings
                        .push(format!("{level}{named} is empty: no cell matched its rule"));
                } else if solid == cells && cells > 1 {
                    self.warnings.push(format!(
                        "{level}{named} is solid everywhere: every cell matched its rule"
                    ));
                }
            }
        }
        self
    }

    /// The map called `name` (an LDtk level's identifier; single maps are called "").
    pub fn map(&self, name: &str) -> Option<&Map> {
        self.maps.iter().find(|m| m.name == name)
    }
}
