//! docs/development.md's layout names today's tree: every top-level folder the repository
//! tracks, every script under scripts/ and every module of the runner crate has its line or
//! word there, and every folder the layout names exists (so the list cannot go stale again).

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The lines of the fenced block after `## Layout`.
fn layout_lines() -> Vec<String> {
    let text = std::fs::read_to_string(repo().join("docs/development.md")).unwrap();
    let after = text.split("## Layout").nth(1).expect("docs/development.md has a Layout section");
    let block = after.split("```").nth(1).expect("the Layout section has a fenced block");
    block.lines().filter(|l| !l.trim().is_empty()).map(str::to_string).collect()
}

/// The words of a layout line (names with their trailing `/`, `,`, `(` and `)` taken off).
fn words(line: &str) -> BTreeSet<String> {
    line.split(|c: char| c.is_whitespace() || ",()".contains(c))
        .map(|w| w.trim_end_matches(['/', ':']).to_string())
        .filter(|w| !w.is_empty())
        .collect()
}

fn tracked() -> Vec<String> {
    let out = Command::new("git")
        .args(["ls-files"])
        .current_dir(repo())
        .output()
        .expect("git, to list the tracked files");
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap().lines().map(str::to_string).collect()
}

#[test]
fn the_layout_names_every_top_level_folder_script_and_runner_module() {
    let lines = layout_lines();
    let line_of = |name: &str| -> &String {
        lines
            .iter()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("docs/development.md's layout has no line for {name}"))
    };
    let files = tracked();
    let folders: BTreeSet<&str> =
        files.iter().filter_map(|f| f.split_once('/').map(|(top, _)| top)).collect();
    for folder in &folders {
        line_of(&format!("{folder}/"));
    }
    for l in &lines {
        let name = l.split_whitespace().next().unwrap();
        assert!(repo().join(name).exists(), "the layout names {name}, which does not exist");
    }
    let scripts = words(line_of("scripts/"));
    let named: BTreeSet<&str> = files
        .iter()
        .filter_map(|f| f.strip_prefix("scripts/"))
        .map(|rest| rest.split('/').next().unwrap())
        .collect();
    for s in named {
        assert!(scripts.contains(s), "docs/development.md's layout does not name scripts/{s}");
    }
    let runner = words(line_of("runner/"));
    for f in files.iter().filter_map(|f| f.strip_prefix("runner/src/")) {
        let module = f.split('/').next().unwrap().trim_end_matches(".rs");
        if module != "lib" {
            assert!(runner.contains(module), "the layout's runner line lacks {module}");
        }
    }
}
