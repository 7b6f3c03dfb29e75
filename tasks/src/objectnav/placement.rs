//! Furnishing a floor plan: furniture per room kind against walls or in the middle, then
//! 1-2 instances of every goal category on furniture surfaces or on the floor, keeping
//! doorways free and passages wide enough for the robot.

use std::f32::consts::{FRAC_PI_2, PI};

use glam::Vec3;
use rand::Rng;
use spp_benchmark::StreamRng;

use super::category::{Category, Support};
use super::floorplan::{Floorplan, Rect, RoomKind, DOOR_WIDTH};
use super::furniture::{FurnitureKind, Surface};
use super::parts::{bounds, frame, Part};
use super::placed::{Furniture, GoalObject, OBJECT_ID};

/// Floor rectangles kept free in front of and behind every doorway.
fn door_zones(plan: &Floorplan) -> Vec<Rect> {
    plan.walls
        .iter()
        .map(|w| {
            let [x, y] = w.door_centre();
            let (along, across) = (DOOR_WIDTH / 2.0 + 0.3, 1.0);
            if w.along_y {
                Rect { x0: x - across, y0: y - along, x1: x + across, y1: y + along }
            } else {
                Rect { x0: x - along, y0: y - across, x1: x + along, y1: y + across }
            }
        })
        .collect()
}

fn room_pieces(kind: RoomKind, rng: &mut StreamRng) -> Vec<(FurnitureKind, bool)> {
    use FurnitureKind as F;
    let mut list = match kind {
        RoomKind::Living => {
            vec![(F::TvStand, true), (F::Sofa, true), (F::CoffeeTable, false), (F::Shelf, true)]
        }
        RoomKind::Kitchen => vec![(F::Counter, true), (F::Fridge, true), (F::Table, false)],
        RoomKind::Bedroom => vec![(F::Bed, true), (F::Nightstand, true)],
        RoomKind::Office => vec![(F::Table, true), (F::Shelf, true)],
    };
    let extra = match kind {
        RoomKind::Living => (F::Armchair, true),
        RoomKind::Kitchen => (F::Counter, true),
        RoomKind::Bedroom => (F::Shelf, true),
        RoomKind::Office => (F::Armchair, true),
    };
    if rng.random_bool(0.6) {
        list.push(extra);
    }
    list
}

/// A footprint of half extents `half` (local x, y) turned by `yaw` (a multiple of 90 deg).
fn turned(half: [f32; 2], yaw: f32) -> [f32; 2] {
    if (yaw.sin()).abs() > 0.5 {
        [half[1], half[0]]
    } else {
        half
    }
}

/// A pose against a wall of `room` for a footprint `half`: (x, y, yaw) with the back
/// (local -x) toward the wall, or in the middle when `against_wall` is false.
fn draw_spot(
    room: &Rect,
    half: [f32; 2],
    against_wall: bool,
    rng: &mut StreamRng,
) -> Option<(f32, f32, f32)> {
    let gap = 0.03;
    if !against_wall {
        let yaw = if rng.random_bool(0.5) { 0.0 } else { FRAC_PI_2 };
        let [hx, hy] = turned(half, yaw);
        let (mx, my) = (hx + 0.7, hy + 0.7);
        if room.width() < 2.0 * mx || room.depth() < 2.0 * my {
            return None;
        }
        return Some((
            rng.random_range(room.x0 + mx..=room.x1 - mx),
            rng.random_range(room.y0 + my..=room.y1 - my),
            yaw,
        ));
    }
    let side = rng.random_range(0..4);
    let yaw = [0.0, PI, FRAC_PI_2, -FRAC_PI_2][side];
    let [hx, hy] = turned(half, yaw);
    let span = |lo: f32, hi: f32, h: f32, rng: &mut StreamRng| {
        (hi - lo > 2.0 * h + 0.1).then(|| rng.random_range(lo + h + 0.05..=hi - h - 0.05))
    };
    Some(match side {
        0 => (room.x0 + hx + gap, span(room.y0, room.y1, hy, rng)?, yaw),
        1 => (room.x1 - hx - gap, span(room.y0, room.y1, hy, rng)?, yaw),
        2 => (span(room.x0, room.x1, hx, rng)?, room.y0 + hy + gap, yaw),
        _ => (span(room.x0, room.x1, hx, rng)?, room.y1 - hy - gap, yaw),
    })
}

fn footprint(x: f32, y: f32, half: [f32; 2]) -> Rect {
    Rect { x0: x - half[0], y0: y - half[1], x1: x + half[0], y1: y + half[1] }
}

/// Space kept between pieces, and between floor objects and pieces (the robot passes).
const PASSAGE: f32 = 0.45;
/// Space kept around floor objects (the robot's diameter with the grid's margin fits).
const FLOOR_PASSAGE: f32 = 0.41;

pub(super) fn furnish(plan: &Floorplan, rng: &mut StreamRng) -> Vec<Furniture> {
    let doors = door_zones(plan);
    let mut placed: Vec<Furniture> = Vec::new();
    for (room, kind) in &plan.rooms {
        for (piece_kind, against_wall) in room_pieces(*kind, rng) {
            let piece = piece_kind.build(rng);
            for _ in 0..40 {
                let Some((x, y, yaw)) = draw_spot(room, piece.half, against_wall, rng) else {
                    continue;
                };
                let fp = footprint(x, y, turned(piece.half, yaw));
                let grown = fp.grown(PASSAGE);
                if doors.iter().any(|d| d.overlaps(&fp))
                    || placed.iter().any(|f| f.footprint.overlaps(&grown))
                {
                    continue;
                }
                let at = frame(Vec3::new(x, y, 0.0), yaw);
                placed.push(Furniture {
                    kind: piece_kind,
                    parts: piece.parts.iter().map(|p| p.placed(at)).collect(),
                    footprint: fp,
                    surfaces: piece
                        .surfaces
                        .iter()
                        .map(|s| (Surface { centre: at.transform_point3(s.centre), ..*s }, yaw))
                        .collect(),
                });
                break;
            }
        }
    }
    placed
}

/// A spot for an object of `category` (footprint `half`, `height` tall) on a furniture
/// surface with room for it: a surface drawn among those it fits (televisions mostly on TV
/// stands), a point on it, a yaw jitter; `None` when no surface fits.
fn surface_spot(
    category: Category,
    half: [f32; 2],
    height: f32,
    furniture: &[Furniture],
    rng: &mut StreamRng,
) -> Option<(Vec3, f32)> {
    let fits = |s: &Surface, yaw: f32| {
        let need = turned(half, yaw);
        let have = turned(s.half, yaw);
        s.headroom > height + 0.02 && have[0] >= need[0] && have[1] >= need[1]
    };
    let candidates: Vec<(Surface, f32)> = furniture
        .iter()
        .filter(|f| {
            category != Category::Television
                || f.kind == FurnitureKind::TvStand
                || rng.random_bool(0.2)
        })
        .flat_map(|f| f.surfaces.iter().copied())
        .filter(|(s, yaw)| fits(s, *yaw))
        .collect();
    if candidates.is_empty() {
        return None;
    }
    let (s, yaw) = candidates[rng.random_range(0..candidates.len())];
    let [ax, ay] = turned(s.half, yaw);
    let [nx, ny] = turned(half, yaw);
    let x = s.centre.x + rng.random_range(-(ax - nx)..=(ax - nx));
    let y = s.centre.y + rng.random_range(-(ay - ny)..=(ay - ny));
    let jitter = if category == Category::Television { 0.0 } else { rng.random_range(-0.6..0.6) };
    Some((Vec3::new(x, y, s.centre.z), yaw + jitter))
}

/// Places the instances of every category; the category that found no place at all fails.
pub(super) fn place_objects(
    plan: &Floorplan,
    furniture: &[Furniture],
    rng: &mut StreamRng,
) -> Result<Vec<GoalObject>, Category> {
    let doors = door_zones(plan);
    let mut objects: Vec<GoalObject> = Vec::new();
    let mut floor_taken: Vec<Rect> = Vec::new();
    for category in Category::ALL {
        let count = if rng.random_bool(0.4) { 2 } else { 1 };
        let mut placed = 0;
        let tries = if category.support() == Support::Floor { 200 } else { 60 };
        for _ in 0..tries {
            if placed == count {
                break;
            }
            let parts = category.build(rng);
            let local = bounds(&parts).expect("every category has parts");
            let height = local.max.z;
            let half = category.footprint();
            let spot = match category.support() {
                Support::Surface => surface_spot(category, half, height, furniture, rng),
                Support::Floor => {
                    let (room, _) = plan.rooms[rng.random_range(0..plan.rooms.len())];
                    draw_spot(&room, half, true, rng).map(|(x, y, yaw)| (Vec3::new(x, y, 0.0), yaw))
                }
            };
            let Some((at, yaw)) = spot else { continue };
            let placed_parts: Vec<Part> = parts.iter().map(|p| p.placed(frame(at, yaw))).collect();
            let aabb = bounds(&placed_parts).expect("parts");
            let fp = Rect { x0: aabb.min.x, y0: aabb.min.y, x1: aabb.max.x, y1: aabb.max.y };
            let on_floor = category.support() == Support::Floor;
            let clash = objects.iter().any(|o| {
                let b = o.aabb;
                fp.grown(0.03).overlaps(&Rect {
                    x0: b.min.x,
                    y0: b.min.y,
                    x1: b.max.x,
                    y1: b.max.y,
                }) && (b.min.z - aabb.min.z).abs() < 0.05
            });
            let blocked = on_floor
                && (doors.iter().any(|d| d.overlaps(&fp))
                    || furniture.iter().any(|f| f.footprint.overlaps(&fp.grown(FLOOR_PASSAGE)))
                    || floor_taken.iter().any(|r| r.overlaps(&fp.grown(FLOOR_PASSAGE))));
            if clash || blocked {
                continue;
            }
            if on_floor {
                floor_taken.push(fp);
            }
            objects.push(GoalObject {
                category,
                parts: placed_parts,
                aabb,
                id: OBJECT_ID + objects.len() as u32,
                viewpoints: Vec::new(),
            });
            placed += 1;
        }
        if placed == 0 {
            return Err(category);
        }
    }
    Ok(objects)
}
