//! The navigation grid of a house (computed at generation time): 10 cm cells where the
//! robot's disk fits, the connected part of them, and per-category geodesic distance fields
//! (Dijkstra with 16 neighbours, under 3 % from the true shortest path) to the viewpoints of
//! the category's instances. SPL's shortest paths and the reward's distances come from here.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::floorplan::Rect;

/// Cell side (m).
pub const CELL: f32 = 0.1;
/// The robot's radius (the LoCoBot base, `assets/robots/locobot.urdf`).
pub const ROBOT_RADIUS: f32 = 0.177;
/// Clearance the grid adds to the robot's radius, so paths through cells stay drivable.
pub const GRID_MARGIN: f32 = 0.02;

/// The grid: which cells the robot can stand on and reach.
#[derive(Clone, Debug)]
pub struct NavGrid {
    /// Lower corner of cell (0, 0).
    pub origin: [f32; 2],
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// The robot fits at the cell centre (with [`GRID_MARGIN`]) and it is in the connected
    /// part of the house.
    pub reachable: Vec<bool>,
    /// Floor rectangles the robot's body may not overlap (walls, furniture, floor objects).
    pub obstacles: Vec<Rect>,
    /// The house's inner outline.
    pub outline: Rect,
}

/// Squared distance from (x, y) to a rectangle (0 inside).
fn rect_distance_sq(r: &Rect, x: f32, y: f32) -> f32 {
    let dx = (r.x0 - x).max(x - r.x1).max(0.0);
    let dy = (r.y0 - y).max(y - r.y1).max(0.0);
    dx * dx + dy * dy
}

/// Whether a disk of `radius` at (x, y) stays inside `outline` and off every obstacle.
pub fn disk_free(outline: &Rect, obstacles: &[Rect], x: f32, y: f32, radius: f32) -> bool {
    let inside = x - radius >= outline.x0
        && x + radius <= outline.x1
        && y - radius >= outline.y0
        && y + radius <= outline.y1;
    inside && obstacles.iter().all(|o| rect_distance_sq(o, x, y) >= radius * radius)
}

/// The 16 neighbour offsets and the cells a move to each must also keep free.
const NEIGHBOURS: [(i32, i32); 16] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
    (1, 2),
    (2, 1),
    (-1, 2),
    (-2, 1),
    (1, -2),
    (2, -1),
    (-1, -2),
    (-2, -1),
];

#[derive(PartialEq)]
struct Entry(f32, usize);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl NavGrid {
    /// Builds the grid of `outline` with `obstacles`; the reachable part is the largest
    /// 4-connected set of free cells.
    pub fn build(outline: Rect, obstacles: Vec<Rect>) -> Self {
        let width = (outline.width() / CELL).ceil() as usize;
        let height = (outline.depth() / CELL).ceil() as usize;
        let origin = [outline.x0, outline.y0];
        let mut grid = Self {
            origin,
            width,
            height,
            reachable: vec![false; width * height],
            obstacles,
            outline,
        };
        let free: Vec<bool> = (0..width * height)
            .map(|i| {
                let [x, y] = grid.centre(i);
                disk_free(&grid.outline, &grid.obstacles, x, y, ROBOT_RADIUS + GRID_MARGIN)
            })
            .collect();
        let mut label = vec![usize::MAX; width * height];
        let mut best = (0usize, usize::MAX);
        for start in 0..free.len() {
            if !free[start] || label[start] != usize::MAX {
                continue;
            }
            let mut stack = vec![start];
            label[start] = start;
            let mut size = 0;
            while let Some(c) = stack.pop() {
                size += 1;
                for n in grid.neighbours4(c) {
                    if free[n] && label[n] == usize::MAX {
                        label[n] = start;
                        stack.push(n);
                    }
                }
            }
            if size > best.0 {
                best = (size, start);
            }
        }
        for (r, l) in grid.reachable.iter_mut().zip(&label) {
            *r = *l == best.1;
        }
        grid
    }

    /// Centre of cell `i`.
    pub fn centre(&self, i: usize) -> [f32; 2] {
        let (cx, cy) = (i % self.width, i / self.width);
        [self.origin[0] + (cx as f32 + 0.5) * CELL, self.origin[1] + (cy as f32 + 0.5) * CELL]
    }

    /// The cell holding (x, y), if inside the grid.
    pub fn cell_at(&self, x: f32, y: f32) -> Option<usize> {
        let cx = ((x - self.origin[0]) / CELL).floor();
        let cy = ((y - self.origin[1]) / CELL).floor();
        let inside =
            cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.width && (cy as usize) < self.height;
        inside.then(|| cy as usize * self.width + cx as usize)
    }

    fn offset(&self, i: usize, dx: i32, dy: i32) -> Option<usize> {
        let (cx, cy) = ((i % self.width) as i32 + dx, (i / self.width) as i32 + dy);
        let inside =
            cx >= 0 && cy >= 0 && (cx as usize) < self.width && (cy as usize) < self.height;
        inside.then(|| cy as usize * self.width + cx as usize)
    }

    fn neighbours4(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        [(1, 0), (-1, 0), (0, 1), (0, -1)]
            .into_iter()
            .filter_map(move |(dx, dy)| self.offset(i, dx, dy))
    }

    /// Whether the robot may stand at (x, y) (its exact disk, without the grid's margin).
    pub fn robot_fits(&self, x: f32, y: f32) -> bool {
        disk_free(&self.outline, &self.obstacles, x, y, ROBOT_RADIUS)
    }

    /// Geodesic distances from every reachable cell to the nearest of `sources` (cell,
    /// initial distance); unreachable cells get infinity.
    pub fn distance_field(&self, sources: &[(usize, f32)]) -> Vec<f32> {
        let mut dist = vec![f32::INFINITY; self.reachable.len()];
        let mut heap = BinaryHeap::new();
        for &(c, d0) in sources {
            if self.reachable[c] && d0 < dist[c] {
                dist[c] = d0;
                heap.push(Entry(d0, c));
            }
        }
        while let Some(Entry(d, c)) = heap.pop() {
            if d > dist[c] {
                continue;
            }
            for (dx, dy) in NEIGHBOURS {
                let Some(n) = self.offset(c, dx, dy) else { continue };
                if !self.reachable[n] {
                    continue;
                }
                // A diagonal or knight move needs the cells it crosses free too.
                let (sx, sy) = (dx.signum(), dy.signum());
                let crossed = match (dx.abs(), dy.abs()) {
                    (1, 1) => [(sx, 0), (0, sy)],
                    (1, 2) => [(0, sy), (dx, sy)],
                    (2, 1) => [(sx, 0), (sx, dy)],
                    _ => [(0, 0), (0, 0)],
                };
                let clear = crossed
                    .iter()
                    .all(|&(ox, oy)| self.offset(c, ox, oy).is_some_and(|m| self.reachable[m]));
                if !clear {
                    continue;
                }
                let nd = d + CELL * ((dx * dx + dy * dy) as f32).sqrt();
                if nd < dist[n] {
                    dist[n] = nd;
                    heap.push(Entry(nd, n));
                }
            }
        }
        dist
    }

    /// The geodesic distance of (x, y) in `field`: the best over the reachable cells around
    /// it of the cell's distance plus the straight step to its centre.
    pub fn geodesic(&self, field: &[f32], x: f32, y: f32) -> f32 {
        let Some(c) = self.cell_at(x, y) else { return f32::INFINITY };
        let mut best = f32::INFINITY;
        for ring in 1..=3 {
            for dy in -ring..=ring {
                for dx in -ring..=ring {
                    let Some(n) = self.offset(c, dx, dy) else { continue };
                    if !self.reachable[n] || !field[n].is_finite() {
                        continue;
                    }
                    let [nx, ny] = self.centre(n);
                    best = best.min(field[n] + ((nx - x).powi(2) + (ny - y).powi(2)).sqrt());
                }
            }
            if best.is_finite() {
                break;
            }
        }
        best
    }
}
