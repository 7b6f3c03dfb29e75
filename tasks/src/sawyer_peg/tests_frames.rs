//! Sawyer-Peg's state-mode vector: the reference's low-dim frames, stacked newest first,
//! kept by snapshots and cleared by resets.

use spp_benchmark::{Observation, Task};

use super::frames::{FRAME_LEN, STACK};
use super::layout::FINGER_OPEN;
use super::tests::{act, env, in_domain};
use super::world::SawyerPegTask;

#[test]
fn the_state_vector_stacks_the_reference_frames_newest_first_and_a_reset_clears_them() {
    let mut t = env(in_domain(), 5);
    let frames = |t: &mut SawyerPegTask| {
        let mut o = Observation::default();
        t.observe(&mut o).expect("observe");
        let v = o.state.expect("state mode has the stacked frames");
        assert_eq!(v.len(), FRAME_LEN * STACK);
        v.chunks(FRAME_LEN).map(<[f32]>::to_vec).collect::<Vec<_>>()
    };
    let first = frames(&mut t);
    // tcp_center, tcp_dist (1 open), obj_pos (the peg head), target.
    let want: Vec<f32> = [
        t.tcp().to_array().to_vec(),
        vec![(t.opening() / FINGER_OPEN) as f32],
        t.peg_head().to_array().to_vec(),
        t.goal_position().to_array().to_vec(),
    ]
    .concat();
    assert_eq!(first[0], want);
    assert!(first.iter().all(|f| *f == first[0]), "after a reset the first frame fills the stack");
    let mut seen = vec![first[0].clone()];
    for _ in 0..5 {
        t.step(&act([3, 0, 2], 1.0)).unwrap();
        let now = frames(&mut t);
        seen.insert(0, now[0].clone());
        let expect: Vec<Vec<f32>> =
            (0..STACK).map(|i| seen[i.min(seen.len() - 1)].clone()).collect();
        assert_eq!(now, expect, "current frame first, then the frames before it");
    }
    assert_ne!(seen[0], seen[1], "the hand moved");
    // A snapshot keeps the stack; a reset clears it.
    let snap = t.snapshot().unwrap();
    let before = frames(&mut t);
    t.reset(6).unwrap();
    let fresh = frames(&mut t);
    assert!(fresh.iter().all(|f| *f == fresh[0]));
    t.restore(&snap).unwrap();
    assert_eq!(frames(&mut t), before);
}
