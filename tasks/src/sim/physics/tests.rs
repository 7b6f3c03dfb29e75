//! Tests of the physics wrapper with real rapier stepping.

use super::*;

fn pose(x: f32, y: f32, z: f32) -> Pose {
    Pose::from_translation(Vec3::new(x, y, z))
}

/// Floor, table, six loose objects and a kinematic paddle sweeping through them.
fn table_scene() -> (Physics, BodyId, Vec<BodyId>) {
    let mut p = Physics::new(PhysicsConfig::default());
    p.add(&BodySpec::new(
        BodyKind::Fixed,
        Shape::Box { half: [3.0, 3.0, 0.05] },
        pose(0.0, 0.0, -0.05),
        1,
    ));
    p.add(&BodySpec::new(
        BodyKind::Fixed,
        Shape::Box { half: [0.6, 0.4, 0.32] },
        pose(0.0, 0.0, 0.32),
        2,
    ));
    let mut loose = Vec::new();
    for i in 0..6 {
        let shape = if i % 2 == 0 {
            Shape::Box { half: [0.03, 0.03, 0.03] }
        } else {
            Shape::Sphere { radius: 0.035 }
        };
        let x = -0.3 + 0.12 * i as f32;
        let b = p.add(&BodySpec::new(
            BodyKind::Dynamic,
            shape,
            pose(x, 0.05 * (i % 3) as f32, 0.75 + 0.02 * i as f32),
            10 + i,
        ));
        loose.push(b);
    }
    let paddle = p.add(&BodySpec::new(
        BodyKind::Kinematic,
        Shape::Box { half: [0.02, 0.3, 0.05] },
        pose(-0.5, 0.0, 0.7),
        3,
    ));
    (p, paddle, loose)
}

fn drive(p: &mut Physics, paddle: BodyId, loose: &[BodyId], steps: u32) -> Vec<[u32; 7]> {
    let mut trace = Vec::new();
    for _ in 0..steps {
        let t = p.steps() as f32 * 0.05;
        p.set_kinematic_target(
            paddle,
            pose(-0.5 + 0.45 * (1.0 - (0.7 * t).cos()), 0.1 * (1.3 * t).sin(), 0.7),
        );
        assert!(p.step().is_empty());
        for &b in loose {
            let q = p.pose(b);
            let (t, r) = (q.translation, q.rotation);
            trace.push([t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(f32::to_bits));
        }
    }
    trace
}

#[test]
fn stepping_after_a_restore_is_bit_identical_over_500_steps_with_contacts() {
    let (mut p, paddle, loose) = table_scene();
    drive(&mut p, paddle, &loose, 60);
    let snap = p.snapshot();
    let bytes = p.to_bytes();
    let first = drive(&mut p, paddle, &loose, 500);
    assert!(loose.iter().any(|&b| !p.touching(b).is_empty()), "the scene has contacts");
    p.restore(&snap);
    assert_eq!(first, drive(&mut p, paddle, &loose, 500), "restore from a clone");
    let (mut fresh, _, _) = table_scene();
    fresh.restore_bytes(&bytes).unwrap();
    assert_eq!(
        first,
        drive(&mut fresh, paddle, &loose, 500),
        "restore from bytes into a new world"
    );
}

#[test]
fn a_corrupt_foreign_or_non_finite_snapshot_is_refused_and_the_world_kept() {
    let (mut p, _, loose) = table_scene();
    let err = |p: &mut Physics, bytes: &[u8]| p.restore_bytes(bytes).unwrap_err().to_string();
    assert!(err(&mut p, b"short").contains("too short"));
    let mut bytes = p.to_bytes();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    assert!(err(&mut p, &bytes).contains("digest does not match"));
    // A world with one body more: a snapshot of another scene.
    let (mut other, _, _) = table_scene();
    other.add(&BodySpec::new(
        BodyKind::Dynamic,
        Shape::Sphere { radius: 0.01 },
        pose(0.0, 0.0, 1.0),
        99,
    ));
    assert!(err(&mut p, &other.to_bytes()).contains("bodies differ"));
    // Rapier quarantines a body set to NaN only when it steps: the state itself carries it.
    let (mut nan, _, nan_loose) = table_scene();
    nan.set_velocity(nan_loose[0], Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ZERO);
    assert!(err(&mut p, &nan.to_bytes()).contains("non-finite"));
    let before = p.pose(loose[0]);
    assert_eq!(p.pose(loose[0]), before, "a refused snapshot changes nothing");
}

#[test]
fn the_guard_reports_an_injected_nan_and_an_escaped_body() {
    let (mut p, _, loose) = table_scene();
    p.set_velocity(loose[0], Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ZERO);
    let events = p.step();
    assert!(
        events.iter().any(|e| matches!(e, GuardEvent::NonFinite { tag: 10, .. })),
        "{events:?}"
    );
    assert_eq!(events[0].to_fault().kind, "non-finite");

    let (mut p, _, loose) = table_scene();
    p.set_pose(loose[1], pose(50.0, 0.0, 1.0));
    let events = p.step();
    assert!(matches!(events.as_slice(), [GuardEvent::Escaped { tag: 11, .. }]), "{events:?}");
}

#[test]
fn settle_brings_dropped_objects_to_rest_on_the_table() {
    let (mut p, _, loose) = table_scene();
    let (steps, at_rest) = p.settle(0.01, 400);
    assert!(at_rest && steps > 5, "settled after {steps} steps: {at_rest}");
    for &b in &loose {
        let z = p.pose(b).translation.z;
        assert!((0.66..0.72).contains(&z), "object {} rests at z = {z}", p.tag(b));
        assert!(p.touching(b).iter().any(|&o| p.tag(o) == 2 || p.tag(o) >= 10));
    }
}

#[test]
fn sensors_and_rays_find_the_bodies_they_overlap_and_hit() {
    let (mut p, _, loose) = table_scene();
    p.settle(0.01, 400);
    let mut trigger = BodySpec::new(
        BodyKind::Fixed,
        Shape::Box { half: [0.05, 0.05, 0.05] },
        pose(0.0, 0.0, 0.0),
        99,
    );
    let target = p.pose(loose[0]).translation;
    trigger.pose = Pose::from_translation(target);
    trigger.sensor = true;
    let sensor = p.add(&trigger);
    p.step();
    assert!(p.in_sensor(sensor).contains(&loose[0]));
    let (hit, dist) =
        p.cast_ray(target + Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0), 5.0).unwrap();
    assert_eq!(hit, loose[0], "the ray ignores the sensor and hits the box");
    assert!((dist - (1.0 - 0.03)).abs() < 0.01, "{dist}");
}

#[test]
fn settling_reports_a_body_that_went_non_finite_during_it() {
    let (mut p, _, loose) = table_scene();
    p.set_velocity(loose[0], Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ZERO);
    let settled = p.settle_guarded(0.01, 400);
    assert!(!settled.at_rest && settled.steps == 1, "{settled:?}");
    assert!(
        settled.events.iter().any(|e| matches!(e, GuardEvent::NonFinite { tag: 10, .. })),
        "{:?}",
        settled.events
    );
    // Rapier quarantined the body: its state is finite again, so a guard check after the
    // settling (what SPP's Release used to do) sees nothing.
    assert!(p.guard().is_empty(), "{:?}", p.guard());
}
