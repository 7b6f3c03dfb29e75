//! Floor plans: a rectangle split recursively (binary space partition) into 3-6 rooms, one
//! doorway in every split wall. Each split wall separates two groups of rooms that are each
//! connected inside, and its doorway joins a room of one group to a room of the other, so
//! every plan is connected by construction (the house tests check it on the nav grid too).

use rand::Rng;
use serde::{Deserialize, Serialize};
use spp_benchmark::StreamRng;

/// Wall thickness (m).
pub const WALL_THICKNESS: f32 = 0.1;
/// Wall height (m).
pub const WALL_HEIGHT: f32 = 2.5;
/// Doorway width (m).
pub const DOOR_WIDTH: f32 = 0.9;
/// Doorway height (m); a lintel fills the wall above.
pub const DOOR_HEIGHT: f32 = 2.1;
/// Smallest room side (m).
pub const MIN_ROOM_SIDE: f32 = 2.4;

/// An axis-aligned rectangle on the floor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Lower x.
    pub x0: f32,
    /// Lower y.
    pub y0: f32,
    /// Upper x.
    pub x1: f32,
    /// Upper y.
    pub y1: f32,
}

impl Rect {
    /// Width along x.
    pub fn width(&self) -> f32 {
        self.x1 - self.x0
    }

    /// Depth along y.
    pub fn depth(&self) -> f32 {
        self.y1 - self.y0
    }

    /// Area.
    pub fn area(&self) -> f32 {
        self.width() * self.depth()
    }

    /// Centre.
    pub fn centre(&self) -> [f32; 2] {
        [(self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0]
    }

    /// Whether (x, y) lies inside.
    pub fn contains(&self, x: f32, y: f32) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }

    /// Whether two rectangles overlap (touching edges do not).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// The rectangle grown by `m` on every side.
    pub fn grown(&self, m: f32) -> Rect {
        Rect { x0: self.x0 - m, y0: self.y0 - m, x1: self.x1 + m, y1: self.y1 + m }
    }
}

/// What a room is furnished as.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RoomKind {
    /// Sofa, TV stand, coffee table, shelf.
    Living,
    /// Counter, fridge, table.
    Kitchen,
    /// Bed, nightstand, shelf.
    Bedroom,
    /// Table (desk), shelf, armchair.
    Office,
}

/// A split wall: a line `x = at` (vertical, `along_y`) or `y = at` from `from` to `to`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SplitWall {
    /// The wall runs along y (it is the line x = `at`); else along x.
    pub along_y: bool,
    /// Its line's coordinate.
    pub at: f32,
    /// Start along the line.
    pub from: f32,
    /// End along the line.
    pub to: f32,
    /// Centre of its doorway along the line.
    pub door: f32,
}

impl SplitWall {
    /// The doorway's centre on the floor.
    pub fn door_centre(&self) -> [f32; 2] {
        if self.along_y {
            [self.at, self.door]
        } else {
            [self.door, self.at]
        }
    }
}

/// A floor plan: the outline, rooms and split walls with their doorways.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Floorplan {
    /// The house's inner outline.
    pub outline: Rect,
    /// Rooms and what they are.
    pub rooms: Vec<(Rect, RoomKind)>,
    /// Interior walls, one doorway each.
    pub walls: Vec<SplitWall>,
}

/// Draws a plan: outline 6.5-10 x 5.5-8.5 m, 3-6 rooms.
pub fn draw_floorplan(rng: &mut StreamRng) -> Floorplan {
    let outline =
        Rect { x0: 0.0, y0: 0.0, x1: rng.random_range(6.5..10.0), y1: rng.random_range(5.5..8.5) };
    let target = rng.random_range(3..=6usize);
    let mut rooms = vec![outline];
    let mut splits: Vec<(bool, f32, f32, f32)> = Vec::new();
    while rooms.len() < target {
        let splittable = |r: &Rect| r.width().max(r.depth()) >= 2.0 * MIN_ROOM_SIDE;
        let Some(i) = (0..rooms.len())
            .filter(|&i| splittable(&rooms[i]))
            .max_by(|&a, &b| rooms[a].area().total_cmp(&rooms[b].area()))
        else {
            break;
        };
        let r = rooms.swap_remove(i);
        let along_y = r.width() >= r.depth();
        let (lo, hi) = if along_y { (r.x0, r.x1) } else { (r.y0, r.y1) };
        let f = rng.random_range(0.38f32..0.62);
        let at = (lo + f * (hi - lo)).clamp(lo + MIN_ROOM_SIDE, hi - MIN_ROOM_SIDE);
        if along_y {
            splits.push((true, at, r.y0, r.y1));
            rooms.push(Rect { x1: at, ..r });
            rooms.push(Rect { x0: at, ..r });
        } else {
            splits.push((false, at, r.x0, r.x1));
            rooms.push(Rect { y1: at, ..r });
            rooms.push(Rect { y0: at, ..r });
        }
    }
    let walls = splits
        .iter()
        .map(|&(along_y, at, from, to)| {
            // Junctions: other walls ending on this one split it into stretches; the doorway
            // goes into the longest stretch, away from its ends.
            let mut cuts = vec![from, to];
            for &(o_along_y, o_at, o_from, o_to) in &splits {
                let ends_here = (o_from - at).abs() < 1e-4 || (o_to - at).abs() < 1e-4;
                if o_along_y != along_y && ends_here && o_at > from && o_at < to {
                    cuts.push(o_at);
                }
            }
            cuts.sort_by(f32::total_cmp);
            let (a, b) = cuts
                .windows(2)
                .map(|w| (w[0], w[1]))
                .max_by(|x, y| (x.1 - x.0).total_cmp(&(y.1 - y.0)))
                .expect("a wall has two ends");
            let margin = DOOR_WIDTH / 2.0 + 0.25;
            let door = if b - a > 2.0 * margin {
                rng.random_range(a + margin..b - margin)
            } else {
                (a + b) / 2.0
            };
            SplitWall { along_y, at, from, to, door }
        })
        .collect();
    rooms.sort_by(|a, b| b.area().total_cmp(&a.area()));
    let kinds = rooms
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let kind = match i {
                0 => RoomKind::Living,
                1 => RoomKind::Kitchen,
                _ if rng.random_bool(0.6) => RoomKind::Bedroom,
                _ => RoomKind::Office,
            };
            (*r, kind)
        })
        .collect();
    Floorplan { outline, rooms: kinds, walls }
}
