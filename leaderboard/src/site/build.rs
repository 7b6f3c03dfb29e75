//! Writing the site: every page in a fixed order, the assets, the pictures and the raw
//! records, into a temporary folder that replaces `OUT` only once its links check.

use std::path::{Path, PathBuf};

use spp_benchmark::results::guard::{replace_folder, ReplaceError};

use super::links::broken_links;
use super::types::{Page, SiteError, SiteInput, SiteRun, WrittenSite};
use super::{assets, board_page, compare_page, entry_page, html, run_page, task_page};

/// The page of each run (`runs/<slug>.html`), unique per run.
pub(crate) fn run_slugs(runs: &[SiteRun]) -> Vec<String> {
    let mut slugs: Vec<String> = Vec::with_capacity(runs.len());
    for r in runs {
        let base = html::slug(&r.loaded.run.run_id);
        let mut slug = base.clone();
        let mut n = 2;
        while slugs.contains(&slug) {
            slug = format!("{base}-{n}");
            n += 1;
        }
        slugs.push(slug);
    }
    slugs
}

fn io<'p>(op: &'static str, path: &'p Path) -> impl FnOnce(std::io::Error) -> SiteError + 'p {
    move |error| SiteError::Io { op, path: path.to_path_buf(), error }
}

fn write_file(root: &Path, rel: &str, bytes: &[u8]) -> Result<(), SiteError> {
    let path = root.join(rel);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io("create", parent))?;
    }
    std::fs::write(&path, bytes).map_err(io("write", &path))
}

/// Every page of the site, in a fixed order.
fn pages(input: &SiteInput) -> Result<Vec<Page>, SiteError> {
    let slugs = run_slugs(&input.runs);
    let mut names: Vec<&str> = Vec::new();
    for e in &input.entries {
        if names.contains(&e.name.as_str()) {
            return Err(SiteError::Duplicate(format!("entry name `{}` appears twice", e.name)));
        }
        names.push(&e.name);
    }
    let mut out = vec![board_page::page(input), run_page::index(input, &slugs)];
    out.extend(task_page::pages(input));
    out.extend(compare_page::pages(input));
    for e in &input.entries {
        out.push(entry_page::page(e, input, &slugs));
    }
    for (r, slug) in input.runs.iter().zip(&slugs) {
        out.push(run_page::page(r, slug, input));
    }
    Ok(out)
}

/// Writes the site for `input` into `out` and returns its files. Records of the runs
/// (`run.json`, `eval.jsonl`) are copied under `raw/`. `out` must be missing, empty or a site
/// an earlier `spp-bench site` wrote (its marker file says so), which is then replaced whole;
/// anything else (a folder with other files, a file, `.`, an ancestor of the current folder,
/// a folder holding one of the runs) is refused with nothing changed.
pub fn write_site(input: &SiteInput, out: &Path) -> Result<WrittenSite, SiteError> {
    if let Ok(resolved) = std::fs::canonicalize(out) {
        for r in &input.runs {
            if std::fs::canonicalize(&r.dir).is_ok_and(|d| d.starts_with(&resolved)) {
                return Err(SiteError::Duplicate(format!(
                    "{} holds the run {} that the site shows; writing the site there would \
                     replace it: give another path",
                    out.display(),
                    r.dir.display()
                )));
            }
        }
    }
    replace_folder(out, "site", env!("CARGO_PKG_VERSION"), |tmp| build_into(input, tmp)).map_err(
        |e| match e {
            ReplaceError::Guard(g) => SiteError::Guard(g),
            ReplaceError::Build(b) => b,
            ReplaceError::Io { op, path, error } => SiteError::Io { op, path, error },
        },
    )?;
    let mut files = Vec::new();
    list_files(out, out, &mut files)?;
    files.sort();
    Ok(WrittenSite { files })
}

fn build_into(input: &SiteInput, root: &Path) -> Result<(), SiteError> {
    for page in pages(input)? {
        write_file(root, &page.path, page.html.as_bytes())?;
    }
    write_file(root, "assets/site.css", assets::CSS.as_bytes())?;
    write_file(root, "assets/site.js", assets::JS.as_bytes())?;
    for task in &input.tasks {
        for split in &task.splits {
            for m in split.views.iter().chain(&split.strip) {
                write_file(root, &format!("media/{}", m.file), &m.bytes)?;
            }
        }
    }
    let slugs = run_slugs(&input.runs);
    for (r, slug) in input.runs.iter().zip(&slugs) {
        for file in [spp_benchmark::results::names::RUN, spp_benchmark::results::names::EVAL] {
            let bytes = spp_benchmark::results::read_record_bytes(&r.dir.join(file))?;
            write_file(root, &format!("raw/{slug}/{file}"), &bytes)?;
        }
    }
    let broken = broken_links(root).map_err(io("check the links of", root))?;
    if !broken.is_empty() {
        return Err(SiteError::BrokenLinks(broken));
    }
    Ok(())
}

fn list_files(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, u64)>) -> Result<(), SiteError> {
    for e in std::fs::read_dir(dir).map_err(io("list", dir))? {
        let e = e.map_err(io("list", dir))?;
        let path = e.path();
        if path.is_dir() {
            list_files(root, &path, out)?;
        } else {
            let size = e.metadata().map_err(io("inspect", &path))?.len();
            out.push((path.strip_prefix(root).unwrap_or(&path).to_path_buf(), size));
        }
    }
    Ok(())
}
