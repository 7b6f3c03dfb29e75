//! Splits as data: TOML files naming a task, a role and the task's typed configuration.
//!
//! A split file looks like this (the `[config]` table belongs to the task and is parsed into
//! its typed configuration, so an unknown key is an error with its line):
//! ```toml
//! task = "line"
//! name = "train"
//! role = "train"
//! description = "Starts in cells 4..=8."
//! episodes = 200
//! [config]
//! start_min = 4
//! ```

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Whether a split is the one a task trains on or one it is evaluated on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SplitRole {
    /// The training distribution (also evaluated, as the paper's in-domain numbers).
    Train,
    /// An evaluation-only distribution (Pos-OoD, novel-box, val...).
    Eval,
}

/// A malformed split file.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("split file {file}: {message}")]
pub struct SplitError {
    /// The file (or embedded source) name.
    pub file: String,
    /// What is wrong, with the line and column where known.
    pub message: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SplitHeader {
    task: String,
    name: String,
    role: SplitRole,
    description: String,
    episodes: u32,
    #[allow(dead_code)]
    config: toml::Table,
}

#[derive(Deserialize)]
struct ConfigOnly<T> {
    config: T,
}

/// One split: its header fields and the raw text its typed configuration is parsed from.
#[derive(Clone, Debug, PartialEq)]
pub struct SplitDef {
    /// The task name the split belongs to.
    pub task: String,
    /// The split name (`train`, `obj-ood`, ...).
    pub name: String,
    /// Training or evaluation split.
    pub role: SplitRole,
    /// One-line description for `spp-bench list`.
    pub description: String,
    /// Number of seeded evaluation tasks (200 for the paper's tasks).
    pub episodes: u32,
    /// Where the split came from, for error messages.
    pub file: String,
    text: String,
}

fn error(file: &str, e: impl std::fmt::Display) -> SplitError {
    SplitError { file: file.to_string(), message: e.to_string().trim_end().to_string() }
}

impl SplitDef {
    /// Parses a split file; `file` names it in errors.
    pub fn parse(file: &str, text: &str) -> Result<Self, SplitError> {
        let h: SplitHeader = toml::from_str(text).map_err(|e| error(file, e))?;
        if h.episodes == 0 {
            return Err(error(file, "`episodes` must be at least 1"));
        }
        Ok(Self {
            task: h.task,
            name: h.name,
            role: h.role,
            description: h.description,
            episodes: h.episodes,
            file: file.to_string(),
            text: text.to_string(),
        })
    }

    /// Parses the `[config]` table into the task's typed configuration.
    pub fn config<T: DeserializeOwned>(&self) -> Result<T, SplitError> {
        toml::from_str::<ConfigOnly<T>>(&self.text)
            .map(|c| c.config)
            .map_err(|e| error(&self.file, e))
    }

    /// Parses every split file of a task, given as (file name, text), and checks each one's
    /// `[config]` as `T` with `validate`; the first bad file is the error, naming it.
    pub fn parse_all<T: DeserializeOwned, E: std::fmt::Display>(
        files: &[(&str, &str)],
        validate: impl Fn(&T) -> Result<(), E>,
    ) -> Result<Vec<SplitDef>, SplitError> {
        files
            .iter()
            .map(|(file, text)| {
                let split = SplitDef::parse(file, text)?;
                validate(&split.config::<T>()?)
                    .map_err(|e| SplitError { file: (*file).into(), message: e.to_string() })?;
                Ok(split)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "task = \"line\"\nname = \"train\"\nrole = \"train\"\n\
        description = \"d\"\nepisodes = 20\n[config]\nstart_min = 4\n";

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    struct Cfg {
        start_min: u32,
    }

    #[test]
    fn parses_header_and_typed_config() {
        let s = SplitDef::parse("train.toml", GOOD).unwrap();
        assert_eq!((s.task.as_str(), s.name.as_str(), s.episodes), ("line", "train", 20));
        assert_eq!(s.config::<Cfg>().unwrap().start_min, 4);
    }

    #[test]
    fn malformed_file_error_names_file_and_line() {
        let bad = GOOD.replace("episodes = 20", "episodes = twenty");
        let e = SplitDef::parse("splits/line/train.toml", &bad).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("splits/line/train.toml") && msg.contains("line 5"), "{msg}");
    }

    #[test]
    fn unknown_config_key_is_an_error_with_its_line() {
        let bad = GOOD.replace("start_min = 4", "start_minn = 4");
        let s = SplitDef::parse("x.toml", &bad).unwrap();
        let msg = s.config::<Cfg>().unwrap_err().to_string();
        assert!(msg.contains("start_minn") && msg.contains("line 7"), "{msg}");
    }
}
