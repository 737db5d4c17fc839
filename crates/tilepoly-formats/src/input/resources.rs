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

/// Reads resources from the file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct FsResources;

impl Resources for FsResources {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }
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
