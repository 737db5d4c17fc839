//! Text grids: one row per line, `#` solid, `.` empty.

use super::{check_rules, lines, InputFormat, Map, Position, ReadError, ReadOptions};
use tilepoly::Grid;

/// Reads a text grid (`docs/cli.md`): one row per line, `#` solid, `.` empty, a
/// trailing newline optional, `\r\n` accepted. An empty input is the 0 × 0 map.
///
/// # Errors
///
/// [`ReadError::BadChar`] for any other character, [`ReadError::Ragged`] for a
/// row of another width than the first, [`ReadError::TooLarge`] past `max_cells`.
///
/// # Examples
///
/// ```
/// use tilepoly_formats::{input::read_text, ReadError, ReadOptions};
/// let map = read_text(b"#.\r\n.#\r\n", &ReadOptions::default())?;
/// assert_eq!((map.width, map.height), (2, 2));
/// let err = read_text(b"#.\n#x\n", &ReadOptions::default()).unwrap_err();
/// assert_eq!(err.to_string(), "2:2: unexpected character 'x' (a text grid holds only '#' and '.')");
/// # Ok::<(), ReadError>(())
/// ```
pub fn read_text(bytes: &[u8], options: &ReadOptions) -> Result<Map, ReadError> {
    // Only the default rule applies, so '#' cells belong to the first class.
    check_rules(&options.classes, InputFormat::Text)?;
    options.check_shapes(InputFormat::Text)?;
    let bytes = super::strip_bom(bytes);
    // First pass: validate and measure, so nothing is allocated for a bad or huge input.
    let mut width = None;
    let mut height = 0u64;
    for (start, line) in lines(bytes) {
        if let Some(i) = line.iter().position(|&b| b != b'#' && b != b'.') {
            let found = String::from_utf8_lossy(&line[i..])
                .chars()
                .next()
                .unwrap_or('\u{fffd}');
            return Err(ReadError::BadChar {
                at: Position::of(bytes, start + i),
                found,
            });
        }
        let w = *width.get_or_insert(line.len());
        if line.len() != w {
            return Err(ReadError::Ragged {
                at: Position {
                    line: Position::of(bytes, start).line,
                    column: w.min(line.len()) + 1,
                },
                expected: w,
                found: line.len(),
            });
        }
        height += 1;
    }
    let width = width.unwrap_or(0) as u64;
    let mut grids = options.grids(width, height)?;
    let rows: Vec<&[u8]> = lines(bytes).map(|(_, l)| l).collect();
    grids[0] = Grid::from_fn(width as u32, height as u32, |x, y| {
        rows[y as usize][x as usize] == b'#'
    })?;
    Ok(options.map(grids))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(s: &str) -> Result<Map, ReadError> {
        read_text(s.as_bytes(), &ReadOptions::default())
    }

    #[test]
    fn sizes_and_line_endings() {
        for s in ["#.\n.#\n", "#.\n.#", "#.\r\n.#\r\n", "#.\r\n.#"] {
            let m = read(s).unwrap();
            assert_eq!((m.width, m.height), (2, 2), "{s:?}");
            assert!(m.classes[0].grid.get(0, 0) && m.classes[0].grid.get(1, 1));
        }
        let empty = read("").unwrap();
        assert_eq!((empty.width, empty.height), (0, 0));
    }

    #[test]
    fn errors_name_line_and_column() {
        assert_eq!(
            read("##\n#é\n").unwrap_err(),
            ReadError::BadChar {
                at: Position { line: 2, column: 2 },
                found: 'é'
            }
        );
        assert_eq!(
            read("##\n###\n").unwrap_err(),
            ReadError::Ragged {
                at: Position { line: 2, column: 3 },
                expected: 2,
                found: 3
            }
        );
        assert_eq!(
            read("###\n#\n").unwrap_err(),
            ReadError::Ragged {
                at: Position { line: 2, column: 2 },
                expected: 3,
                found: 1
            }
        );
        // A blank line inside the grid is a row of width 0: ragged.
        assert!(matches!(
            read("##\n\n##").unwrap_err(),
            ReadError::Ragged {
                at: Position { line: 2, .. },
                ..
            }
        ));
        assert!(matches!(
            read("# #").unwrap_err(),
            ReadError::BadChar {
                at: Position { column: 2, .. },
                found: ' ',
                ..
            }
        ));
    }

    #[test]
    fn max_cells_is_checked_before_building() {
        let opts = ReadOptions::default().with_max_cells(3);
        assert_eq!(
            read_text(b"##\n##\n", &opts).unwrap_err(),
            ReadError::TooLarge {
                width: 2,
                height: 2,
                max_cells: 3
            }
        );
    }
}
