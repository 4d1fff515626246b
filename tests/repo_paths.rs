//! The product names nothing outside its repository: a bare clone has nothing beside it. Every
//! file under `src/`, `benches/` and `tools/`, and the build files, are searched for a path out
//! of the checkout (the reference folder beside it, home folders, the checkout's own absolute
//! location). Tests may name the reference folder (tests/data_drift.rs does); the product may not.

use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// What counts as a path out of the repository, with the reason shown on failure.
fn forbidden() -> Vec<(String, &'static str)> {
    let mut needles = vec![
        ("../shared".to_string(), "the reference folder beside the checkout"),
        ("shared/data/".to_string(), "the reference data (the repository's copy is data/)"),
        ("shared/spec/".to_string(), "the reference contracts (the copy is docs/contracts/)"),
        ("SCC_SHARED_DIR".to_string(), "the reference folder beside the checkout"),
        ("/home/".to_string(), "a home folder"),
        ("/Users/".to_string(), "a home folder"),
        ("/root/".to_string(), "a home folder"),
    ];
    let parent = Path::new(ROOT).parent().unwrap().to_string_lossy().into_owned();
    if parent.len() > 1 {
        needles.push((format!("{parent}/"), "the checkout's own absolute location"));
    }
    needles
}

#[test]
fn no_product_file_names_a_path_outside_the_repository() {
    let root = Path::new(ROOT);
    let mut files = Vec::new();
    for dir in ["src", "benches", "tools"] {
        files_under(&root.join(dir), &mut files);
    }
    for file in ["Makefile", "Cargo.toml", "cbindgen.toml", "README.md", ".ci/run"] {
        files.push(root.join(file));
    }
    assert!(files.len() > 50, "only {} files found under {ROOT}", files.len());
    let needles = forbidden();
    let mut problems = Vec::new();
    for file in &files {
        let Ok(text) = std::fs::read_to_string(file) else { continue };
        for (n, line) in text.lines().enumerate() {
            for (needle, what) in &needles {
                if line.contains(needle.as_str()) {
                    let shown = file.strip_prefix(root).unwrap().display();
                    problems.push(format!("{shown}:{}: names {what} ({needle})", n + 1));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_search_finds_what_it_forbids() {
    let line = "include_str!(\"../../shared/data/paste_viscosity.csv\")";
    assert!(forbidden().iter().any(|(needle, _)| line.contains(needle.as_str())));
}
