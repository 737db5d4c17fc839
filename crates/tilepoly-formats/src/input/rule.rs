//! Which cells are solid: rules, collision classes, and the one place a
//! reader's cell is matched against them.

use super::{InputFormat, ReadError};
use std::fmt;
use std::str::FromStr;

/// Which cells are solid (`--solid`, and the rule of each `--class`).
///
/// # Examples
///
/// ```
/// use tilepoly_formats::SolidRule;
/// let rule: SolidRule = "property:collides".parse()?;
/// assert_eq!(rule, SolidRule::Property { name: "collides".into(), value: None });
/// assert_eq!("1, 3".parse::<SolidRule>()?, SolidRule::Values(vec![1, 3]));
/// assert_eq!("gids:2,3".parse::<SolidRule>()?, SolidRule::Gids(vec![2, 3]));
/// assert_eq!("color:#ff0080".parse::<SolidRule>()?, SolidRule::Color([255, 0, 128]));
/// assert!("1,x".parse::<SolidRule>().is_err());
/// assert_eq!(rule.to_string(), "property:collides");
/// # Ok::<(), tilepoly_formats::RuleError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum SolidRule {
    /// The format's default: `#` (text), any non-zero value (CSV, LDtk
    /// IntGrid), any non-empty tile (Tiled), alpha ≥ 128 (images with
    /// transparency) or [`SolidRule::Dark`] (opaque images, which have none).
    #[default]
    Any,
    /// These values: CSV values, LDtk IntGrid values, Tiled global tile ids.
    Values(Vec<i64>),
    /// Tiled: these global tile ids, as stored in the layer data (flip flags masked).
    Gids(Vec<u32>),
    /// Tiled: tiles whose tileset gives them this property, equal to `value`
    /// (`None`: a boolean `true`).
    Property {
        /// Property name.
        name: String,
        /// Its expected value, compared as text; `None` means `true`.
        value: Option<String>,
    },
    /// Tiled: tiles with collision objects in their tileset; each such cell
    /// is the union of its tile's objects (`docs/shapes.md`).
    Shapes,
    /// Tiled: tiles with collision objects in their tileset, each the whole
    /// cell whatever its objects (`shapes:whole`; what `shapes` was before 0.2).
    ShapesWhole,
    /// Tiled: tiles whose class (Tiled's tile "Class", formerly "Type") is this.
    TileClass(String),
    /// Images: alpha at least this.
    Alpha(u8),
    /// Images: exactly this colour (red, green, blue), alpha not zero.
    Color([u8; 3]),
    /// Images: dark pixels, luminance below 50 % (Rec. 709 weights, in
    /// integers: 2126 R + 7152 G + 722 B < 1,275,000), alpha ≥ 128.
    Dark,
    /// LDtk: IntGrid values by their identifiers in the layer's definition
    /// (`walls`, `walls,ice`).
    Names(Vec<String>),
}

/// Why a rule (`--solid`) or a class (`--class NAME=RULE`) does not parse.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RuleError {
    /// A list item that is not an integer.
    #[error("'{0}' is not an integer (expected a list such as 1,3)")]
    NotAnInteger(String),
    /// A global tile id out of range.
    #[error("'{0}' is not a global tile id (1 to 2^29 - 1)")]
    NotAGid(i64),
    /// An alpha threshold that is not 0 to 255.
    #[error("'{0}' is not an alpha threshold (0 to 255)")]
    NotAnAlpha(String),
    /// A colour that is not `#rrggbb`.
    #[error("'{0}' is not a colour (expected #rrggbb)")]
    NotAColor(String),
    /// None of the rule forms.
    #[error("'{0}' is not a rule (expected any, 1,3, gids:2,3, property:NAME[=VALUE], shapes, shapes:whole, class:NAME, alpha:N, color:#rrggbb, dark, or LDtk IntGrid value names such as walls,ice)")]
    Unknown(String),
    /// A class without `=`.
    #[error("'{0}' is not NAME=RULE (e.g. solid=property:collides)")]
    NotAClass(String),
    /// A shape that is not `VALUE=KIND`.
    #[error("'{0}' is not VALUE=KIND with KIND one of full, half-top, half-bottom, half-left, half-right, slope45-bl/br/tl/tr, slope22-bl/br/tl/tr-low/high (e.g. 3=slope45-br)")]
    NotAShape(String),
    /// A class with an empty name.
    #[error("'{0}': the class name is empty")]
    EmptyClassName(String),
}

impl FromStr for SolidRule {
    type Err = RuleError;

    /// Parses a rule: `any`; a list `1,3` (or `values:1,3`); `gids:2,3`;
    /// `property:NAME` or `property:NAME=VALUE`; `shapes`; `class:NAME`;
    /// `alpha:N`; `color:#rrggbb`; `dark`; `names:walls,ice` or just
    /// `walls,ice` (LDtk IntGrid identifiers: letters, digits, `_`, `-`).
    fn from_str(spec: &str) -> Result<SolidRule, RuleError> {
        let spec = spec.trim();
        let list = |s: &str| -> Result<Vec<i64>, RuleError> {
            s.split(',')
                .map(|v| {
                    let v = v.trim();
                    v.parse::<i64>()
                        .map_err(|_| RuleError::NotAnInteger(v.to_string()))
                })
                .collect()
        };
        let (kind, arg) = match spec.split_once(':') {
            Some((k, a)) => (k.trim().to_ascii_lowercase(), Some(a.trim())),
            None => (spec.to_ascii_lowercase(), None),
        };
        match (kind.as_str(), arg) {
            ("any" | "nonempty" | "non-empty", None) => Ok(SolidRule::Any),
            ("shapes", None) => Ok(SolidRule::Shapes),
            ("shapes", Some("whole")) => Ok(SolidRule::ShapesWhole),
            ("dark", None) => Ok(SolidRule::Dark),
            ("names", Some(a)) => names(a).ok_or_else(|| RuleError::Unknown(spec.to_string())),
            ("values", Some(a)) => list(a).map(SolidRule::Values),
            ("gids", Some(a)) => list(a)?
                .into_iter()
                .map(|g| {
                    u32::try_from(g)
                        .ok()
                        .filter(|&g| g > 0 && g < 1 << 29)
                        .ok_or(RuleError::NotAGid(g))
                })
                .collect::<Result<_, _>>()
                .map(SolidRule::Gids),
            ("property", Some(a)) if !a.is_empty() => Ok(match a.split_once('=') {
                Some((n, v)) => SolidRule::Property {
                    name: n.trim().to_string(),
                    value: Some(v.trim().to_string()),
                },
                None => SolidRule::Property {
                    name: a.to_string(),
                    value: None,
                },
            }),
            ("class", Some(a)) if !a.is_empty() => Ok(SolidRule::TileClass(a.to_string())),
            ("alpha", Some(a)) => a
                .parse::<u8>()
                .map(SolidRule::Alpha)
                .map_err(|_| RuleError::NotAnAlpha(a.to_string())),
            ("color" | "colour", Some(a)) => parse_color(a).map(SolidRule::Color),
            _ if arg.is_none() && spec.starts_with(|c: char| c.is_ascii_digit() || c == '-') => {
                list(spec).map(SolidRule::Values)
            }
            _ if arg.is_none() => names(spec).ok_or_else(|| RuleError::Unknown(spec.to_string())),
            _ => Err(RuleError::Unknown(spec.to_string())),
        }
    }
}

/// `walls,ice` as identifiers (LDtk's: a letter or `_` first, then letters,
/// digits, `_` or `-`).
fn names(list: &str) -> Option<SolidRule> {
    let ok = |n: &str| {
        n.starts_with(|c: char| c.is_alphabetic() || c == '_')
            && n.chars()
                .all(|c| c.is_alphanumeric() || c == '_' || c == '-')
    };
    let names: Vec<String> = list.split(',').map(|n| n.trim().to_string()).collect();
    names
        .iter()
        .all(|n| ok(n))
        .then_some(SolidRule::Names(names))
}

impl fmt::Display for SolidRule {
    /// The rule as written on the command line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let join = |v: &mut dyn Iterator<Item = String>| v.collect::<Vec<_>>().join(",");
        match self {
            SolidRule::Any => f.write_str("any"),
            SolidRule::Values(v) => f.write_str(&join(&mut v.iter().map(i64::to_string))),
            SolidRule::Gids(v) => write!(f, "gids:{}", join(&mut v.iter().map(u32::to_string))),
            SolidRule::Property { name, value: None } => write!(f, "property:{name}"),
            SolidRule::Property {
                name,
                value: Some(v),
            } => write!(f, "property:{name}={v}"),
            SolidRule::Shapes => f.write_str("shapes"),
            SolidRule::ShapesWhole => f.write_str("shapes:whole"),
            SolidRule::TileClass(c) => write!(f, "class:{c}"),
            SolidRule::Alpha(a) => write!(f, "alpha:{a}"),
            SolidRule::Color([r, g, b]) => write!(f, "color:#{r:02x}{g:02x}{b:02x}"),
            SolidRule::Dark => f.write_str("dark"),
            SolidRule::Names(n) => write!(f, "names:{}", n.join(",")),
        }
    }
}

fn parse_color(s: &str) -> Result<[u8; 3], RuleError> {
    let hex = s.strip_prefix('#').unwrap_or(s);
    let bad = || RuleError::NotAColor(s.to_string());
    if hex.len() != 6 || !hex.is_ascii() {
        return Err(bad());
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
    Ok([byte(0)?, byte(2)?, byte(4)?])
}

/// What a reader knows of one cell, to match against the rules.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Cell<'a> {
    /// A CSV value or an LDtk IntGrid value.
    Value(i64),
    /// A Tiled tile: its gid (flags masked) and what its tileset says of it.
    #[cfg_attr(not(feature = "tiled"), allow(dead_code))]
    Tile {
        gid: u32,
        properties: &'a [(String, String)],
        has_shapes: bool,
        class: &'a str,
    },
    /// An image pixel.
    #[cfg_attr(not(feature = "png"), allow(dead_code))]
    Pixel { rgb: [u8; 3], alpha: u8 },
}

impl SolidRule {
    /// Whether the rule can say anything of `format`'s cells.
    fn applies_to(&self, format: InputFormat) -> bool {
        use InputFormat as F;
        match self {
            SolidRule::Any => true,
            SolidRule::Values(_) => matches!(format, F::Csv | F::Ldtk | F::Tiled | F::TiledJson),
            SolidRule::Gids(_)
            | SolidRule::Property { .. }
            | SolidRule::Shapes
            | SolidRule::ShapesWhole
            | SolidRule::TileClass(_) => matches!(format, F::Tiled | F::TiledJson),
            SolidRule::Alpha(_) | SolidRule::Color(_) | SolidRule::Dark => format == F::Png,
            SolidRule::Names(_) => format == F::Ldtk,
        }
    }

    /// Whether `cell` matches.
    fn matches(&self, cell: &Cell<'_>) -> bool {
        match (self, *cell) {
            (SolidRule::Any, Cell::Pixel { alpha, .. }) => alpha >= 128,
            (SolidRule::Any, Cell::Value(v)) => v != 0,
            (SolidRule::Any, _) => true,
            (SolidRule::Values(list), Cell::Value(v)) => list.contains(&v),
            (SolidRule::Values(list), Cell::Tile { gid, .. }) => list.contains(&(gid as i64)),
            (SolidRule::Gids(list), Cell::Tile { gid, .. }) => list.contains(&gid),
            (SolidRule::Property { name, value }, Cell::Tile { properties, .. }) => properties
                .iter()
                .any(|(n, v)| n == name && v == value.as_deref().unwrap_or("true")),
            (SolidRule::Shapes | SolidRule::ShapesWhole, Cell::Tile { has_shapes, .. }) => {
                has_shapes
            }
            (SolidRule::TileClass(want), Cell::Tile { class, .. }) => class == want,
            (SolidRule::Alpha(t), Cell::Pixel { alpha, .. }) => alpha >= *t,
            (SolidRule::Color(c), Cell::Pixel { rgb, alpha }) => alpha > 0 && rgb == *c,
            (
                SolidRule::Dark,
                Cell::Pixel {
                    rgb: [r, g, b],
                    alpha,
                },
            ) => {
                alpha >= 128
                    && 2126 * u32::from(r) + 7152 * u32::from(g) + 722 * u32::from(b) < 1_275_000
            }
            _ => false,
        }
    }

    /// The error for a rule used on a format it does not fit.
    fn not_for(&self, format: InputFormat) -> ReadError {
        let expected = match format {
            InputFormat::Text => "a text grid has only '#' cells: no rule applies",
            InputFormat::Csv => "expected any or a list of values such as 1,3",
            InputFormat::Ldtk => {
                "expected any, a list of values such as 1,3, or of value names such as walls,ice"
            }
            InputFormat::Tiled | InputFormat::TiledJson => {
                "expected any, gids:2,3, property:NAME[=VALUE], shapes, shapes:whole or class:NAME"
            }
            InputFormat::Png => "expected any, alpha:N, color:#rrggbb or dark",
        };
        ReadError::Rule {
            rule: self.to_string(),
            format,
            expected,
        }
    }
}

/// A collision class to read: its name and the rule for its cells. A cell
/// belongs to the first class whose rule it matches.
///
/// # Examples
///
/// ```
/// use tilepoly_formats::{ClassSpec, SolidRule};
/// let c: ClassSpec = "oneway=gids:12,13".parse()?;
/// assert_eq!((c.name.as_str(), c.rule), ("oneway", SolidRule::Gids(vec![12, 13])));
/// # Ok::<(), tilepoly_formats::RuleError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct ClassSpec {
    /// Name written to the output.
    pub name: String,
    /// Which cells.
    pub rule: SolidRule,
}

impl ClassSpec {
    /// A class.
    pub fn new(name: impl Into<String>, rule: SolidRule) -> ClassSpec {
        ClassSpec {
            name: name.into(),
            rule,
        }
    }
}

impl FromStr for ClassSpec {
    type Err = RuleError;

    /// Parses `NAME=RULE` (`--class`).
    fn from_str(s: &str) -> Result<ClassSpec, RuleError> {
        let (name, rule) = s
            .split_once('=')
            .ok_or_else(|| RuleError::NotAClass(s.to_string()))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(RuleError::EmptyClassName(s.to_string()));
        }
        Ok(ClassSpec::new(name, rule.parse()?))
    }
}

/// Refuses a class whose rule does not fit `format`.
pub(crate) fn check_rules(classes: &[ClassSpec], format: InputFormat) -> Result<(), ReadError> {
    match classes.iter().find(|c| !c.rule.applies_to(format)) {
        Some(c) => Err(c.rule.not_for(format)),
        None => Ok(()),
    }
}

/// The first class whose rule `cell` matches.
pub(crate) fn class_of(classes: &[ClassSpec], cell: &Cell<'_>) -> Option<usize> {
    classes.iter().position(|c| c.rule.matches(cell))
}
