//! Tile maps as Bevy assets: `.tmx`, `.tmj`, `.ldtk` (and tilepoly's text,
//! CSV and PNG inputs) through `tilepoly-formats`, with the files a map
//! refers to (tilesets, templates, levels) read through the asset server.

use super::TileColliders;
use bevy::asset::{io::Reader, AssetLoader, LoadContext};
use bevy::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use tilepoly_formats::{InputFormat, Loaded, ReadError, ReadOptions, Resources};

/// A loaded map file: every map (one, or one per LDtk level) with its
/// classes, and the reader's warnings.
#[derive(Asset, TypePath, Debug)]
pub struct TileMapAsset {
    /// What `tilepoly-formats` read.
    pub loaded: Loaded,
}

/// Put on an entity: once the asset has loaded, the plugin inserts the
/// [`TileColliders`] of its map `level` (an LDtk level's identifier; the
/// first map when `None`), in the map's pixels.
#[derive(Component, Clone, Debug)]
pub struct TileMapHandle {
    /// The map file.
    pub handle: Handle<TileMapAsset>,
    /// Which map of the file.
    pub level: Option<String>,
}

/// Reads tile maps with the default [`ReadOptions`] (layers named like
/// collision, any non-empty tile solid).
#[derive(Default, TypePath)]
pub struct TileMapLoader;

/// Why a map asset could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum TileMapLoadError {
    /// Reading the asset's bytes failed.
    #[error("cannot read the map: {0}")]
    Io(#[from] std::io::Error),
    /// A file the map refers to could not be read through the asset server.
    #[error("cannot read {path}, which the map refers to: {message}")]
    Referenced {
        /// The file, relative to the assets folder.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The map itself is not valid.
    #[error("{0}")]
    Read(#[from] ReadError),
}

/// Files already read for the map; the first one asked for that is not is
/// recorded, so the loader can fetch it through the asset server and retry.
struct Fetched<'a> {
    files: &'a HashMap<PathBuf, Vec<u8>>,
    missing: Option<PathBuf>,
}

impl Resources for Fetched<'_> {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        match self.files.get(path) {
            Some(bytes) => Ok(bytes.clone()),
            None => {
                self.missing.get_or_insert_with(|| path.to_path_buf());
                Err(std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "not fetched yet",
                ))
            }
        }
    }
}

/// At most this many referenced files per map.
const MAX_REFERENCED: usize = 256;

impl AssetLoader for TileMapLoader {
    type Asset = TileMapAsset;
    type Settings = ();
    type Error = TileMapLoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<TileMapAsset, TileMapLoadError> {
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).await?;
        let path = load_context.path().path().to_path_buf();
        let format = InputFormat::detect(&path, &bytes)?;
        let options = ReadOptions::default();
        let mut files = HashMap::new();
        // Read; when the map asks for a file not fetched yet, fetch it and read again.
        for _ in 0..=MAX_REFERENCED {
            let mut fetched = Fetched {
                files: &files,
                missing: None,
            };
            let result = format.read(&path, &bytes, &mut fetched, &options);
            match (result, fetched.missing) {
                (Ok(loaded), _) => return Ok(TileMapAsset { loaded }),
                (Err(_), Some(missing)) => {
                    let content = load_context
                        .read_asset_bytes(missing.clone())
                        .await
                        .map_err(|e| TileMapLoadError::Referenced {
                            path: missing.clone(),
                            message: e.to_string(),
                        })?;
                    files.insert(missing, content);
                }
                (Err(e), None) => return Err(e.into()),
            }
        }
        Err(TileMapLoadError::Referenced {
            path,
            message: format!("refers to more than {MAX_REFERENCED} files"),
        })
    }

    fn extensions(&self) -> &[&str] {
        &["tmx", "tmj", "ldtk"]
    }
}

/// Turns each loaded [`TileMapHandle`] into its map's [`TileColliders`].
fn insert_loaded(
    mut commands: Commands,
    assets: Res<Assets<TileMapAsset>>,
    pending: Query<(Entity, &TileMapHandle), Without<TileColliders>>,
) {
    for (entity, wanted) in &pending {
        let Some(asset) = assets.get(&wanted.handle) else {
            continue;
        };
        let map = match &wanted.level {
            Some(name) => asset.loaded.map(name),
            None => asset.loaded.maps.first(),
        };
        match map {
            Some(map) => {
                commands.entity(entity).insert(TileColliders::from_map(map));
            }
            None => {
                bevy::log::warn!("tilepoly: no map {:?} in the asset", wanted.level);
                commands.entity(entity).remove::<TileMapHandle>();
            }
        }
    }
}

pub(super) fn register(app: &mut App) {
    // The loader needs the asset server (AssetPlugin); without it, maps come as grids only.
    if app.is_plugin_added::<AssetPlugin>() {
        app.init_asset::<TileMapAsset>()
            .register_asset_loader(TileMapLoader)
            .add_systems(PreUpdate, insert_loaded);
    }
}
