//! PNG images: one pixel per cell.

use super::{check_rules, class_of, Cell, InputFormat, ReadError, ReadOptions};
use crate::Map;

/// Reads a PNG image, one pixel per cell. A pixel belongs to the first class
/// whose rule it matches: [`SolidRule::Any`](crate::SolidRule::Any) is alpha ≥ 128,
/// [`SolidRule::Alpha`](crate::SolidRule::Alpha) alpha ≥ its threshold, [`SolidRule::Color`](crate::SolidRule::Color) exactly
/// that colour with alpha above 0. Every colour type and bit depth is read
/// (palettes expanded, 16-bit reduced to 8).
///
/// # Errors
///
/// [`ReadError::Image`] for bytes that are not a PNG or a corrupt one;
/// [`ReadError::TooLarge`] from the header alone, before the pixels are decoded.
pub fn read_png(bytes: &[u8], options: &ReadOptions) -> Result<Map, ReadError> {
    check_rules(&options.classes, InputFormat::Png)?;
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let header = decoder
        .read_header_info()
        .map_err(|e| ReadError::Image(e.to_string()))?;
    let (w, h) = (header.width as u64, header.height as u64);
    let mut grids = options.grids(w, h)?;
    let mut reader = decoder
        .read_info()
        .map_err(|e| ReadError::Image(e.to_string()))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| ReadError::Image("the image is too large to decode".into()))?;
    let mut buf = vec![0; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| ReadError::Image(e.to_string()))?;
    let (color, depth) = reader.output_color_type();
    if depth != png::BitDepth::Eight {
        return Err(ReadError::Image(format!(
            "unexpected bit depth {depth:?} after expansion"
        )));
    }
    let channels = color.samples();
    let line = frame.line_size;
    for y in 0..h as usize {
        let row = &buf[y * line..y * line + w as usize * channels];
        for x in 0..w as usize {
            let px = &row[x * channels..(x + 1) * channels];
            let (rgb, alpha) = match color {
                png::ColorType::Grayscale => ([px[0]; 3], 255),
                png::ColorType::GrayscaleAlpha => ([px[0]; 3], px[1]),
                png::ColorType::Rgb => ([px[0], px[1], px[2]], 255),
                png::ColorType::Rgba => ([px[0], px[1], px[2]], px[3]),
                png::ColorType::Indexed => {
                    return Err(ReadError::Image("palette not expanded".into()))
                }
            };
            if let Some(k) = class_of(&options.classes, &Cell::Pixel { rgb, alpha }) {
                grids[k].set(x as u32, y as u32, true)?;
            }
        }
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
