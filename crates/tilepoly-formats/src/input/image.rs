//! PNG images: one pixel per cell.

use super::{check_rules, class_of, Cell, InputFormat, ReadError, ReadOptions};
use crate::{Map, SolidRule};

/// Reads a PNG image, one pixel per cell. A pixel belongs to the first class
/// whose rule it matches: [`SolidRule::Any`](crate::SolidRule::Any) is alpha ≥ 128 on an image
/// with transparency and [`SolidRule::Dark`](crate::SolidRule::Dark) on one without (an
/// opaque image would otherwise be solid everywhere), [`SolidRule::Alpha`](crate::SolidRule::Alpha) alpha ≥ its
/// threshold, [`SolidRule::Color`](crate::SolidRule::Color) exactly that colour with alpha above 0.
/// Every colour type and bit depth is read (palettes expanded, 16-bit
/// reduced to 8), row by row: memory is the grids and one row.
///
/// # Errors
///
/// [`ReadError::Image`] for bytes that are not a PNG or a corrupt one;
/// [`ReadError::TooLarge`] from the header alone, before the pixels are decoded.
pub fn read_png(bytes: &[u8], options: &ReadOptions) -> Result<Map, ReadError> {
    read_png_noting(bytes, options, &mut Vec::new())
}

/// [`read_png`], adding to `notes` what it chose for the user.
pub(crate) fn read_png_noting(
    bytes: &[u8],
    options: &ReadOptions,
    notes: &mut Vec<String>,
) -> Result<Map, ReadError> {
    check_rules(&options.classes, InputFormat::Png)?;
    let image = |e: png::DecodingError| ReadError::Image(e.to_string());
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let header = decoder.read_header_info().map_err(image)?;
    let (w, h) = (header.width as u64, header.height as u64);
    let mut grids = options.grids(w, h)?;
    let mut reader = decoder.read_info().map_err(image)?;
    let (color, depth) = reader.output_color_type();
    if depth != png::BitDepth::Eight {
        return Err(ReadError::Image(format!(
            "unexpected bit depth {depth:?} after expansion"
        )));
    }
    let opaque = matches!(color, png::ColorType::Grayscale | png::ColorType::Rgb);
    let mut classes = options.classes.clone();
    if opaque {
        for c in classes.iter_mut().filter(|c| c.rule == SolidRule::Any) {
            c.rule = SolidRule::Dark;
            notes.push(format!(
                "the image has no transparency, so class '{}' is its dark pixels (luminance < 50 %); choose with --solid alpha:N, color:#rrggbb or dark",
                c.name
            ));
        }
    }
    let channels = color.samples();
    let mut kinds = vec![u8::MAX; w as usize];
    let mut table: Vec<u8> = Vec::new();
    let mut y = 0u32;
    while let Some(row) = reader.next_row().map_err(image)? {
        let row = row.data();
        if y as u64 >= h || row.len() < w as usize * channels {
            return Err(ReadError::Image("a row of unexpected size".into()));
        }
        // Each pixel's class (u8::MAX: none), then each class's row at once.
        // Grey pixels go through a table of every value; colours through the
        // last colour seen (images are mostly runs of one colour).
        let class = |rgb, alpha| {
            class_of(&classes, &Cell::Pixel { rgb, alpha }).map_or(u8::MAX, |k| k as u8)
        };
        match color {
            png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha => {
                let grey = color == png::ColorType::Grayscale;
                if table.is_empty() {
                    table = (0..=u16::MAX)
                        .map(|v| {
                            class(
                                [(v & 255) as u8; 3],
                                if grey { 255 } else { (v >> 8) as u8 },
                            )
                        })
                        .collect();
                }
                for (k, px) in kinds.iter_mut().zip(row.chunks_exact(channels)) {
                    let alpha = if grey { 0 } else { px[1] as usize };
                    *k = table[alpha << 8 | px[0] as usize];
                }
            }
            png::ColorType::Rgb | png::ColorType::Rgba => {
                let mut last = None;
                for (k, px) in kinds.iter_mut().zip(row.chunks_exact(channels)) {
                    let (rgb, alpha) = ([px[0], px[1], px[2]], px.get(3).copied().unwrap_or(255));
                    *k = match last {
                        Some((r, a, c)) if (r, a) == (rgb, alpha) => c,
                        _ => {
                            let c = class(rgb, alpha);
                            last = Some((rgb, alpha, c));
                            c
                        }
                    };
                }
            }
            png::ColorType::Indexed => return Err(ReadError::Image("palette not expanded".into())),
        }
        for (k, grid) in grids.iter_mut().enumerate() {
            grid.set_row_eq(y, &kinds, k as u8)?;
        }
        y += 1;
    }
    if (y as u64) < h {
        return Err(ReadError::Image(format!(
            "the image ends after {y} of its {h} rows (truncated?)"
        )));
    }
    Ok(options.map(grids))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SolidRule;

    /// A PNG of `w × h` RGBA pixels.
    fn png(w: u32, h: u32, pixels: &[[u8; 4]]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().unwrap();
        wr.write_image_data(pixels.concat().as_slice()).unwrap();
        wr.finish().unwrap();
        out
    }

    #[test]
    fn alpha_and_colour_rules() {
        let red = [255, 0, 0, 255];
        let faint = [0, 0, 255, 100];
        let clear = [0, 0, 0, 0];
        let bytes = png(3, 1, &[red, faint, clear]);
        let any = read_png(&bytes, &ReadOptions::default()).unwrap();
        assert_eq!(any.classes[0].grid.count_solid(), 1);
        let low = read_png(
            &bytes,
            &ReadOptions::default().with_solid(SolidRule::Alpha(50)),
        )
        .unwrap();
        assert_eq!(low.classes[0].grid.count_solid(), 2);
        let blue = ReadOptions::default().with_solid(SolidRule::Color([0, 0, 255]));
        let b = read_png(&bytes, &blue).unwrap();
        assert!(b.classes[0].grid.get(1, 0) && !b.classes[0].grid.get(0, 0));
    }

    /// An opaque RGB PNG of `w × h` pixels.
    fn rgb(w: u32, h: u32, pixels: &[[u8; 3]]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        let mut wr = enc.write_header().unwrap();
        wr.write_image_data(pixels.concat().as_slice()).unwrap();
        wr.finish().unwrap();
        out
    }

    #[test]
    fn opaque_images_default_to_dark_pixels_and_say_so() {
        // Black, mid grey just below and just above 50 %, white.
        let bytes = rgb(
            4,
            1,
            &[[0, 0, 0], [127, 127, 127], [128, 128, 128], [255, 255, 255]],
        );
        let mut notes = Vec::new();
        let map = read_png_noting(&bytes, &ReadOptions::default(), &mut notes).unwrap();
        let g = &map.classes[0].grid;
        assert_eq!(
            (0..4).map(|x| g.get(x, 0)).collect::<Vec<_>>(),
            [true, true, false, false]
        );
        assert!(notes[0].contains("no transparency"), "{notes:?}");
        // An explicit rule is kept: alpha 255 everywhere is all solid.
        let alpha = ReadOptions::default().with_solid(SolidRule::Alpha(128));
        let mut notes = Vec::new();
        let all = read_png_noting(&bytes, &alpha, &mut notes).unwrap();
        assert_eq!((all.classes[0].grid.count_solid(), notes.len()), (4, 0));
        // Pure green is bright (luminance 72 %), pure blue dark (7 %).
        let gb = rgb(2, 1, &[[0, 255, 0], [0, 0, 255]]);
        let dark = read_png(&gb, &ReadOptions::default().with_solid(SolidRule::Dark)).unwrap();
        assert!(!dark.classes[0].grid.get(0, 0) && dark.classes[0].grid.get(1, 0));
    }

    #[test]
    fn not_an_image_and_too_large() {
        assert!(matches!(
            read_png(b"GIF89a", &ReadOptions::default()),
            Err(ReadError::Image(_))
        ));
        let bytes = png(4, 4, &[[0, 0, 0, 255]; 16]);
        assert!(matches!(
            read_png(&bytes, &ReadOptions::default().with_max_cells(15)),
            Err(ReadError::TooLarge { .. })
        ));
        // Truncated pixel data.
        assert!(matches!(
            read_png(&bytes[..bytes.len() - 20], &ReadOptions::default()),
            Err(ReadError::Image(_))
        ));
    }
}
