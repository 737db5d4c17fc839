//! load → build → write. No geometry here: the core does it.

use crate::args::{is_tiled_path, Args, Format, InputFormatArg, ModeArg};
use anyhow::{bail, Context, Result};
use std::fs;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;
use tilepoly::pieces::{self, ConvexOptions};
use tilepoly::{Connectivity, OutlineOptions, Tracer};
use tilepoly_formats::output::{write_tiled, TiledForm};
use tilepoly_formats::{
    ClassSpec, Document, FsResources, Geometry, InputFormat, MapGeometry, Mode, OutputFormat,
    ReadOptions, Transform,
};

/// Runs the command. Errors carry their context (file, line, cause).
pub fn run(args: &Args) -> Result<()> {
    let started = Instant::now();
    let from_stdin = args.input.as_os_str() == "-";
    let format = match (args.input_format, from_stdin) {
        (Some(f), _) => match f {
            InputFormatArg::Text => InputFormat::Text,
            InputFormatArg::Csv => InputFormat::Csv,
            InputFormatArg::Tmx => InputFormat::Tiled,
            InputFormatArg::Tmj => InputFormat::TiledJson,
            InputFormatArg::Ldtk => InputFormat::Ldtk,
            InputFormatArg::Png => InputFormat::Png,
        },
        (None, true) => InputFormat::Text,
        (None, false) => args
            .input
            .extension()
            .and_then(|e| e.to_str())
            .and_then(InputFormat::from_extension)
            .with_context(|| {
                format!(
                    "{}: cannot tell the format from the extension (known: .txt, .csv, .tmx, .tmj, .ldtk, .png); use --input-format",
                    args.input.display()
                )
            })?,
    };
    let name = if from_stdin {
        "<stdin>".to_string()
    } else {
        args.input.display().to_string()
    };
    if let Some(out) = &args.output {
        if !from_stdin && same_file(&args.input, out) {
            bail!("{}: the output would overwrite the input", out.display());
        }
    }
    let plain = match args.format {
        Some(Format::Json) => Some(OutputFormat::Json),
        Some(Format::Geojson) => Some(OutputFormat::GeoJson),
        Some(Format::Svg) => Some(OutputFormat::Svg),
        Some(Format::Tiled) => None,
        None => match args.output.as_deref() {
            Some(p) if is_tiled_path(p) => None,
            p => Some(
                p.and_then(Path::extension)
                    .and_then(|e| e.to_str())
                    .and_then(OutputFormat::from_extension)
                    .unwrap_or(OutputFormat::Json),
            ),
        },
    };
    // Tiled output is the input map with layers added, in the input's own form.
    let out = match (plain, format) {
        (Some(f), _) => Out::Plain(f),
        (None, InputFormat::Tiled) => Out::Tiled(TiledForm::Tmx),
        (None, InputFormat::TiledJson) => Out::Tiled(TiledForm::Tmj),
        (None, _) => bail!(
            "{name}: Tiled output adds object layers to the input map, so the input must be a Tiled map (.tmx or .tmj), not {format}"
        ),
    };

    let bytes = if from_stdin {
        let mut b = Vec::new();
        io::stdin()
            .read_to_end(&mut b)
            .context("<stdin>: cannot read")?;
        b
    } else {
        fs::read(&args.input).with_context(|| format!("{name}: cannot read"))?
    };
    let classes = if args.class.is_empty() {
        vec![ClassSpec::new(
            "solid",
            args.solid.clone().unwrap_or_default(),
        )]
    } else {
        args.class.clone()
    };
    let options = ReadOptions::default()
        .with_classes(classes)
        .with_layers(args.layer.clone())
        .with_level(args.level.clone())
        .with_max_cells(args.max_cells);
    let loaded = format
        .read(&args.input, &bytes, &mut FsResources, &options)
        .map_err(|e| anyhow::anyhow!("{name}:{}{e}", sep(&e.to_string())))?;
    for w in &loaded.warnings {
        eprintln!("tilepoly: warning: {name}: {w}");
    }
    // Only Tiled output needs the input again.
    let bytes = if matches!(out, Out::Tiled(_)) {
        bytes
    } else {
        Vec::new()
    };

    let connectivity = if args.connectivity == 8 {
        Connectivity::Eight
    } else {
        Connectivity::Four
    };
    let opts = OutlineOptions::default().with_connectivity(connectivity);
    let mut tracer = Tracer::new();
    let traced = Instant::now();
    let maps: Vec<MapGeometry> = loaded
        .maps
        .iter()
        .map(|map| {
            let classes = map
                .classes
                .iter()
                .map(|class| {
                    let grid = &class.grid;
                    let geometry = match args.mode {
                        ModeArg::Outlines => Geometry::Outlines(tracer.outlines(grid, &opts)),
                        ModeArg::Bridged => Geometry::Bridged(tracer.bridged(grid, &opts)),
                        // Every piece mode starts from the outlines.
                        ModeArg::Triangles => Geometry::Pieces(
                            Mode::Triangles,
                            pieces::triangles(&tracer.outlines(grid, &opts)),
                        ),
                        ModeArg::Convex => {
                            let cap = ConvexOptions::default()
                                .with_max_vertices(args.max_vertices.unwrap_or(8))
                                .with_connectivity(connectivity);
                            Geometry::Pieces(
                                Mode::Convex,
                                pieces::convex(grid, &tracer.outlines(grid, &opts), &cap),
                            )
                        }
                        ModeArg::Rects => Geometry::Pieces(
                            Mode::Rects,
                            pieces::rects(grid, &tracer.outlines(grid, &opts)).0,
                        ),
                    };
                    (class.name.clone(), geometry)
                })
                .collect();
            MapGeometry::new(map, classes)
        })
        .collect();
    let trace_time = traced.elapsed();

    let mut transform = Transform::default()
        .with_tile_size(args.tile_size.width, args.tile_size.height)
        .with_origin(args.origin.0, args.origin.1)
        .with_reverse(args.reverse);
    if args.y_up {
        transform = transform.with_y_up(0);
    }
    let doc = Document::of_maps(transform, maps).with_connectivity(connectivity);
    if matches!(out, Out::Tiled(_)) && doc.maps.len() != 1 {
        bail!("{name}: Tiled output holds one map");
    }
    let write = |mut w: &mut dyn Write| -> io::Result<()> {
        match out {
            Out::Tiled(form) => write_tiled(&mut w, &bytes, form, &doc),
            Out::Plain(f) => f.write(&mut w, &doc),
        }
    };
    match &args.output {
        Some(path) if path.as_os_str() != "-" => write_atomically(path, |w| write(w))?,
        _ => {
            let stdout = io::stdout();
            let mut w = BufWriter::with_capacity(1 << 16, stdout.lock());
            write(&mut w)
                .and_then(|()| w.flush())
                .context("<stdout>: cannot write")?;
        }
    }
    if args.stats {
        let stats = doc
            .maps
            .iter()
            .flat_map(|m| &m.classes)
            .map(|(_, g)| g.counts())
            .fold((0, 0, 0), |s, c| (s.0 + c.0, s.1 + c.1, s.2 + c.2));
        let (w, h) = doc
            .maps
            .iter()
            .fold((0, 0), |a, m| (a.0.max(m.width), a.1.max(m.height)));
        eprintln!(
            "tilepoly: {}: {} map{} up to {} × {}, {} class{}, mode {}, connectivity {}: {} {}, {} holes, {} vertices; traced in {:.3} ms, {:.3} ms in all",
            name,
            doc.maps.len(),
            if doc.maps.len() == 1 { "" } else { "s" },
            w,
            h,
            options.classes.len(),
            if options.classes.len() == 1 { "" } else { "es" },
            doc.mode().name(),
            args.connectivity,
            stats.0,
            match doc.mode() {
                Mode::Outlines | Mode::Bridged => "polygons",
                _ => "pieces",
            },
            stats.1,
            stats.2,
            trace_time.as_secs_f64() * 1e3,
            started.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}

/// The output: a format of its own, or the input Tiled map with layers added.
#[derive(Clone, Copy)]
enum Out {
    Plain(OutputFormat),
    Tiled(TiledForm),
}

/// `": "` before a message that does not start with a line:column, else `":"`.
fn sep(message: &str) -> &'static str {
    if message.starts_with(|c: char| c.is_ascii_digit()) {
        ""
    } else {
        " "
    }
}

/// Whether `a` and `b` name the same existing file (through links and `..`).
fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Writes through `write` into a temporary file beside `path`, then renames it
/// into place: a failure leaves `path` as it was and no temporary file behind.
///
/// Only a regular file is replaced that way. A path that names something else
/// (`/dev/null`, a FIFO, a terminal) is written in place, since renaming over
/// it would replace the device with a file; a symbolic link is followed, so
/// the link stays and its target gets the new content.
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<()> {
    let cannot = || format!("{}: cannot write", path.display());
    if let Ok(meta) = fs::metadata(path) {
        if !meta.is_file() && !meta.is_dir() {
            let file = fs::OpenOptions::new()
                .write(true)
                .open(path)
                .with_context(cannot)?;
            let mut w = BufWriter::with_capacity(1 << 16, file);
            return write(&mut w).and_then(|()| w.flush()).with_context(cannot);
        }
    }
    // Through a link to its target, so the link itself survives.
    let resolved;
    let path = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            resolved = fs::canonicalize(path).with_context(cannot)?;
            resolved.as_path()
        }
        _ => path,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .with_context(|| format!("{}: not a file name", path.display()))?;
    if path.is_dir() {
        bail!("{}: is a directory", path.display());
    }
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> io::Result<()> {
        let file = fs::File::create(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 16, file);
        write(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("{}: cannot write", path.display()));
    }
    Ok(())
}
