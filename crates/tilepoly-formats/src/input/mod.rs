//! Readers: bytes in, [`Map`]s out. They never touch the file system, so tests
//! and fuzzers feed them directly; files a map refers to come through
//! [`Resources`]. [`load`] reads a map file and what it refers to from the
//! file system.

mod csv;
mod error;
#[cfg(feature = "png")]
mod image;
#[cfg(any(feature = "tiled", feature = "ldtk"))]
mod layers;
#[cfg(feature = "ldtk")]
mod ldtk;
mod map;
mod options;
mod resources;
mod rule;
mod shapes;
mod text;
#[cfg(feature = "tiled")]
pub(crate) mod tiled;

pub use csv::read_csv;
pub use error::{Cause, Position, ReadError};
#[cfg(feature = "png")]
pub use image::read_png;
#[cfg(feature = "ldtk")]
pub use ldtk::read_ldtk;
pub use map::{Class, Loaded, Map};
pub use options::ReadOptions;
pub(crate) use resources::normalize;
pub use resources::{FsResources, NoResources, Resources, MAX_RESOURCE_BYTES};
pub use rule::{ClassSpec, RuleError, SolidRule};
pub use shapes::ShapeSpec;
pub(crate) use shapes::Shaped;
pub use text::read_text;
#[cfg(feature = "tiled")]
pub use tiled::{read_tmj, read_tmx};

#[cfg(any(feature = "tiled", feature = "ldtk"))]
pub(crate) use layers::{claim, looks_like_collision, quoted, select_layers};
pub(crate) use rule::{check_rules, class_of, Cell};

use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// `bytes` without a leading UTF-8 byte-order mark, which editors on Windows
/// write and no format here means.
pub(crate) fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// `text` quoted for a message: control characters (a NUL, an escape)
/// escaped so they reach the terminal as text, and at most 40 characters.
pub(crate) fn shown(text: &str) -> String {
    let mut out = String::from("'");
    for (i, c) in text.chars().enumerate() {
        if i == 40 {
            out.push('…');
            break;
        }
        out.extend(c.escape_debug());
    }
    out.push('\'');
    out
}

/// Reads the map file at `path` and the files it refers to (tilesets,
/// templates, LDtk levels, relative to the map's folder) from the file
/// system. The format comes from the extension (`txt`, `csv`, `tmx`, `tmj`,
/// `ldtk`, `png`) and, for `.json`, from the content: a Tiled map or an LDtk project.
///
/// # Errors
///
/// [`ReadError::Io`] if the file cannot be read, [`ReadError::UnknownFormat`]
/// if the extension or content names no format, else as the format's reader.
///
/// # Examples
///
/// ```
/// use tilepoly_formats::{load, ReadOptions};
/// let loaded = load("../../testdata/maps/rs-tiled/assets/tiled_base64_zlib.tmx", &ReadOptions::default().with_layers(["*"]))?;
/// let map = &loaded.maps[0];
/// assert_eq!(map.tile_pixels, Some((32, 32)));
/// assert!(map.classes[0].grid.count_solid() > 0);
/// # Ok::<(), tilepoly_formats::ReadError>(())
/// ```
pub fn load(path: impl AsRef<Path>, options: &ReadOptions) -> Result<Loaded, ReadError> {
    let path = path.as_ref();
    let bytes = resources::read_regular(path, u64::MAX).map_err(|e| ReadError::Io {
        source: Arc::new(e),
    })?;
    InputFormat::detect(path, &bytes)?.read(path, &bytes, &mut FsResources, options)
}

/// The input formats, chosen by file extension or `--input-format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum InputFormat {
    /// Text grid: `#` solid, `.` empty, one row per line.
    Text,
    /// Comma-separated integers, one row per line.
    Csv,
    /// Tiled's XML map (`.tmx`), through the `tiled` crate.
    Tiled,
    /// Tiled's JSON map (`.tmj`, `.json`).
    TiledJson,
    /// An LDtk project (`.ldtk`).
    Ldtk,
    /// A PNG image: one pixel per cell.
    Png,
}

impl InputFormat {
    /// The format of a file extension (`txt`, `csv`, `tmx`, `tmj`, `ldtk`,
    /// `png`), case-insensitive. `json` is not guessed from the name: see
    /// [`InputFormat::detect`].
    pub fn from_extension(ext: &str) -> Option<InputFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "txt" => Some(InputFormat::Text),
            "csv" => Some(InputFormat::Csv),
            "tmx" => Some(InputFormat::Tiled),
            "tmj" => Some(InputFormat::TiledJson),
            "ldtk" => Some(InputFormat::Ldtk),
            "png" => Some(InputFormat::Png),
            _ => None,
        }
    }

    /// The format of the file at `path` with content `bytes`: by extension,
    /// and for `.json` by content (a Tiled map or an LDtk project).
    ///
    /// # Errors
    ///
    /// [`ReadError::UnknownFormat`] if neither says; a `.json` file that is
    /// not JSON gives its [`ReadError::Json`].
    ///
    /// # Examples
    ///
    /// ```
    /// use std::path::Path;
    /// use tilepoly_formats::InputFormat;
    /// let tiled = br#"{"type":"map","orientation":"orthogonal","layers":[]}"#;
    /// assert_eq!(InputFormat::detect(Path::new("a.json"), tiled)?, InputFormat::TiledJson);
    /// let ldtk = br#"{"jsonVersion":"1.5.3","levels":[]}"#;
    /// assert_eq!(InputFormat::detect(Path::new("a.json"), ldtk)?, InputFormat::Ldtk);
    /// assert_eq!(InputFormat::detect(Path::new("a.CSV"), b"")?, InputFormat::Csv);
    /// assert!(InputFormat::detect(Path::new("a.bmp"), b"").is_err());
    /// # Ok::<(), tilepoly_formats::ReadError>(())
    /// ```
    pub fn detect(path: &Path, bytes: &[u8]) -> Result<InputFormat, ReadError> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if let Some(f) = InputFormat::from_extension(ext) {
            return Ok(f);
        }
        let unknown = || {
            ReadError::UnknownFormat(
                "cannot tell the format from the extension (known: .txt, .csv, .tmx, .tmj, .json, .ldtk, .png); use --input-format".into(),
            )
        };
        if !ext.eq_ignore_ascii_case("json") {
            return Err(unknown());
        }
        #[cfg(any(feature = "tiled", feature = "ldtk"))]
        {
            /// The top-level keys that tell the two apart; the rest is skipped.
            #[derive(serde::Deserialize)]
            struct Sniff {
                #[serde(rename = "jsonVersion")]
                json_version: Option<serde::de::IgnoredAny>,
                #[serde(rename = "__header__")]
                header: Option<serde::de::IgnoredAny>,
                orientation: Option<serde::de::IgnoredAny>,
                tiledversion: Option<serde::de::IgnoredAny>,
            }
            let s: Sniff = serde_json::from_slice(strip_bom(bytes)).map_err(ReadError::json)?;
            if s.json_version.is_some() || s.header.is_some() {
                return Ok(InputFormat::Ldtk);
            }
            if s.orientation.is_some() || s.tiledversion.is_some() {
                return Ok(InputFormat::TiledJson);
            }
            Err(ReadError::UnknownFormat(
                "a .json file that is neither a Tiled map (no \"orientation\") nor an LDtk project (no \"jsonVersion\"); use --input-format".into(),
            ))
        }
        #[cfg(not(any(feature = "tiled", feature = "ldtk")))]
        {
            let _ = bytes;
            Err(unknown())
        }
    }

    /// Reads `bytes` in this format. `source` is the file's path: Tiled and
    /// LDtk resolve the files they refer to relative to it, through `resources`.
    ///
    /// # Errors
    ///
    /// As the format's reader; [`ReadError::NotBuilt`] for a format whose
    /// cargo feature is off.
    pub fn read(
        self,
        source: &Path,
        bytes: &[u8],
        resources: &mut dyn Resources,
        options: &ReadOptions,
    ) -> Result<Loaded, ReadError> {
        let _ = (source, &resources); // unused when the map formats are not built
        let loaded = match self {
            InputFormat::Text => read_text(bytes, options).map(Loaded::one),
            InputFormat::Csv => read_csv(bytes, options).map(Loaded::one),
            #[cfg(feature = "tiled")]
            InputFormat::Tiled => read_tmx(source, bytes, resources, options),
            #[cfg(feature = "tiled")]
            InputFormat::TiledJson => read_tmj(source, bytes, resources, options),
            #[cfg(feature = "ldtk")]
            InputFormat::Ldtk => read_ldtk(source, bytes, resources, options),
            #[cfg(feature = "png")]
            InputFormat::Png => {
                let mut notes = Vec::new();
                image::read_png_noting(bytes, options, &mut notes).map(|map| Loaded {
                    notes,
                    ..Loaded::one(map)
                })
            }
            #[allow(unreachable_patterns)]
            other => Err(ReadError::NotBuilt(other)),
        };
        loaded.map(Loaded::warn_degenerate)
    }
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
            InputFormat::Csv => "CSV",
            InputFormat::Tiled => "Tiled (.tmx)",
            InputFormat::TiledJson => "Tiled JSON (.tmj)",
            InputFormat::Ldtk => "LDtk",
            InputFormat::Png => "PNG",
        })
    }
}
