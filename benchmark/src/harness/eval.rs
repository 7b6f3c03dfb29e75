//! Checkpoint evaluation: the frozen agent on a split's seeded tasks, episodic, task goals only.
//!
//! Task `i` of a split is reset with [`eval_task_seed`]`(task id, split, i)`; its task goal is
//! drawn from the stream `"goal"` of that seed and the agent's actions from its stream
//! `"agent"`. Evaluation resets are never counted and the agent never learns here.

use std::collections::BTreeMap;

use crate::agent::{ActInput, ActMode, Agent};
use crate::goal::GoalKind;
use crate::harness::events::HarnessEvents;
use crate::harness::workers::Workers;
use crate::harness::HarnessError;
use crate::observation::Observation;
use crate::record::{RecordError, RecordedStep, Recording};
use crate::rng::{eval_task_seed, stream, StreamRng};
use crate::scene::ScenePrimitive;
use crate::space::{Action, Space};
use crate::stats::wilson_interval;
use crate::task::{Task, TaskId};

/// One buffered step of a recorded episode: observation, scene, action, reward, success.
type RecordedEntry = (Observation, Vec<ScenePrimitive>, Action, f32, bool);

/// How to evaluate one split.
#[derive(Clone, Debug)]
pub struct EvalSpec {
    /// The task's versioned ID (part of every task seed).
    pub task: TaskId,
    /// Split name (part of every task seed).
    pub split: String,
    /// Number of seeded tasks.
    pub episodes: u32,
    /// Step budget of an episode.
    pub episode_len: u32,
    /// Greedy actions instead of sampled ones.
    pub greedy: bool,
}

/// The result of one evaluation episode.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeResult {
    /// Task index in the split.
    pub index: u32,
    /// The task goal was achieved.
    pub success: bool,
    /// Sum of rewards.
    pub return_: f64,
    /// Steps taken.
    pub length: u32,
    /// Task metrics at the episode end.
    pub metrics: BTreeMap<String, f64>,
    /// The episode ended in a simulation fault (counted a failure and recorded).
    pub fault: bool,
}

/// Aggregates of one evaluated split.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalSummary {
    /// Episodes, in task order.
    pub episodes: Vec<EpisodeResult>,
    /// Successful episodes.
    pub successes: u32,
    /// Success rate.
    pub success_rate: f64,
    /// 95 % Wilson interval.
    pub success_ci95: (f64, f64),
    /// Mean return.
    pub mean_return: f64,
    /// Mean length.
    pub mean_length: f64,
    /// Mean of each task metric.
    pub metrics: BTreeMap<String, f64>,
    /// Episodes that ended in a simulation fault.
    pub faults: u32,
}

impl EvalSummary {
    fn from_episodes(episodes: Vec<EpisodeResult>) -> Self {
        let n = episodes.len().max(1) as f64;
        let successes = episodes.iter().filter(|e| e.success).count() as u32;
        let mut metrics = BTreeMap::new();
        for e in &episodes {
            for (k, v) in &e.metrics {
                *metrics.entry(k.clone()).or_insert(0.0) += v / n;
            }
        }
        Self {
            successes,
            success_rate: f64::from(successes) / n,
            success_ci95: wilson_interval(u64::from(successes), episodes.len() as u64),
            mean_return: episodes.iter().map(|e| e.return_).sum::<f64>() / n,
            mean_length: episodes.iter().map(|e| f64::from(e.length)).sum::<f64>() / n,
            metrics,
            faults: episodes.iter().filter(|e| e.fault).count() as u32,
            episodes,
        }
    }

    /// The `eval.jsonl` record of this summary of `spec`, taken at checkpoint `checkpoint`
    /// after `total_steps` training steps and `total_resets` resets.
    pub fn record(
        &self,
        spec: &EvalSpec,
        checkpoint: u64,
        total_steps: u64,
        total_resets: u64,
    ) -> crate::results::EvalRecord {
        crate::results::EvalRecord {
            checkpoint,
            total_steps,
            total_resets,
            split: spec.split.clone(),
            episodes: spec.episodes,
            successes: self.successes,
            success_rate: self.success_rate,
            success_ci95: self.success_ci95,
            mean_return: self.mean_return,
            mean_length: self.mean_length,
            metrics: self.metrics.clone(),
            episode_success: self.success_string(),
            faults: self.faults,
        }
    }

    /// Per-episode success as a string of `1`/`0` in task order.
    pub fn success_string(&self) -> String {
        self.episodes.iter().map(|e| if e.success { '1' } else { '0' }).collect()
    }
}

struct Running {
    index: u32,
    return_: f64,
    length: u32,
    first: bool,
    done: bool,
    success: bool,
    fault: bool,
}

/// A chunk's episodes as they start: first observations, agent streams, running records and
/// official seeds, one each per task.
type ChunkStart = (Vec<Observation>, Vec<StreamRng>, Vec<Running>, Vec<u64>);

/// Resets `tasks` to the chunk of episodes from `start` on (each on its official seed, with its
/// task goal).
fn start_chunk(
    tasks: &mut [Box<dyn Task>],
    spec: &EvalSpec,
    start: u32,
    workers: &Workers,
) -> Result<ChunkStart, HarnessError> {
    let n = tasks.len();
    let mut obs: Vec<Observation> = vec![Observation::default(); n];
    let mut rngs: Vec<StreamRng> = Vec::with_capacity(n);
    let mut running: Vec<Running> = Vec::with_capacity(n);
    let seeds: Vec<u64> = (0..n)
        .map(|j| eval_task_seed(&spec.task, &spec.split, u64::from(start) + j as u64))
        .collect();
    let started = workers.map3(tasks, &mut obs, &seeds, |_, task, o, &seed| {
        task.reset(seed)?;
        let goal = task.sample_goal(GoalKind::Task, &mut stream(seed, "goal", 0));
        task.set_goal(&goal)?;
        task.observe(o)?;
        Ok::<(), crate::task::TaskError>(())
    });
    for (j, r) in started.into_iter().enumerate() {
        r.map_err(|e| HarnessError::task(j, e))?;
        rngs.push(stream(seeds[j], "agent", 0));
        running.push(Running {
            index: start + j as u32,
            return_: 0.0,
            length: 0,
            first: true,
            done: false,
            success: false,
            fault: false,
        });
    }
    Ok((obs, rngs, running, seeds))
}

/// Hands the chunk's recorded episodes to the recorder whole, in task order.
fn hand_over_recorded(
    rec: &mut Recording<'_>,
    split: &str,
    running: &[Running],
    seeds: &[u64],
    recorded: &[bool],
    buffers: &[Vec<RecordedEntry>],
) -> Result<(), HarnessError> {
    let record_err = |e: RecordError| HarnessError::Config(e.to_string());
    for j in (0..running.len()).filter(|&j| recorded[j]) {
        let r = &running[j];
        rec.recorder.begin_episode(split, r.index, seeds[j]).map_err(record_err)?;
        for (k, (o, scene, a, reward, success)) in buffers[j].iter().enumerate() {
            let step = RecordedStep {
                step: k as u32,
                observation: o,
                action: a,
                reward: *reward,
                success: *success,
                scene,
            };
            rec.recorder.step(&step).map_err(record_err)?;
        }
        rec.recorder.end_episode(r.success, r.return_, r.length).map_err(record_err)?;
    }
    Ok(())
}

/// Evaluates `agent` on `spec`, running up to `pool.len()` tasks in lockstep at a time.
///
/// The pool's instances must have been built for the split in evaluation mode. Episodes run
/// in chunks of the pool size; results are merged in task order.
pub fn evaluate(
    pool: &mut [Box<dyn Task>],
    agent: &mut dyn Agent,
    spec: &EvalSpec,
    workers: &Workers,
    events: &mut dyn HarnessEvents,
    mut recording: Option<&mut Recording<'_>>,
) -> Result<EvalSummary, HarnessError> {
    assert!(!pool.is_empty(), "evaluation needs at least one task instance");
    let privileged_agent = agent.uses_privileged_state();
    let action_space = pool[0].spec().action_space.clone();
    let mut results = Vec::with_capacity(spec.episodes as usize);
    events.eval_started(&spec.split, spec.episodes);
    let mut start = 0u32;
    while start < spec.episodes {
        let n = (spec.episodes - start).min(pool.len() as u32) as usize;
        let tasks = &mut pool[..n];
        let (mut obs, mut rngs, mut running, seeds) = start_chunk(tasks, spec, start, workers)?;
        // Recorded episodes are buffered and handed over whole, in task order, at the chunk's
        // end, so a recorder sees one episode at a time.
        let recorded: Vec<bool> = running
            .iter()
            .map(|r| recording.as_ref().is_some_and(|rec| rec.episodes.contains(&r.index)))
            .collect();
        let mut buffers: Vec<Vec<RecordedEntry>> = vec![Vec::new(); n];
        let mut active: Vec<usize> = (0..n).collect();
        while !active.is_empty() {
            let mut chunk = Chunk {
                tasks: &mut *tasks,
                obs: &mut obs,
                rngs: &mut rngs,
                running: &mut running,
                recorded: &recorded,
                buffers: &mut buffers,
            };
            let per_slot = chunk.actions(&active, agent, spec, &action_space, privileged_agent)?;
            chunk.step(&per_slot, spec, workers)?;
            active.retain(|&j| !running[j].done);
        }
        if let Some(rec) = recording.as_mut() {
            hand_over_recorded(rec, &spec.split, &running, &seeds, &recorded, &buffers)?;
        }
        for (j, r) in running.into_iter().enumerate() {
            results.push(EpisodeResult {
                index: r.index,
                success: r.success,
                return_: r.return_,
                length: r.length,
                metrics: tasks[j].episode_metrics(),
                fault: r.fault,
            });
        }
        start += n as u32;
        events.eval_progress(start);
    }
    Ok(EvalSummary::from_episodes(results))
}

/// The episodes of one evaluation chunk while they run, one slot per task instance.
struct Chunk<'a> {
    tasks: &'a mut [Box<dyn Task>],
    obs: &'a mut [Observation],
    rngs: &'a mut [StreamRng],
    running: &'a mut [Running],
    recorded: &'a [bool],
    buffers: &'a mut [Vec<RecordedEntry>],
}

impl Chunk<'_> {
    /// The agent's validated actions for the `active` slots (`None` for the others).
    fn actions(
        &mut self,
        active: &[usize],
        agent: &mut dyn Agent,
        spec: &EvalSpec,
        action_space: &Space,
        privileged_agent: bool,
    ) -> Result<Vec<Option<Action>>, HarnessError> {
        let act_obs: Vec<Observation> =
            active.iter().map(|&j| std::mem::take(&mut self.obs[j])).collect();
        let mut act_rngs: Vec<StreamRng> = active.iter().map(|&j| self.rngs[j].clone()).collect();
        let phase_start: Vec<bool> = active.iter().map(|&j| self.running[j].first).collect();
        let privileged: Vec<Vec<f32>> = if privileged_agent {
            active.iter().map(|&j| self.tasks[j].privileged_state()).collect()
        } else {
            Vec::new()
        };
        let actions = agent
            .act(ActInput {
                observations: &act_obs,
                envs: active,
                phase_start: &phase_start,
                rngs: &mut act_rngs,
                privileged: &privileged,
                mode: ActMode::Eval { greedy: spec.greedy },
            })
            .map_err(HarnessError::Agent)?;
        if actions.len() != active.len() {
            return Err(HarnessError::ActionCount { got: actions.len(), expected: active.len() });
        }
        for (k, (&j, o)) in active.iter().zip(act_obs).enumerate() {
            self.obs[j] = o;
            self.rngs[j] = act_rngs[k].clone();
            self.running[j].first = false;
        }
        let mut per_slot: Vec<Option<Action>> = vec![None; self.tasks.len()];
        for (&j, a) in active.iter().zip(actions) {
            action_space
                .validate(&a)
                .map_err(|error| HarnessError::invalid_action(j, error, action_space))?;
            per_slot[j] = Some(a);
        }
        Ok(per_slot)
    }

    /// Steps every slot with an action on the workers, buffers recorded steps and ends the
    /// episodes that succeeded, terminated, faulted or ran out of steps.
    fn step(
        &mut self,
        per_slot: &[Option<Action>],
        spec: &EvalSpec,
        workers: &Workers,
    ) -> Result<(), HarnessError> {
        let before: Vec<Option<(Observation, Vec<ScenePrimitive>)>> = (0..self.tasks.len())
            .map(|j| {
                (self.recorded[j] && per_slot[j].is_some()).then(|| {
                    let mut scene = Vec::new();
                    self.tasks[j].scene_primitives(&mut scene);
                    (self.obs[j].clone(), scene)
                })
            })
            .collect();
        let outcomes = workers.map3(self.tasks, self.obs, per_slot, |_, task, o, a| match a {
            None => Ok(None),
            Some(a) => {
                let out = task.step(a)?;
                task.observe(o)?;
                Ok(Some(out))
            }
        });
        for (j, out) in outcomes.into_iter().enumerate() {
            let Some(out) = out.map_err(|e| HarnessError::task(j, e))? else { continue };
            if let (Some((o, scene)), Some(a)) = (&before[j], &per_slot[j]) {
                self.buffers[j].push((
                    o.clone(),
                    scene.clone(),
                    a.clone(),
                    out.reward,
                    out.success,
                ));
            }
            let r = &mut self.running[j];
            r.return_ += f64::from(out.reward);
            r.length += 1;
            if out.fault.is_some() {
                r.done = true;
                r.fault = true;
            } else if out.success || out.terminated {
                r.done = true;
                r.success = out.success;
            } else if r.length >= spec.episode_len {
                r.done = true;
            }
        }
        Ok(())
    }
}
