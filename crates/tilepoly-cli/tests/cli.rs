//! The real binary: outputs, error messages and exit codes (docs/cli.md).

mod common;

use common::{path, run, scratch, stderr};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tilepoly"))
}

fn testdata(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata")
        .join(rel)
}

fn golden(name: &str) -> String {
    std::fs::read_to_string(testdata(&format!("golden/{name}"))).unwrap()
}

#[track_caller]
fn fails_with(o: &Output, code: i32, message: &str) {
    assert_eq!(o.status.code(), Some(code), "stderr: {}", stderr(o));
    assert!(
        stderr(o).contains(message),
        "expected {message:?} in {:?}",
        stderr(o)
    );
    assert!(o.stdout.is_empty(), "nothing on stdout after an error");
}

#[test]
fn writes_the_same_json_as_the_library() {
    let cave = testdata("golden/cave.txt");
    let o = run(&[cave.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        golden("cave.txt.outlines.json")
    );
    let o = run(&[cave.to_str().unwrap(), "--mode", "bridged"]);
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        golden("cave.txt.bridged.json")
    );
    let o = run(&[cave.to_str().unwrap(), "--connectivity", "8"]);
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        golden("cave.txt.outlines8.json")
    );
    let pinches = testdata("golden/pinches.txt");
    let o = run(&[
        pinches.to_str().unwrap(),
        "--tile-size",
        "16",
        "--origin",
        "8,-4",
        "--y-up",
    ]);
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        golden("pinches.txt.yup16.json")
    );
}

#[test]
fn reads_standard_input_and_csv() {
    let mut child = bin()
        .arg("-")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(child.stdin.as_mut().unwrap(), b"##\n#.\n").unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(String::from_utf8(o.stdout)
        .unwrap()
        .contains(r#""outer":[[0,0],[2,0],[2,1],[1,1],[1,2],[0,2]]"#));
    let csv = testdata("golden/values.csv");
    let o = run(&[csv.to_str().unwrap(), "--solid", "1,3"]);
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        golden("values.csv.outlines.json")
    );
    let o = run(&[
        testdata("golden/cave.txt").to_str().unwrap(),
        "--input-format",
        "csv",
    ]);
    fails_with(
        &o,
        1,
        "cave.txt:1:1: '######################.....#############…' is not an integer",
    );
}

#[test]
fn picks_the_format_from_the_extension_and_writes_atomically() {
    let dir = scratch();
    let cave = testdata("golden/cave.txt");
    for (name, expected) in [
        ("out.geojson", golden("cave.txt.geojson")),
        ("out.svg", golden("cave.txt.svg")),
        ("out.json", golden("cave.txt.outlines.json")),
        ("out.data", golden("cave.txt.outlines.json")),
    ] {
        let out = dir.join(name);
        let o = run(&[cave.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert!(o.status.success() && o.stdout.is_empty(), "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&out).unwrap(), expected, "{name}");
    }
    let out = dir.join("forced.svg");
    run(&[
        cave.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--format",
        "geojson",
    ]);
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        golden("cave.txt.geojson")
    );
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 5, "no temporary files left: {names:?}");
}

#[test]
fn stats_go_to_standard_error() {
    let o = run(&[testdata("golden/nested.txt").to_str().unwrap(), "--stats"]);
    assert!(o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("9 × 9")
            && e.contains("3 polygons, 2 holes, 20 vertices")
            && ["read ", "grids ", "traced ", "written ", "in all"]
                .iter()
                .all(|part| e.contains(part)),
        "{e}"
    );
}

#[test]
fn bad_input_exits_1_naming_file_and_place() {
    let dir = scratch();
    let write = |name: &str, body: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p.to_str().unwrap().to_string()
    };
    let bad = write("bad.txt", b"##\n#x\n");
    fails_with(
        &run(&[&bad]),
        1,
        &format!("{bad}:2:2: unexpected character 'x'"),
    );
    let ragged = write("ragged.txt", b"###\n##\n");
    fails_with(
        &run(&[&ragged]),
        1,
        &format!("{ragged}:2:3: row has 2 cells, but the first row has 3"),
    );
    let csv = write("bad.csv", b"1,0\n0,?\n");
    fails_with(
        &run(&[&csv]),
        1,
        &format!("{csv}:2:3: '?' is not an integer"),
    );
    let ragged_csv = write("ragged.csv", b"1,0\n0\n");
    fails_with(
        &run(&[&ragged_csv]),
        1,
        &format!("{ragged_csv}:2:2: row has 1 cells"),
    );
    let missing = dir.join("missing.txt");
    fails_with(
        &run(&[missing.to_str().unwrap()]),
        1,
        "missing.txt: cannot read: No such file",
    );
    let folder = dir.join("folder.txt");
    std::fs::create_dir(&folder).unwrap();
    fails_with(
        &run(&[folder.to_str().unwrap()]),
        1,
        "folder.txt: is a directory",
    );
    let unknown = write("map.bmp", b"##");
    fails_with(
        &run(&[&unknown]),
        1,
        "map.bmp: cannot tell the format from the extension",
    );
    let big = write("big.txt", b"####\n####\n");
    fails_with(
        &run(&[&big, "--max-cells", "7"]),
        1,
        "big.txt: the map is 4 × 2 cells, more than the limit of 7",
    );
    fails_with(
        &run(&[&big, "-o", &big]),
        1,
        "the output would overwrite the input",
    );
    assert_eq!(std::fs::read(&big).unwrap(), b"####\n####\n");
    let out_dir = dir.join("outdir");
    std::fs::create_dir(&out_dir).unwrap();
    fails_with(
        &run(&[&big, "-o", out_dir.to_str().unwrap()]),
        1,
        "outdir: is a directory",
    );
}

#[test]
fn a_failure_leaves_the_output_untouched() {
    let dir = scratch();
    let out = dir.join("level.json");
    std::fs::write(&out, "previous").unwrap();
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "#?").unwrap();
    let o = run(&[bad.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous");
    // Unwritable destination (a good map, so the write is reached): the
    // temporary file cannot be made, nothing is left.
    let good = testdata("golden/cave.txt");
    let o = run(&[
        good.to_str().unwrap(),
        "-o",
        dir.join("no/such/dir/x.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
}

#[test]
fn usage_errors_exit_2() {
    let cave = testdata("golden/cave.txt");
    let cave = cave.to_str().unwrap();
    for (args, message) in [
        (vec![cave, "--connectivity", "5"], "'5' is not 4 or 8"),
        (
            vec![cave, "--mode", "wedges"],
            "invalid value 'wedges' for '--mode <MODE>'",
        ),
        (
            vec![cave, "--mode", "convex", "--max-vertices", "2"],
            "invalid value '2' for '--max-vertices <N>': 2 is below 3",
        ),
        (
            vec![cave, "--mode", "convex", "--max-vertices", "eight"],
            "invalid value 'eight' for '--max-vertices <N>': 'eight' is not a number",
        ),
        (
            vec![cave, "--mode", "rects", "--max-vertices", "6"],
            "--max-vertices applies to --mode convex only, not --mode rects",
        ),
        (
            vec![cave, "--tile-size", "0"],
            "'0' is not a positive number",
        ),
        (
            vec![cave, "--tile-size", "16xabc"],
            "'abc' is not a positive number",
        ),
        (vec![cave, "--origin", "1"], "'1' is not X,Y"),
        (vec![cave, "--solid", "1,x"], "'x' is not an integer"),
        (vec![cave, "--format", "png"], "invalid value 'png'"),
        (vec![cave, "--bogus"], "unexpected argument '--bogus'"),
        (vec![], "the following required arguments were not provided"),
    ] {
        fails_with(&run(&args), 2, message);
    }
    let help = run(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&help.stdout).contains("--connectivity"));
}

#[test]
fn a_closed_pipe_is_not_a_failure() {
    let dir = scratch();
    let map = dir.join("noise.txt");
    let grid = testkit::noise(300, 300, 0.5, 1);
    std::fs::write(&map, testkit::picture(&grid)).unwrap();
    let mut child = bin()
        .arg(&map)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child
        .stdout
        .as_mut()
        .unwrap()
        .read_exact(&mut first)
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty());
}

#[test]
fn special_and_linked_outputs_are_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let cave = testdata("golden/cave.txt");
    // A device: written to, never replaced by a file (a rename over
    // /dev/null would turn it into a regular file for every process).
    let o = run(&[cave.to_str().unwrap(), "-o", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta = std::fs::metadata("/dev/null").unwrap();
    assert!(
        meta.file_type().is_char_device(),
        "/dev/null is still a device"
    );
    // A symbolic link: its target gets the output, the link stays.
    let dir = scratch();
    let target = dir.join("real.json");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = run(&[cave.to_str().unwrap(), "-o", link.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        golden("cave.txt.outlines.json")
    );
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "no temporary file left: {names:?}");
}

/// The progress line: never drawn when standard error is not a terminal; on
/// a terminal (a pseudo-terminal from util-linux `script`, where present),
/// drawn once the run has taken `TILEPOLY_PROGRESS_AFTER_MS`, naming the
/// stage, and cleared at the end, the output unchanged.
#[test]
fn progress_only_on_a_terminal() {
    let map = testdata("bench/platformer_4096.png");
    let dir = scratch();
    let (piped, shown) = (dir.join("piped.json"), dir.join("shown.json"));
    let o = bin()
        .env("TILEPOLY_PROGRESS_AFTER_MS", "0")
        .args([map.to_str().unwrap(), "--solid", "color:#000000", "-o"])
        .arg(&piped)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "a pipe gets no progress");
    let script = Path::new("/usr/bin/script");
    if !script.exists() {
        eprintln!("no /usr/bin/script: the terminal half is skipped");
        return;
    }
    let cmd = format!(
        "{} {} --solid color:#000000 -o {}",
        env!("CARGO_BIN_EXE_tilepoly"),
        map.display(),
        shown.display()
    );
    let o = Command::new(script)
        .env("TILEPOLY_PROGRESS_AFTER_MS", "0")
        .args(["-qec", &cmd, "/dev/null"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let seen = String::from_utf8_lossy(&o.stdout);
    assert!(seen.contains("tilepoly: "), "{seen:?}");
    assert!(
        seen.contains("outlines solid (1/1)") || seen.contains("writing"),
        "{seen:?}"
    );
    // Cleared: the last thing drawn erases the line.
    assert!(
        seen.trim_end_matches(['\r', '\n']).ends_with("\x1b[2K"),
        "{seen:?}"
    );
    assert_eq!(
        std::fs::read(&piped).unwrap(),
        std::fs::read(&shown).unwrap()
    );
}

/// `--threads`: the same bytes on one thread, two and every core, on maps
/// large enough to be traced in bands (caves in both connectivities, noise;
/// checker is traced on one thread whatever N, see docs/cli.md). The
/// library's own tests compare bands with one thread on many small grids.
#[test]
fn threads_give_the_same_bytes() {
    for (map, conn) in [("caves", "4"), ("caves", "8"), ("noise", "4")] {
        let path = testdata(&format!("bench/{map}_4096.png"));
        {
            let outs: Vec<Vec<u8>> = ["1", "2", "0"]
                .iter()
                .map(|n| {
                    let o = bin()
                        .arg(&path)
                        .args([
                            "--solid",
                            "color:#000000",
                            "--connectivity",
                            conn,
                            "--threads",
                            n,
                        ])
                        .output()
                        .unwrap();
                    assert!(o.status.success(), "{}", stderr(&o));
                    o.stdout
                })
                .collect();
            assert!(outs[0].len() > 1000);
            assert!(
                outs[1] == outs[0] && outs[2] == outs[0],
                "{map}, connectivity {conn}"
            );
        }
    }
}

#[test]
fn a_large_map_in_strips_is_written_as_it_is_traced() {
    // Squares on every other cell of every other row, 2048 × 2050: 4.2 M
    // nodes with a cut between every two rows, so the tracer hands the
    // writer its outlines in parts (strips); the output is still one
    // document, every square in canonical order.
    let (w, h) = (2048, 2050);
    let mut text = Vec::with_capacity((w + 1) * h);
    for y in 0..h {
        for x in 0..w {
            text.push(if x % 2 == 0 && y % 2 == 0 { b'#' } else { b'.' });
        }
        text.push(b'\n');
    }
    let dir = scratch();
    let input = dir.join("squares.txt");
    std::fs::write(&input, &text).unwrap();
    let mut expected = format!(
        "{{\"format\":\"tilepoly\",\"version\":2,\"mode\":\"outlines\",\"connectivity\":4,\n\
         \"tile\":{{\"width\":1,\"height\":1}},\"offset\":[0,0],\"y_axis\":\"down\",\"orientation\":\"solid-left\",\n\
         \"maps\":[\n{{\"name\":\"\",\"width\":{w},\"height\":{h},\"origin\":[0,0],\"world\":[0,0],\"tile_pixels\":null,\"classes\":[\n\
         {{\"class\":\"solid\",\"polygons\":["
    );
    for y in (0..h).step_by(2) {
        for x in (0..w).step_by(2) {
            let sep = if (x, y) == (0, 0) { "\n" } else { ",\n" };
            let (x1, y1) = (x + 1, y + 1);
            expected.push_str(&format!(
                "{sep}{{\"outer\":[[{x},{y}],[{x1},{y}],[{x1},{y1}],[{x},{y1}]],\"holes\":[]}}"
            ));
        }
    }
    expected.push_str("]}]}]}\n");
    for threads in ["1", "2"] {
        let out = dir.join(format!("squares-{threads}.json"));
        let o = run(&[
            path(&input),
            "--threads",
            threads,
            "--stats",
            "-o",
            path(&out),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("1049600 polygons, 0 holes, 4198400 vertices"),
            "{}",
            stderr(&o)
        );
        let written = std::fs::read(&out).unwrap();
        assert!(written == expected.as_bytes(), "{threads} threads");
    }
}
