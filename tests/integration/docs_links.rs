//! The documentation's links: every relative link and image in README.md and the Markdown
//! pages under docs/ and leaderboard/ names a file or folder of the repository (links to the
//! web and in-page anchors are not checked: CI has no network).

use std::fs;
use std::path::{Path, PathBuf};

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn markdown_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            markdown_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "md") {
            out.push(path);
        }
    }
}

/// The targets of `[text](target)` links and `<img src="target">` outside fenced code blocks.
fn targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            rest = &rest[i + 2..];
            if let Some(end) = rest.find(')') {
                out.push(rest[..end].split_whitespace().next().unwrap_or_default().to_string());
                rest = &rest[end..];
            }
        }
        let mut rest = line;
        while let Some(i) = rest.find("src=\"") {
            rest = &rest[i + 5..];
            if let Some(end) = rest.find('"') {
                out.push(rest[..end].to_string());
                rest = &rest[end..];
            }
        }
    }
    out
}

#[test]
fn every_relative_link_in_the_readme_and_docs_resolves() {
    let mut files = vec![repo().join("README.md")];
    markdown_files(&repo().join("docs"), &mut files);
    markdown_files(&repo().join("leaderboard"), &mut files);
    files.sort();
    let mut broken = Vec::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        let dir = file.parent().unwrap();
        for target in targets(&text) {
            let skip = target.is_empty()
                || target.starts_with('#')
                || target.contains("://")
                || target.starts_with("mailto:");
            if skip {
                continue;
            }
            let path = target.split('#').next().unwrap_or_default();
            if !dir.join(path).exists() {
                let rel = file.strip_prefix(repo()).unwrap_or(file);
                broken.push(format!("{} -> {target}", rel.display()));
            }
        }
    }
    assert!(files.len() > 5, "the docs were found");
    assert!(broken.is_empty(), "dead links:\n  {}", broken.join("\n  "));
}
