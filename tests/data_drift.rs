//! The repository's copies of the thesis tables (`data/*.csv`) and of the contracts
//! (`docs/contracts/*.md`) against the project's reference copies, byte for byte, whenever the
//! reference folder is beside the checkout (`../shared`, or `SCC_REFERENCE_DIR`). A bare clone
//! has no such folder: the test then says that it skipped and passes, because the product reads
//! only its own copies. A correction of the reference data shows up here as a failure.

use std::io::Write;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Each copied folder of the repository and the folder of the reference it copies.
const COPIES: [(&str, &str, &str); 2] = [("data", "data", "csv"), ("docs/contracts", "spec", "md")];

fn reference_dir() -> PathBuf {
    std::env::var_os("SCC_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(ROOT).join("..").join("shared"))
}

/// Written past the test harness's capture, so that `cargo test` shows it on success too.
fn say(line: &str) {
    let _ = writeln!(std::io::stderr(), "data_drift: {line}");
}

fn copied_files(folder: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .filter(|p| p.file_name().is_some_and(|n| n != "README.md"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_copy_equals_its_reference_when_the_reference_is_beside_the_checkout() {
    let reference = reference_dir();
    if !reference.is_dir() {
        say(&format!("skipped: no reference folder at {}", reference.display()));
        return;
    }
    let mut compared = 0;
    let mut problems = Vec::new();
    for (ours, theirs, ext) in COPIES {
        for file in copied_files(&Path::new(ROOT).join(ours), ext) {
            let name = file.file_name().unwrap();
            let source = reference.join(theirs).join(name);
            match std::fs::read(&source) {
                Ok(bytes) if bytes == std::fs::read(&file).unwrap() => compared += 1,
                Ok(_) => problems.push(format!(
                    "{ours}/{} differs from {}: copy the reference again (never retype it)",
                    name.to_string_lossy(),
                    source.display()
                )),
                Err(e) => problems.push(format!(
                    "{ours}/{} has no reference at {}: {e}",
                    name.to_string_lossy(),
                    source.display()
                )),
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert!(compared >= 9, "only {compared} copies compared");
    say(&format!("{compared} copies equal to {}", reference.display()));
}

#[test]
fn every_reference_table_the_product_reads_is_copied() {
    let reference = reference_dir().join("data");
    if !reference.is_dir() {
        say(&format!("skipped: no reference folder at {}", reference.display()));
        return;
    }
    for table in copied_files(&reference, "csv") {
        let name = table.file_name().unwrap();
        assert!(
            Path::new(ROOT).join("data").join(name).is_file(),
            "reference table {} has no copy in data/",
            name.to_string_lossy()
        );
    }
}
