//! The site's link check: every `href` and `src` of every page names a file of the site.

use std::path::{Path, PathBuf};

/// The links of the HTML files under `root` that name no file there, as
/// `page -> target`; links off the site (`https:`, `mailto:`) and in-page anchors are not
/// checked, because the site must open from disk with no network.
pub fn broken_links(root: &Path) -> std::io::Result<Vec<String>> {
    let mut pages = Vec::new();
    html_files(root, &mut pages)?;
    pages.sort();
    let mut broken = Vec::new();
    for page in pages {
        let text = std::fs::read_to_string(&page)?;
        let dir = page.parent().unwrap_or(root);
        for target in targets(&text) {
            if target.is_empty()
                || target.starts_with('#')
                || target.contains("://")
                || target.starts_with("mailto:")
                || target.starts_with("data:")
            {
                continue;
            }
            let file = target.split(['#', '?']).next().unwrap_or_default();
            if !dir.join(file).is_file() {
                let rel = page.strip_prefix(root).unwrap_or(&page);
                broken.push(format!("{} -> {target}", rel.display()));
            }
        }
    }
    Ok(broken)
}

fn html_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let path = e?.path();
        if path.is_dir() {
            html_files(&path, out)?;
        } else if path.extension().is_some_and(|x| x == "html") {
            out.push(path);
        }
    }
    Ok(())
}

/// The values of `href="..."` and `src="..."` attributes (the generator always quotes them
/// with `"`), unescaped of `&amp;`.
fn targets(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in [" href=\"", " src=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            if let Some(end) = rest.find('"') {
                out.push(rest[..end].replace("&amp;", "&"));
                rest = &rest[end..];
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_to_a_missing_file_is_reported_and_anchors_and_the_web_are_not() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("runs")).unwrap();
        std::fs::write(dir.path().join("a.html"), "<a href=\"runs/b.html#x\">b</a>").unwrap();
        std::fs::write(
            dir.path().join("runs/b.html"),
            "<a href=\"../a.html\">a</a> <a href=\"#top\">t</a> <a href=\"https://x.org\">x</a> \
             <img src=\"../media/none.png\">",
        )
        .unwrap();
        let broken = broken_links(dir.path()).unwrap();
        assert_eq!(broken, ["runs/b.html -> ../media/none.png"]);
    }
}
