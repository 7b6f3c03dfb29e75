//! Building the SPP room in the physics world: floor, walls, table, the Stretch, the target
//! object, the container and (All-OoD) background furniture, from a serialisable recipe.

use glam::{Quat, Vec3};
use nalgebra::{Isometry3, Translation3};
use rapier3d::math::Pose;
use serde::{Deserialize, Serialize};

use super::layout::{TABLE_MAX, TABLE_MIN, TABLE_THICKNESS, TABLE_TOP, WALLS, WALL_HEIGHT};
use super::looks::Looks;
use crate::sim::assets::{Catalogue, Prop};
use crate::sim::render::{Material, Scene};
use crate::sim::robot::{RobotBody, RobotModel};
use crate::sim::{BodyId, BodyKind, BodySpec, Physics, PhysicsConfig, Shape};

/// Render and body tags of the room's parts.
pub mod tags {
    /// Floor.
    pub const FLOOR: u32 = 1;
    /// Walls.
    pub const WALLS: u32 = 2;
    /// Table top.
    pub const TABLE_TOP: u32 = 3;
    /// Table legs.
    pub const LEGS: u32 = 4;
    /// The target object.
    pub const OBJECT: u32 = 10;
    /// The container.
    pub const CONTAINER: u32 = 11;
    /// First background furniture piece.
    pub const DISTRACTOR0: u32 = 20;
    /// First robot link (link i gets `ROBOT0 + i`).
    pub const ROBOT0: u32 = 100;
}

/// A prop and where it stands: bounding-box centre (x, y) on the table and yaw.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Placed {
    /// Catalogue name.
    pub name: String,
    /// Centre x, y.
    pub at: [f32; 2],
    /// Yaw about +Z in radians.
    pub yaw: f32,
}

/// Everything a reset draws: enough to rebuild the same world (snapshots store it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recipe {
    /// The target object.
    pub object: Placed,
    /// The container.
    pub container: Placed,
    /// Background furniture (on the floor).
    pub distractors: Vec<Placed>,
    /// The room's looks.
    pub looks: Looks,
    /// The robot's start configuration (base x, lift, arm extension, wrist yaw).
    pub start: [f64; 4],
}

/// The built world of one env.
pub struct Room {
    /// The physics world.
    pub physics: Physics,
    /// The robot's link bodies.
    pub robot: RobotBody,
    /// The target object.
    pub object: BodyId,
    /// The container.
    pub container: BodyId,
    /// Static geometry that blocks the robot (table, walls, furniture; not the floor), then
    /// the container, then the object: [`Room::obstacles`] hands out prefixes of it.
    obstacles: Vec<BodyId>,
    /// The object's catalogue entry.
    pub object_prop: Prop,
    /// The container's catalogue entry.
    pub container_prop: Prop,
    materials: Vec<(u32, Material)>,
}

/// Physics settings of SPP: 20 Hz control, 4 substeps, the room as the scene bounds.
pub fn physics_config() -> PhysicsConfig {
    PhysicsConfig {
        control_dt: 1.0 / 20.0,
        substeps: 4,
        solver_iterations: 4,
        gravity: Vec3::new(0.0, 0.0, -9.81),
        bounds: (Vec3::new(-2.5, -2.5, -0.5), Vec3::new(2.5, 2.5, 3.0)),
        ..PhysicsConfig::default()
    }
}

fn fixed_box(p: &mut Physics, half: [f32; 3], centre: [f32; 3], tag: u32) -> BodyId {
    let pose = Pose::from_translation(Vec3::from(centre));
    p.add(&BodySpec::new(BodyKind::Fixed, Shape::Box { half }, pose, tag))
}

/// A prop's pose standing on a surface at height `z` (its bounding-box centre above it).
pub fn standing_pose(prop: &Prop, placed: &Placed, z: f32) -> Pose {
    let half = prop.half_extents();
    Pose::from_parts(
        Vec3::new(placed.at[0], placed.at[1], z + half[2]),
        Quat::from_rotation_z(placed.yaw),
    )
}

impl Room {
    /// Builds the room of `recipe`; the robot stands at `recipe.start`.
    pub fn build(
        recipe: &Recipe,
        catalogue: &Catalogue,
        model: &RobotModel,
    ) -> Result<Self, String> {
        let get = |name: &str| catalogue.get(name).cloned().map_err(|e| e.to_string());
        let mut p = Physics::new(physics_config());
        let [x0, x1, y0, y1] = WALLS;
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let (hx, hy) = ((x1 - x0) / 2.0, (y1 - y0) / 2.0);
        fixed_box(&mut p, [hx + 0.1, hy + 0.1, 0.05], [cx, cy, -0.05], tags::FLOOR);
        let h = WALL_HEIGHT / 2.0;
        let mut blockers = vec![
            fixed_box(&mut p, [0.05, hy, h], [x0 - 0.05, cy, h], tags::WALLS),
            fixed_box(&mut p, [0.05, hy, h], [x1 + 0.05, cy, h], tags::WALLS),
            fixed_box(&mut p, [hx, 0.05, h], [cx, y0 - 0.05, h], tags::WALLS),
            fixed_box(&mut p, [hx, 0.05, h], [cx, y1 + 0.05, h], tags::WALLS),
        ];
        let (tx, ty) = ((TABLE_MIN[0] + TABLE_MAX[0]) / 2.0, (TABLE_MIN[1] + TABLE_MAX[1]) / 2.0);
        let (thx, thy) = ((TABLE_MAX[0] - TABLE_MIN[0]) / 2.0, (TABLE_MAX[1] - TABLE_MIN[1]) / 2.0);
        let top_z = TABLE_TOP - TABLE_THICKNESS / 2.0;
        blockers.push(fixed_box(
            &mut p,
            [thx, thy, TABLE_THICKNESS / 2.0],
            [tx, ty, top_z],
            tags::TABLE_TOP,
        ));
        let leg_h = (TABLE_TOP - TABLE_THICKNESS) / 2.0;
        for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            let at = [tx + sx * (thx - 0.05), ty + sy * (thy - 0.05), leg_h];
            blockers.push(fixed_box(&mut p, [0.025, 0.025, leg_h], at, tags::LEGS));
        }
        let mut materials = vec![
            (tags::FLOOR, recipe.looks.floor),
            (tags::WALLS, recipe.looks.walls),
            (tags::TABLE_TOP, recipe.looks.table_top),
            (tags::LEGS, recipe.looks.legs),
        ];
        for (i, d) in recipe.distractors.iter().enumerate() {
            let prop = get(&d.name)?;
            let tag = tags::DISTRACTOR0 + i as u32;
            blockers.push(p.add(&prop.body_spec(
                BodyKind::Fixed,
                standing_pose(&prop, d, 0.0),
                tag,
            )));
            materials.push((tag, prop.material));
        }
        let object_prop = get(&recipe.object.name)?;
        let container_prop = get(&recipe.container.name)?;
        let container = p.add(&loose(&container_prop, &recipe.container, tags::CONTAINER));
        let object = p.add(&loose(&object_prop, &recipe.object, tags::OBJECT));
        materials.push((tags::OBJECT, object_prop.material));
        materials.push((tags::CONTAINER, container_prop.material));
        let base = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.002), Default::default());
        let robot = RobotBody::spawn(&mut p, model, base, &recipe.start, tags::ROBOT0);
        p.settle(0.01, 40);
        let mut obstacles = blockers;
        obstacles.extend([container, object]);
        Ok(Self {
            physics: p,
            robot,
            object,
            container,
            obstacles,
            object_prop,
            container_prop,
            materials,
        })
    }

    /// What a move must not overlap: the static geometry, plus the container (and the object,
    /// unless it is held) when the move lowers the hand.
    pub fn obstacles(&self, lowering: bool, holding: bool) -> &[BodyId] {
        let n = self.obstacles.len();
        match (lowering, holding) {
            (false, _) => &self.obstacles[..n - 2],
            (true, true) => &self.obstacles[..n - 1],
            (true, false) => &self.obstacles,
        }
    }

    /// The render scene of the room's current state.
    pub fn scene(&self, looks: &Looks) -> Scene {
        let mut scene = Scene {
            instances: Vec::with_capacity(48),
            lights: looks.lights(),
            ambient: [0.3, 0.3, 0.3],
            background: [0.1, 0.1, 0.12],
        };
        scene.add_physics(&self.physics, |tag| self.material(tag));
        scene
    }

    /// Appends the room's colliders as named primitives (`floor`, `walls`, `table/top`,
    /// `table/legs`, `object`, `container`, `furniture/<i>`, `robot/<link>`).
    pub fn primitives(&self, links: &[String], out: &mut Vec<spp_benchmark::ScenePrimitive>) {
        let name = |tag: u32| match tag {
            tags::FLOOR => "floor".to_string(),
            tags::WALLS => "walls".into(),
            tags::TABLE_TOP => "table/top".into(),
            tags::LEGS => "table/legs".into(),
            tags::OBJECT => "object".into(),
            tags::CONTAINER => "container".into(),
            t if t >= tags::ROBOT0 => {
                let i = (t - tags::ROBOT0) as usize;
                format!("robot/{}", links.get(i).map_or("link", |s| s.as_str()))
            }
            t => format!("furniture/{}", t.saturating_sub(tags::DISTRACTOR0)),
        };
        let color = |tag: u32| crate::sim::color_bytes(self.material(tag).color);
        self.physics.primitives(name, color, out);
    }

    fn material(&self, tag: u32) -> Material {
        if tag >= tags::ROBOT0 {
            let dark = [0.12, 0.12, 0.13];
            let grey = [0.6, 0.6, 0.62];
            return Material::plain(if tag.is_multiple_of(2) { dark } else { grey });
        }
        self.materials.iter().find(|(t, _)| *t == tag).map_or(Material::plain([0.5; 3]), |m| m.1)
    }
}

/// A loose prop standing 1 mm above the table top (it settles onto it).
fn loose(prop: &Prop, placed: &Placed, tag: u32) -> BodySpec {
    let mut spec =
        prop.body_spec(BodyKind::Dynamic, standing_pose(prop, placed, TABLE_TOP + 0.001), tag);
    spec.friction = 0.8;
    spec.damping = (0.2, 1.0);
    spec
}
