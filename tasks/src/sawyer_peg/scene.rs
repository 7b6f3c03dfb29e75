//! Building the Sawyer-Peg world: floor, table, the robot's pedestal, the Sawyer (kinematic
//! links, fingers on force-limited drives), the box with its hole (a compound of five solid
//! blocks around a blind square hole) and the peg.

use glam::Vec3;
use rapier3d::math::Pose;

use super::arm::Arm;
use super::fingers::Fingers;
use super::layout::{
    BOX_HALF, FLOOR_Z, HOLE_DEPTH, HOLE_HALF, PEG_DENSITY, PEG_HALF, TABLE_THICKNESS, TABLE_TOP,
    TABLE_X, TABLE_Y,
};
use super::recipe::BoxLayout;
use crate::sim::render::{Light, Material, Pattern, Scene};
use crate::sim::robot::RobotBody;
use crate::sim::{BodyId, BodyKind, BodySpec, Physics, PhysicsConfig, Shape};

/// Render and body tags of the world's parts.
pub mod tags {
    /// Floor.
    pub const FLOOR: u32 = 1;
    /// Table top.
    pub const TABLE: u32 = 2;
    /// Table legs.
    pub const LEGS: u32 = 3;
    /// The robot's pedestal.
    pub const PEDESTAL: u32 = 4;
    /// The box's outer blocks.
    pub const BOX: u32 = 5;
    /// The block at the bottom of the hole (drawn darker, so the hole reads in images).
    pub const HOLE_BACK: u32 = 6;
    /// The peg.
    pub const PEG: u32 = 10;
    /// First robot link (link i gets `ROBOT0 + i`).
    pub const ROBOT0: u32 = 100;
}

/// Physics settings: 20 Hz control, 2 substeps, 4 solver iterations (the peg has CCD), and
/// no contact recycling: rapier would keep the contact between the peg's head and the hole's
/// mouth made while the head was still outside (a diagonal normal) as the peg slides in, and
/// it would push the peg back out.
pub fn physics_config() -> PhysicsConfig {
    PhysicsConfig {
        control_dt: 1.0 / 20.0,
        substeps: 2,
        solver_iterations: 4,
        gravity: Vec3::new(0.0, 0.0, -9.81),
        bounds: (Vec3::new(-3.0, -3.0, FLOOR_Z - 0.5), Vec3::new(3.0, 3.0, 2.0)),
        contact_recycling: false,
    }
}

/// The built world of one env.
pub struct Bench {
    /// The physics world.
    pub physics: Physics,
    /// The robot's link bodies (kinematic, but for the fingers).
    pub robot: RobotBody,
    /// The hand (flange) body the fingers and a grasp hang on.
    pub hand: BodyId,
    /// The fingers: dynamic bodies on force-limited drives to the hand.
    pub fingers: Fingers,
    /// The peg.
    pub peg: BodyId,
    /// What the robot and the peg must not enter: the table top, the box's outer blocks and
    /// the block at the hole's bottom.
    pub blockers: [BodyId; 3],
}

fn fixed_box(p: &mut Physics, half: [f32; 3], centre: [f32; 3], tag: u32) -> BodyId {
    let pose = Pose::from_translation(Vec3::from(centre));
    p.add(&BodySpec::new(BodyKind::Fixed, Shape::Box { half }, pose, tag))
}

/// A block spanning `lo..hi` (box-local corners) as a (shape, local pose) pair.
fn block(lo: [f32; 3], hi: [f32; 3]) -> (Shape, Pose) {
    let half = [(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0, (hi[2] - lo[2]) / 2.0];
    let centre = Vec3::new((hi[0] + lo[0]) / 2.0, (hi[1] + lo[1]) / 2.0, (hi[2] + lo[2]) / 2.0);
    (Shape::Box { half }, Pose::from_translation(centre))
}

/// The box's blocks in its local frame (centre at the origin): behind the hole, below,
/// above, left and right of it.
fn box_blocks(layout: &BoxLayout) -> (Vec<(Shape, Pose)>, (Shape, Pose)) {
    let [hx, hy, hz] = BOX_HALF;
    let zc = layout.hole_target()[2] - hz;
    let yc = layout.hole[0];
    let back_x = hx - HOLE_DEPTH;
    let back = block([-hx, -hy, -hz], [back_x, hy, hz]);
    let h = HOLE_HALF;
    let outer = vec![
        block([back_x, -hy, -hz], [hx, hy, zc - h]),
        block([back_x, -hy, zc + h], [hx, hy, hz]),
        block([back_x, -hy, zc - h], [hx, yc - h, zc + h]),
        block([back_x, yc + h, zc - h], [hx, hy, zc + h]),
    ];
    (outer, back)
}

/// The peg's body at `pose`.
pub fn peg_spec(pose: Pose) -> BodySpec {
    let mut spec = BodySpec::new(BodyKind::Dynamic, Shape::Box { half: PEG_HALF }, pose, tags::PEG);
    spec.density = PEG_DENSITY;
    spec.friction = 1.0;
    spec.damping = (0.5, 1.0);
    spec.ccd = true;
    spec
}

/// The peg resting on the table at `at`, lying along x.
pub fn peg_rest_pose(at: [f32; 2]) -> Pose {
    Pose::from_translation(Vec3::new(at[0], at[1], TABLE_TOP + PEG_HALF[2]))
}

impl Bench {
    /// Builds the world of `layout` with the robot at the arm's start and the peg at `peg`.
    pub fn build(layout: &BoxLayout, arm: &Arm, peg: [f32; 2]) -> Self {
        let mut p = Physics::new(physics_config());
        let floor = [TABLE_X[1] + 2.0, TABLE_Y[1] + 2.0, 0.05];
        fixed_box(&mut p, floor, [0.0, 0.5, FLOOR_Z - 0.05], tags::FLOOR);
        let (tx, ty) = ((TABLE_X[0] + TABLE_X[1]) / 2.0, (TABLE_Y[0] + TABLE_Y[1]) / 2.0);
        let (thx, thy) = ((TABLE_X[1] - TABLE_X[0]) / 2.0, (TABLE_Y[1] - TABLE_Y[0]) / 2.0);
        let top_z = TABLE_TOP - TABLE_THICKNESS / 2.0;
        let table =
            fixed_box(&mut p, [thx, thy, TABLE_THICKNESS / 2.0], [tx, ty, top_z], tags::TABLE);
        let leg_h = (TABLE_TOP - TABLE_THICKNESS - FLOOR_Z) / 2.0;
        for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            let at = [tx + sx * (thx - 0.05), ty + sy * (thy - 0.05), FLOOR_Z + leg_h];
            fixed_box(&mut p, [0.03, 0.03, leg_h], at, tags::LEGS);
        }
        let ped_h = (TABLE_TOP - FLOOR_Z) / 2.0;
        fixed_box(&mut p, [0.13, 0.13, ped_h], [0.0, 0.0, FLOOR_Z + ped_h], tags::PEDESTAL);
        let centre = Vec3::new(layout.at[0], layout.at[1], TABLE_TOP + BOX_HALF[2]);
        let (outer, back) = box_blocks(layout);
        let mut spec =
            BodySpec::new(BodyKind::Fixed, outer[0].0, Pose::from_translation(centre), tags::BOX);
        spec.shapes = outer;
        let box_body = p.add(&spec);
        // The hole's back is a second body of the same box (its own tag colours it).
        let back_pose = Pose::from_translation(centre) * back.1;
        let back_body = p.add(&BodySpec::new(BodyKind::Fixed, back.0, back_pose, tags::HOLE_BACK));
        let robot = RobotBody::spawn(&mut p, &arm.model, arm.base, &arm.start, tags::ROBOT0);
        let hand = robot.links[arm.hand].expect("Arm::sawyer checked the hand's collision box");
        let fingers = Fingers::install(&mut p, &robot, arm, hand);
        let peg = p.add(&peg_spec(peg_rest_pose(peg)));
        p.keep_awake(peg);
        Self { physics: p, robot, hand, fingers, peg, blockers: [table, box_body, back_body] }
    }

    /// The render scene of the world as it is now.
    pub fn scene(&self) -> Scene {
        let mut scene = Scene {
            instances: Vec::with_capacity(40),
            lights: vec![
                Light::Directional {
                    direction: [0.3, -0.4, 1.0],
                    color: [1.0, 1.0, 1.0],
                    intensity: 0.85,
                },
                Light::Point { position: [0.8, 0.2, 1.2], color: [1.0, 0.96, 0.9], intensity: 0.5 },
            ],
            ambient: [0.35, 0.35, 0.37],
            background: [0.78, 0.82, 0.86],
        };
        scene.add_physics(&self.physics, material);
        scene
    }

    /// Appends the world's colliders as named primitives (`floor`, `table/top`, `table/legs`,
    /// `pedestal`, `box`, `box/hole-back`, `peg`, `robot/<link>`).
    pub fn primitives(&self, links: &[String], out: &mut Vec<spp_benchmark::ScenePrimitive>) {
        let name = |tag: u32| match tag {
            tags::FLOOR => "floor".to_string(),
            tags::TABLE => "table/top".into(),
            tags::LEGS => "table/legs".into(),
            tags::PEDESTAL => "pedestal".into(),
            tags::BOX => "box".into(),
            tags::HOLE_BACK => "box/hole-back".into(),
            tags::PEG => "peg".into(),
            t => {
                let i = t.saturating_sub(tags::ROBOT0) as usize;
                format!("robot/{}", links.get(i).map_or("link", |s| s.as_str()))
            }
        };
        let color = |tag: u32| crate::sim::color_bytes(material(tag).color);
        self.physics.primitives(name, color, out);
    }
}

/// The fixed looks of every part (Sawyer-Peg has no visual randomisation).
fn material(tag: u32) -> Material {
    match tag {
        tags::FLOOR => Material::patterned([0.45, 0.45, 0.47], Pattern::Checker),
        tags::TABLE => Material::patterned([0.62, 0.48, 0.33], Pattern::Wood),
        tags::LEGS | tags::PEDESTAL => Material::plain([0.2, 0.2, 0.22]),
        tags::BOX => Material::plain([0.25, 0.55, 0.32]),
        tags::HOLE_BACK => Material::plain([0.08, 0.2, 0.1]),
        tags::PEG => Material::plain([0.85, 0.2, 0.15]),
        t if t % 2 == 0 => Material::plain([0.72, 0.1, 0.08]),
        _ => Material::patterned([0.15, 0.15, 0.16], Pattern::Metal),
    }
}
