//! The board's tables: one per (task, track, split, semantics version), in the order a reader
//! wants them (the paper's current tasks first, then tutorial tasks, then superseded task
//! versions and semantics), each with its Pareto front. The Markdown board and the site's
//! leaderboard page both show these tables.

use std::collections::BTreeMap;

use crate::entry::{agent_label, regime_label, Entry, SplitResult};

/// A registered task as the board orders it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BoardTask {
    /// Task ID with its current version (`spp-v2`).
    pub id: String,
    /// Task name (`spp`).
    pub name: String,
    /// A toy for tests and first steps, not one of the paper's tasks.
    pub tutorial: bool,
    /// Split names in the task's own order (training split first).
    pub splits: Vec<String>,
}

/// The registry's tasks in the board's order (the registry's: SPP, Sawyer-Peg, RM-ObjectNav,
/// then the line world).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BoardTasks(pub Vec<BoardTask>);

/// Where a table stands, which decides where the board puts it.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Standing {
    /// A current version of one of the paper's tasks under the current semantics.
    Current,
    /// A current version of a tutorial task under the current semantics.
    Tutorial,
    /// An older task version or older semantics (or a task this build does not register):
    /// kept for the record, never compared with the current tables.
    Superseded(String),
}

impl Standing {
    /// The heading of the board's group of tables that stand so.
    pub fn group(&self) -> &'static str {
        match self {
            Standing::Current => "The paper's tasks",
            Standing::Tutorial => "Tutorial tasks",
            Standing::Superseded(_) => "Superseded task versions and semantics",
        }
    }
}

/// One row of a board table: the entry, its result on the table's split, and whether it is
/// on the table's Pareto front.
pub type BoardRow<'a> = (&'a Entry, &'a SplitResult, bool);

/// One table of the board.
#[derive(Clone, Debug)]
pub struct BoardTable<'a> {
    /// Task ID with version.
    pub task: String,
    /// Track (`state/custom`).
    pub track: String,
    /// Split.
    pub split: String,
    /// Semantics version every entry of the table was made under.
    pub semantics_version: u32,
    /// Where the table stands.
    pub standing: Standing,
    /// Rows, best score first (ties by name).
    pub rows: Vec<BoardRow<'a>>,
}

impl BoardTable<'_> {
    /// `spp-v2 · train · state/custom`, with the semantics version where it is not current.
    pub fn title(&self) -> String {
        let mut t = format!("{} · {} · {}", self.task, self.split, self.track);
        if self.semantics_version != spp_benchmark::results::SEMANTICS_VERSION {
            t.push_str(&format!(" · semantics v{}", self.semantics_version));
        }
        t
    }

    /// A file-name-safe key of the table (`spp-v2.state_custom.train.v3`).
    pub fn key(&self) -> String {
        let raw =
            format!("{}.{}.{}.v{}", self.task, self.track, self.split, self.semantics_version);
        raw.chars()
            .map(|c| if c.is_ascii_alphanumeric() || "-.".contains(c) { c } else { '_' })
            .collect()
    }
}

/// Entries on the success-versus-resets Pareto front of one table: a final success above 0,
/// and no other entry with at most as many final resets and at least as much final success,
/// one of them strictly. An entry that never succeeds is on no front: "cheapest at success 0"
/// tells a reader nothing.
pub fn pareto(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(r, s)| {
            s > 0.0 && !points.iter().any(|&(r2, s2)| r2 <= r && s2 >= s && (r2 < r || s2 > s))
        })
        .collect()
}

/// What the Pareto marker means, in the words both boards print.
pub const PARETO_MEANING: &str = "Pareto: on the success-versus-resets front of its table: no \
     other entry of the table reaches at least its final success with at most its final resets; \
     an entry whose final success is 0 is never marked";

/// How `entry`'s task stands against the registry (`tasks`).
fn standing(task: &str, semantics_version: u32, tasks: &BoardTasks) -> Standing {
    let name = task.rsplit_once("-v").map_or(task, |(n, _)| n);
    let Some(t) = tasks.0.iter().find(|t| t.name == name) else {
        return Standing::Superseded(format!("task {task} is not registered in this build"));
    };
    let mut why = Vec::new();
    if t.id != task {
        why.push(format!("{task}, superseded by {}", t.id));
    }
    if semantics_version != spp_benchmark::results::SEMANTICS_VERSION {
        why.push(format!(
            "semantics v{semantics_version}, superseded by v{}",
            spp_benchmark::results::SEMANTICS_VERSION
        ));
    }
    if !why.is_empty() {
        return Standing::Superseded(why.join("; "));
    }
    if t.tutorial {
        Standing::Tutorial
    } else {
        Standing::Current
    }
}

/// Tracks in board order: the full protocol (`custom`) before the short one (`lite`), the
/// state track before the visual within each; a scripted-reset track (`+oracle-reset`) right
/// after its protocol's.
fn track_rank(track: &str) -> (bool, bool, String) {
    let base = track.split('+').next().unwrap_or(track);
    (base.ends_with("/lite"), !track.starts_with("state/"), track.to_string())
}

/// The sort key of a table: standing, the task's place in the registry, track, the split's
/// place in its task, newer semantics first.
fn order_key(t: &BoardTable<'_>, tasks: &BoardTasks) -> impl Ord {
    let name = t.task.rsplit_once("-v").map_or(t.task.as_str(), |(n, _)| n);
    let (task_rank, split_rank) = match tasks.0.iter().position(|x| x.name == name) {
        Some(i) => {
            let splits = &tasks.0[i].splits;
            (i, splits.iter().position(|s| *s == t.split).unwrap_or(splits.len()))
        }
        None => (tasks.0.len(), 0),
    };
    let rank = match t.standing {
        Standing::Current => 0,
        Standing::Tutorial => 1,
        Standing::Superseded(_) => 2,
    };
    (
        rank,
        task_rank,
        std::cmp::Reverse(t.task.clone()),
        std::cmp::Reverse(t.semantics_version),
        track_rank(&t.track),
        split_rank,
        t.split.clone(),
    )
}

/// The board's tables in board order, rows best score first (ties by name), each row marked
/// when it is on the table's Pareto front.
pub fn board_tables<'a>(entries: &'a [Entry], tasks: &BoardTasks) -> Vec<BoardTable<'a>> {
    type Key = (String, String, String, u32);
    let mut grouped: BTreeMap<Key, Vec<(&Entry, &SplitResult)>> = BTreeMap::new();
    for e in entries {
        for (split, r) in &e.splits {
            let key = (e.task.clone(), e.track.clone(), split.clone(), e.semantics_version);
            grouped.entry(key).or_default().push((e, r));
        }
    }
    let mut tables: Vec<BoardTable<'a>> = grouped
        .into_iter()
        .map(|((task, track, split, semantics_version), mut rows)| {
            rows.sort_by(|a, b| b.1.score.total_cmp(&a.1.score).then(a.0.name.cmp(&b.0.name)));
            let points: Vec<(f64, f64)> =
                rows.iter().map(|(_, r)| (r.final_resets, r.final_success)).collect();
            let front = pareto(&points);
            let rows = rows.into_iter().zip(front).map(|((e, r), f)| (e, r, f)).collect();
            let standing = standing(&task, semantics_version, tasks);
            BoardTable { task, track, split, semantics_version, standing, rows }
        })
        .collect();
    tables.sort_by_cached_key(|t| order_key(t, tasks));
    tables
}

/// The first line of every board [`board`] writes (how `leaderboard --out` knows a file it may
/// replace).
pub const BOARD_HEADING: &str = "# spp-bench leaderboard";

/// The board as Markdown: the tables of [`board_tables`] under one heading per standing.
pub fn board(entries: &[Entry], tasks: &BoardTasks) -> String {
    let mut s = String::from(BOARD_HEADING);
    s.push_str(&format!(
        "\n\nGenerated by `spp-bench leaderboard` from `leaderboard/entries/*.json`. Score: area \
         under success versus log10 resets from K to 10^4 K resets, normalised to [0, 1]. \
         {PARETO_MEANING}. Superseded tables (older task versions or semantics) come last and \
         are never compared with the current ones.\n"
    ));
    let mut group = "";
    for t in board_tables(entries, tasks) {
        if t.standing.group() != group {
            group = t.standing.group();
            s.push_str(&format!("\n## {group}\n"));
        }
        s.push_str(&format!("\n### {}\n\n", t.title()));
        if let Standing::Superseded(why) = &t.standing {
            s.push_str(&format!("Superseded: {why}.\n\n"));
        }
        s.push_str(
            "| entry | agent | regime | seeds | score | final success | final resets | Pareto \
             |\n|---|---|---|---|---|---|---|---|\n",
        );
        for (e, r, on_front) in &t.rows {
            s.push_str(&format!(
                "| {} | {} | {} | {} | {:.3} | {:.3} | {:.0} | {} |\n",
                e.name,
                agent_label(e),
                regime_label(e),
                r.seeds,
                r.score,
                r.final_success,
                r.final_resets,
                if *on_front { "yes" } else { "" }
            ));
        }
    }
    s
}

/// The registry's tasks as `spp-bench` passes them, for the crate's tests (the leaderboard
/// crate does not depend on the tasks).
#[cfg(test)]
pub(crate) fn registry_order() -> BoardTasks {
    let task = |id: &str, tutorial: bool, splits: &[&str]| BoardTask {
        id: id.into(),
        name: id.rsplit_once("-v").unwrap().0.into(),
        tutorial,
        splits: splits.iter().map(|s| s.to_string()).collect(),
    };
    BoardTasks(vec![
        task(
            "spp-v2",
            false,
            &["train", "pos-ood", "pos-ood-wide", "vis-ood", "obj-ood", "all-ood"],
        ),
        task("sawyer-peg-v3", false, &["in-domain", "novel-box", "novel-hole"]),
        task("objectnav-v1", false, &["train", "val"]),
        task("line-v1", true, &["train", "far"]),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(
        name: &str,
        task: &str,
        split: &str,
        semantics: u32,
        resets: f64,
        success: f64,
    ) -> Entry {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("entries/line-oracle-episodic.json"),
        )
        .unwrap();
        let mut e: Entry = serde_json::from_str(&text).unwrap();
        e.name = name.into();
        e.task = task.into();
        e.semantics_version = semantics;
        let mut r = e.splits.values().next().unwrap().clone();
        r.final_resets = resets;
        r.final_success = success;
        e.splits = [(split.to_string(), r)].into_iter().collect();
        e
    }

    fn tasks() -> BoardTasks {
        registry_order()
    }

    #[test]
    fn the_pareto_front_keeps_entries_no_other_beats_on_both_axes_and_never_success_zero() {
        let pts = [(10.0, 0.5), (100.0, 0.6), (100.0, 0.4), (5.0, 0.5), (1000.0, 0.9)];
        assert_eq!(pareto(&pts), [false, true, false, true, true]);
        // The cheapest entry never succeeds: it is not on the front, and it hides no one.
        assert_eq!(pareto(&[(1.0, 0.0), (50.0, 0.2), (60.0, 0.0)]), [false, true, false]);
        assert_eq!(pareto(&[(1.0, 0.0)]), [false]);
    }

    #[test]
    fn current_paper_tasks_come_first_then_tutorials_then_superseded_tables() {
        let v = spp_benchmark::results::SEMANTICS_VERSION;
        let entries = vec![
            entry("line-a", "line-v1", "train", v, 10.0, 1.0),
            entry("peg-old", "sawyer-peg-v2", "in-domain", v - 1, 10.0, 1.0),
            entry("peg-new", "sawyer-peg-v3", "novel-box", v, 10.0, 0.5),
            entry("peg-new-b", "sawyer-peg-v3", "in-domain", v, 10.0, 0.5),
            entry("spp-pos", "spp-v2", "pos-ood", v, 10.0, 0.5),
            entry("spp-train", "spp-v2", "train", v, 10.0, 0.5),
            entry("spp-train-old", "spp-v2", "train", v - 1, 10.0, 0.5),
            entry("gone", "gone-v1", "train", v, 10.0, 0.5),
        ];
        let tables = board_tables(&entries, &tasks());
        let order: Vec<(String, &Standing)> =
            tables.iter().map(|t| (t.title(), &t.standing)).collect();
        let titles: Vec<&str> = order.iter().map(|(t, _)| t.as_str()).collect();
        let old = format!(" · semantics v{}", v - 1);
        assert_eq!(
            titles,
            [
                "spp-v2 · train · state/custom".to_string(),
                "spp-v2 · pos-ood · state/custom".into(),
                "sawyer-peg-v3 · in-domain · state/custom".into(),
                "sawyer-peg-v3 · novel-box · state/custom".into(),
                "line-v1 · train · state/custom".into(),
                format!("spp-v2 · train · state/custom{old}"),
                format!("sawyer-peg-v2 · in-domain · state/custom{old}"),
                "gone-v1 · train · state/custom".into(),
            ]
        );
        assert_eq!(*order[0].1, Standing::Current);
        assert_eq!(*order[4].1, Standing::Tutorial);
        assert!(
            matches!(order[6].1, Standing::Superseded(why) if why.contains("superseded by sawyer-peg-v3"))
        );
        assert!(matches!(order[7].1, Standing::Superseded(why) if why.contains("not registered")));
        // Old and current semantics of one task and split are two tables, never one.
        assert_eq!(tables[0].rows.len(), 1);
        let md = board(&entries, &tasks());
        let paper = md.find("## The paper's tasks").unwrap();
        let tutorial = md.find("## Tutorial tasks").unwrap();
        let superseded = md.find("## Superseded").unwrap();
        assert!(paper < tutorial && tutorial < superseded);
        assert!(md.contains(&format!(
            "Superseded: sawyer-peg-v2, superseded by sawyer-peg-v3; semantics v{}, superseded by v{v}.",
            v - 1
        )));
    }

    #[test]
    fn an_oracle_reset_track_is_a_table_of_its_own_after_its_protocols() {
        let v = spp_benchmark::results::SEMANTICS_VERSION;
        let mut scripted = entry("spp-orr", "spp-v2", "train", v, 16.0, 0.9);
        scripted.track = "state/custom+oracle-reset".into();
        let mut lite = entry("spp-lite", "spp-v2", "train", v, 16.0, 0.5);
        lite.track = "state/lite".into();
        let entries = vec![lite, scripted, entry("spp-ppo", "spp-v2", "train", v, 900.0, 0.5)];
        let tables = board_tables(&entries, &tasks());
        let titles: Vec<String> = tables.iter().map(|t| t.title()).collect();
        assert_eq!(
            titles,
            [
                "spp-v2 · train · state/custom",
                "spp-v2 · train · state/custom+oracle-reset",
                "spp-v2 · train · state/lite",
            ]
        );
        assert!(tables.iter().all(|t| t.rows.len() == 1), "never mixed with its protocol's");
        assert_eq!(tables[1].key(), format!("spp-v2.state_custom_oracle-reset.train.v{v}"));
    }

    #[test]
    fn table_keys_are_file_names_and_distinct_per_semantics() {
        let v = spp_benchmark::results::SEMANTICS_VERSION;
        let entries = vec![
            entry("a", "spp-v2", "train", v, 10.0, 0.5),
            entry("b", "spp-v2", "train", v - 1, 10.0, 0.5),
        ];
        let tables = board_tables(&entries, &tasks());
        assert_eq!(tables[0].key(), format!("spp-v2.state_custom.train.v{v}"));
        assert_ne!(tables[0].key(), tables[1].key());
    }
}
