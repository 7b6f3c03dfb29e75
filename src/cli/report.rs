//! `spp-bench report`: plots and tables of success versus resets and steps from run folders
//! (written by `spp_leaderboard::report_files`, which a sweep's end also calls).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use spp_leaderboard::report::cell;
use spp_leaderboard::report_files::write_report;

use super::run::CRATE_VERSION;

/// Arguments of `spp-bench report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Run folders, or folders holding run folders.
    #[arg(required = true)]
    results: Vec<PathBuf>,
    /// Folder the report is written to.
    #[arg(long, default_value = "report")]
    out: PathBuf,
}

/// Writes the report and prints its table.
pub fn report(args: ReportArgs) -> Result<()> {
    let written = write_report(&args.results, &args.out, CRATE_VERSION)?;
    let mut t = Table::new();
    let mut header = vec!["split".to_string(), "regime".into(), "agent".into(), "seeds".into()];
    header.extend(written.budgets.iter().map(|b| format!("@ {b} resets")));
    header.push("final".into());
    t.load_preset(UTF8_FULL_CONDENSED).set_header(header);
    for r in &written.rows {
        let mut cells = vec![
            r.key.split.clone(),
            r.key.regime_label(),
            r.key.agent.clone(),
            r.final_success.map_or(0, |e| e.n).to_string(),
        ];
        cells.extend(r.at_budget.iter().map(|e| cell(e, 3)));
        cells.push(cell(&r.final_success, 3));
        t.add_row(cells);
    }
    println!("{t}\nreport: {}", written.index.display());
    Ok(())
}
