//! Golden files: one harness for a whole folder, every mismatch reported at once.

use std::fs;
use std::path::{Path, PathBuf};

/// For each file in `dir` whose name ends with `input_suffix`, computes
/// `render(path)` and compares it with the file of the same stem ending in
/// `expected_suffix`. Panics listing every mismatch. With `BLESS=1` in the
/// environment, writes the expected files instead.
pub fn golden_dir(
    dir: &Path,
    input_suffix: &str,
    expected_suffix: &str,
    render: impl Fn(&Path) -> String,
) {
    let bless = std::env::var_os("BLESS").is_some_and(|v| v == "1");
    let mut inputs: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(input_suffix))
        .collect();
    inputs.sort();
    assert!(
        !inputs.is_empty(),
        "no {input_suffix} inputs in {}",
        dir.display()
    );
    let mut failures = Vec::new();
    for input in &inputs {
        let name = input.to_string_lossy();
        let expected_path = PathBuf::from(format!(
            "{}{}",
            &name[..name.len() - input_suffix.len()],
            expected_suffix
        ));
        let actual = render(input);
        if bless {
            fs::write(&expected_path, &actual).unwrap();
            continue;
        }
        match fs::read_to_string(&expected_path) {
            Ok(expected) if expected == actual => {}
            Ok(_) => failures.push(format!("{}: output differs", expected_path.display())),
            Err(e) => failures.push(format!("{}: {e}", expected_path.display())),
        }
    }
    assert!(
        failures.is_empty(),
        "{} golden mismatches (rerun with BLESS=1 to accept):\n{}",
        failures.len(),
        failures.join("\n")
    );
}
