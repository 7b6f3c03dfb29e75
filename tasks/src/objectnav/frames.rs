//! A small per-env cache of rendered views. The house is static, so the view is a pure
//! function of the house and the exact pose (the key holds the position's bits): a cached
//! frame is the very image a new render would give, and the same seed gives the same
//! observations whether a frame came from the cache or the renderer. Turning back, a failed
//! move, a refused tilt and End all revisit a pose.

use std::collections::VecDeque;

use spp_benchmark::Image;

use super::motion::Pose;

/// Frames kept per env (about 150 KB each at 224x224).
pub const FRAME_CACHE: usize = 24;

/// The exact pose a frame was rendered at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameKey {
    house: usize,
    x: u32,
    y: u32,
    heading: u8,
    tilt: i8,
}

impl FrameKey {
    /// The key of `pose` in house `house`.
    pub fn of(house: usize, pose: &Pose) -> Self {
        Self {
            house,
            x: pose.x.to_bits(),
            y: pose.y.to_bits(),
            heading: pose.heading,
            tilt: pose.tilt,
        }
    }
}

/// The most recently rendered frames, newest last.
#[derive(Default)]
pub struct FrameCache {
    frames: VecDeque<(FrameKey, Image)>,
    hits: u64,
    misses: u64,
}

impl FrameCache {
    /// The frame at `key`, if kept (counts a hit or a miss).
    pub fn get(&mut self, key: &FrameKey) -> Option<&Image> {
        match self.frames.iter().position(|(k, _)| k == key) {
            Some(i) => {
                self.hits += 1;
                let entry = self.frames.remove(i).expect("found above");
                self.frames.push_back(entry);
                self.frames.back().map(|(_, image)| image)
            }
            None => {
                self.misses += 1;
                None
            }
        }
    }

    /// Keeps `image` as the frame at `key`, dropping the oldest beyond [`FRAME_CACHE`].
    pub fn insert(&mut self, key: FrameKey, image: Image) {
        if self.frames.len() == FRAME_CACHE {
            self.frames.pop_front();
        }
        self.frames.push_back((key, image));
    }

    /// (hits, misses) so far.
    pub fn stats(&self) -> (u64, u64) {
        (self.hits, self.misses)
    }
}
