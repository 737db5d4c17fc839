//! CSV grids: integers separated by commas, one row per line.

use super::{
    check_rules, class_of, lines, Cell, InputFormat, Map, Position, ReadError, ReadOptions, Shaped,
};

/// Reads a CSV grid: integers separated by commas (spaces around them
/// allowed), one row per line; blank lines at the end are ignored. A value
/// belongs to the first class whose rule it matches ([`SolidRule::Any`]:
/// non-zero; [`SolidRule::Values`]: in the list).
///
/// [`SolidRule::Any`]: crate::SolidRule::Any
/// [`SolidRule::Values`]: crate::SolidRule::Values
///
/// # Errors
///
/// [`ReadError::NotAnInteger`] naming line and column, [`ReadError::Ragged`]
/// for a row of another length, [`ReadError::NotUtf8`], [`ReadError::TooLarge`].
///
/// # Examples
///
/// ```
/// use tilepoly_formats::{input::read_csv, ReadOptions, SolidRule};
/// let opts = ReadOptions::default().with_solid(SolidRule::Values(vec![3]));
/// let map = read_csv(b"0,3,1\n3, 3 ,0\n", &opts)?;
/// assert_eq!(map.classes[0].grid.count_solid(), 3);
/// let err = read_csv(b"0,1\n0,a\n", &opts).unwrap_err();
/// assert_eq!(err.to_string(), "2:3: 'a' is not an integer");
/// # Ok::<(), tilepoly_formats::ReadError>(())
/// ```
pub fn read_csv(bytes: &[u8], options: &ReadOptions) -> Result<Map, ReadError> {
    check_rules(&options.classes, InputFormat::Csv)?;
    let bytes = super::strip_bom(bytes);
    if let Err(e) = std::str::from_utf8(bytes) {
        return Err(ReadError::NotUtf8 {
            at: Position::of(bytes, e.valid_up_to()),
        });
    }
    // Blank lines at the end are not rows.
    let blank = |l: &[u8]| l.iter().all(u8::is_ascii_whitespace);
    let end = lines(bytes)
        .filter(|(_, l)| !blank(l))
        .last()
        .map_or(0, |(start, l)| start + l.len());
    let body = &bytes[..end];
    // First pass: measure and check, so nothing is allocated for a bad or huge input.
    let mut width = None;
    let mut height = 0u64;
    for (start, line) in lines(body) {
        let n = line.split(|&b| b == b',').count();
        let w = *width.get_or_insert(n);
        if n != w {
            return Err(ReadError::Ragged {
                at: Position {
                    line: Position::of(bytes, start).line,
                    column: line.len() + 1,
                },
                expected: w,
                found: n,
            });
        }
        height += 1;
    }
    let width = width.unwrap_or(0) as u64;
    let mut grids = options.grids(width, height)?;
    let mut shaped = Shaped::default();
    let shapes = !options.shapes.is_empty();
    for (y, (start, line)) in lines(body).enumerate() {
        let mut offset = 0;
        for (x, field) in line.split(|&b| b == b',').enumerate() {
            let text = std::str::from_utf8(field).unwrap_or_default();
            let trimmed = text.trim();
            let value: i64 = trimmed.parse().map_err(|_| {
                let lead = text.len() - text.trim_start().len();
                ReadError::NotAnInteger {
                    at: Position::of(bytes, start + offset + lead),
                    field: trimmed.to_string(),
                }
            })?;
            if let Some(k) = class_of(&options.classes, &Cell::Value(value)) {
                if shapes {
                    let make = || options.value_shape(value).map(|b| b.shape());
                    let id = shaped.id(value as u64, make);
                    shaped.note(&grids, k, x as u32, y as u32, id);
                }
                grids[k].set(x as u32, y as u32, true)?;
            }
            offset += field.len() + 1;
        }
    }
    options.map_shaped(grids, shaped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClassSpec, SolidRule};

    fn read(s: &str) -> Result<Map, ReadError> {
        read_csv(s.as_bytes(), &ReadOptions::default())
    }

    #[test]
    fn values_spaces_and_blank_tail() {
        let m = read("0, 5 ,-1\r\n0,0,0\n\n\n").unwrap();
        assert_eq!((m.width, m.height), (3, 2));
        let g = &m.classes[0].grid;
        assert_eq!((g.get(0, 0), g.get(1, 0), g.get(2, 0)), (false, true, true));
        let only_five = read_csv(
            b"0,5,-1\n",
            &ReadOptions::default().with_solid(SolidRule::Values(vec![5])),
        )
        .unwrap();
        assert_eq!(only_five.classes[0].grid.count_solid(), 1);
        // A cell goes to the first class whose rule it matches.
        let classes = ReadOptions::default().with_classes(vec![
            ClassSpec::new("five", SolidRule::Values(vec![5])),
            ClassSpec::new("rest", SolidRule::Any),
        ]);
        let m = read_csv(b"0,5,-1,5\n", &classes).unwrap();
        assert_eq!(m.classes[0].grid.count_solid(), 2);
        assert_eq!(m.classes[1].grid.count_solid(), 1);
        assert_eq!(m.classes[1].name, "rest");
        assert!(matches!(
            read_csv(b"1", &ReadOptions::default().with_solid(SolidRule::Shapes)),
            Err(ReadError::Rule { .. })
        ));
        // No class, or one name twice: an error, not a panic.
        let none = ReadOptions::default().with_classes(Vec::new());
        assert!(read_csv(b"1", &none)
            .unwrap_err()
            .to_string()
            .contains("no class"));
        let twice = ReadOptions::default().with_classes(vec![
            ClassSpec::new("a", SolidRule::Any),
            ClassSpec::new("a", SolidRule::Values(vec![2])),
        ]);
        assert!(read_csv(b"1", &twice)
            .unwrap_err()
            .to_string()
            .contains("given twice"));
        assert_eq!(read("").unwrap().width, 0);
    }

    #[test]
    fn a_byte_order_mark_is_not_a_value() {
        let map = read("\u{feff}0,1\n1,0\n").unwrap();
        assert_eq!((map.width, map.height), (2, 2));
        assert_eq!(map.classes[0].grid.count_solid(), 2);
    }

    #[test]
    fn max_cells_is_checked_before_building() {
        let many = "0\n".repeat(10);
        let opts = ReadOptions::default().with_max_cells(5);
        assert_eq!(
            read_csv(many.as_bytes(), &opts).unwrap_err(),
            ReadError::TooLarge {
                width: 1,
                height: 10,
                max_cells: 5
            }
        );
    }

    #[test]
    fn errors_name_line_and_column() {
        assert_eq!(
            read("1,2\n3, x4\n").unwrap_err(),
            ReadError::NotAnInteger {
                at: Position { line: 2, column: 4 },
                field: "x4".into()
            }
        );
        assert_eq!(
            read("1,2\n3,4,5\n").unwrap_err(),
            ReadError::Ragged {
                at: Position { line: 2, column: 6 },
                expected: 2,
                found: 3
            }
        );
        assert!(matches!(
            read("1,,2").unwrap_err(),
            ReadError::NotAnInteger {
                at: Position { column: 3, .. },
                ..
            }
        ));
        assert!(matches!(
            read("1.5").unwrap_err(),
            ReadError::NotAnInteger { .. }
        ));
        assert!(matches!(
            read_csv(b"1,\xff", &ReadOptions::default()).unwrap_err(),
            ReadError::NotUtf8 {
                at: Position { line: 1, column: 3 }
            }
        ));
    }
}
