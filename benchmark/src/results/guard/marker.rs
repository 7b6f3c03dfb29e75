//! The marker file a command leaves in each folder it writes: which command, and every
//! top-level entry it wrote; and the layouts of folders written before markers existed.

use std::fs;
use std::io;
use std::path::Path;

/// The marker file a command leaves in each folder it writes (`site`, `report`): its first
/// line is `spp-bench <kind>`.
pub const MARKER: &str = ".spp-bench-output";

/// What a marker file says: the command, and the top-level entries it wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Marker {
    /// The command (`site`, `report`).
    pub kind: String,
    /// The top-level entries it wrote (`entry NAME` lines).
    pub entries: Vec<String>,
}

/// The marker in `dir`, if it has one.
pub fn marker(dir: &Path) -> Option<Marker> {
    let text = fs::read_to_string(dir.join(MARKER)).ok()?;
    let mut lines = text.lines();
    let kind = lines.next()?.strip_prefix("spp-bench ")?.to_string();
    let entries = lines.filter_map(|l| l.strip_prefix("entry ")).map(str::to_string).collect();
    Some(Marker { kind, entries })
}

/// Writes the marker of `spp-bench <kind>` into `dir`: the command, the crate version and every
/// top-level entry `dir` holds now (what the command wrote).
pub fn write_marker(dir: &Path, kind: &str, version: &str) -> io::Result<()> {
    let mut names: Vec<String> = fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()?;
    names.retain(|n| n != MARKER);
    names.sort();
    let mut text = format!(
        "spp-bench {kind}\nversion {version}\n# Written by `spp-bench {kind}`, which replaces this \
         folder whole when asked to write here again, as long as it holds only these entries:\n"
    );
    for n in names {
        text.push_str(&format!("entry {n}\n"));
    }
    fs::write(dir.join(MARKER), text)
}

/// The top-level names a folder of `spp-bench <kind>` written before markers existed may hold
/// (`report`: its tables, index and plots; `site`: its pages and folders), with a check of
/// its index page, so such a folder is replaced and not refused.
pub fn legacy_layout(dir: &Path, kind: &str, names: &[String]) -> bool {
    let (index, heading) = match kind {
        "report" => ("index.md", "# spp-bench report"),
        "site" => ("index.html", "spp-bench"),
        _ => return false,
    };
    let allowed = |n: &str| match kind {
        "report" => {
            matches!(n, "index.md" | "table.md" | "table.csv")
                || ((n.starts_with("success_vs_") || n.starts_with("trace_"))
                    && (n.ends_with(".svg") || n.ends_with(".png")))
        }
        _ => {
            matches!(n, "assets" | "media" | "raw" | "runs" | "tasks" | "entries")
                || n.ends_with(".html")
        }
    };
    names.iter().all(|n| allowed(n))
        && fs::read_to_string(dir.join(index)).is_ok_and(|t| t.contains(heading))
}
