//! Named state vectors a task exposes after every step for the near-irreversibility measures.

/// Named vectors such as `hand` or `obj`, refilled in place after every step.
///
/// The buffers are reused between steps so that reading the state allocates nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeasureState {
    entries: Vec<(&'static str, Vec<f32>)>,
}

impl MeasureState {
    /// Sets (or overwrites) the vector stored under `key`.
    pub fn set(&mut self, key: &'static str, values: &[f32]) {
        match self.entries.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => {
                v.clear();
                v.extend_from_slice(values);
            }
            None => self.entries.push((key, values.to_vec())),
        }
    }

    /// The vector stored under `key`.
    pub fn get(&self, key: &str) -> Option<&[f32]> {
        self.entries.iter().find(|(k, _)| *k == key).map(|(_, v)| v.as_slice())
    }

    /// All entries in the order they were first set.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &[f32])> {
        self.entries.iter().map(|(k, v)| (*k, v.as_slice()))
    }

    /// Number of keys.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no key is set.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_overwrites_in_place_and_keeps_key_order() {
        let mut m = MeasureState::default();
        m.set("hand", &[1.0, 2.0, 3.0]);
        m.set("obj", &[4.0]);
        m.set("hand", &[5.0, 6.0, 7.0]);
        assert_eq!(m.get("hand"), Some(&[5.0, 6.0, 7.0][..]));
        assert_eq!(m.iter().map(|(k, _)| k).collect::<Vec<_>>(), ["hand", "obj"]);
        assert_eq!(m.get("peg"), None);
    }
}
