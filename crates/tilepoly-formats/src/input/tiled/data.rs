//! Tile layer data: CSV or base64, raw or zlib/gzip/zstd, as Tiled stores it
//! in both of its map formats. Decompression is bounded by the tile count the
//! layer declares, so a small file cannot inflate into a huge allocation.

use base64::Engine;
use std::io::Read;

/// The flip and rotation flags of a stored gid (bits 29 to 31).
pub(crate) const FLAGS: u32 = 0xE000_0000;

/// Decodes `text` as `expected` tile gids (flags kept).
pub(crate) fn decode(
    encoding: Option<&str>,
    compression: Option<&str>,
    text: &str,
    expected: usize,
) -> Result<Vec<u32>, String> {
    match (encoding, compression.filter(|c| !c.is_empty())) {
        (Some("csv"), None) => decode_csv(text, expected),
        (Some("base64"), compression) => {
            let clean: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
            let raw = base64::engine::general_purpose::STANDARD
                .decode(&clean)
                .map_err(|e| format!("bad base64 data: {e}"))?;
            let bytes = match compression {
                None => raw,
                Some("zlib") => {
                    inflate(flate2::read::ZlibDecoder::new(&raw[..]), expected, "zlib")?
                }
                Some("gzip") => inflate(flate2::read::GzDecoder::new(&raw[..]), expected, "gzip")?,
                Some("zstd") => {
                    let decoder = zstd::stream::read::Decoder::with_buffer(&raw[..])
                        .map_err(|e| format!("corrupt zstd data: {e}"))?;
                    inflate(decoder, expected, "zstd")?
                }
                Some(other) => {
                    return Err(format!(
                        "unknown compression '{other}' (known: zlib, gzip, zstd)"
                    ))
                }
            };
            if bytes.len() != expected * 4 {
                return Err(format!(
                    "layer data holds {} bytes, but {} tiles need {} (truncated or corrupt)",
                    bytes.len(),
                    expected,
                    expected * 4
                ));
            }
            Ok(bytes
                .chunks_exact(4)
                .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect())
        }
        (Some("csv"), Some(c)) => Err(format!("CSV data cannot be compressed (compression '{c}')")),
        (Some(other), _) => Err(format!("unknown encoding '{other}' (known: csv, base64)")),
        (None, _) => Err("layer data without an encoding".into()),
    }
}

/// Reads at most `expected × 4 + 1` bytes: enough to tell a size mismatch.
fn inflate(decoder: impl Read, expected: usize, name: &str) -> Result<Vec<u8>, String> {
    let limit = (expected as u64).saturating_mul(4).saturating_add(1);
    let mut out = Vec::with_capacity((expected * 4).min(1 << 24));
    decoder
        .take(limit)
        .read_to_end(&mut out)
        .map_err(|e| format!("corrupt or truncated {name} data: {e}"))?;
    Ok(out)
}

fn decode_csv(text: &str, expected: usize) -> Result<Vec<u32>, String> {
    let mut out = Vec::with_capacity(expected.min(1 << 24));
    let text = text.trim();
    if text.is_empty() {
        return if expected == 0 {
            Ok(out)
        } else {
            Err(format!(
                "layer data holds no tiles, but the layer has {expected}"
            ))
        };
    }
    for (i, field) in text.split(',').enumerate() {
        let f = field.trim();
        // Tiled ends each row with a comma, and some writers end the data with one.
        if f.is_empty() && i == expected {
            continue;
        }
        let gid: u32 = f
            .parse()
            .map_err(|_| format!("CSV tile {}: '{f}' is not a tile id", i + 1))?;
        if out.len() == expected {
            return Err(format!(
                "layer data holds more than the layer's {expected} tiles"
            ));
        }
        out.push(gid);
    }
    if out.len() != expected {
        return Err(format!(
            "layer data holds {} tiles, but the layer has {expected} (truncated?)",
            out.len()
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_encoding() {
        assert_eq!(
            decode(Some("csv"), None, "1,2,\n3,0\n", 4).unwrap(),
            [1, 2, 3, 0]
        );
        assert_eq!(decode(Some("csv"), None, "1,2,", 2).unwrap(), [1, 2]);
        // 1, 2 as little-endian u32s.
        let b64 = "AQAAAAIAAAA=";
        assert_eq!(decode(Some("base64"), None, b64, 2).unwrap(), [1, 2]);
        assert_eq!(decode(Some("base64"), Some(""), b64, 2).unwrap(), [1, 2]);
        let zlib = "eJxjZGBgYAJiAAAYAAQ=";
        assert_eq!(
            decode(Some("base64"), Some("zlib"), zlib, 2).unwrap(),
            [1, 2]
        );
    }

    #[test]
    fn bad_data_is_an_error() {
        let e = |r: Result<Vec<u32>, String>| r.unwrap_err();
        assert!(e(decode(Some("csv"), None, "1,2", 3)).contains("truncated"));
        assert!(e(decode(Some("csv"), None, "1,2,3", 2)).contains("more than"));
        assert!(e(decode(Some("csv"), None, "1,x", 2)).contains("'x'"));
        assert!(e(decode(Some("base64"), None, "AQAAAA==", 2)).contains("truncated"));
        assert!(e(decode(Some("base64"), None, "**", 1)).contains("base64"));
        assert!(e(decode(Some("base64"), Some("zlib"), "AQAAAAIAAAA=", 2)).contains("zlib"));
        assert!(e(decode(Some("base64"), Some("lz4"), "AQAAAA==", 1)).contains("lz4"));
        assert!(e(decode(Some("hex"), None, "", 0)).contains("hex"));
        // A zlib stream that inflates far past the declared size stops early.
        let big = vec![0u8; 1 << 20];
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
        std::io::Write::write_all(&mut z, &big).unwrap();
        let packed = base64::engine::general_purpose::STANDARD.encode(z.finish().unwrap());
        assert!(e(decode(Some("base64"), Some("zlib"), &packed, 4)).contains("holds 17 bytes"));
    }
}
