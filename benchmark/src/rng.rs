//! Seeded, named random streams and the documented evaluation-task seed hash.
//!
//! Every random draw in spp-bench comes from a [`StreamRng`] created by [`stream`] from a root
//! seed and a name (plus an index such as the env number). Seeds are derived with 64-bit FNV-1a
//! over the little-endian root seed and the labels, finished with the SplitMix64 mixer, so they
//! are stable across platforms, Rust versions and thread counts.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::task_id::TaskId;

/// The generator behind every stream: ChaCha8, serialisable for checkpoints.
pub type StreamRng = ChaCha8Rng;

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

fn fnv1a(mut hash: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(FNV_PRIME);
    }
    hash
}

/// The SplitMix64 finaliser: spreads FNV's weak low bits over the whole word.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// One label of a derived seed: a name or a number.
#[derive(Clone, Copy, Debug)]
pub enum SeedPart<'a> {
    /// A name such as `"goal"`; hashed as its UTF-8 bytes followed by a 0 byte.
    Name(&'a str),
    /// A number such as an env index; hashed as 8 little-endian bytes.
    Index(u64),
}

/// Derives a seed from `root` and `parts` (FNV-1a 64 + SplitMix64).
pub fn derive_seed(root: u64, parts: &[SeedPart<'_>]) -> u64 {
    let mut h = fnv1a(FNV_OFFSET, &root.to_le_bytes());
    for part in parts {
        h = match part {
            SeedPart::Name(s) => fnv1a(fnv1a(h, s.as_bytes()), &[0]),
            SeedPart::Index(i) => fnv1a(h, &i.to_le_bytes()),
        };
    }
    splitmix64(h)
}

/// The random stream `name` of entity `index` under `root` (for example env 3's `"goal"` stream).
pub fn stream(root: u64, name: &str, index: u64) -> StreamRng {
    StreamRng::seed_from_u64(derive_seed(root, &[SeedPart::Name(name), SeedPart::Index(index)]))
}

/// The seed of evaluation task `index` of `split` of `task`: the one documented hash.
///
/// `derive_seed(0, [Name("spp-bench/eval"), Name(task id with version), Name(split), Index(i)])`.
/// It depends on nothing else (not the agent, the regime, the run seed or the thread count), so
/// every entry is evaluated on the same tasks.
pub fn eval_task_seed(task: &TaskId, split: &str, index: u64) -> u64 {
    let id = task.to_string();
    derive_seed(
        0,
        &[
            SeedPart::Name("spp-bench/eval"),
            SeedPart::Name(&id),
            SeedPart::Name(split),
            SeedPart::Index(index),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_reproducible_and_distinct_by_name_and_index() {
        let a: u64 = stream(1, "goal", 0).random();
        assert_eq!(a, stream(1, "goal", 0).random::<u64>());
        assert_ne!(a, stream(1, "goal", 1).random::<u64>());
        assert_ne!(a, stream(1, "reset", 0).random::<u64>());
        assert_ne!(a, stream(2, "goal", 0).random::<u64>());
    }

    #[test]
    fn name_boundaries_matter() {
        let ab = derive_seed(0, &[SeedPart::Name("ab"), SeedPart::Name("c")]);
        let a_bc = derive_seed(0, &[SeedPart::Name("a"), SeedPart::Name("bc")]);
        assert_ne!(ab, a_bc);
    }

    #[test]
    fn eval_seed_is_pinned() {
        const PINNED: u64 = 0x790f_bd5a_e673_0e36; // also computed by an independent Python script
                                                   // Pinned so that a change of the hash (which would change every published number) fails.
        let id = TaskId::new("line", 1);
        assert_eq!(eval_task_seed(&id, "train", 0), eval_task_seed(&id, "train", 0));
        assert_ne!(eval_task_seed(&id, "train", 0), eval_task_seed(&id, "far", 0));
        assert_ne!(
            eval_task_seed(&id, "train", 0),
            eval_task_seed(&TaskId::new("line", 2), "train", 0)
        );
        assert_eq!(
            eval_task_seed(&id, "train", 0),
            PINNED,
            "got {:#x}",
            eval_task_seed(&id, "train", 0)
        );
    }
}
