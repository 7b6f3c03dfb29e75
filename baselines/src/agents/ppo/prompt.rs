//! The prompt as words: each word (lower-cased, numbers dropped, since the goal vector carries
//! them) hashed into one of `vocab` buckets, up to [`PROMPT_TOKENS`] per prompt; the network
//! learns an embedding per bucket and averages the prompt's words (a bag of words). The
//! paper's frozen CLIP text encoder is not available offline.

use candle_core::{Device, Tensor};

/// Word slots per prompt (longer prompts keep their first words).
pub const PROMPT_TOKENS: usize = 12;

/// FNV-1a 64 of a word.
fn hash(word: &str) -> u64 {
    word.bytes()
        .fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3))
}

/// Appends the [`PROMPT_TOKENS`] bucket ids of `prompt` (padding is `vocab`, which no word
/// takes).
pub fn push_tokens(prompt: &str, vocab: usize, out: &mut Vec<u32>) {
    let start = out.len();
    let words = prompt
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty() && !w.chars().all(|c| c.is_ascii_digit()))
        .take(PROMPT_TOKENS);
    for w in words {
        out.push((hash(&w.to_lowercase()) % vocab as u64) as u32);
    }
    out.resize(start + PROMPT_TOKENS, vocab as u32);
}

/// The bag-of-words matrix `[n, vocab]` of token rows: each row's word counts divided by its
/// number of words, so that `bag x table` is the mean word embedding (zero for an empty prompt).
pub fn bag_of_words(tokens: &[u32], vocab: usize) -> Result<Tensor, candle_core::Error> {
    let n = tokens.len() / PROMPT_TOKENS;
    let mut bag = vec![0f32; n * vocab];
    for (row, words) in tokens.chunks(PROMPT_TOKENS).enumerate() {
        let real: Vec<usize> = words.iter().map(|&t| t as usize).filter(|&t| t < vocab).collect();
        for &t in &real {
            bag[row * vocab + t] += 1.0 / real.len() as f32;
        }
    }
    Tensor::from_vec(bag, (n, vocab), &Device::Cpu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_hash_to_buckets_and_numbers_are_dropped() {
        let mut a = Vec::new();
        push_tokens("Put Apple into (0.31, -1.2).", 64, &mut a);
        let mut b = Vec::new();
        push_tokens("put apple into", 64, &mut b);
        assert_eq!(a, b, "case and numbers do not matter");
        assert_eq!(a.len(), PROMPT_TOKENS);
        assert_eq!(a[3..], [64; PROMPT_TOKENS - 3]);
        let mut c = Vec::new();
        push_tokens("Put Mug into Bowl.", 64, &mut c);
        assert_ne!(a[1], c[1], "apple and mug take different buckets here");
        let bag = bag_of_words(&[a, c.clone()].concat(), 64).unwrap().to_vec2::<f32>().unwrap();
        assert!((bag[0].iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert!((bag[1][c[3] as usize] - 0.25).abs() < 1e-6, "bowl is one of four words");
    }
}
