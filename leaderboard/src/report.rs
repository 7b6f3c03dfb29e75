//! Report tables: success at each reset budget and at the final checkpoint, per group.

use std::collections::BTreeMap;

use spp_benchmark::results::EvalRecord;

use crate::stats::{estimate, Estimate};
use crate::GroupKey;

/// Reset budgets: K x 10^i (K = the runs' initial resets), up to the largest count seen.
pub fn budgets(k: u64, max_resets: u64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut b = k.max(1);
    while b <= max_resets.max(k) {
        out.push(b);
        b = b.saturating_mul(10);
    }
    out
}

/// Success at reset budget `budget`: the last checkpoint whose reset count is at most the
/// budget (a step function); `None` if even the first checkpoint spent more.
pub fn success_at_budget(evals: &[EvalRecord], budget: u64) -> Option<f64> {
    evals
        .iter()
        .filter(|e| e.total_resets <= budget)
        .max_by_key(|e| e.total_steps)
        .map(|e| e.success_rate)
}

/// One row of the report table.
#[derive(Clone, Debug)]
pub struct Row {
    /// The group.
    pub key: GroupKey,
    /// Success at each budget.
    pub at_budget: Vec<Option<Estimate>>,
    /// Success at the final checkpoint.
    pub final_success: Option<Estimate>,
    /// Resets at the final checkpoint.
    pub final_resets: Option<Estimate>,
    /// Env steps at the final checkpoint (the first run's).
    pub final_steps: u64,
}

fn seed_of(key: &GroupKey, what: &str) -> u64 {
    spp_benchmark::derive_seed(
        0,
        &[
            spp_benchmark::SeedPart::Name("spp-bench/report"),
            spp_benchmark::SeedPart::Name(&key.task),
            spp_benchmark::SeedPart::Name(&key.split),
            spp_benchmark::SeedPart::Name(&key.regime),
            spp_benchmark::SeedPart::Name(&key.agent),
            spp_benchmark::SeedPart::Name(what),
        ],
    )
}

/// The table rows of every group at `budgets`.
pub fn rows(groups: &BTreeMap<GroupKey, Vec<Vec<EvalRecord>>>, budgets: &[u64]) -> Vec<Row> {
    groups
        .iter()
        .map(|(key, runs)| {
            let at_budget = budgets
                .iter()
                .map(|&b| {
                    let v: Vec<f64> = runs.iter().filter_map(|r| success_at_budget(r, b)).collect();
                    estimate(&v, seed_of(key, &format!("budget-{b}")))
                })
                .collect();
            let last: Vec<&EvalRecord> =
                runs.iter().filter_map(|r| r.iter().max_by_key(|e| e.total_steps)).collect();
            let succ: Vec<f64> = last.iter().map(|e| e.success_rate).collect();
            let resets: Vec<f64> = last.iter().map(|e| e.total_resets as f64).collect();
            Row {
                key: key.clone(),
                at_budget,
                final_success: estimate(&succ, seed_of(key, "final")),
                final_resets: estimate(&resets, seed_of(key, "resets")),
                final_steps: last.first().map_or(0, |e| e.total_steps),
            }
        })
        .collect()
}

/// `0.42 [0.30, 0.55]` (or `-`).
pub fn cell(e: &Option<Estimate>, digits: usize) -> String {
    match e {
        None => "-".into(),
        Some(e) => format!("{:.d$} [{:.d$}, {:.d$}]", e.value, e.low, e.high, d = digits),
    }
}

/// The table as Markdown.
pub fn markdown(rows: &[Row], budgets: &[u64]) -> String {
    let mut header =
        vec!["task".to_string(), "split".into(), "regime".into(), "agent".into(), "seeds".into()];
    header.extend(budgets.iter().map(|b| format!("success @ {b} resets")));
    header.extend(["final success".into(), "final resets".into(), "final steps".into()]);
    let mut s = format!("| {} |\n|{}|\n", header.join(" | "), vec!["---"; header.len()].join("|"));
    for r in rows {
        let n = r.final_success.map_or(0, |e| e.n);
        let mut cells = vec![
            r.key.task.clone(),
            r.key.split.clone(),
            r.key.regime_label(),
            r.key.agent.clone(),
            n.to_string(),
        ];
        cells.extend(r.at_budget.iter().map(|e| cell(e, 3)));
        cells.extend([
            cell(&r.final_success, 3),
            cell(&r.final_resets, 0),
            r.final_steps.to_string(),
        ]);
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    s.push_str(
        "\nValues: mean [min, max] over seeds; from 5 seeds up, interquartile mean [95 % stratified-bootstrap interval]. \
         Success at B resets = the last checkpoint whose reset count is at most B.\n",
    );
    s
}

/// The table as CSV (value, low and high in separate columns).
pub fn csv(rows: &[Row], budgets: &[u64]) -> String {
    let mut s = String::from("task,split,regime,agent,seeds");
    for b in budgets {
        s.push_str(&format!(",success_at_{b},low_at_{b},high_at_{b}"));
    }
    s.push_str(",final_success,final_low,final_high,final_resets,final_steps\n");
    let trip = |e: &Option<Estimate>| {
        e.map_or(",,".to_string(), |e| format!("{},{},{}", e.value, e.low, e.high))
    };
    for r in rows {
        let n = r.final_success.map_or(0, |e| e.n);
        s.push_str(&format!(
            "{},{},{},{},{n}",
            r.key.task,
            r.key.split,
            r.key.regime_label(),
            r.key.agent
        ));
        for e in &r.at_budget {
            s.push_str(&format!(",{}", trip(e)));
        }
        s.push_str(&format!(
            ",{},{},{}\n",
            trip(&r.final_success),
            r.final_resets.map_or(String::new(), |e| e.value.to_string()),
            r.final_steps
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(steps: u64, resets: u64, success: f64) -> EvalRecord {
        crate::test_eval(steps, resets, success)
    }

    #[test]
    fn success_at_a_budget_is_a_step_function_of_the_checkpoints() {
        let evals = [eval(100, 4, 0.1), eval(200, 30, 0.4), eval(300, 45, 0.6)];
        assert_eq!(success_at_budget(&evals, 3), None);
        assert_eq!(success_at_budget(&evals, 4), Some(0.1));
        assert_eq!(success_at_budget(&evals, 40), Some(0.4));
        assert_eq!(success_at_budget(&evals, 1000), Some(0.6));
        assert_eq!(budgets(4, 450), [4, 40, 400]);
        assert_eq!(budgets(16, 10), [16]);
    }
}
