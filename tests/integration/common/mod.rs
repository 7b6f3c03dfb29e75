//! Helpers shared by the integration tests: scripted agents and a line-world trainer builder.
#![allow(dead_code)]

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

use spp_benchmark::harness::{TrainConfig, Trainer};
use spp_benchmark::{
    ActInput, Action, Agent, AgentError, ObsMode, Observation, TaskFactory, Transition,
};

/// Always takes the same action (1 = stay, 0 = left, 2 = right on the line world).
pub struct Constant(pub u32);

impl Agent for Constant {
    fn name(&self) -> String {
        format!("constant-{}", self.0)
    }
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        Ok(vec![Action::Discrete(self.0); input.observations.len()])
    }
}

/// Stays put and asks for a reset at every phase end.
pub struct AlwaysReset;

impl Agent for AlwaysReset {
    fn name(&self) -> String {
        "always-reset".into()
    }
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        Ok(vec![Action::Discrete(1); input.observations.len()])
    }
    fn wants_reset(&mut self, _env: usize) -> bool {
        true
    }
}

/// A stateful "learner": its actions depend on everything it has observed, so a resumed run
/// matches an uninterrupted one only if its state is saved and loaded exactly.
#[derive(Default)]
pub struct Tally {
    pub steps: u64,
    pub reward_bits: u64,
}

impl Agent for Tally {
    fn name(&self) -> String {
        "tally".into()
    }
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        use rand::Rng;
        let bias = (self.reward_bits ^ self.steps) % 3;
        Ok(input
            .rngs
            .iter_mut()
            .map(|r| Action::Discrete(((r.random_range(0..3u64) + bias) % 3) as u32))
            .collect())
    }
    fn observe(&mut self, transitions: &[Transition]) -> Result<(), AgentError> {
        for t in transitions {
            self.steps += 1;
            self.reward_bits = self.reward_bits.rotate_left(5) ^ u64::from(t.reward.to_bits());
        }
        Ok(())
    }
    fn learns(&self) -> bool {
        true
    }
    fn save(&self, dir: &Path) -> Result<(), AgentError> {
        std::fs::write(dir.join("tally.txt"), format!("{} {}", self.steps, self.reward_bits))
            .map_err(|e| AgentError::Other(e.to_string()))
    }
    fn load(&mut self, dir: &Path) -> Result<(), AgentError> {
        let text = std::fs::read_to_string(dir.join("tally.txt"))
            .map_err(|e| AgentError::Other(e.to_string()))?;
        let mut it = text.split(' ').map(|s| s.parse::<u64>().unwrap());
        self.steps = it.next().unwrap();
        self.reward_bits = it.next().unwrap();
        Ok(())
    }
}

/// Records the first observation of every evaluation episode.
pub struct EvalStarts<A: Agent> {
    pub inner: A,
    pub starts: Vec<Observation>,
}

impl<A: Agent> Agent for EvalStarts<A> {
    fn name(&self) -> String {
        self.inner.name()
    }
    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        if matches!(input.mode, spp_benchmark::ActMode::Eval { .. }) {
            for (o, &first) in input.observations.iter().zip(input.phase_start) {
                if first {
                    self.starts.push(o.clone());
                }
            }
        }
        self.inner.act(input)
    }
    fn observe(&mut self, t: &[Transition]) -> Result<(), AgentError> {
        self.inner.observe(t)
    }
    fn wants_reset(&mut self, env: usize) -> bool {
        self.inner.wants_reset(env)
    }
    fn uses_privileged_state(&self) -> bool {
        self.inner.uses_privileged_state()
    }
}

/// The line world's factory.
pub fn line() -> Box<dyn TaskFactory> {
    Box::new(spp_tasks::line::LineWorldFactory::new().unwrap())
}

/// A training config on the line world with no slip (deterministic dynamics).
pub fn config(
    num_envs: usize,
    train_steps: u64,
    eval_every: u64,
    eval_splits: &[&str],
) -> TrainConfig {
    TrainConfig {
        seed: 7,
        num_envs,
        train_steps,
        eval_every,
        eval_splits: eval_splits.iter().map(|s| s.to_string()).collect(),
        split_eval_every: Default::default(),
        eval_episodes: Some(12),
        eval_batch: 5,
        greedy: false,
        obs_mode: ObsMode::State,
        options: [("slip".to_string(), "0".to_string())].into(),
        interrupt_at_step: None,
        parallelism: Default::default(),
    }
}

/// A trainer under the named regime.
pub fn trainer<'f>(
    factory: &'f dyn TaskFactory,
    config: TrainConfig,
    threads: usize,
    regime: &str,
) -> Trainer<'f> {
    let regime = regime.to_string();
    Trainer::new(factory, config, threads, &move |spec| spp_baselines::build_regime(&regime, spec))
        .unwrap()
}

/// Runs the `spp-bench` binary with `args`. Every error it prints is checked
/// ([`error_message_faults`]): each cause said once, every OS error with its path; so every CLI
/// error any integration test provokes is checked.
pub fn bench(args: &[&str]) -> Output {
    let o =
        Command::new(env!("CARGO_BIN_EXE_spp-bench")).args(args).output().expect("spp-bench runs");
    checked(o, args)
}

/// [`bench`] run in the folder `cwd`.
pub fn bench_in(cwd: &Path, args: &[&str]) -> Output {
    let o = Command::new(env!("CARGO_BIN_EXE_spp-bench"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("spp-bench runs");
    checked(o, args)
}

/// `o` after its error lines passed [`error_message_faults`].
fn checked(o: Output, args: &[&str]) -> Output {
    let text = String::from_utf8_lossy(&o.stderr);
    for line in text.lines().filter(|l| l.starts_with("error: ")) {
        let faults = error_message_faults(line);
        assert!(faults.is_empty(), "spp-bench {args:?} printed `{line}`: {faults:?}");
    }
    o
}

/// What is wrong with an error line: a clause (text between `: `) said twice, or an OS error
/// (`(os error N)`) with no path or operation before it.
pub fn error_message_faults(line: &str) -> Vec<String> {
    let text = line.strip_prefix("error: ").unwrap_or(line);
    let clauses: Vec<&str> = text.split(": ").map(str::trim).collect();
    let mut faults = Vec::new();
    for (i, c) in clauses.iter().enumerate() {
        if c.len() >= 12 && clauses[..i].contains(c) {
            faults.push(format!("`{c}` is said twice"));
        }
        if c.contains("(os error") {
            let before = &clauses[..i];
            let named =
                before.iter().any(|b| b.contains('/') || b.contains('.') || b.contains("cannot "));
            if !named {
                faults.push(format!("the OS error `{c}` names no path"));
            }
        }
    }
    faults
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn read_all(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<_> =
        walk(dir).into_iter().map(|p| (p.display().to_string(), fs::read(&p).unwrap())).collect();
    files.sort();
    files
}

pub fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// The spec of `factory`'s training split in state mode.
pub fn spec_of(factory: &dyn TaskFactory) -> spp_benchmark::TaskSpec {
    let options = spp_benchmark::TaskOptions::new();
    spp_runner::training_spec(factory, spp_benchmark::ObsMode::State, &options).unwrap()
}

/// A short line-world run into `out/<id>`: `train_steps` steps with a checkpoint every 200, K = 2,
/// `episodes` evaluation episodes (`extra` appended).
pub fn line_run(out: &Path, id: &str, train_steps: &str, episodes: &str, extra: &[&str]) -> Output {
    let out = out.to_str().unwrap();
    let base = [
        "run",
        "--split",
        "far",
        "--train-steps",
        train_steps,
        "--eval-every",
        "200",
        "--episodes",
        episodes,
        "--envs",
        "2",
        "--out",
        out,
        "--run-id",
        id,
        "--quiet",
    ];
    bench(&[&base[..], extra].concat())
}

/// Runs each `spp-bench` command line, which must fail with a message containing its text and
/// leave nothing in `out`.
pub fn assert_each_fails(cases: &[(&[&str], &str)], out: &Path) {
    for (args, expected) in cases {
        let o = bench(args);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
    }
    assert_eq!(std::fs::read_dir(out).unwrap().count(), 0, "a failed run left files behind");
}
