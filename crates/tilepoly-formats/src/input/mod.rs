//! Readers: bytes in, a [`Map`] out. They never touch the file system, so tests
//! and fuzzers feed them directly; the CLI adds the file name to errors.

mod csv;
mod text;

pub use csv::read_csv;
pub use text::read_text;

use std::fmt;
use tilepoly::{Grid, GridError};

/// A map read from a file: its size and, per collision class, a grid.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Map {
    /// Width in cells.
    pub width: u32,
    /// Height in cells.
    pub height: u32,
    /// The classes, each traced separately, in output order.
    pub classes: Vec<MapClass>,
}

/// One collision class of a [`Map`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct MapClass {
    /// The class name written to the output (`solid` unless chosen).
    pub name: String,
    /// Its cells.
    pub grid: Grid,
}

impl Map {
    /// A map of one class called `solid`.
    pub fn solid(grid: Grid) -> Map {
        Map {
            width: grid.width(),
            height: grid.height(),
            classes: vec![MapClass {
                name: "solid".into(),
                grid,
            }],
        }
    }
}

/// Which CSV values are solid.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum SolidValues {
    /// Any non-zero value.
    #[default]
    NonZero,
    /// Exactly these values.
    List(Vec<i64>),
}

impl SolidValues {
    /// Parses `--solid`: a comma-separated list of integers.
    ///
    /// # Errors
    ///
    /// A message naming the entry that is not an integer.
    ///
    /// # Examples
    ///
    /// ```
    /// use tilepoly_formats::SolidValues;
    /// assert_eq!(SolidValues::parse("1, 3").unwrap(), SolidValues::List(vec![1, 3]));
    /// assert!(SolidValues::parse("1,x").is_err());
    /// ```
    pub fn parse(spec: &str) -> Result<SolidValues, String> {
        spec.split(',')
            .map(|s| {
                let s = s.trim();
                s.parse::<i64>()
                    .map_err(|_| format!("'{s}' is not an integer (expected a list such as 1,3)"))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(SolidValues::List)
    }

    /// Whether `value` is solid.
    pub fn is_solid(&self, value: i64) -> bool {
        match self {
            SolidValues::NonZero => value != 0,
            SolidValues::List(v) => v.contains(&value),
        }
    }
}

/// Options shared by the readers.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct ReadOptions {
    /// Which values are solid (CSV). Default: [`SolidValues::NonZero`].
    pub solid: SolidValues,
    /// Refuse maps with more cells than this, before allocating them.
    /// Default: 2^30 (also the core's [`Grid::MAX_CELLS`]).
    pub max_cells: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            solid: SolidValues::NonZero,
            max_cells: Grid::MAX_CELLS,
        }
    }
}

impl ReadOptions {
    /// Sets [`ReadOptions::solid`].
    pub fn with_solid(mut self, solid: SolidValues) -> Self {
        self.solid = solid;
        self
    }

    /// Sets [`ReadOptions::max_cells`].
    pub fn with_max_cells(mut self, max_cells: u64) -> Self {
        self.max_cells = max_cells;
        self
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
}

/// The input formats, chosen by file extension or `--input-format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum InputFormat {
    /// Text grid: `#` solid, `.` empty, one row per line.
    Text,
    /// Comma-separated integers, one row per line.
    Csv,
}

impl InputFormat {
    /// The format of a file extension (`txt`, `csv`), case-insensitive.
    pub fn from_extension(ext: &str) -> Option<InputFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "txt" => Some(InputFormat::Text),
            "csv" => Some(InputFormat::Csv),
            _ => None,
        }
    }

    /// Reads `bytes` in this format.
    ///
    /// # Errors
    ///
    /// As the format's reader.
    pub fn read(self, bytes: &[u8], options: &ReadOptions) -> Result<Map, ReadError> {
        match self {
            InputFormat::Text => read_text(bytes, options),
            InputFormat::Csv => read_csv(bytes, options),
        }
    }
}

/// Why a map could not be read. Line and column numbers start at 1; columns count characters.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// A character that is neither `#` nor `.` in a text grid.
    #[error(
        "{line}:{column}: unexpected character {found:?} (a text grid holds only '#' and '.')"
    )]
    BadChar {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// The character.
        found: char,
    },
    /// A row whose length differs from the first row's.
    #[error("{line}:{column}: row has {found} cells, but the first row has {expected}")]
    Ragged {
        /// Line.
        line: usize,
        /// Column where the row ends or exceeds the expected width.
        column: usize,
        /// Cells in the first row.
        expected: usize,
        /// Cells in this row.
        found: usize,
    },
    /// A CSV field that is not an integer.
    #[error("{line}:{column}: '{field}' is not an integer")]
    NotAnInteger {
        /// Line.
        line: usize,
        /// Column of the field's first character.
        column: usize,
        /// The field, trimmed.
        field: String,
    },
    /// Not UTF-8 text.
    #[error("{line}:{column}: not UTF-8 text")]
    NotUtf8 {
        /// Line.
        line: usize,
        /// Column.
        column: usize,
    },
    /// More cells than `max_cells`.
    #[error(
        "the map is {width} × {height} cells, more than the limit of {max_cells} (see --max-cells)"
    )]
    TooLarge {
        /// Declared width.
        width: u64,
        /// Declared height.
        height: u64,
        /// The limit.
        max_cells: u64,
    },
    /// The core refused the size.
    #[error("{0}")]
    Grid(GridError),
}

impl From<GridError> for ReadError {
    fn from(e: GridError) -> Self {
        ReadError::Grid(e)
    }
}

/// Line and column (1-based, in characters) of byte offset `at` of `bytes`.
pub(crate) fn line_col(bytes: &[u8], at: usize) -> (usize, usize) {
    let before = &bytes[..at.min(bytes.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = String::from_utf8_lossy(&before[start..]).chars().count() + 1;
    (line, column)
}

/// The lines of `bytes`: split on `\n`, a trailing `\r` dropped, with the byte
/// offset of each line's start; a final empty line (trailing newline) is not a line.
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    let mut start = 0;
    std::iter::from_fn(move || {
        if start >= bytes.len() {
            return None;
        }
        let end = bytes[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| start + i);
        let line = &bytes[start..end];
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let item = (start, line);
        start = end + 1;
        Some(item)
    })
}

impl fmt::Display for InputFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InputFormat::Text => "text",
            InputFormat::Csv => "csv",
        })
    }
}
