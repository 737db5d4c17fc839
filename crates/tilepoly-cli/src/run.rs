//! args → load → build → write. No geometry here: the core does it.

use crate::args::{is_tiled_path, Args, Format};
use crate::progress::Progress;
use anyhow::{bail, Context, Result};
use std::fs;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use tilepoly::{BuildOptions, Mode, Tracer};
use tilepoly_formats::output::{write_tiled_moved, Moved, Stream, TiledForm};
use tilepoly_formats::{
    ClassSpec, Document, FsResources, InputFormat, Loaded, MapGeometry, OutputFormat, ReadError,
    ReadOptions, Transform,
};

/// Runs the command. Errors carry their context (file, line, cause).
pub fn run(args: &Args) -> Result<()> {
    let started = Instant::now();
    let progress = Progress::start();
    progress.stage("reading");
    let input = Input::of(args);
    if let Some(out) = &args.output {
        if !input.stdin && same_file(&args.input, out) {
            bail!("{}: the output would overwrite the input", out.display());
        }
    }
    let plain = plain_format(args);
    let bytes = input.bytes(args)?;
    let read_time = started.elapsed();
    let format = input.format(args, &bytes)?;
    let out = output_kind(plain, format, &input.name)?;
    let options = read_options(args);
    let parsing = Instant::now();
    progress.stage("building grids");
    let loaded = format
        .read(&args.input, &bytes, &mut FsResources, &options)
        .map_err(|e| input.error(&e))?;
    let grid_time = parsing.elapsed();
    for n in &loaded.notes {
        progress.eprintln(&format!("tilepoly: note: {}: {n}", input.name));
    }
    for w in &loaded.warnings {
        progress.eprintln(&format!("tilepoly: warning: {}: {w}", input.name));
    }
    if args.strict && !loaded.warnings.is_empty() {
        bail!(
            "{}: {} warning{} with --strict; nothing written",
            input.name,
            loaded.warnings.len(),
            if loaded.warnings.len() == 1 { "" } else { "s" }
        );
    }
    let shaped = loaded
        .maps
        .iter()
        .flat_map(|m| &m.classes)
        .any(|c| c.has_shapes());
    if shaped && (args.edits.is_some() || args.provenance) {
        bail!(
            "{}: {} is not available for maps with tile shapes (--shape) yet: cells are whole tiles there",
            input.name,
            if args.provenance { "--provenance" } else { "--edits" }
        );
    }
    if let Some(script) = &args.edits {
        progress.stage("replaying edits");
        return crate::edits::replay(args, &input.name, script, &loaded);
    }
    // Only Tiled output needs the input again.
    let original = if matches!(out, Out::Tiled(_)) {
        bytes
    } else {
        Vec::new()
    };
    let places = places(args, &loaded);
    check_finite(&places)?;
    let (summary, times) = match out {
        Out::Tiled(form) => {
            if places.maps.len() != 1 {
                bail!("{}: Tiled output holds one map", input.name);
            }
            let traced = Instant::now();
            let doc = build(args, &loaded, places, &progress);
            let trace = traced.elapsed();
            let writing = Instant::now();
            progress.stage("writing");
            write_tiled(args, form, &original, &doc)?;
            (Summary::of(&doc), (trace, writing.elapsed()))
        }
        Out::Plain(format) => stream(args, format, &loaded, &places, &progress)?,
    };
    if args.stats {
        let times = Times {
            read: read_time,
            grids: grid_time,
            trace: times.0,
            write: times.1,
            all: started.elapsed(),
        };
        print_stats(args, &input.name, &options, &summary, &times);
    }
    Ok(())
}

/// The most read from a map that is not a regular file (standard input, a FIFO, a device).
const MAX_STREAM_BYTES: u64 = 1 << 30;

fn is_regular(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| m.is_file())
}

/// Where the map comes from: a file or standard input, and its name in messages.
struct Input {
    stdin: bool,
    name: String,
}

impl Input {
    fn of(args: &Args) -> Input {
        let stdin = args.input.as_os_str() == "-";
        let name = if stdin {
            "<stdin>".to_string()
        } else {
            args.input.display().to_string()
        };
        Input { stdin, name }
    }

    /// The map's bytes. A file that is not a regular one (standard input, a
    /// FIFO, `/dev/zero`) is read up to [`MAX_STREAM_BYTES`].
    fn bytes(&self, args: &Args) -> Result<Vec<u8>> {
        let cannot = || format!("{}: cannot read", self.name);
        let mut b = Vec::new();
        if self.stdin {
            io::stdin()
                .take(MAX_STREAM_BYTES + 1)
                .read_to_end(&mut b)
                .with_context(cannot)?;
        } else {
            let file = fs::File::open(&args.input).with_context(cannot)?;
            let meta = file.metadata().with_context(cannot)?;
            if meta.is_dir() {
                bail!("{}: is a directory, not a map", self.name);
            }
            let limit = if meta.is_file() {
                u64::MAX
            } else {
                MAX_STREAM_BYTES + 1
            };
            file.take(limit).read_to_end(&mut b).with_context(cannot)?;
        }
        if b.len() as u64 > MAX_STREAM_BYTES && (self.stdin || !is_regular(&args.input)) {
            bail!(
                "{}: gives more than {MAX_STREAM_BYTES} bytes (not a regular file; tilepoly stops there)",
                self.name
            );
        }
        Ok(b)
    }

    /// `--input-format`, else a text grid on standard input, else the file's
    /// extension (and, for `.json`, its content).
    fn format(&self, args: &Args, bytes: &[u8]) -> Result<InputFormat> {
        match (args.input_format, self.stdin) {
            (Some(f), _) => Ok(f.format()),
            (None, true) => Ok(InputFormat::Text),
            (None, false) => InputFormat::detect(&args.input, bytes).map_err(|e| self.error(&e)),
        }
    }

    /// A reader's error, prefixed with the file's name (`map.csv:2:3: …` or `map.tmx: …`).
    fn error(&self, e: &ReadError) -> anyhow::Error {
        match e.position() {
            Some(_) => anyhow::anyhow!("{}:{e}", self.name),
            None => anyhow::anyhow!("{}: {e}", self.name),
        }
    }
}

/// The output: a format of its own, or the input Tiled map with layers added.
#[derive(Clone, Copy)]
enum Out {
    Plain(OutputFormat),
    Tiled(TiledForm),
}

/// `--format`, else the output's extension, else JSON; `None` for Tiled output.
fn plain_format(args: &Args) -> Option<OutputFormat> {
    match args.format {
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
    }
}

/// Tiled output is the input map with layers added, in the input's own form.
fn output_kind(plain: Option<OutputFormat>, format: InputFormat, name: &str) -> Result<Out> {
    Ok(match (plain, format) {
        (Some(f), _) => Out::Plain(f),
        (None, InputFormat::Tiled) => Out::Tiled(TiledForm::Tmx),
        (None, InputFormat::TiledJson) => Out::Tiled(TiledForm::Tmj),
        (None, _) => bail!(
            "{name}: Tiled output adds object layers to the input map, so the input must be a Tiled map (.tmx or .tmj), not {format}"
        ),
    })
}

/// `--solid` or `--class`, `--layer`, `--level`, `--max-cells`.
fn read_options(args: &Args) -> ReadOptions {
    let classes = if args.class.is_empty() {
        vec![ClassSpec::new(
            "solid",
            args.solid.clone().unwrap_or_default(),
        )]
    } else {
        args.class.clone()
    };
    ReadOptions::default()
        .with_classes(classes)
        .with_layers(args.layer.iter().cloned())
        .with_level(args.level.clone())
        .with_max_cells(args.max_cells)
        .with_shapes(args.shape.iter().copied())
        .with_max_deviation(args.max_deviation)
        .with_objects(args.objects.iter().cloned())
}

/// The build options the arguments ask for.
fn build_options(args: &Args) -> BuildOptions {
    BuildOptions::default()
        .with_mode(args.mode.mode())
        .with_connectivity(args.connectivity())
        .with_max_vertices(args.max_vertices.unwrap_or(8))
}

/// Every map's place and size, without geometry, in the world transform.
fn places(args: &Args, loaded: &Loaded) -> Document {
    let maps = loaded
        .maps
        .iter()
        .map(|map| MapGeometry::new(map, Vec::new()))
        .collect();
    let mut doc = Document::of_maps(world_transform(args), maps);
    if args.place_levels {
        doc = doc.with_placed_levels();
    }
    if args.provenance {
        doc = doc.with_provenance();
    }
    doc
}

/// Each class of each map in turn, with its map's index; the progress bar
/// says which class of how many.
fn each_class<'a>(
    loaded: &'a Loaded,
    options: &BuildOptions,
    progress: &'a Progress,
) -> impl Iterator<Item = (usize, &'a tilepoly_formats::Class)> + 'a {
    let total: usize = loaded.maps.iter().map(|m| m.classes.len()).sum();
    let mode = options.mode.name();
    loaded
        .maps
        .iter()
        .enumerate()
        .flat_map(|(m, map)| map.classes.iter().map(move |c| (m, c)))
        .enumerate()
        .map(move |(done, (m, class))| {
            progress.stage(format!("{mode} {} ({}/{total})", class.name, done + 1));
            (m, class)
        })
}

/// A class's geometry built whole: a class with tile shapes.
fn build_shaped(
    tracer: &mut Tracer,
    class: &tilepoly_formats::Class,
    options: &BuildOptions,
) -> tilepoly::Geometry {
    // The reader checked the size a shaped map may have.
    let shaped = class.to_shaped().expect("a shaped map of a readable size");
    tracer.build_shaped(&shaped, options)
}

/// Every class of every map, built whole in the chosen mode, in `places`.
fn build(args: &Args, loaded: &Loaded, mut places: Document, progress: &Progress) -> Document {
    let options = build_options(args);
    let mut tracer = Tracer::new().with_threads(args.threads);
    for (m, class) in each_class(loaded, &options, progress) {
        let geometry = if class.has_shapes() {
            build_shaped(&mut tracer, class, &options)
        } else {
            tracer.build(&class.grid, &options)
        };
        places.maps[m].classes.push((class.name.clone(), geometry));
    }
    places
}

/// Builds every class and writes it as it comes, in parts where the tracer
/// gives them ([`Tracer::build_in_parts`]): a large map's geometry is not
/// held whole. Returns the counts and the times traced and written.
fn stream(
    args: &Args,
    format: OutputFormat,
    loaded: &Loaded,
    places: &Document,
    progress: &Progress,
) -> Result<(Summary, (Duration, Duration))> {
    let options = build_options(args);
    let mut tracer = Tracer::new().with_threads(args.threads);
    let mut summary = Summary::of(places);
    // The head says what a document says without geometry, where there is none.
    let none = loaded.maps.iter().all(|m| m.classes.is_empty());
    let (mode, conn) = if none {
        (Mode::Outlines, tilepoly::Connectivity::Four)
    } else {
        (options.mode, options.connectivity)
    };
    summary.mode = mode;
    let started = Instant::now();
    // Time in the tracer: each build, less the parts' writing inside it.
    let mut traced = Duration::ZERO;
    let write = |w: &mut dyn Write| -> io::Result<()> {
        let mut s = Stream::new(format, w, places, mode, conn)?;
        for (m, class) in each_class(loaded, &options, progress) {
            let at = Instant::now();
            let shaped = class
                .has_shapes()
                .then(|| build_shaped(&mut tracer, class, &options));
            traced += at.elapsed();
            s.class(m, &class.name, shaped.as_ref().map_or(1, |g| g.unit()))?;
            let mut writing = Duration::ZERO;
            let mut part = |g: &tilepoly::Geometry| {
                summary.add(g);
                let at = Instant::now();
                let r = s.part(g);
                writing += at.elapsed();
                r
            };
            match &shaped {
                Some(g) => part(g)?,
                None => {
                    let at = Instant::now();
                    tracer.build_in_parts(&class.grid, &options, &mut part)?;
                    traced += at.elapsed().saturating_sub(writing);
                }
            }
        }
        s.finish()?;
        Ok(())
    };
    write_output(args, write)?;
    let all = started.elapsed();
    Ok((summary, (traced, all.saturating_sub(traced))))
}

/// `--tile-size`, `--origin`, `--y-up`, `--reverse` as a transform (without a map's extent).
pub(crate) fn world_transform(args: &Args) -> Transform {
    let transform = Transform::default()
        .with_tile_size(args.tile_size.width, args.tile_size.height)
        .with_origin(args.origin.0, args.origin.1)
        .with_reverse(args.reverse);
    if args.y_up {
        transform.with_y_up()
    } else {
        transform
    }
}

/// A usage error found after reading the map (exit status 2, as clap's).
#[derive(Debug)]
pub struct Usage(pub String);

impl std::fmt::Display for Usage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Usage {}

/// Refuses a tile size and origin that put some map's corners at infinite
/// (or NaN) world coordinates: nothing would be written but `inf`.
fn check_finite(doc: &Document) -> Result<()> {
    for map in &doc.maps {
        check_corners(
            &doc.transform_for(map),
            &doc.transform,
            map.width,
            map.height,
        )?;
    }
    Ok(())
}

/// Refuses a transform `t` that puts a corner of a `width × height` map at
/// an infinite (or NaN) world coordinate: a usage error (exit status 2)
/// quoting the options as `asked` holds them.
pub(crate) fn check_corners(
    t: &Transform,
    asked: &Transform,
    width: u32,
    height: u32,
) -> Result<()> {
    let (w, h) = (width as i32, height as i32);
    let corners =
        [(0, 0), (w, 0), (0, h), (w, h)].map(|(x, y)| t.apply(tilepoly::Point::new(x, y)));
    if corners.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Usage(format!(
            "--tile-size {} × {} and --origin {},{} put the map's world coordinates out of range (not finite)",
            asked.tile_width, asked.tile_height, asked.origin_x, asked.origin_y
        ))
        .into());
    }
    Ok(())
}

/// Writes the Tiled map with the document's layers to `-o` (atomically) or standard output.
fn write_tiled(args: &Args, form: TiledForm, original: &[u8], doc: &Document) -> Result<()> {
    // A written-back map in another folder keeps reaching its tilesets.
    let moved = match &args.output {
        Some(o) if o.as_os_str() != "-" && args.input.as_os_str() != "-" => {
            Moved::new(&args.input, o)
        }
        _ => Moved::default(),
    };
    write_output(args, |mut w: &mut dyn Write| {
        write_tiled_moved(&mut w, original, form, doc, &moved)
    })
}

/// Runs `write` on `-o` (atomically: a temporary file renamed into place)
/// or on standard output.
pub(crate) fn write_output(
    args: &Args,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<()> {
    match &args.output {
        Some(path) if path.as_os_str() != "-" => write_atomically(path, write),
        _ => {
            let stdout = io::stdout();
            let mut w = BufWriter::with_capacity(1 << 16, stdout.lock());
            write(&mut w)
                .and_then(|()| w.flush())
                .context("<stdout>: cannot write")
        }
    }
}

/// `--stats`: one line on standard error.
/// Where a run's time went (`--stats`).
struct Times {
    /// Reading the input's bytes.
    read: Duration,
    /// Parsing them into grids (referenced files included).
    grids: Duration,
    /// Tracing every class in the mode.
    trace: Duration,
    /// Writing the output.
    write: Duration,
    /// The whole run.
    all: Duration,
}

/// What `--stats` counts: the maps (how many, the largest size), the
/// mode, and the shapes, holes and vertices of every class.
struct Summary {
    maps: usize,
    size: (u32, u32),
    mode: Mode,
    counts: (usize, usize, usize),
}

impl Summary {
    /// The maps of `doc` and the geometry it holds.
    fn of(doc: &Document) -> Summary {
        let mut s = Summary {
            maps: doc.maps.len(),
            size: doc
                .maps
                .iter()
                .fold((0, 0), |a, m| (a.0.max(m.width), a.1.max(m.height))),
            mode: doc.mode(),
            counts: (0, 0, 0),
        };
        for (_, g) in doc.maps.iter().flat_map(|m| &m.classes) {
            s.add(g);
        }
        s
    }

    fn add(&mut self, g: &tilepoly::Geometry) {
        let c = g.counts();
        self.counts = (
            self.counts.0 + c.0,
            self.counts.1 + c.1,
            self.counts.2 + c.2,
        );
    }
}

fn print_stats(args: &Args, name: &str, options: &ReadOptions, s: &Summary, t: &Times) {
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let plural = |n: usize, one: &'static str, many: &'static str| if n == 1 { one } else { many };
    let mode = s.mode;
    eprintln!(
        "tilepoly: {}: {} map{} up to {} × {}, {} class{}, mode {}, connectivity {}: {} {}, {} holes, {} vertices; read {:.3} ms, grids {:.3} ms, traced {:.3} ms, written {:.3} ms, {:.3} ms in all",
        name,
        s.maps,
        plural(s.maps, "", "s"),
        s.size.0,
        s.size.1,
        options.classes.len(),
        plural(options.classes.len(), "", "es"),
        mode.name(),
        args.connectivity,
        s.counts.0,
        if mode.is_pieces() { "pieces" } else { "polygons" },
        s.counts.1,
        s.counts.2,
        ms(t.read),
        ms(t.grids),
        ms(t.trace),
        ms(t.write),
        ms(t.all)
    );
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
pub(crate) fn write_atomically(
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
    remove_stale(&dir, file_name);
    let tmp = dir.join(temp_name(file_name, std::process::id()));
    let old_mode = fs::metadata(path).ok().map(|m| m.permissions());
    interrupt::arm(&tmp);
    // The geometry is made as it is written: a panic on the way (a bug)
    // unwinds through here, and the temporary file goes with it.
    let guard = RemoveOnDrop(&tmp);
    let result = (|| -> io::Result<()> {
        let file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        if let Some(mode) = old_mode {
            file.set_permissions(mode)?;
        }
        let mut w = BufWriter::with_capacity(1 << 16, file);
        write(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_ok() {
        // Renamed into place: nothing left to remove.
        std::mem::forget(guard);
    } else {
        drop(guard);
    }
    interrupt::disarm();
    result.with_context(|| format!("{}: cannot write", path.display()))
}

/// Removes a temporary file when dropped (forget it to keep the file).
struct RemoveOnDrop<'a>(&'a Path);

impl Drop for RemoveOnDrop<'_> {
    fn drop(&mut self) {
        let _ = fs::remove_file(self.0);
    }
}

/// The temporary file for output `name` of process `pid`: short whatever
/// the name's length (a 255-byte name still has room), and tied to the
/// name by a hash so a later run can find and remove its own leftovers.
fn temp_name(name: &std::ffi::OsStr, pid: u32) -> String {
    format!(
        ".tilepoly-{:016x}.{pid}.tmp",
        fnv1a(name.as_encoded_bytes())
    )
}

/// FNV-1a, 64 bits: the same name gives the same hash on every run.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Removes the temporary files a killed run (SIGKILL, a power cut) left for
/// output `name` in `dir`: those of processes that no longer exist.
fn remove_stale(dir: &Path, name: &std::ffi::OsStr) {
    let prefix = format!(".tilepoly-{:016x}.", fnv1a(name.as_encoded_bytes()));
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    // Without /proc there is no telling whether a process lives: keep them.
    if !Path::new("/proc/self").exists() {
        return;
    }
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(pid) = file
            .to_str()
            .and_then(|f| f.strip_prefix(&prefix))
            .and_then(|f| f.strip_suffix(".tmp"))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// SIGINT, SIGTERM or SIGHUP while a temporary file is being written:
/// remove it, then exit 130 (as an interrupted shell command).
mod interrupt {
    use std::path::{Path, PathBuf};
    use std::sync::{Mutex, Once};

    static TEMP: Mutex<Option<PathBuf>> = Mutex::new(None);
    static HANDLER: Once = Once::new();

    pub fn arm(tmp: &Path) {
        *TEMP.lock().unwrap_or_else(|e| e.into_inner()) = Some(tmp.to_path_buf());
        HANDLER.call_once(|| {
            // Without a handler (another one is set) a signal kills as before.
            let _ = ctrlc::set_handler(|| {
                if let Some(tmp) = TEMP.lock().unwrap_or_else(|e| e.into_inner()).take() {
                    let _ = std::fs::remove_file(tmp);
                }
                std::process::exit(130);
            });
        });
    }

    pub fn disarm() {
        *TEMP.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }
}
