//! Tile layer data: CSV or base64, raw or zlib/gzip/zstd, as Tiled stores it
//! in both of its map formats. Decompression is bounded by the tile count the
//! layer declares, so a small file cannot inflate into a huge allocation.

use base64::Engine;
use std::io::Read;

/// The flip and rotation flags of a stored gid (bits 29 to 31).
pub(crate) const FLAGS: u32 = 0xE000_0000;

/// Decodes `text` as `expected` tile gids (flags kept), into a vector.
/// Readers use [`visit`], which stores nothing; this is its test view.
#[cfg(test)]
pub(crate) fn decode(
    encoding: Option<&str>,
    compression: Option<&str>,
    text: &str,
    expected: usize,
) -> Result<Vec<u32>, String> {
    let mut out = Vec::new();
    visit(encoding, compression, text, expected, |_, g| {
        out.push(g);
        Ok::<(), String>(())
    })
    .map_err(|e| match e {
        Failure::Data(m) | Failure::Visitor(m) => m,
    })?;
    Ok(out)
}

/// Why [`visit`] stopped: the data is bad, or the visitor said stop.
#[derive(Debug)]
pub(crate) enum Failure<E> {
    Data(String),
    Visitor(E),
}

/// Decodes `text` as exactly `expected` tile gids (flags kept), handing each
/// to `cell` with its index, and keeps none of them: memory stays bounded by
/// the text and a small buffer, whatever the data inflates to. `encoding`
/// `json` is a JSON array of numbers (a `.tmj` layer's `data`).
pub(crate) fn visit<E>(
    encoding: Option<&str>,
    compression: Option<&str>,
    text: &str,
    expected: usize,
    mut cell: impl FnMut(usize, u32) -> Result<(), E>,
) -> Result<(), Failure<E>> {
    match (encoding, compression.filter(|c| !c.is_empty())) {
        (Some("csv"), None) => visit_csv(text, expected, &mut cell),
        (Some("json"), None) => {
            let t = text.trim();
            let inner = t
                .strip_prefix('[')
                .and_then(|t| t.strip_suffix(']'))
                .ok_or_else(|| {
                    Failure::Data("layer data is neither an array of tile ids nor a string".into())
                })?;
            visit_csv(inner, expected, &mut cell)
        }
        (Some("base64"), compression) => {
            let clean: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
            let raw = base64::engine::general_purpose::STANDARD
                .decode(&clean)
                .map_err(|e| Failure::Data(format!("bad base64 data: {e}")))?;
            drop(clean);
            let mut gids = Gids::new(expected, &mut cell);
            match compression {
                None => gids.feed(&raw)?,
                Some("zlib") => gids.inflate(flate2::read::ZlibDecoder::new(&raw[..]), "zlib")?,
                Some("gzip") => gids.inflate(flate2::read::GzDecoder::new(&raw[..]), "gzip")?,
                Some("zstd") => {
                    let decoder = zstd::stream::read::Decoder::with_buffer(&raw[..])
                        .map_err(|e| Failure::Data(format!("corrupt zstd data: {e}")))?;
                    gids.inflate(decoder, "zstd")?
                }
                Some(other) => {
                    return Err(Failure::Data(format!(
                        "unknown compression '{other}' (known: zlib, gzip, zstd)"
                    )))
                }
            }
            gids.finish()
        }
        (Some("csv"), Some(c)) => Err(Failure::Data(format!(
            "CSV data cannot be compressed (compression '{c}')"
        ))),
        (Some(other), _) => Err(Failure::Data(format!(
            "unknown encoding '{other}' (known: csv, base64)"
        ))),
        (None, _) => Err(Failure::Data("layer data without an encoding".into())),
    }
}

/// Little-endian gids from a byte stream, counted against the layer's size.
struct Gids<'f, F> {
    expected: usize,
    /// Bytes seen so far.
    bytes: usize,
    /// A gid split across two reads.
    partial: [u8; 4],
    /// Whether the bytes come from a decompressor (so may be endless).
    stream: bool,
    cell: &'f mut F,
}

impl<'f, E, F: FnMut(usize, u32) -> Result<(), E>> Gids<'f, F> {
    fn new(expected: usize, cell: &'f mut F) -> Self {
        Gids {
            expected,
            bytes: 0,
            partial: [0; 4],
            stream: false,
            cell,
        }
    }

    fn feed(&mut self, mut data: &[u8]) -> Result<(), Failure<E>> {
        let limit = self.expected.saturating_mul(4);
        if self.bytes.saturating_add(data.len()) > limit {
            return Err(Failure::Data(if !self.stream {
                format!(
                    "layer data holds {} bytes, but {} tiles need {limit} (not this layer's data?)",
                    data.len(),
                    self.expected
                )
            } else {
                format!(
                    "layer data inflates to more than the {limit} bytes its {} tiles need (corrupt, or not this layer's data)",
                    self.expected
                )
            }));
        }
        while !data.is_empty() {
            let k = self.bytes % 4;
            if k == 0 && data.len() >= 4 {
                let whole = data.len() / 4 * 4;
                for (j, c) in data[..whole].chunks_exact(4).enumerate() {
                    let gid = u32::from_le_bytes([c[0], c[1], c[2], c[3]]);
                    (self.cell)(self.bytes / 4 + j, gid).map_err(Failure::Visitor)?;
                }
                self.bytes += whole;
                data = &data[whole..];
            } else {
                self.partial[k] = data[0];
                self.bytes += 1;
                data = &data[1..];
                if k == 3 {
                    let gid = u32::from_le_bytes(self.partial);
                    (self.cell)(self.bytes / 4 - 1, gid).map_err(Failure::Visitor)?;
                }
            }
        }
        Ok(())
    }

    /// Inflates through a small buffer; stops as soon as the stream holds
    /// more than the layer needs.
    fn inflate(&mut self, mut decoder: impl Read, name: &str) -> Result<(), Failure<E>> {
        self.stream = true;
        let mut buf = vec![0u8; 1 << 16];
        loop {
            let n = match decoder.read(&mut buf) {
                Ok(0) => return Ok(()),
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    return Err(Failure::Data(format!(
                        "corrupt or truncated {name} data: {e}"
                    )))
                }
            };
            self.feed(&buf[..n])?;
        }
    }

    fn finish(self) -> Result<(), Failure<E>> {
        let need = self.expected.saturating_mul(4);
        if self.bytes != need {
            return Err(Failure::Data(format!(
                "layer data holds {} bytes, but {} tiles need {need} (truncated or corrupt)",
                self.bytes, self.expected
            )));
        }
        Ok(())
    }
}

fn visit_csv<E>(
    text: &str,
    expected: usize,
    cell: &mut impl FnMut(usize, u32) -> Result<(), E>,
) -> Result<(), Failure<E>> {
    let text = text.trim();
    if text.is_empty() {
        return if expected == 0 {
            Ok(())
        } else {
            Err(Failure::Data(format!(
                "layer data holds no tiles, but the layer has {expected}"
            )))
        };
    }
    let mut count = 0;
    for (i, field) in text.split(',').enumerate() {
        let f = field.trim();
        // Tiled ends each row with a comma, and some writers end the data with one.
        if f.is_empty() && i == expected {
            continue;
        }
        let gid: u32 = f.parse().map_err(|_| {
            Failure::Data(format!(
                "tile {}: {} is not a tile id",
                i + 1,
                crate::input::shown(f)
            ))
        })?;
        if count == expected {
            return Err(Failure::Data(format!(
                "layer data holds more than the layer's {expected} tiles"
            )));
        }
        cell(count, gid).map_err(Failure::Visitor)?;
        count += 1;
    }
    if count != expected {
        return Err(Failure::Data(format!(
            "layer data holds {count} tiles, but the layer has {expected} (truncated?)"
        )));
    }
    Ok(())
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
        assert!(e(decode(Some("csv"), None, "1,\0", 2)).contains("'\\0'"));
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
        assert!(
            e(decode(Some("base64"), Some("zlib"), &packed, 4)).contains("more than the 16 bytes")
        );
        // Split reads (a gid across two reads) decode as one.
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
        let gids: Vec<u8> = (1..=40_000u32).flat_map(u32::to_le_bytes).collect();
        std::io::Write::write_all(&mut z, &gids).unwrap();
        let packed = base64::engine::general_purpose::STANDARD.encode(z.finish().unwrap());
        let back = decode(Some("base64"), Some("zlib"), &packed, 40_000).unwrap();
        assert!(back.iter().copied().eq(1..=40_000));
        assert_eq!(
            decode(Some("json"), None, " [1, 2 ,0] ", 3).unwrap(),
            [1, 2, 0]
        );
    }
}
