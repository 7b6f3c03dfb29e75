//! Renders each shipped robot in a small scene of its task to `docs/robots/<robot>.png`,
//! and the Stretch wrist camera's view to `docs/robots/stretch_wrist_camera.png`.
//!
//! `cargo run -p spp-tools --release --example robot_gallery`

use std::path::Path;

use glam::{Mat4, Vec3};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rapier3d::math::Pose;
use spp_tasks::sim::assets::Catalogue;
use spp_tasks::sim::render::{save_png, Camera, Light, Material, Pattern, Renderer, Scene, View};
use spp_tasks::sim::robot::{robot, to_pose, RobotModel};
use spp_tasks::sim::Shape;

fn room(floor: Pattern) -> Scene {
    let mut s = Scene {
        lights: vec![
            Light::Directional {
                direction: [0.4, -0.5, 1.0],
                color: [1.0, 1.0, 1.0],
                intensity: 0.9,
            },
            Light::Point { position: [1.0, 1.5, 2.2], color: [1.0, 0.95, 0.9], intensity: 0.5 },
        ],
        ambient: [0.35, 0.35, 0.38],
        background: [0.85, 0.88, 0.9],
        ..Default::default()
    };
    let floor_material = Material::patterned([0.75, 0.72, 0.68], floor);
    let at = Mat4::from_translation(Vec3::new(0.0, 0.0, -0.01));
    s.add_shape(Shape::Box { half: [3.0, 3.0, 0.01] }, at, floor_material, 1);
    s
}

fn add_robot(s: &mut Scene, m: &RobotModel, base: Isometry3<f64>, q: &[f64]) {
    let colors = [[0.15, 0.15, 0.17], [0.85, 0.85, 0.85], [0.8, 0.2, 0.15], [0.25, 0.25, 0.3]];
    for (i, (link, pose)) in m.links.iter().zip(m.link_poses(&base, q)).enumerate() {
        for (shape, local) in &link.collisions {
            let p = to_pose(&(pose * local));
            let pattern = if i % 2 == 0 { Pattern::Metal } else { Pattern::Plain };
            let material = Material::patterned(colors[i % colors.len()], pattern);
            let m = Mat4::from_rotation_translation(p.rotation, p.translation);
            s.add_shape(*shape, m, material, 100 + i as u32);
        }
    }
}

fn add_prop(s: &mut Scene, c: &Catalogue, name: &str, at: Vec3, id: u32) {
    let prop = c.get(name).expect("catalogue prop");
    for part in &prop.parts {
        let centre = at + Vec3::from(part.centre());
        s.add_shape(part.shape, Mat4::from_translation(centre), prop.material, id);
    }
}

fn table(s: &mut Scene, at: Vec3) {
    let wood = Material::patterned([0.6, 0.42, 0.25], Pattern::Wood);
    let top = Mat4::from_translation(at + Vec3::new(0.0, 0.0, 0.62));
    s.add_shape(Shape::Box { half: [0.5, 0.4, 0.02] }, top, wood, 2);
    for (dx, dy) in [(-0.45, -0.35), (0.45, -0.35), (-0.45, 0.35), (0.45, 0.35)] {
        let leg = Mat4::from_translation(at + Vec3::new(dx, dy, 0.3));
        s.add_shape(Shape::Box { half: [0.025, 0.025, 0.3] }, leg, wood, 2);
    }
}

/// The Stretch beside the SPP table, its arm reaching over it; with its wrist camera's pose.
fn stretch_scene(catalogue: &Catalogue) -> Result<(Scene, Pose), Box<dyn std::error::Error>> {
    let stretch = robot("stretch_re1")?;
    let mut spp = room(Pattern::Checker);
    table(&mut spp, Vec3::new(0.0, -0.75, 0.0));
    add_prop(&mut spp, catalogue, "striped plate", Vec3::new(0.05, -0.75, 0.64), 3);
    add_prop(&mut spp, catalogue, "red apple", Vec3::new(-0.2, -0.6, 0.64), 4);
    let q = [0.0, 0.55, 0.3, 0.0];
    add_robot(&mut spp, &stretch, Isometry3::identity(), &q);
    let wrist_link = stretch.link("wrist_camera")?;
    let wrist = to_pose(&stretch.link_poses(&Isometry3::identity(), &q)[wrist_link]);

    Ok((spp, wrist))
}

/// The Sawyer at its table with a peg and the box.
fn sawyer_scene(catalogue: &Catalogue) -> Result<Scene, Box<dyn std::error::Error>> {
    let sawyer = robot("sawyer")?;
    let mut peg = room(Pattern::Plain);
    // The Sawyer stands on its table (top at z = 0); the room's floor is 0.8 m below.
    for inst in &mut peg.instances {
        inst.transform = Mat4::from_translation(Vec3::new(0.0, 0.0, -0.8)) * inst.transform;
    }
    let top = Mat4::from_translation(Vec3::new(0.0, 0.6, -0.02));
    let wood = Material::patterned([0.5, 0.4, 0.3], Pattern::Wood);
    peg.add_shape(Shape::Box { half: [0.7, 0.5, 0.02] }, top, wood, 2);
    add_prop(&mut peg, catalogue, "blue cube", Vec3::new(0.1, 0.6, 0.0), 3);
    let peg_box = Mat4::from_translation(Vec3::new(-0.3, 0.6, 0.06));
    peg.add_shape(
        Shape::Box { half: [0.06, 0.1, 0.06] },
        peg_box,
        Material::plain([0.2, 0.6, 0.3]),
        4,
    );
    let mut qs = vec![0.0; sawyer.dofs.len()];
    qs[1] = 0.25;
    qs[3] = -1.1;
    qs[5] = -0.6;
    add_robot(&mut peg, &sawyer, Isometry3::identity(), &qs);

    Ok(peg)
}

/// The LoCoBot-like base in a room with furniture.
fn locobot_scene(catalogue: &Catalogue) -> Result<Scene, Box<dyn std::error::Error>> {
    let locobot = robot("locobot")?;
    let mut nav = room(Pattern::Wood);
    add_prop(&mut nav, catalogue, "fridge", Vec3::new(1.2, 0.6, 0.0), 3);
    add_prop(&mut nav, catalogue, "shelves", Vec3::new(1.1, -0.8, 0.0), 4);
    add_prop(&mut nav, catalogue, "house plant", Vec3::new(-0.6, 1.0, 0.0), 5);
    let yaw = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3);
    add_robot(
        &mut nav,
        &locobot,
        Isometry3::from_parts(Translation3::identity(), yaw),
        &[0.0, 0.2],
    );

    Ok(nav)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/robots");
    std::fs::create_dir_all(&out)?;
    let catalogue = Catalogue::builtin();
    let mut renderer = Renderer::new()?;
    println!("adapter: {}", renderer.adapter().name);

    let (spp, wrist) = stretch_scene(&catalogue)?;
    let peg = sawyer_scene(&catalogue)?;
    let nav = locobot_scene(&catalogue)?;

    let third = |eye: Vec3, target: Vec3| Camera::look_at(eye, target, 55.0, 320, 240);
    let wrist_camera = Camera {
        position: wrist.translation,
        rotation: wrist.rotation,
        fov_y_deg: 75.0,
        width: 224,
        height: 224,
        near: 0.02,
        far: 30.0,
    };
    let views = [
        View { scene: 0, camera: third(Vec3::new(1.6, 1.1, 1.6), Vec3::new(0.0, -0.4, 0.6)) },
        View { scene: 1, camera: third(Vec3::new(1.4, -0.6, 1.2), Vec3::new(0.0, 0.5, 0.3)) },
        View { scene: 2, camera: third(Vec3::new(-1.6, -1.4, 1.5), Vec3::new(0.3, 0.0, 0.4)) },
        View { scene: 0, camera: wrist_camera },
    ];
    let frames = renderer.render(&[spp, peg, nav], &views, false)?;
    for (name, f) in
        ["stretch_re1", "sawyer", "locobot", "stretch_wrist_camera"].iter().zip(&frames)
    {
        let path = out.join(format!("{name}.png"));
        save_png(&f.image, &path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
