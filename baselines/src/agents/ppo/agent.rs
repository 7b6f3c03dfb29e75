//! The PPO agent: acts on the K envs in lockstep, stores the rollout, updates every `rollout`
//! locksteps, evaluates greedily or by sampling, and saves / loads everything needed to
//! continue bit-identically (weights and Adam moments as safetensors; rollout, normaliser,
//! counters and streams as JSON).

use std::path::Path;

use candle_core::{Device, Tensor};
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use spp_benchmark::{
    stream, ActInput, ActMode, Action, Agent, AgentError, Space, StreamRng, TaskSpec, Transition,
};

use super::buffer::{Rollout, CONTINUES, TERMINATED, TRUNCATED};
use super::config::PpoConfig;
use super::features::{feature_len, goal_span, push_features, RunningNorm};
use super::images::{push_views, to_tensor};
use super::net::{Extras, Inputs, Net, Output};
use super::params::{Adam, Params};
use super::prompt::{bag_of_words, push_tokens};
use super::update::{Learner, UpdateStats};
use super::PpoError;

mod checkpoint;
mod memory;
mod state_check;

/// What `act` in training left for `observe`.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Pending {
    feats: Vec<f32>,
    actions: Vec<u32>,
    logp: Vec<f32>,
    values: Vec<f32>,
    policy: Vec<u8>,
    #[serde(default)]
    tokens: Vec<u32>,
    #[serde(skip)]
    images: Vec<u8>,
}

/// Everything besides the tensors, saved as JSON.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct State {
    config: PpoConfig,
    norm: RunningNorm,
    rollout: Rollout,
    pending: Option<Pending>,
    rng: StreamRng,
    env_steps: u64,
    updates: u64,
    adam_t: u64,
    last: UpdateStats,
    /// GRU state per training env (recurrent networks).
    #[serde(default)]
    hidden: Vec<f32>,
}

/// PPO with an MLP actor-critic over the vector observations.
pub struct PpoAgent {
    state: State,
    /// Camera names the CNN reads (empty in state mode).
    views: Vec<String>,
    /// Loaded from a checkpoint for evaluation: `run` does not train it by default.
    frozen: bool,
    inputs: usize,
    params: Params,
    /// One network, or one per goal kind (`two_policy`).
    nets: Vec<Net>,
    adam: Adam,
    /// GRU state per evaluation env slot (an episode starts from zeros).
    eval_hidden: std::collections::HashMap<usize, Vec<f32>>,
}

/// Which network acts on `obs`: the second (backward goals) under `two_policy`.
fn policy_of(obs: &spp_benchmark::Observation, policies: usize) -> usize {
    usize::from(policies > 1 && obs.goal_kind == Some(spp_benchmark::GoalKind::Backward))
}

fn err(e: PpoError) -> AgentError {
    match e {
        PpoError::Incompatible(m) => AgentError::Incompatible(m),
        other => AgentError::Other(other.to_string()),
    }
}

impl PpoAgent {
    /// A fresh agent for a task with `spec`.
    pub fn new(spec: &TaskSpec, config: PpoConfig) -> Result<Self, PpoError> {
        config.validate().map_err(PpoError::Incompatible)?;
        let nvec: Vec<usize> = match &spec.action_space {
            Space::Discrete { n } => vec![*n as usize],
            Space::MultiDiscrete { nvec } => nvec.iter().map(|n| *n as usize).collect(),
            Space::Box(_) => {
                return Err(PpoError::Incompatible(
                    "PPO here has categorical heads only; the task's actions are continuous".into(),
                ))
            }
        };
        let inputs = feature_len(&spec.observation_space);
        let mut init = StreamRng::seed_from_u64(config.seed);
        let mut params = Params::default();
        let views: Vec<String> =
            spec.observation_space.cameras.iter().map(|c| c.name.clone()).collect();
        let extras = Extras {
            images: (!views.is_empty()).then_some((views.len(), config.image_size, config.cnn)),
            prompt: (config.prompt_dim > 0).then_some((config.prompt_vocab, config.prompt_dim)),
            recurrent: (config.recurrent > 0).then_some(config.recurrent),
            goal: (!views.is_empty()).then(|| goal_span(&spec.observation_space)),
        };
        let h = config.hidden;
        let mut nets = vec![Net::new(&mut params, "", inputs, h, nvec.clone(), extras, &mut init)?];
        if config.two_policy {
            nets.push(Net::new(&mut params, "pi1.", inputs, h, nvec, extras, &mut init)?);
        }
        let adam = Adam::new(&params)?;
        let state = State {
            norm: RunningNorm::new(inputs),
            rollout: Rollout::default(),
            pending: None,
            rng: stream(config.seed, "ppo-minibatch", 0),
            env_steps: 0,
            updates: 0,
            adam_t: 0,
            last: UpdateStats::default(),
            hidden: Vec::new(),
            config,
        };
        let eval_hidden = Default::default();
        Ok(Self { state, views, frozen: false, inputs, params, nets, adam, eval_hidden })
    }

    /// The agent saved in the checkpoint folder `dir` (its `ppo.json` and tensors), for
    /// evaluation (`learns` is false, so `run` evaluates it unless given `--train-steps`).
    pub fn from_checkpoint(spec: &TaskSpec, dir: &Path) -> Result<Self, AgentError> {
        let ck = |e: String| AgentError::Checkpoint { path: dir.display().to_string(), message: e };
        let text = std::fs::read(dir.join("ppo.json")).map_err(|e| ck(e.to_string()))?;
        let state: State =
            serde_json::from_slice(&text).map_err(|e| ck(format!("ppo.json: {e}")))?;
        let mut agent = Self::new(spec, state.config).map_err(err)?;
        agent.load(dir)?;
        agent.frozen = true;
        Ok(agent)
    }

    /// Env steps learned from.
    pub fn env_steps(&self) -> u64 {
        self.state.env_steps
    }

    /// Updates made.
    pub fn updates(&self) -> u64 {
        self.state.updates
    }

    fn features(&self, input: &ActInput<'_>) -> Vec<f32> {
        let mut f = Vec::with_capacity(input.observations.len() * self.inputs);
        for o in input.observations {
            push_features(o, &mut f);
        }
        f
    }

    /// The resized camera views of observations (empty in state mode).
    fn images_of<'o>(&self, obs: impl Iterator<Item = &'o spp_benchmark::Observation>) -> Vec<u8> {
        let mut out = Vec::new();
        if !self.views.is_empty() {
            for o in obs {
                push_views(o, &self.views, self.state.config.image_size, &mut out);
            }
        }
        out
    }

    /// The prompts' word buckets (empty without a prompt embedding).
    fn tokens_of<'o>(&self, obs: impl Iterator<Item = &'o spp_benchmark::Observation>) -> Vec<u32> {
        let mut out = Vec::new();
        if self.state.config.prompt_dim > 0 {
            for o in obs {
                push_tokens(&o.prompt, self.state.config.prompt_vocab, &mut out);
            }
        }
        out
    }

    /// The network inputs of feature rows, their camera views and prompt tokens.
    fn inputs(&self, feats: &[f32], images: &[u8], tokens: &[u32]) -> Result<Inputs, PpoError> {
        let c = &self.state.config;
        let n = feats.len() / self.inputs;
        Ok(Inputs {
            feats: Tensor::from_slice(feats, (n, self.inputs), &Device::Cpu)?,
            images: (!self.views.is_empty())
                .then(|| to_tensor(images, c.image_size))
                .transpose()?,
            prompts: (c.prompt_dim > 0)
                .then(|| bag_of_words(tokens, c.prompt_vocab))
                .transpose()?,
            hidden: None,
        })
    }

    /// Samples (or takes the most likely) action per row of `logits`.
    fn choose(&self, logits: &[Vec<f32>], rngs: &mut [StreamRng], greedy: bool) -> Vec<Vec<u32>> {
        logits
            .iter()
            .zip(rngs.iter_mut())
            .map(|(row, rng)| {
                let mut offset = 0;
                self.nets[0]
                    .nvec
                    .iter()
                    .map(|&n| {
                        let l = &row[offset..offset + n];
                        offset += n;
                        pick(l, rng, greedy)
                    })
                    .collect()
            })
            .collect()
    }

    /// Values of `inputs`, row i from the network `which[i]`.
    fn values(&self, inputs: &Inputs, which: &[usize]) -> Result<Vec<f32>, PpoError> {
        let mut per: Vec<Vec<f32>> = Vec::with_capacity(self.nets.len());
        for n in &self.nets {
            per.push(n.value(inputs)?.to_vec1::<f32>()?);
        }
        Ok(which.iter().enumerate().map(|(i, &k)| per[k][i]).collect())
    }

    fn update_now(&mut self, next: &Inputs, which: &[usize]) -> Result<(), PpoError> {
        let envs = which.len();
        let bootstrap = self.values(next, which)?;
        let lr = self.state.config.lr_at(self.state.env_steps);
        let mut learner = Learner {
            config: &self.state.config,
            nets: &self.nets,
            params: &self.params,
            adam: &mut self.adam,
            rng: &mut self.state.rng,
        };
        self.state.last = learner.update(&self.state.rollout, envs, self.inputs, &bootstrap, lr)?;
        self.state.rollout.clear();
        self.state.updates += 1;
        Ok(())
    }

    fn act_inner(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, PpoError> {
        let mut feats = self.features(&input);
        let images = self.images_of(input.observations.iter());
        let tokens = self.tokens_of(input.observations.iter());
        let which: Vec<usize> =
            input.observations.iter().map(|o| policy_of(o, self.nets.len())).collect();
        // A checkpoint loaded as an agent acts in training phases (calibrate probes it) but
        // never learns: no normaliser update, no rollout, no update.
        let train = matches!(input.mode, ActMode::Train) && !self.frozen;
        if train {
            self.state.norm.update(&feats);
        }
        self.state.norm.apply(&mut feats, self.state.config.input_min_spread);
        let mut inputs = self.inputs(&feats, &images, &tokens)?;
        let hidden = self.hidden_before(&input, train);
        inputs.hidden = self.hidden_tensor(&hidden)?;
        if train && self.state.rollout.steps >= self.state.config.rollout {
            self.update_now(&inputs, &which)?;
        }
        if train && self.state.rollout.steps == 0 {
            self.state.rollout.hidden0 = hidden;
        }
        let outs: Vec<Output> =
            self.nets.iter().map(|n| n.forward(&inputs)).collect::<Result<_, _>>()?;
        if let Some(h) = &outs[0].hidden {
            let h = h.flatten_all()?.to_vec1::<f32>()?;
            if train {
                self.state.hidden = h;
            } else {
                let w = self.state.config.recurrent;
                for (i, env) in input.envs.iter().enumerate() {
                    self.eval_hidden.insert(*env, h[i * w..(i + 1) * w].to_vec());
                }
            }
        }
        let per_rows: Vec<Vec<Vec<f32>>> =
            outs.iter().map(|o| o.logits.to_vec2::<f32>()).collect::<Result<_, _>>()?;
        let rows: Vec<Vec<f32>> =
            which.iter().enumerate().map(|(i, &k)| per_rows[k][i].clone()).collect();
        let greedy = matches!(input.mode, ActMode::Eval { greedy: true });
        let chosen = self.choose(&rows, input.rngs, greedy);
        if train {
            let flat: Vec<u32> = chosen.iter().flatten().copied().collect();
            let dims = self.nets[0].nvec.len();
            let a = Tensor::from_slice(&flat, (chosen.len(), dims), &Device::Cpu)?;
            let mut logps = Vec::new();
            let mut vals = Vec::new();
            for (net, out) in self.nets.iter().zip(&outs) {
                logps.push(net.log_prob_entropy(&out.logits, &a)?.0.to_vec1::<f32>()?);
                vals.push(out.value.to_vec1::<f32>()?);
            }
            let pick = |v: &[Vec<f32>]| -> Vec<f32> {
                which.iter().enumerate().map(|(i, &k)| v[k][i]).collect()
            };
            self.state.pending = Some(Pending {
                feats,
                actions: flat,
                logp: pick(&logps),
                values: pick(&vals),
                policy: which.iter().map(|&k| k as u8).collect(),
                tokens,
                images,
            });
        }
        Ok(chosen
            .into_iter()
            .map(|a| if a.len() == 1 { Action::Discrete(a[0]) } else { Action::MultiDiscrete(a) })
            .collect())
    }

    fn observe_inner(&mut self, transitions: &[Transition]) -> Result<(), PpoError> {
        if self.frozen {
            return Ok(());
        }
        let p = self.state.pending.take().ok_or_else(|| {
            PpoError::Incompatible("observe without a training act before it".into())
        })?;
        if p.values.len() != transitions.len() {
            return Err(PpoError::Incompatible(format!(
                "acted on {} envs, observed {}",
                p.values.len(),
                transitions.len()
            )));
        }
        // Bootstrap values of truncated phases, from the observation before the switch.
        let mut final_feats = Vec::new();
        let mut which = Vec::new();
        let mut nets_of = Vec::new();
        for (i, t) in transitions.iter().enumerate() {
            if t.truncated && !t.terminated {
                if let Some(o) = &t.final_observation {
                    push_features(o, &mut final_feats);
                    which.push(i);
                    nets_of.push(policy_of(o, self.nets.len()));
                }
            }
        }
        let mut trunc = vec![0f32; transitions.len()];
        if !which.is_empty() {
            self.state.norm.apply(&mut final_feats, self.state.config.input_min_spread);
            let finals = || which.iter().filter_map(|&i| transitions[i].final_observation.as_ref());
            let final_images = self.images_of(finals());
            let final_tokens = self.tokens_of(finals());
            let mut inputs = self.inputs(&final_feats, &final_images, &final_tokens)?;
            // The state after the step that led to the final observation.
            let w = self.state.config.recurrent;
            let rows: Vec<f32> = which
                .iter()
                .flat_map(|&i| self.state.hidden[i * w..(i + 1) * w].iter().copied())
                .collect();
            inputs.hidden = self.hidden_tensor(&rows)?;
            let v = self.values(&inputs, &nets_of)?;
            for (k, &i) in which.iter().enumerate() {
                trunc[i] = v[k];
            }
        }
        let r = &mut self.state.rollout;
        r.feats.extend_from_slice(&p.feats);
        r.actions.extend_from_slice(&p.actions);
        r.logp.extend_from_slice(&p.logp);
        r.values.extend_from_slice(&p.values);
        r.policy.extend_from_slice(&p.policy);
        r.tokens.extend_from_slice(&p.tokens);
        r.images.extend_from_slice(&p.images);
        for (i, t) in transitions.iter().enumerate() {
            r.rewards.push(t.reward);
            r.ends.push(if t.terminated {
                TERMINATED
            } else if t.truncated {
                TRUNCATED
            } else {
                CONTINUES
            });
            r.trunc_values.push(trunc[i]);
            r.resets.push(t.reset);
        }
        let w = self.state.config.recurrent;
        for (i, t) in transitions.iter().enumerate() {
            if w > 0 && t.reset {
                self.state.hidden[i * w..(i + 1) * w].fill(0.0);
            }
        }
        r.steps += 1;
        self.state.env_steps += transitions.len() as u64;
        Ok(())
    }
}

/// A categorical draw from logits (or the arg-max when `greedy`).
fn pick(logits: &[f32], rng: &mut StreamRng, greedy: bool) -> u32 {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    if greedy {
        return logits.iter().position(|l| *l == max).unwrap_or(0) as u32;
    }
    let w: Vec<f64> = logits.iter().map(|l| f64::from(l - max).exp()).collect();
    let total: f64 = w.iter().sum();
    let mut u = rng.random::<f64>() * total;
    for (i, wi) in w.iter().enumerate() {
        if u < *wi {
            return i as u32;
        }
        u -= wi;
    }
    (w.len() - 1) as u32
}

impl Agent for PpoAgent {
    fn name(&self) -> String {
        "ppo".into()
    }

    fn act(&mut self, input: ActInput<'_>) -> Result<Vec<Action>, AgentError> {
        self.act_inner(input).map_err(err)
    }

    fn observe(&mut self, transitions: &[Transition]) -> Result<(), AgentError> {
        self.observe_inner(transitions).map_err(err)
    }

    fn learns(&self) -> bool {
        !self.frozen
    }

    fn params(&self) -> serde_json::Value {
        serde_json::to_value(&self.state.config).unwrap_or_default()
    }

    fn save(&self, dir: &Path) -> Result<(), AgentError> {
        self.save_checkpoint(dir)
    }

    fn load(&mut self, dir: &Path) -> Result<(), AgentError> {
        self.load_checkpoint(dir)
    }
}
