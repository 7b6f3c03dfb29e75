//! The summary table printed at the end of `run`.

use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use spp_benchmark::harness::Counters;
use spp_benchmark::results::EvalRecord;

/// The evaluation records and final counters as a table.
pub fn summary_table(evals: &[EvalRecord], totals: &Counters) -> String {
    let mut t = Table::new();
    // Tasks that report SPL (RM-ObjectNav) get its column.
    let spl = evals.iter().any(|e| e.metrics.contains_key("spl"));
    let mut header =
        vec!["checkpoint", "env steps", "resets", "split", "success [95% CI]", "return", "length"];
    if spl {
        header.push("SPL");
    }
    t.load_preset(UTF8_FULL_CONDENSED).set_header(header);
    for e in evals {
        let mut row = vec![
            e.checkpoint.to_string(),
            e.total_steps.to_string(),
            e.total_resets.to_string(),
            e.split.clone(),
            format!(
                "{:.3} [{:.3}, {:.3}] ({}/{})",
                e.success_rate, e.success_ci95.0, e.success_ci95.1, e.successes, e.episodes
            ),
            format!("{:.2}", e.mean_return),
            format!("{:.1}", e.mean_length),
        ];
        if spl {
            row.push(e.metrics.get("spl").map_or("n/a".into(), |v| format!("{v:.3}")));
        }
        t.add_row(row);
    }
    if totals.env_steps == 0 {
        return format!("{t}\nevaluation only (no training)");
    }
    let d = &totals.detector;
    let pct = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{:.1} %", 100.0 * x));
    let detector = format!(
        "detector vs ground truth: precision {}, recall {}, mean steps in irreversible states before a reset {}",
        pct(d.precision()),
        pct(d.recall()),
        d.mean_steps_before_reset().map_or("n/a".to_string(), |x| format!("{x:.1}"))
    );
    let s = &totals.scripted;
    let scripted = if s.returns > 0 {
        format!(
            "\nscripted returns (oracle-reset): {} ({} back at a start state, {} failed and reset), \
             {} env steps",
            s.returns,
            s.returns_reached,
            s.returns - s.returns_reached,
            s.return_steps
        )
    } else {
        String::new()
    };
    format!(
        "{t}\n{detector}{scripted}\ntraining: {} env steps, {} resets ({} initial, {} regime, {} agent, {} ground-truth, {} fault), \
         {} phases, {} successes (task {}, random {}, backward {}), {} repairs",
        totals.env_steps,
        totals.resets,
        totals.resets_by_cause.initial,
        totals.resets_by_cause.regime,
        totals.resets_by_cause.agent,
        totals.resets_by_cause.ground_truth,
        totals.resets_by_cause.fault,
        totals.phases,
        totals.successes.total(),
        totals.successes.task,
        totals.successes.random,
        totals.successes.backward,
        totals.repairs,
    )
}
