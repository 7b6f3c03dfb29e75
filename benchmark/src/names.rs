//! Unknown-name errors with a "did you mean" suggestion and the list of accepted names.

use std::fmt;

use thiserror::Error;

/// An unknown name (task, split, regime, agent, option) with the closest match and the accepted
/// names.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub struct UnknownName {
    /// What kind of name it is (`task`, `split`, `regime`, ...).
    pub what: String,
    /// The name given.
    pub given: String,
    /// The closest accepted name, when one is close enough to be a likely typo.
    pub suggestion: Option<String>,
    /// Every accepted name.
    pub accepted: Vec<String>,
}

impl UnknownName {
    /// Builds the error, choosing the suggestion among `accepted`.
    pub fn new<S: AsRef<str>>(what: &str, given: &str, accepted: &[S]) -> Self {
        let accepted: Vec<String> = accepted.iter().map(|s| s.as_ref().to_string()).collect();
        Self {
            what: what.to_string(),
            given: given.to_string(),
            suggestion: closest(given, &accepted).map(str::to_string),
            accepted,
        }
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} `{}`", self.what, self.given)?;
        if let Some(s) = &self.suggestion {
            write!(f, " (did you mean `{s}`?)")?;
        }
        write!(f, "; accepted: {}", self.accepted.join(", "))
    }
}

/// The candidate closest to `given` by edit distance, if it is within a third of its length
/// (at least 2 edits), or the candidate that `given` is a prefix of.
pub fn closest<'a>(given: &str, candidates: &'a [String]) -> Option<&'a str> {
    let given_lower = given.to_lowercase();
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        let d = strsim::damerau_levenshtein(&given_lower, &c.to_lowercase());
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c.as_str()));
        }
    }
    let (d, c) = best?;
    let limit = (c.chars().count() / 3).max(2);
    if d <= limit || (given.len() >= 2 && c.starts_with(given)) {
        Some(c)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_the_closest_name_and_lists_all() {
        let e = UnknownName::new("split", "obj-od", &["train", "pos-ood", "obj-ood"]);
        assert_eq!(e.suggestion.as_deref(), Some("obj-ood"));
        assert_eq!(
            e.to_string(),
            "unknown split `obj-od` (did you mean `obj-ood`?); accepted: train, pos-ood, obj-ood"
        );
    }

    #[test]
    fn no_suggestion_for_a_far_name() {
        let e = UnknownName::new("task", "zzzzzzzz", &["spp", "sawyer-peg"]);
        assert_eq!(e.suggestion, None);
        assert!(!e.to_string().contains("did you mean"));
    }
}
