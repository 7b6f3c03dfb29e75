//! The shortest-path expert (Habitat's "shortest path follower", here from our nav grid):
//! A* over (position, heading) with the robot's real moves and collision test, guided by the
//! category's geodesic field, to a viewpoint cell facing an instance; then the tilt that
//! centres the instance, then End.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use glam::Vec3;

use super::category::Category;
use super::house::{GoalObject, House, CAMERA_HEIGHT};
use super::motion::{NavAction, Pose, TILT_RANGE, TURN_DEG};

/// Cost of a rotation relative to a 0.25 m move (so plans do not turn for nothing).
const TURN_COST: f32 = 0.02;
/// Expansions before the search gives up (then the expert turns in place).
const BUDGET: usize = 40_000;
/// Largest angle (deg) between the heading and an instance's direction that counts as facing.
const FACING_DEG: f32 = 16.0;

#[derive(PartialEq)]
struct Open(f32, usize);

impl Eq for Open {}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

struct Node {
    pose: Pose,
    cost: f32,
    parent: usize,
    action: NavAction,
}

/// The instance of `category` that `pose` stands at a viewpoint of and faces, if any.
pub fn faced_instance<'h>(
    house: &'h House,
    category: Category,
    pose: &Pose,
) -> Option<&'h GoalObject> {
    let cell = house.nav.cell_at(pose.x, pose.y)?;
    if house.fields[category.index()][cell] != 0.0 {
        return None;
    }
    let (c, s) = pose.forward();
    house.objects.iter().filter(|o| o.category == category).find(|o| {
        let centre = o.aabb.centre();
        let (dx, dy) = (centre.x - pose.x, centre.y - pose.y);
        let cos = (dx * c + dy * s) / (dx * dx + dy * dy).sqrt().max(1e-6);
        o.viewpoints.binary_search(&cell).is_ok() && cos >= FACING_DEG.to_radians().cos()
    })
}

/// The tilt (in steps) that looks most directly at `target` from `pose`.
pub fn tilt_toward(pose: &Pose, target: Vec3) -> i8 {
    let horizontal = ((target.x - pose.x).powi(2) + (target.y - pose.y).powi(2)).sqrt();
    let down = (CAMERA_HEIGHT - target.z).atan2(horizontal).to_degrees();
    ((down / TURN_DEG).round() as i8).clamp(TILT_RANGE.0, TILT_RANGE.1)
}

fn key(p: &Pose) -> (i32, i32, u8) {
    ((p.x / 0.05).round() as i32, (p.y / 0.05).round() as i32, p.heading)
}

/// The expert's next action toward `category` from `pose`.
pub fn expert_action(house: &House, category: Category, pose: &Pose) -> NavAction {
    if let Some(o) = faced_instance(house, category, pose) {
        let want = tilt_toward(pose, o.aabb.centre());
        return match want.cmp(&pose.tilt) {
            Ordering::Greater => NavAction::LookDown,
            Ordering::Less => NavAction::LookUp,
            Ordering::Equal => NavAction::End,
        };
    }
    let field = &house.fields[category.index()];
    let h = |p: &Pose| house.nav.geodesic(field, p.x, p.y);
    let mut nodes =
        vec![Node { pose: *pose, cost: 0.0, parent: usize::MAX, action: NavAction::End }];
    let mut best: HashMap<(i32, i32, u8), f32> = HashMap::new();
    best.insert(key(pose), 0.0);
    let mut open = BinaryHeap::new();
    open.push(Open(h(pose), 0));
    let mut expansions = 0;
    while let Some(Open(_, i)) = open.pop() {
        let (p, g) = (nodes[i].pose, nodes[i].cost);
        if best.get(&key(&p)).is_some_and(|&b| b < g) {
            continue;
        }
        if i != 0 && faced_instance(house, category, &p).is_some() {
            let mut at = i;
            while nodes[at].parent != 0 {
                at = nodes[at].parent;
            }
            return nodes[at].action;
        }
        expansions += 1;
        if expansions > BUDGET {
            break;
        }
        for (action, step) in [
            (NavAction::MoveAhead, 0.25),
            (NavAction::RotateLeft, TURN_COST),
            (NavAction::RotateRight, TURN_COST),
        ] {
            let Some(mut next) = p.apply(action, &house.nav) else { continue };
            next.tilt = pose.tilt;
            let ng = g + step;
            let k = key(&next);
            if best.get(&k).is_some_and(|&b| b <= ng) {
                continue;
            }
            let hn = h(&next);
            if !hn.is_finite() {
                continue;
            }
            best.insert(k, ng);
            nodes.push(Node { pose: next, cost: ng, parent: i, action });
            open.push(Open(ng + hn, nodes.len() - 1));
        }
    }
    // No plan within the budget: turn, which changes the next search's start.
    NavAction::RotateLeft
}
