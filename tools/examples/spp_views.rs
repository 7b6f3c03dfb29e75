//! Renders SPP's wrist camera at the start of evaluation task 0 of every split, and a
//! third-person view of the room, into `docs/spp/` (run: `cargo run --release -p spp-tools
//! --example spp_views`).

use std::path::Path;

use glam::Vec3;
use spp_benchmark::{
    eval_task_seed, ObsMode, Observation, Task, TaskFactory, TaskMode, TaskOptions, TaskRequest,
};
use spp_tasks::sim::render::{render_pool, save_png, Camera, View};
use spp_tasks::spp::{SppFactory, SppTask};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/spp");
    std::fs::create_dir_all(&out)?;
    let factory = SppFactory::new()?;
    let options = TaskOptions::new();
    for split in factory.splits() {
        let request = TaskRequest {
            split,
            mode: TaskMode::Eval,
            obs_mode: ObsMode::Rgb,
            options: &options,
            env: 0,
        };
        let mut task = factory.make(&request)?;
        task.reset(eval_task_seed(&factory.id(), &split.name, 0))?;
        let mut obs = Observation::default();
        task.observe(&mut obs).expect("observe");
        let file = out.join(format!("wrist-{}.png", split.name));
        save_png(&obs.images["wrist"], &file)?;
        println!("{} ({}): {}", split.name, obs.prompt, file.display());
    }
    // Third-person views of the training room and an All-OoD room, for docs/tasks/spp.md.
    let renderer = render_pool()?;
    let catalogue = std::sync::Arc::new(spp_tasks::sim::assets::Catalogue::builtin());
    for name in ["train", "all-ood"] {
        let config = factory.split(name)?.config()?;
        let mut task = SppTask::new(config, 1, catalogue.clone(), ObsMode::State, None)?;
        task.reset(eval_task_seed(&factory.id(), name, 0))?;
        let eye = Vec3::new(1.3, 1.0, 1.6);
        let camera = Camera::look_at(eye, Vec3::new(0.0, -0.45, 0.6), 60.0, 480, 360);
        let view = View { scene: 0, camera };
        let frame = renderer.render(&[task.room_scene()], &[view], false)?;
        let file = out.join(format!("room-{name}.png"));
        save_png(&frame[0].image, &file)?;
        println!("third-person {name}: {}", file.display());
    }
    Ok(())
}
