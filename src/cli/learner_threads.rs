//! The learner's share of `--threads`: candle, which runs the PPO networks, keeps its own CPU
//! threads, a matrix-product pool sized by `RAYON_NUM_THREADS` and an element-wise pool sized by
//! `CANDLE_NUM_THREADS`, each every physical core of the machine when unset (and then it reads
//! `/proc/cpuinfo` again at every matrix product). A run asked to use N threads gives both N, so
//! two one-thread runs on two cores do not each keep workers busy on both. Candle's results do
//! not depend on its thread counts (`tests/integration/determinism.rs`): this changes speed only.

/// The variables that size candle's pools (the harness sizes its own pool explicitly).
const LEARNER_THREAD_VARS: [&str; 2] = ["RAYON_NUM_THREADS", "CANDLE_NUM_THREADS"];

/// Sets each of candle's thread-count variables to `threads` unless the user set it; called
/// before the run starts any thread or touches candle (which reads them when it builds its pools).
pub fn give_learner_threads(threads: usize) {
    for name in LEARNER_THREAD_VARS {
        if std::env::var_os(name).is_none() {
            std::env::set_var(name, threads.to_string());
        }
    }
}
