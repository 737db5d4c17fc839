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
    options.check_shapes(InputFormat::Png)?;
    let image = |e: png::DecodingError| ReadError::Image(e.to_string());
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let header = decoder.read_header_info().map_err(image)?;
    let (w, h) = (header.width as u64, header.height as u64);
    // 1-bit grey without transparency (what bitmaps of a map usually are):
    // the rows are already one bit per cell, so they are not expanded.
    let bits = header.color_type == png::ColorType::Grayscale
        && header.bit_depth == png::BitDepth::One
        && header.trns.is_none()
        && !header.interlaced;
    let mut grids = options.grids(w, h)?;
    if bits {
        decoder.set_transformations(png::Transformations::IDENTITY);
    }
    let mut reader = decoder.read_info().map_err(image)?;
    let (color, depth) = reader.output_color_type();
    if depth != png::BitDepth::Eight && !bits {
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
    if bits {
        return read_bits(&mut reader, &classes, grids, options);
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

/// The rows of a 1-bit grey image without transparency, packed straight into
/// the grids: a pixel is 0 (black) or 1 (white), so each class's row is the
/// row's bits, their complement, all or nothing. PNG packs a row's first
/// pixel into a byte's top bit; a grid word holds cell 0 in its low bit, so
/// 8 bytes read big-endian and bit-reversed are a grid word.
fn read_bits<R: std::io::BufRead + std::io::Seek>(
    reader: &mut png::Reader<R>,
    classes: &[crate::ClassSpec],
    mut grids: Vec<tilepoly::Grid>,
    options: &ReadOptions,
) -> Result<Map, ReadError> {
    let image = |e: png::DecodingError| ReadError::Image(e.to_string());
    let class = |v: u8| {
        class_of(
            classes,
            &Cell::Pixel {
                rgb: [v; 3],
                alpha: 255,
            },
        )
    };
    let (black, white) = (class(0), class(255));
    let Some(first) = grids.first() else {
        return Ok(options.map(grids));
    };
    let (w, h) = (first.width() as usize, first.height());
    if h == 0 {
        return Ok(options.map(grids));
    }
    let mut words = vec![0u64; first.row(0).len()];
    let mut picked = words.clone();
    let mut y = 0u32;
    while let Some(row) = reader.next_row().map_err(image)? {
        let row = row.data();
        if y >= h || row.len() < w.div_ceil(8) {
            return Err(ReadError::Image("a row of unexpected size".into()));
        }
        for (word, chunk) in words.iter_mut().zip(row.chunks(8)) {
            let mut b = [0u8; 8];
            b[..chunk.len()].copy_from_slice(chunk);
            *word = u64::from_be_bytes(b).reverse_bits();
        }
        for (k, grid) in grids.iter_mut().enumerate() {
            let (on_black, on_white) = (black == Some(k), white == Some(k));
            if !(on_black || on_white) {
                continue;
            }
            for (out, &v) in picked.iter_mut().zip(&words) {
                *out = match (on_black, on_white) {
                    (true, true) => u64::MAX,
                    (true, false) => !v,
                    _ => v,
                };
            }
            grid.set_row_bits(y, &picked)?;
        }
        y += 1;
    }
    if y < h {
        return Err(ReadError::Image(format!(
            "the image ends after {y} of its {h} rows (truncated?)"
        )));
    }
    Ok(options.map(grids))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClassSpec, SolidRule};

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

    /// A grey PNG of `w × h` pixels (0 black, 1 white) at this bit depth.
    fn grey(w: u32, h: u32, px: &[u8], depth: png::BitDepth) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(depth);
        let data: Vec<u8> = if depth == png::BitDepth::One {
            px.chunks(w as usize)
                .flat_map(|row| {
                    row.chunks(8).map(|c| {
                        c.iter()
                            .enumerate()
                            .fold(0u8, |b, (i, &v)| b | (v & 1) << (7 - i))
                    })
                })
                .collect()
        } else {
            px.iter().map(|&v| v * 255).collect()
        };
        let mut wr = enc.write_header().unwrap();
        wr.write_image_data(&data).unwrap();
        wr.finish().unwrap();
        out
    }

    /// 1-bit images are packed without expansion; they read as the same
    /// image at 8 bits does, at widths around the word and byte sizes, for
    /// classes on black, on white, on both and on neither.
    #[test]
    fn one_bit_images_read_as_eight_bit_ones() {
        let classes = || {
            [
                ClassSpec::new("dark", SolidRule::Dark),
                ClassSpec::new("white", SolidRule::Color([255; 3])),
                ClassSpec::new("red", SolidRule::Color([255, 0, 0])),
                ClassSpec::new("all", SolidRule::Alpha(1)),
            ]
        };
        for w in [1u32, 7, 8, 9, 63, 64, 65, 130] {
            let h = 3;
            let px: Vec<u8> = (0..w * h)
                .map(|i| ((i * 7 + i / 5) % 3 == 0) as u8)
                .collect();
            let opts = ReadOptions::default().with_classes(classes());
            let one = read_png(&grey(w, h, &px, png::BitDepth::One), &opts).unwrap();
            let eight = read_png(&grey(w, h, &px, png::BitDepth::Eight), &opts).unwrap();
            for (a, b) in one.classes.iter().zip(&eight.classes) {
                assert_eq!(a.grid, b.grid, "width {w}, class {}", a.name);
            }
            assert_eq!(
                one.classes[0].grid.count_solid() as usize,
                px.iter().filter(|&&v| v == 0).count()
            );
            assert_eq!(one.classes[2].grid.count_solid(), 0);
        }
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
