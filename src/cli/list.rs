//! `spp-bench list`: every task, split, regime and agent with a one-line description.

use anyhow::Result;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use spp_baselines::regime_catalog;

use spp_runner::{Registry, AGENTS};

fn table(header: &[&str]) -> Table {
    let mut t = Table::new();
    t.load_preset(UTF8_FULL_CONDENSED).set_header(header.to_vec());
    t
}

/// Prints the registry.
pub fn list() -> Result<()> {
    let registry = Registry::load()?;
    let mut tasks = table(&["task", "description", "options"]);
    let mut splits = table(&["task", "split", "role", "episodes", "description"]);
    for f in registry.tasks() {
        let options: Vec<String> = f
            .options()
            .iter()
            .map(|o| {
                format!("{} ({}; default {}): {}", o.name, o.accepted, o.default, o.description)
            })
            .collect();
        tasks.add_row(vec![f.id().to_string(), f.description(), options.join("\n")]);
        for s in f.splits() {
            let role = format!("{:?}", s.role).to_lowercase();
            splits.add_row(vec![
                f.id().name,
                s.name.clone(),
                role,
                s.episodes.to_string(),
                s.description.clone(),
            ]);
        }
    }
    let mut regimes = table(&["regime", "description", "parameters"]);
    for r in regime_catalog() {
        regimes.add_row(vec![r.name, r.description, r.params]);
    }
    let mut agents = table(&["agent", "description"]);
    for a in AGENTS {
        agents.add_row(vec![a.name, a.description]);
    }
    println!("Tasks\n{tasks}\n\nSplits\n{splits}\n\nRegimes\n{regimes}\n\nAgents\n{agents}");
    Ok(())
}
