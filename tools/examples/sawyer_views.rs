//! Renders Sawyer-Peg's two 84x84 views (third-person, wrist) at the start of an in-domain and
//! a novel-box task, with the peg grasped and with it inserted, to `docs/sawyer-peg/`, plus a
//! 480x360 overview of each split.
//!
//! `cargo run --release -p spp-tools --example sawyer_views`

use std::path::Path;
use std::sync::Arc;

use glam::Vec3;
use rand::SeedableRng;
use spp_benchmark::{
    ActInput, ActMode, Agent, Image, ObsMode, Observation, StreamRng, Task, TaskFactory,
};
use spp_tasks::sawyer_peg::{
    Arm, SawyerPegConfig, SawyerPegFactory, SawyerPegOracle, SawyerPegTask,
};
use spp_tasks::sim::render::{render_pool, save_png, Camera, View};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = Path::new("docs/sawyer-peg");
    std::fs::create_dir_all(out)?;
    let factory = SawyerPegFactory::new()?;
    let arm = Arc::new(Arm::sawyer()?);
    let mut sheet = Vec::new();
    for (split, seed) in [("in-domain", 3u64), ("novel-box", 11)] {
        let def = factory.splits().iter().find(|s| s.name == split).ok_or("split")?;
        let config = def.config::<SawyerPegConfig>()?;
        let renderer = Some(render_pool()?);
        let mut task = SawyerPegTask::new(config, arm.clone(), ObsMode::Rgb, renderer)?;
        task.reset(seed)?;
        let mut oracle = SawyerPegOracle::new();
        let mut obs = vec![Observation::default()];
        let mut rngs = vec![StreamRng::seed_from_u64(0)];
        let mut stage = "start";
        for i in 0..300 {
            task.observe(&mut obs[0]).expect("observe");
            let privileged = [task.privileged_state()];
            let held = privileged[0][4] > 0.5;
            if i == 0 || (held && stage == "start") {
                stage = if i == 0 { "start" } else { "grasped" };
                save_views(&obs[0], out, split, stage, &mut sheet)?;
                if i > 0 {
                    stage = "carrying";
                }
            }
            let input = ActInput {
                observations: &obs,
                envs: &[0],
                phase_start: &[i == 0],
                rngs: &mut rngs,
                privileged: &privileged,
                mode: ActMode::Eval { greedy: true },
            };
            let a = oracle.act(input)?;
            if task.step(&a[0])?.success {
                task.observe(&mut obs[0]).expect("observe");
                save_views(&obs[0], out, split, "inserted", &mut sheet)?;
                break;
            }
        }
        overview(&task, out, split)?;
    }
    // Rows: in-domain, novel-box; columns: (third-person, wrist) at start, grasped, inserted.
    save_png(&contact_sheet(&sheet, 6), &out.join("views.png"))?;
    Ok(())
}

fn save_views(
    o: &Observation,
    out: &Path,
    split: &str,
    stage: &str,
    sheet: &mut Vec<Image>,
) -> Result<(), image::ImageError> {
    for name in ["third_person", "wrist"] {
        let image = &o.images[name];
        save_png(image, &out.join(format!("{split}-{stage}-{name}.png")))?;
        sheet.push(image.clone());
    }
    Ok(())
}

/// Tiles equally sized images into rows of `per_row`, each pixel doubled.
fn contact_sheet(images: &[Image], per_row: usize) -> Image {
    let (w, h) = (images[0].width as usize, images[0].height as usize);
    let rows = images.len().div_ceil(per_row);
    let (sw, sh) = (w * per_row * 2, h * rows * 2);
    let mut rgb = vec![255u8; sw * sh * 3];
    for (k, img) in images.iter().enumerate() {
        let (ox, oy) = ((k % per_row) * w * 2, (k / per_row) * h * 2);
        for y in 0..h * 2 {
            for x in 0..w * 2 {
                let src = ((y / 2) * w + x / 2) * 3;
                let dst = ((oy + y) * sw + ox + x) * 3;
                rgb[dst..dst + 3].copy_from_slice(&img.rgb[src..src + 3]);
            }
        }
    }
    Image { width: sw as u32, height: sh as u32, rgb }
}

/// A larger third-person picture of the world as it is now.
fn overview(
    task: &SawyerPegTask,
    out: &Path,
    split: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let renderer = render_pool()?;
    let scene = task.world_scene();
    let camera =
        Camera::look_at(Vec3::new(0.85, 1.25, 0.6), Vec3::new(-0.15, 0.6, 0.05), 45.0, 480, 360);
    let frames =
        renderer.render(std::slice::from_ref(&scene), &[View { scene: 0, camera }], false)?;
    save_png(&frames[0].image, &out.join(format!("{split}-overview.png")))?;
    Ok(())
}
