//! Writes the RM-ObjectNav pictures of docs/tasks/objectnav.md: for three validation houses a
//! top-down view (ceiling removed), the robot's 224x224 view at an evaluation start, and its
//! view at the oracle's End (facing the goal), into `docs/objectnav/`.
//!
//! `cargo run --release -p spp-tools --example objectnav_views`

use std::time::Instant;

use glam::Vec3;
use spp_benchmark::{
    eval_task_seed, stream, Action, GoalKind, ObsMode, TaskFactory, TaskMode, TaskRequest,
};
use spp_tasks::objectnav::{House, ObjectNavFactory, PRIVILEGED_OBS_LEN};
use spp_tasks::sim::render::{render_pool, save_png, Camera, View};

const CEILING_ID: u32 = 3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::Path::new("docs/objectnav");
    std::fs::create_dir_all(out)?;
    let factory = ObjectNavFactory::new()?;
    let split = factory.split("val")?.clone();
    let options = Default::default();
    let request = TaskRequest {
        split: &split,
        mode: TaskMode::Eval,
        obs_mode: ObsMode::Rgb,
        options: &options,
        env: 0,
    };
    let mut task = factory.make(&request)?;
    let renderer = render_pool()?;
    for house_index in 0..3u64 {
        let t = Instant::now();
        let house = House::generate(1001 + house_index)?;
        println!(
            "house {}: generated in {:.1} ms, {} rooms, {} objects, {} pieces",
            house.seed,
            t.elapsed().as_secs_f64() * 1e3,
            house.plan.rooms.len(),
            house.objects.len(),
            house.furniture.len()
        );
        let mut scene = house.scene.clone();
        scene.instances.retain(|i| i.id != CEILING_ID);
        let o = house.plan.outline;
        let [cx, cy] = o.centre();
        let span = o.width().max(o.depth()) + 0.6;
        let eye = Vec3::new(cx, cy - 0.01, span / 2.0 / 20f32.to_radians().tan());
        let camera = Camera::look_at(eye, Vec3::new(cx, cy, 0.0), 40.0, 640, 640);
        let frame =
            renderer.render(std::slice::from_ref(&scene), &[View { scene: 0, camera }], false)?;
        save_png(&frame[0].image, &out.join(format!("house{}_top.png", house_index + 1)))?;
        // Task index i is in house i % 15: the first task of this house.
        let seed = eval_task_seed(&factory.id(), "val", house_index);
        task.reset(seed)?;
        let goal = task.sample_goal(GoalKind::Task, &mut stream(seed, "goal", 0));
        task.set_goal(&goal)?;
        let mut obs = Default::default();
        task.observe(&mut obs).expect("observe");
        save_png(&obs.images["rgb"], &out.join(format!("house{}_start.png", house_index + 1)))?;
        let mut steps = 0;
        loop {
            let p = task.privileged_state();
            let a = p[PRIVILEGED_OBS_LEN] as u32;
            if a == 5 || steps > 400 {
                break;
            }
            task.step(&Action::Discrete(a))?;
            steps += 1;
        }
        task.observe(&mut obs).expect("observe");
        save_png(&obs.images["rgb"], &out.join(format!("house{}_goal.png", house_index + 1)))?;
        let outcome = task.step(&Action::Discrete(5))?;
        println!("  task: {} -> {} steps, success {}", goal.label, steps, outcome.success);
    }
    Ok(())
}
