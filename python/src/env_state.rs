//! The state behind one Python vector env: the lockstep core, its settings, the pending
//! reset requests and where phase records go.

use spp_benchmark::harness::{Lockstep, LockstepConfig, ResolvedEnd, Workers};
use spp_benchmark::results::{MemoryOutput, RunOutput};
use spp_benchmark::{
    ActInput, ActMode, Action, Agent, ObsMode, StreamRng, TaskFactory, TaskOptions, TaskSpec,
    Transition,
};

use crate::obs::ObsLayout;
use crate::run_state::RunState;
use crate::viewer::Viewer;

/// When an ended phase is resolved (Gymnasium's autoreset modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Autoreset {
    /// The step after a phase end resolves it: that env is not stepped, its reward is 0.
    NextStep,
    /// The ending step resolves it; the ended phase's last observation is in the info.
    SameStep,
}

/// What the envs are built from.
#[derive(Clone, Debug)]
pub struct EnvSettings {
    pub regime: String,
    pub obs_mode: ObsMode,
    pub options: TaskOptions,
    pub num_envs: usize,
    pub seed: u64,
    pub threads: usize,
    pub autoreset: Autoreset,
    /// The split resets draw from (`None`: the training split).
    pub split: Option<String>,
    /// What follows every reset.
    pub start: spp_benchmark::harness::EpisodeStart,
}

/// The task's scripted oracle with one seeded stream per env (named `oracle`, so drawing from
/// it never moves the agent's or the regime's streams).
pub struct Oracle {
    pub agent: Box<dyn Agent>,
    pub rngs: Vec<StreamRng>,
}

/// Which scripted oracle `oracle_actions` asks: the task's forward or backward one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// The forward oracle (solves the task).
    Forward,
    /// The backward oracle (back into the start-state support).
    Backward,
}

impl Direction {
    /// Parses `forward` or `backward`, or the error naming both.
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "forward" => Ok(Direction::Forward),
            "backward" => Ok(Direction::Backward),
            other => Err(format!("oracle direction `{other}`; accepted: forward, backward")),
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    fn name(self) -> &'static str {
        match self {
            Direction::Forward => "oracle",
            Direction::Backward => "backward oracle",
        }
    }
}

/// What one call of `step` produced.
pub struct StepOutput {
    pub transitions: Vec<Transition>,
    pub resolved: Vec<ResolvedEnd>,
}

/// The vector env's state.
pub struct EnvState {
    pub factory: &'static dyn TaskFactory,
    pub settings: EnvSettings,
    pub spec: TaskSpec,
    pub layout: ObsLayout,
    pub core: Option<Lockstep>,
    pub requests: Vec<bool>,
    pub out: Box<dyn RunOutput + Send>,
    pub run: Option<RunState>,
    /// The twin that renders `render()` frames in state mode (built at the first call).
    pub viewer: Option<Viewer>,
    /// The task's scripted oracles (forward, backward) and their per-env `oracle` streams
    /// (each built at its first `oracle_actions` call, dropped at the next start).
    pub oracles: [Option<Oracle>; 2],
    pub closed: bool,
}

impl EnvState {
    /// (Re)builds the K envs with `seed`: a new run of K initial resets.
    pub fn start(&mut self, seed: u64) -> Result<(), spp_benchmark::harness::HarnessError> {
        let s = &self.settings;
        let workers = Workers::new(s.threads)
            .map_err(|e| spp_benchmark::harness::HarnessError::Config(format!("threads: {e}")))?;
        let config = LockstepConfig {
            seed,
            num_envs: s.num_envs,
            obs_mode: s.obs_mode,
            options: s.options.clone(),
            split: s.split.clone(),
            start: s.start,
        };
        let regime = s.regime.clone();
        let core = Lockstep::new(self.factory, &config, workers, &|spec| {
            crate::registry::regime(&regime, spec)
        })?;
        self.settings.seed = seed;
        self.core = Some(core);
        self.oracles = Default::default();
        self.requests = vec![false; self.settings.num_envs];
        if self.run.is_none() {
            self.out = Box::new(MemoryOutput::default());
        }
        Ok(())
    }

    /// The task's scripted oracle's actions (`direction`'s) for the current observations
    /// (built at the first call with per-env `oracle` streams of the run seed). A scripted
    /// oracle takes microseconds per env, so callers need not release the GIL for it (the
    /// lockstep core is not `Sync`, so it could not be lent to a GIL-free closure anyway).
    pub fn oracle_actions(&mut self, direction: Direction) -> Result<Vec<Action>, String> {
        let slot = &mut self.oracles[direction.index()];
        if slot.is_none() {
            let agent = match direction {
                Direction::Forward => self.factory.oracle(&self.spec),
                Direction::Backward => self.factory.backward_oracle(&self.spec),
            }
            .ok_or_else(|| {
                format!("task `{}` has no scripted {}", self.spec.id, direction.name())
            })?;
            let seed = self.settings.seed;
            let rngs = (0..self.settings.num_envs)
                .map(|i| spp_benchmark::stream(seed, "oracle", i as u64))
                .collect();
            *slot = Some(Oracle { agent, rngs });
        }
        let oracle = slot.as_mut().expect("built above");
        let core = self.core.as_mut().ok_or("call reset() first")?;
        let privileged = core.privileged_states();
        oracle
            .agent
            .act(ActInput {
                observations: core.observations(),
                envs: core.env_ids(),
                phase_start: core.phase_start(),
                rngs: &mut oracle.rngs,
                privileged: &privileged,
                mode: ActMode::Train,
            })
            .map_err(|e| format!("{}: {e}", direction.name()))
    }

    /// One call of the vector env's `step` (with the GIL released): resolves and steps per
    /// the autoreset mode.
    pub fn step(
        &mut self,
        actions: Vec<Action>,
    ) -> Result<StepOutput, spp_benchmark::harness::HarnessError> {
        let core = self.core.as_mut().expect("checked by the caller");
        let requests = &mut self.requests;
        let mut wants = |i: usize| std::mem::take(&mut requests[i]);
        match self.settings.autoreset {
            Autoreset::NextStep => {
                let pending: Vec<bool> = (0..core.num_envs()).map(|i| core.is_pending(i)).collect();
                let resolved =
                    core.resolve_phase_ends(&|i| pending[i], &mut wants, self.out.as_mut(), None)?;
                let actions: Vec<Option<Action>> = actions
                    .into_iter()
                    .zip(&pending)
                    .map(|(a, &p)| if p { None } else { Some(a) })
                    .collect();
                let transitions = core.step(&actions)?;
                Ok(StepOutput { transitions, resolved })
            }
            Autoreset::SameStep => {
                let transitions = core.step(&actions.into_iter().map(Some).collect::<Vec<_>>())?;
                let resolved =
                    core.resolve_phase_ends(&|_| true, &mut wants, self.out.as_mut(), None)?;
                Ok(StepOutput { transitions, resolved })
            }
        }
    }

    /// Resolves every pending phase end without stepping (the single env's `reset()` after
    /// a phase end).
    pub fn resolve(&mut self) -> Result<Vec<ResolvedEnd>, spp_benchmark::harness::HarnessError> {
        let core = self.core.as_mut().expect("checked by the caller");
        let requests = &mut self.requests;
        core.resolve_phase_ends(
            &|_| true,
            &mut |i| std::mem::take(&mut requests[i]),
            self.out.as_mut(),
            None,
        )
    }
}
