//! The guard's tests: user files survive, its own folders are replaced, protected paths refused.

use std::fs;
use std::io;
use std::path::Path;

use super::*;

fn build_ok(dir: &Path) -> Result<(), io::Error> {
    fs::write(dir.join("index.html"), "site")
}

#[test]
fn a_folder_with_a_user_file_is_refused_and_left_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("mydocs");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("thesis.tex"), "mine").unwrap();
    let e = replace_folder(&out, "site", "0", build_ok).unwrap_err().to_string();
    assert!(e.contains("thesis.tex") && e.contains("mydocs"), "{e}");
    assert_eq!(fs::read_to_string(out.join("thesis.tex")).unwrap(), "mine");
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1, "no temporary folder left");
}

#[test]
fn a_folder_it_wrote_is_replaced_whole_and_a_file_is_never_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("site");
    let two = |dir: &Path| -> Result<(), io::Error> {
        fs::write(dir.join("index.html"), "site")?;
        fs::write(dir.join("old-page.html"), "page")
    };
    replace_folder(&out, "site", "0", two).unwrap();
    assert_eq!(marker(&out).unwrap().entries, ["index.html", "old-page.html"]);
    replace_folder(&out, "site", "0", build_ok).unwrap();
    assert!(out.join("index.html").exists() && !out.join("old-page.html").exists());
    assert_eq!(marker(&out).map(|m| m.kind).as_deref(), Some("site"));
    // an entry the user added since is not the command's: refused, and kept
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let e = replace_folder(&out, "site", "0", build_ok).unwrap_err().to_string();
    assert!(e.contains("notes.txt"), "{e}");
    assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    fs::remove_file(out.join("notes.txt")).unwrap();
    // another command's folder is foreign
    let e = replace_folder(&out, "report", "0", build_ok).unwrap_err().to_string();
    assert!(e.contains("`spp-bench report` did not write"), "{e}");
    let file = tmp.path().join("afile");
    fs::write(&file, "mine").unwrap();
    let e = replace_folder(&file, "site", "0", build_ok).unwrap_err().to_string();
    assert!(e.contains("is a file"), "{e}");
    assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 2, "no temporary folder left");
}

#[test]
fn a_report_written_before_markers_is_recognised_by_its_layout() {
    let tmp = tempfile::tempdir().unwrap();
    let old = tmp.path().join("report");
    fs::create_dir(&old).unwrap();
    fs::write(old.join("index.md"), "# spp-bench report\n").unwrap();
    for f in ["table.md", "table.csv", "success_vs_resets_line-v1_far.png", "trace_r.svg"] {
        fs::write(old.join(f), "x").unwrap();
    }
    assert_eq!(check_folder(&old, "report").unwrap(), FolderState::Ours);
    // the first marker format listed no entries: such a folder is judged by its layout too
    fs::write(old.join(MARKER), "spp-bench report\nversion 0.1.0\n").unwrap();
    assert_eq!(check_folder(&old, "report").unwrap(), FolderState::Ours);
    assert!(check_folder(&old, "site").is_err(), "a report is not a site");
    fs::write(old.join("thesis.tex"), "mine").unwrap();
    assert!(check_folder(&old, "report").is_err(), "another file makes it foreign");
}

#[test]
fn a_link_is_not_replaced_through() {
    let tmp = tempfile::tempdir().unwrap();
    let real = tmp.path().join("real");
    replace_folder(&real, "site", "0", build_ok).unwrap();
    let link = tmp.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let e = replace_folder(&link, "site", "0", build_ok).unwrap_err().to_string();
    assert!(e.contains("symbolic link"), "{e}");
    assert!(real.join("index.html").exists());
}

#[test]
fn a_failed_build_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("site");
    replace_folder(&out, "site", "0", build_ok).unwrap();
    let failed = replace_folder(&out, "site", "0", |_| Err::<(), _>("boom"));
    assert!(matches!(failed, Err(ReplaceError::Build("boom"))));
    assert!(out.join("index.html").exists());
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);
}

#[test]
fn the_current_folder_its_ancestors_root_and_home_are_protected() {
    let cwd = std::env::current_dir().unwrap();
    for p in [Path::new("."), Path::new(".."), Path::new("/"), Path::new(""), &cwd] {
        assert!(
            matches!(check_folder(p, "site"), Err(GuardError::Protected { .. })),
            "{p:?} is not refused"
        );
    }
    let ancestor = cwd.parent().unwrap();
    assert!(matches!(check_not_protected(ancestor, "site"), Err(GuardError::Protected { .. })));
    assert!(check_not_protected(&cwd.join("new-site"), "site").is_ok());
    if let Some(home) = std::env::var_os("HOME") {
        assert!(check_not_protected(Path::new(&home), "site").is_err());
    }
}

#[test]
fn a_file_is_replaced_only_when_its_writer_recognises_it() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("LEADERBOARD.md");
    assert!(check_file(&f, "leaderboard", |_| false).is_ok(), "a missing file");
    fs::write(&f, "<!-- spp-bench leaderboard -->\n").unwrap();
    assert!(check_file(&f, "leaderboard", |h| h.starts_with(b"<!-- spp-bench")).is_ok());
    fs::write(&f, "my notes").unwrap();
    let e = check_file(&f, "leaderboard", |h| h.starts_with(b"<!-- spp-bench")).unwrap_err();
    assert!(e.to_string().contains("LEADERBOARD.md exists"), "{e}");
    assert!(matches!(check_file(tmp.path(), "run", |_| true), Err(GuardError::IsAFolder { .. })));
}
