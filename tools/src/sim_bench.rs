//! Speed of the simulation layer on a 60-object table scene (`spp-bench bench sim`).

use std::time::Instant;

use glam::Vec3;
use rapier3d::math::Pose;
use spp_tasks::sim::figure::Figure;
use spp_tasks::sim::physics::{BodyKind, BodySpec, Physics, PhysicsConfig};
use spp_tasks::sim::render::{
    Camera, Light, Material, Pattern, RenderError, Renderer, Scene, View,
};
use spp_tasks::sim::shapes::Shape;

/// The 60-body scene: floor, table and 58 loose objects on the table.
pub fn table_scene() -> Physics {
    let mut p = Physics::new(PhysicsConfig::default());
    let at = |x: f32, y: f32, z: f32| Pose::from_translation(Vec3::new(x, y, z));
    p.add(&BodySpec::new(
        BodyKind::Fixed,
        Shape::Box { half: [3.0, 3.0, 0.05] },
        at(0.0, 0.0, -0.05),
        1,
    ));
    p.add(&BodySpec::new(
        BodyKind::Fixed,
        Shape::Box { half: [0.8, 0.5, 0.32] },
        at(0.0, 0.0, 0.32),
        2,
    ));
    for i in 0..58u32 {
        let shape = match i % 3 {
            0 => Shape::Box { half: [0.025, 0.02, 0.02] },
            1 => Shape::Sphere { radius: 0.025 },
            _ => Shape::Cylinder { radius: 0.02, half_length: 0.025 },
        };
        let (x, y) = (-0.7 + 0.1 * (i % 15) as f32, -0.4 + 0.2 * (i / 15) as f32);
        p.add(&BodySpec::new(BodyKind::Dynamic, shape, at(x, y, 0.7), 10 + i));
    }
    p
}

/// The render scene of a physics world, with a material per tag.
pub fn scene_of(p: &Physics) -> Scene {
    let mut s = Scene {
        lights: vec![Light::Directional {
            direction: [0.4, 0.3, 1.0],
            color: [1.0, 1.0, 1.0],
            intensity: 1.0,
        }],
        ambient: [0.35, 0.35, 0.35],
        background: [0.7, 0.75, 0.8],
        ..Default::default()
    };
    s.add_physics(p, |tag| {
        let color = [0.3 + 0.1 * (tag % 7) as f32, 0.5, 0.9 - 0.1 * (tag % 5) as f32];
        Material::patterned(color, Pattern::ALL[(tag % 5) as usize])
    });
    s
}

fn time<F: FnMut()>(n: u32, mut f: F) -> f64 {
    f();
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_secs_f64() / f64::from(n)
}

/// Runs every measurement; `scale` multiplies the repetitions.
pub fn run(scale: u32) -> Result<(Vec<Figure>, String), RenderError> {
    let mut out = Vec::new();
    let mut fig =
        |name: &str, value: f64, unit| out.push(Figure { name: name.into(), value, unit });
    let mut p = table_scene();
    p.settle(0.01, 300);
    // Keep the objects awake so the step cost is the worst case (a robot keeps touching them).
    let loose: Vec<_> = p.bodies().filter(|(_, tag)| *tag >= 10).map(|(b, _)| b).collect();
    let step = time(200 * scale, || {
        for &b in &loose {
            {
                let (v, w) = p.velocity(b);
                p.set_velocity(b, v, w);
            }
        }
        p.step();
    });
    fig("physics control step (3 substeps, 60 bodies, awake)", step * 1e6, "us");
    let snap = p.snapshot();
    fig(
        "physics snapshot",
        time(2000 * scale, || drop(std::hint::black_box(p.snapshot()))) * 1e6,
        "us",
    );
    fig("physics restore", time(2000 * scale, || p.restore(&snap)) * 1e6, "us");

    let mut r = Renderer::new()?;
    let adapter =
        format!("{} ({}, {})", r.adapter().name, r.adapter().driver, r.adapter().device_type);
    let scene = scene_of(&p);
    let cam = |w, h, i: usize| {
        Camera::look_at(
            Vec3::new(1.2 - 0.02 * i as f32, 0.9, 1.3),
            Vec3::new(0.0, 0.0, 0.64),
            75.0,
            w,
            h,
        )
    };
    let one = [View { scene: 0, camera: cam(224, 224, 0) }];
    let t1 = time(100 * scale, || {
        drop(r.render(std::slice::from_ref(&scene), &one, false).expect("render"))
    });
    fig("one 224x224 view + readback", 1.0 / t1, "frames/s");
    let scenes: Vec<Scene> = (0..16).map(|_| scene.clone()).collect();
    let sixteen: Vec<View> = (0..16).map(|i| View { scene: i, camera: cam(224, 224, i) }).collect();
    let t16 = time(30 * scale, || drop(r.render(&scenes, &sixteen, false).expect("render")));
    fig("16 envs x 224x224, one submission", 16.0 / t16, "frames/s");
    let two: Vec<View> = (0..32).map(|i| View { scene: i / 2, camera: cam(84, 84, i) }).collect();
    let t32 = time(30 * scale, || drop(r.render(&scenes, &two, false).expect("render")));
    fig("16 envs x two 84x84, one submission (render only)", 16.0 / t32, "env steps/s");
    let mut worlds: Vec<Physics> = (0..16)
        .map(|_| p.snapshot())
        .map(|s| {
            let mut w = table_scene();
            w.restore(&s);
            w
        })
        .collect();
    let tfull = time(20 * scale, || {
        for w in &mut worlds {
            w.step();
        }
        let scenes: Vec<Scene> = worlds.iter().map(scene_of).collect();
        drop(r.render(&scenes, &two, false).expect("render"));
    });
    fig(
        "16 envs x (physics step + scene build + two 84x84), 1 thread",
        16.0 / tfull,
        "env steps/s",
    );
    let tids = time(30 * scale, || drop(r.render(&scenes, &sixteen, true).expect("render")));
    fig("16 envs x 224x224 with instance IDs", 16.0 / tids, "frames/s");
    Ok((out, adapter))
}
