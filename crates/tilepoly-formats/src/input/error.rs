//! Why a map could not be read, and where in the file.

use super::InputFormat;
use std::fmt;
use std::sync::Arc;
use tilepoly::GridError;

/// A place in a text file: line and column, both from 1; columns count characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, in characters.
    pub column: usize,
}

impl Position {
    /// The position of byte offset `at` of `bytes`.
    pub(crate) fn of(bytes: &[u8], at: usize) -> Position {
        let before = &bytes[..at.min(bytes.len())];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&before[start..]).chars().count() + 1;
        Position { line, column }
    }
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// An underlying error (I/O, JSON, the `tiled` crate's), shared so that
/// [`ReadError`] stays `Clone`.
pub type Cause = Arc<dyn std::error::Error + Send + Sync>;

/// Why a map could not be read. Each message is complete on its own (the
/// cause included); [`std::error::Error::source`] gives the underlying error
/// where there is one, and [`ReadError::position`] the place in the file.
/// Two errors are equal when they are the same variant with the same message.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// A character that is neither `#` nor `.` in a text grid.
    #[error("{at}: unexpected character {found:?} (a text grid holds only '#' and '.')")]
    BadChar {
        /// Where.
        at: Position,
        /// The character.
        found: char,
    },
    /// A row whose length differs from the first row's.
    #[error("{at}: row has {found} cells, but the first row has {expected}")]
    Ragged {
        /// Where the row ends or exceeds the expected width.
        at: Position,
        /// Cells in the first row.
        expected: usize,
        /// Cells in this row.
        found: usize,
    },
    /// A CSV field that is not an integer.
    #[error("{at}: {} is not an integer", super::shown(.field))]
    NotAnInteger {
        /// The field's first character.
        at: Position,
        /// The field, trimmed.
        field: String,
    },
    /// Not UTF-8 text.
    #[error("{at}: not UTF-8 text")]
    NotUtf8 {
        /// The first byte that is not.
        at: Position,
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
    Grid(#[from] GridError),
    /// Malformed XML, or an element or attribute the format does not allow there.
    #[error("{at}: {message}")]
    Xml {
        /// Where.
        at: Position,
        /// What is wrong.
        message: String,
    },
    /// Malformed JSON, or JSON of the wrong shape.
    #[error("{at}: {}{message}", if *.malformed { "malformed JSON: " } else { "" })]
    Json {
        /// Where.
        at: Position,
        /// Whether it is not JSON at all (else: JSON of the wrong shape).
        malformed: bool,
        /// serde_json's message, without its position.
        message: String,
        /// serde_json's error.
        #[source]
        source: Cause,
    },
    /// What the `tiled` crate refused in a `.tmx` or `.tsx`.
    #[error("Tiled map: {source}")]
    Tiled {
        /// Its error.
        #[source]
        source: Cause,
    },
    /// A structure the format does not allow (no position known).
    #[error("{0}")]
    Syntax(String),
    /// Layer data that cannot be decoded (bad base64, corrupt or truncated
    /// compression, an unknown encoding, too few tiles).
    #[error("layer '{layer}': {message}")]
    LayerData {
        /// The layer's name.
        layer: String,
        /// What is wrong.
        message: String,
    },
    /// A tile id that no tileset holds.
    #[error("layer '{layer}': tile ({x}, {y}) has global tile id {gid}, which no tileset holds ({tilesets})")]
    UnknownGid {
        /// The layer's name.
        layer: String,
        /// Tile x.
        x: i64,
        /// Tile y.
        y: i64,
        /// The id, flip flags masked.
        gid: u32,
        /// The tilesets' id ranges.
        tilesets: String,
    },
    /// A file the map refers to that cannot be read or parsed.
    #[error("{path}: cannot read {what}: {source}")]
    Resource {
        /// Its path, joined to the map's folder.
        path: String,
        /// What it is (external tileset, external level).
        what: &'static str,
        /// Why: an I/O error, or the [`ReadError`] of its contents.
        #[source]
        source: Cause,
    },
    /// A layer, level or other name that does not exist, with the ones that do.
    #[error("no {what} named '{name}' (there are: {available})")]
    UnknownName {
        /// What was looked for (layer, level).
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names there are, quoted and comma-separated.
        available: String,
    },
    /// No layer chosen and no layer looks like a collision layer.
    #[error("no {what} is named like a collision layer (collision, collide, wall, solid); choose with --layer from: {available}")]
    NoCollisionLayer {
        /// tile layer (Tiled), IntGrid layer (LDtk).
        what: &'static str,
        /// The layers there are.
        available: String,
    },
    /// A map kind tilepoly does not trace (isometric, hexagonal, …).
    #[error("{0}")]
    Unsupported(String),
    /// A rule that does not apply to the format.
    #[error("--solid/--class rule '{rule}' does not apply to {format} input ({expected})")]
    Rule {
        /// The rule.
        rule: String,
        /// The format.
        format: InputFormat,
        /// What is expected instead.
        expected: &'static str,
    },
    /// Not an image, or a corrupt one.
    #[error("not a readable PNG image: {0}")]
    Image(String),
    /// The file's extension names no format, or `.json` content is neither a
    /// Tiled map nor an LDtk project.
    #[error("{0}")]
    UnknownFormat(String),
    /// The map file itself cannot be read.
    #[error("cannot read: {source}")]
    Io {
        /// The I/O error.
        #[source]
        source: Cause,
    },
    /// Any other inconsistency, described.
    #[error("{0}")]
    Invalid(String),
    /// The format's cargo feature was not built in.
    #[error("{0} input is not built into this tilepoly (cargo feature off)")]
    NotBuilt(InputFormat),
}

impl PartialEq for ReadError {
    fn eq(&self, other: &Self) -> bool {
        std::mem::discriminant(self) == std::mem::discriminant(other)
            && self.to_string() == other.to_string()
    }
}

impl Eq for ReadError {}

impl ReadError {
    /// Where in the file, when the error knows.
    pub fn position(&self) -> Option<Position> {
        match self {
            ReadError::BadChar { at, .. }
            | ReadError::Ragged { at, .. }
            | ReadError::NotAnInteger { at, .. }
            | ReadError::NotUtf8 { at }
            | ReadError::Xml { at, .. }
            | ReadError::Json { at, .. } => Some(*at),
            _ => None,
        }
    }

    /// A serde_json error, its position taken out of the message.
    #[cfg(any(feature = "tiled", feature = "ldtk"))]
    pub(crate) fn json(e: serde_json::Error) -> ReadError {
        let msg = e.to_string();
        // serde_json ends its message with " at line L column C".
        let message = msg.split(" at line ").next().unwrap_or(&msg).to_string();
        ReadError::Json {
            at: Position {
                line: e.line(),
                column: e.column(),
            },
            malformed: e.is_syntax() || e.is_eof(),
            message,
            source: Arc::new(e),
        }
    }

    /// A file the map refers to that failed with `source`.
    #[cfg(any(feature = "tiled", feature = "ldtk"))]
    pub(crate) fn resource(
        path: &std::path::Path,
        what: &'static str,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> ReadError {
        ReadError::Resource {
            path: path.display().to_string(),
            what,
            source: Arc::new(source),
        }
    }
}
