//! Where readers find the files a map refers to.

use std::collections::HashMap;
use std::io;
use std::path::{Component, Path, PathBuf};

/// Where readers find the files a map refers to (Tiled's external
/// tilesets and templates, LDtk's external levels). Paths come joined to the
/// map's folder; paths outside it are allowed, as Tiled allows them.
pub trait Resources {
    /// The bytes of `path`.
    ///
    /// # Errors
    ///
    /// Why it cannot be read.
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>>;
}

/// Reads resources from the file system: regular files only (a tileset
/// `source="/dev/zero"` is refused, not read forever), of at most
/// [`MAX_RESOURCE_BYTES`].
#[derive(Clone, Copy, Debug, Default)]
pub struct FsResources;

/// The largest file a map may refer to (a tileset, template or LDtk level): 256 MiB.
pub const MAX_RESOURCE_BYTES: u64 = 256 << 20;

impl Resources for FsResources {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        read_regular(path, MAX_RESOURCE_BYTES)
    }
}

/// The bytes of the regular file at `path` (links followed), if it holds at most `limit`.
pub(crate) fn read_regular(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            if meta.is_dir() {
                "is a directory, not a file"
            } else {
                "is not a regular file (a device, FIFO or socket)"
            },
        ));
    }
    if meta.len() > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "is {} bytes, more than the {limit} tilepoly reads",
                meta.len()
            ),
        ));
    }
    let mut out = Vec::with_capacity(meta.len() as usize);
    // The file may grow while it is read: stop just past the limit.
    io::Read::read_to_end(&mut io::Read::take(file, limit.saturating_add(1)), &mut out)?;
    if out.len() as u64 > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("grew past the {limit} bytes tilepoly reads"),
        ));
    }
    Ok(out)
}

/// No resources: every lookup fails with "not found".
#[derive(Clone, Copy, Debug, Default)]
pub struct NoResources;

impl Resources for NoResources {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        Err(io::Error::new(
            io::ErrorKind::NotFound,
            format!("{}: no such resource", path.display()),
        ))
    }
}

/// In-memory resources (tests, fuzzers): paths are compared after removing
/// `.` and resolving `..` lexically.
impl Resources for HashMap<PathBuf, Vec<u8>> {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        let want = normalize(path);
        self.iter()
            .find(|(k, _)| normalize(k) == want)
            .map(|(_, v)| v.clone())
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file"))
    }
}

/// `path` with `.` removed and `..` applied lexically.
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            c => out.push(c),
        }
    }
    out
}
