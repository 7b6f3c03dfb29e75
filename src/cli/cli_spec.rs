//! `spp-bench cli-spec` (hidden): every subcommand's arguments as JSON, read from the clap
//! definitions themselves, so the property tests generate argument vectors from what the CLI
//! really accepts (tests/integration/cli_properties.rs).

use anyhow::Result;
use clap::CommandFactory;
use serde_json::{json, Value};

use super::Cli;

/// One argument: its id, flag, whether it takes a value, its accepted values and whether a
/// value may be a comma-separated list.
fn arg_spec(a: &clap::Arg) -> Value {
    let takes_value = a.get_action().takes_values();
    json!({
        "id": a.get_id().as_str(),
        "long": a.get_long(),
        "positional": a.is_positional(),
        "takes_value": takes_value,
        "required": a.is_required_set(),
        "multiple": a.get_num_args().is_some_and(|n| n.max_values() > 1)
            || matches!(a.get_action(), clap::ArgAction::Append),
        "delimiter": a.get_value_delimiter().map(|c| c.to_string()),
        "possible_values": a.get_possible_values().iter().map(|v| v.get_name().to_string()).collect::<Vec<_>>(),
    })
}

/// Prints the subcommands (nested ones as `bench harness`) with their arguments.
pub fn cli_spec() -> Result<()> {
    let mut out = Vec::new();
    fn walk(prefix: &[String], cmd: &clap::Command, out: &mut Vec<Value>) {
        for sub in cmd.get_subcommands().filter(|s| s.get_name() != "cli-spec") {
            let mut path = prefix.to_vec();
            path.push(sub.get_name().to_string());
            if sub.has_subcommands() {
                walk(&path, sub, out);
            } else {
                let args: Vec<Value> = sub
                    .get_arguments()
                    .filter(|a| !matches!(a.get_id().as_str(), "help" | "version"))
                    .map(arg_spec)
                    .collect();
                out.push(json!({"command": path, "args": args}));
            }
        }
    }
    walk(&[], &Cli::command(), &mut out);
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
