//! Procedural houses: a floor plan, walls with doorways, floor and wall materials, lights,
//! furniture per room kind and 1-2 instances of each of the 12 goal categories, all from one
//! seed; then the navigation grid, every instance's viewpoints and one geodesic distance field
//! per category. A furnishing that leaves a room or a category unreachable is redrawn.

use glam::{Mat4, Vec3};
use rand::Rng;
use spp_benchmark::{stream, StreamRng};

use super::category::{vary, Category, Support, CATEGORY_COUNT};
use super::floorplan::{
    draw_floorplan, Floorplan, Rect, DOOR_HEIGHT, DOOR_WIDTH, WALL_HEIGHT, WALL_THICKNESS,
};
use super::navgrid::NavGrid;
use super::parts::{frame, Aabb, Part};
pub use super::placed::{Furniture, GoalObject, FURNITURE_ID, OBJECT_ID};
use super::placement::{furnish, place_objects};
use crate::sim::render::{Light, Material, Pattern, Scene};

/// Height of the camera above the floor at tilt 0 (LoCoBot URDF).
pub const CAMERA_HEIGHT: f32 = 0.62;
/// The robot's height: parts lower than this block it.
pub const ROBOT_HEIGHT: f32 = 0.7;
/// A cell is a viewpoint of an instance when the camera there is at most this far from the
/// instance's box (1 m, less a margin for positions off the cell centre) and sees its centre.
pub const VIEW_REACH: f32 = 0.9;
/// Instance ID of walls in renders.
pub const WALL_ID: u32 = 1;
/// Instance ID of floors.
pub const FLOOR_ID: u32 = 2;
/// Instance ID of the ceiling.
pub const CEILING_ID: u32 = 3;
/// Furnishing attempts before generation gives up.
const ATTEMPTS: u64 = 40;

/// A generated house.
#[derive(Clone, Debug)]
pub struct House {
    /// The seed it was generated from.
    pub seed: u64,
    /// Floor plan.
    pub plan: Floorplan,
    /// Furniture.
    pub furniture: Vec<Furniture>,
    /// Goal objects.
    pub objects: Vec<GoalObject>,
    /// Boxes of every solid part with the instance ID it renders as (line of sight).
    pub occluders: Vec<(Aabb, u32)>,
    /// The navigation grid.
    pub nav: NavGrid,
    /// Per category (by index), the geodesic distance from each cell to the nearest viewpoint
    /// of one of its instances.
    pub fields: Vec<Vec<f32>>,
    /// The render scene (everything static; the robot is not drawn in its own camera).
    pub scene: Scene,
    /// Furnishing attempts it took (1 = the first).
    pub attempts: u64,
}

/// Why a seed gave no house.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("house seed {seed}: no furnishing in {ATTEMPTS} attempts keeps every room and category reachable (last: {reason})")]
pub struct HouseError {
    /// The seed.
    pub seed: u64,
    /// Why the last attempt failed.
    pub reason: String,
}

fn wall_parts(plan: &Floorplan, material: Material) -> Vec<Part> {
    let (o, t, h) = (plan.outline, WALL_THICKNESS, WALL_HEIGHT);
    let mut parts = Vec::new();
    let mut push = |x0: f32, y0: f32, x1: f32, y1: f32, z0: f32, z1: f32| {
        let c = Vec3::new((x0 + x1) / 2.0, (y0 + y1) / 2.0, (z0 + z1) / 2.0);
        let half = Vec3::new((x1 - x0) / 2.0, (y1 - y0) / 2.0, (z1 - z0) / 2.0);
        parts.push(Part::cuboid(c, half, material));
    };
    push(o.x0 - t, o.y0 - t, o.x1 + t, o.y0, 0.0, h);
    push(o.x0 - t, o.y1, o.x1 + t, o.y1 + t, 0.0, h);
    push(o.x0 - t, o.y0, o.x0, o.y1, 0.0, h);
    push(o.x1, o.y0, o.x1 + t, o.y1, 0.0, h);
    for w in &plan.walls {
        let (d0, d1) = (w.door - DOOR_WIDTH / 2.0, w.door + DOOR_WIDTH / 2.0);
        let (a0, a1) = (w.at - t / 2.0, w.at + t / 2.0);
        for (s0, s1, z0, z1) in [(w.from, d0, 0.0, h), (d1, w.to, 0.0, h), (d0, d1, DOOR_HEIGHT, h)]
        {
            if s1 - s0 < 1e-3 {
                continue;
            }
            if w.along_y {
                push(a0, s0, a1, s1, z0, z1);
            } else {
                push(s0, a0, s1, a1, z0, z1);
            }
        }
    }
    parts
}

fn to_rect(b: &Aabb) -> Rect {
    Rect { x0: b.min.x, y0: b.min.y, x1: b.max.x, y1: b.max.y }
}

/// The camera position over cell `c` (tilt 0).
pub fn camera_over(nav: &NavGrid, c: usize) -> Vec3 {
    let [x, y] = nav.centre(c);
    Vec3::new(x, y, CAMERA_HEIGHT)
}

fn viewpoints(nav: &NavGrid, object: &GoalObject, occluders: &[(Aabb, u32)]) -> Vec<usize> {
    let reach = VIEW_REACH + 0.1;
    let near: Vec<&Aabb> = occluders
        .iter()
        .filter(|(b, id)| {
            *id != object.id
                && b.floor_distance(object.aabb.centre().x, object.aabb.centre().y) < reach + 0.6
        })
        .map(|(b, _)| b)
        .collect();
    let target = object.aabb.centre();
    let (lo, hi) = (object.aabb.min - Vec3::splat(reach), object.aabb.max + Vec3::splat(reach));
    let mut out = Vec::new();
    let (Some(c0), Some(c1)) = (
        nav.cell_at(lo.x.max(nav.origin[0]), lo.y.max(nav.origin[1])),
        nav.cell_at(hi.x.min(nav.outline.x1 - 1e-3), hi.y.min(nav.outline.y1 - 1e-3)),
    ) else {
        return out;
    };
    let (x0, y0, x1, y1) = (c0 % nav.width, c0 / nav.width, c1 % nav.width, c1 / nav.width);
    for cy in y0..=y1 {
        for cx in x0..=x1 {
            let c = cy * nav.width + cx;
            if !nav.reachable[c] {
                continue;
            }
            let eye = camera_over(nav, c);
            if object.aabb.distance(eye) <= VIEW_REACH
                && !near.iter().any(|b| b.hits_segment(eye, target))
            {
                out.push(c);
            }
        }
    }
    out
}

fn looks(plan: &Floorplan, rng: &mut StreamRng) -> (Material, Vec<Material>) {
    let paints = [
        [0.86, 0.84, 0.78],
        [0.75, 0.8, 0.84],
        [0.84, 0.76, 0.7],
        [0.78, 0.82, 0.74],
        [0.9, 0.9, 0.9],
    ];
    let base = paints[rng.random_range(0..paints.len())];
    let paint = vary(rng, base);
    let wall = if rng.random_bool(0.3) {
        Material::patterned(paint, Pattern::Fabric)
    } else {
        Material::plain(paint)
    };
    let floors = plan
        .rooms
        .iter()
        .map(|_| {
            let (c, pattern, scale) = match rng.random_range(0..4) {
                0 => ([0.6, 0.42, 0.26], Pattern::Wood, 3.0),
                1 => ([0.75, 0.74, 0.7], Pattern::Checker, 2.5),
                2 => ([0.45, 0.4, 0.42], Pattern::Fabric, 10.0),
                _ => ([0.7, 0.62, 0.5], Pattern::Plain, 10.0),
            };
            Material { pattern_scale: scale, ..Material::patterned(vary(rng, c), pattern) }
        })
        .collect();
    (wall, floors)
}

fn build_scene(
    plan: &Floorplan,
    walls: &[Part],
    floors: &[Material],
    furniture: &[Furniture],
    objects: &[GoalObject],
    rng: &mut StreamRng,
) -> Scene {
    let mut scene =
        Scene { ambient: [0.38, 0.38, 0.4], background: [0.1, 0.1, 0.12], ..Scene::default() };
    let add =
        |p: &Part, id: u32, scene: &mut Scene| scene.add_shape(p.shape, p.pose, p.material, id);
    let t = WALL_THICKNESS / 2.0;
    for ((room, _), m) in plan.rooms.iter().zip(floors) {
        let r = room.grown(t);
        let [x, y] = r.centre();
        add(
            &Part::cuboid(
                Vec3::new(x, y, -0.01),
                Vec3::new(r.width() / 2.0, r.depth() / 2.0, 0.01),
                *m,
            ),
            FLOOR_ID,
            &mut scene,
        );
    }
    let o = plan.outline;
    let [x, y] = o.centre();
    let ceiling = Part::cuboid(
        Vec3::new(x, y, WALL_HEIGHT + 0.01),
        Vec3::new(o.width() / 2.0, o.depth() / 2.0, 0.01),
        Material::plain([0.95, 0.95, 0.93]),
    );
    add(&ceiling, CEILING_ID, &mut scene);
    for w in walls {
        add(w, WALL_ID, &mut scene);
    }
    for (i, f) in furniture.iter().enumerate() {
        for p in &f.parts {
            add(p, FURNITURE_ID + i as u32, &mut scene);
        }
    }
    for obj in objects {
        for p in &obj.parts {
            add(p, obj.id, &mut scene);
        }
    }
    let tint = vary(rng, [0.95, 0.92, 0.85]);
    scene.lights.push(Light::Directional {
        direction: [0.3, 0.2, 1.0],
        color: [1.0, 1.0, 1.0],
        intensity: 0.55,
    });
    for (room, _) in plan.rooms.iter().take(3) {
        let [x, y] = room.centre();
        scene.lights.push(Light::Point {
            position: [x, y, WALL_HEIGHT - 0.3],
            color: tint,
            intensity: 0.8,
        });
    }
    scene
}

/// The navigation grid of a furnished plan: walls low enough to block the robot, furniture
/// and floor objects are obstacles.
fn nav_grid(
    plan: &Floorplan,
    walls: &[Part],
    furniture: &[Furniture],
    objects: &[GoalObject],
) -> NavGrid {
    let mut obstacles: Vec<Rect> = walls
        .iter()
        .map(Part::aabb)
        .filter(|b| b.min.z < ROBOT_HEIGHT)
        .map(|b| to_rect(&b))
        .collect();
    obstacles.extend(furniture.iter().map(|f| f.footprint));
    obstacles.extend(
        objects.iter().filter(|o| o.category.support() == Support::Floor).map(|o| to_rect(&o.aabb)),
    );
    NavGrid::build(plan.outline, obstacles)
}

/// Whether every room of the plan has a reachable cell.
fn every_room_reachable(plan: &Floorplan, nav: &NavGrid) -> bool {
    plan.rooms.iter().all(|(r, _)| {
        (0..nav.reachable.len()).any(|c| {
            nav.reachable[c] && {
                let [x, y] = nav.centre(c);
                r.contains(x, y)
            }
        })
    })
}

/// Every box that blocks a line of sight, with the instance ID it shows as: walls, each
/// furniture piece's parts, each object's parts.
fn occluders_of(
    walls: &[Part],
    furniture: &[Furniture],
    objects: &[GoalObject],
) -> Vec<(Aabb, u32)> {
    let mut occluders: Vec<(Aabb, u32)> = walls.iter().map(|p| (p.aabb(), WALL_ID)).collect();
    for (i, f) in furniture.iter().enumerate() {
        occluders.extend(f.parts.iter().map(|p| (p.aabb(), FURNITURE_ID + i as u32)));
    }
    for o in objects {
        occluders.extend(o.parts.iter().map(|p| (p.aabb(), o.id)));
    }
    occluders
}

/// Per category, the geodesic distance field to its instances' viewpoints.
fn distance_fields(nav: &NavGrid, objects: &[GoalObject]) -> Vec<Vec<f32>> {
    Category::ALL
        .iter()
        .map(|c| {
            let sources: Vec<(usize, f32)> = objects
                .iter()
                .filter(|o| o.category == *c)
                .flat_map(|o| o.viewpoints.iter().map(|&v| (v, 0.0)))
                .collect();
            nav.distance_field(&sources)
        })
        .collect()
}

impl House {
    /// Generates the house of `seed` (deterministic: the same seed gives the same house).
    pub fn generate(seed: u64) -> Result<House, HouseError> {
        let plan = draw_floorplan(&mut stream(seed, "floorplan", 0));
        let mut look_rng = stream(seed, "looks", 0);
        let (wall_material, floors) = looks(&plan, &mut look_rng);
        let walls = wall_parts(&plan, wall_material);
        let mut reason = String::new();
        for attempt in 0..ATTEMPTS {
            let mut rng = stream(seed, "furnish", attempt);
            let furniture = furnish(&plan, &mut rng);
            let mut objects = match place_objects(&plan, &furniture, &mut rng) {
                Ok(objects) => objects,
                Err(c) => {
                    reason = format!("no place for a {}", c.name());
                    continue;
                }
            };
            let nav = nav_grid(&plan, &walls, &furniture, &objects);
            let every_room = every_room_reachable(&plan, &nav);
            if !every_room {
                reason = "a room has no reachable cell".into();
                continue;
            }
            let mut occluders = occluders_of(&walls, &furniture, &objects);
            for o in objects.iter_mut() {
                o.viewpoints = viewpoints(&nav, o, &occluders);
            }
            // A floor instance no cell sees is an obstacle the nav grid already holds: redraw.
            // A surface instance no cell sees is dropped (from the scene too; IDs keep gaps).
            if let Some(o) = objects
                .iter()
                .find(|o| o.viewpoints.is_empty() && o.category.support() == Support::Floor)
            {
                reason = format!("no cell sees the {} on the floor", o.category.name());
                continue;
            }
            objects.retain(|o| !o.viewpoints.is_empty());
            if let Some(c) =
                Category::ALL.iter().find(|c| !objects.iter().any(|o| o.category == **c))
            {
                reason = format!("no cell sees any {}", c.name());
                continue;
            }
            occluders.retain(|(_, id)| *id < OBJECT_ID || objects.iter().any(|o| o.id == *id));
            let fields = distance_fields(&nav, &objects);
            debug_assert_eq!(fields.len(), CATEGORY_COUNT);
            let scene = build_scene(&plan, &walls, &floors, &furniture, &objects, &mut look_rng);
            return Ok(House {
                seed,
                plan,
                furniture,
                objects,
                occluders,
                nav,
                fields,
                scene,
                attempts: attempt + 1,
            });
        }
        Err(HouseError { seed, reason })
    }

    /// The geodesic distance from (x, y) to the nearest viewpoint of `category`.
    pub fn geodesic(&self, category: Category, x: f32, y: f32) -> f32 {
        self.nav.geodesic(&self.fields[category.index()], x, y)
    }

    /// The goal object with render ID `id`.
    pub fn object_by_id(&self, id: u32) -> Option<&GoalObject> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// A transform placing the robot's base at (x, y) with `yaw`.
    pub fn base_frame(x: f32, y: f32, yaw: f32) -> Mat4 {
        frame(Vec3::new(x, y, 0.0), yaw)
    }
}
