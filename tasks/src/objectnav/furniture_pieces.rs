//! How each kind of furniture is built: a piece's parts, footprint and the surfaces objects may
//! stand on, in its local frame (standing on z = 0, back toward -x), sized and coloured from the
//! house's stream.

use glam::Vec3;
use rand::Rng;
use spp_benchmark::StreamRng;

use super::category_looks::vary;
use super::parts::Part;
use crate::sim::render::{Material, Pattern};

/// A horizontal surface of a piece where objects may stand (local frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Centre of the surface's top face.
    pub centre: Vec3,
    /// Half extents (x, y) of the usable area.
    pub half: [f32; 2],
    /// Free height above it (a shelf board below another).
    pub headroom: f32,
}

/// A built piece in its local frame.
#[derive(Clone, Debug)]
pub struct Piece {
    /// Its parts.
    pub parts: Vec<Part>,
    /// Footprint half extents (x, y).
    pub half: [f32; 2],
    /// Surfaces objects may stand on.
    pub surfaces: Vec<Surface>,
}

fn wood(rng: &mut StreamRng) -> Material {
    let c = vary(rng, [0.55, 0.38, 0.22]);
    Material { pattern_scale: 6.0, ..Material::patterned(c, Pattern::Wood) }
}

fn fabric(rng: &mut StreamRng) -> Material {
    let palette = [[0.35, 0.4, 0.55], [0.55, 0.3, 0.25], [0.45, 0.5, 0.35], [0.6, 0.58, 0.52]];
    let c = palette[rng.random_range(0..palette.len())];
    Material::patterned(vary(rng, c), Pattern::Fabric)
}

/// A table top of half extents (hx, hy) at height h on four legs.
fn four_legged_top(hx: f32, hy: f32, h: f32, m: Material) -> Vec<Part> {
    let mut parts = vec![Part::cuboid(Vec3::new(0.0, 0.0, h - 0.02), Vec3::new(hx, hy, 0.02), m)];
    for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
        let at = Vec3::new(sx * (hx - 0.04), sy * (hy - 0.04), (h - 0.04) / 2.0);
        parts.push(Part::cuboid(at, Vec3::new(0.025, 0.025, (h - 0.04) / 2.0), m));
    }
    parts
}

fn top(hx: f32, hy: f32, h: f32, headroom: f32) -> Surface {
    Surface { centre: Vec3::new(0.0, 0.0, h), half: [hx - 0.03, hy - 0.03], headroom }
}

/// A coffee table.
pub(super) fn coffee_table(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (rng.random_range(0.28..0.38), rng.random_range(0.45..0.6), 0.42);
    Piece {
        parts: four_legged_top(hx, hy, h, wood(rng)),
        half: [hx, hy],
        surfaces: vec![top(hx, hy, h, 1.0)],
    }
}

/// A table.
pub(super) fn table(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (rng.random_range(0.38..0.48), rng.random_range(0.55..0.8), 0.75);
    Piece {
        parts: four_legged_top(hx, hy, h, wood(rng)),
        half: [hx, hy],
        surfaces: vec![top(hx, hy, h, 1.0)],
    }
}

/// A nightstand.
pub(super) fn nightstand(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (0.2, 0.22, 0.55);
    let m = wood(rng);
    let parts = vec![
        Part::cuboid(Vec3::new(0.0, 0.0, h / 2.0), Vec3::new(hx, hy, h / 2.0), m),
        Part::cuboid(
            Vec3::new(hx, 0.0, h * 0.6),
            Vec3::new(0.004, 0.05, 0.012),
            Material::plain([0.8, 0.75, 0.55]),
        ),
    ];
    Piece { parts, half: [hx, hy], surfaces: vec![top(hx, hy, h, 1.0)] }
}

/// A tv stand.
pub(super) fn tv_stand(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (0.22, rng.random_range(0.6..0.8), 0.5);
    let m = wood(rng);
    let parts = vec![
        Part::cuboid(Vec3::new(0.0, 0.0, h / 2.0 + 0.04), Vec3::new(hx, hy, h / 2.0 - 0.04), m),
        Part::cuboid(
            Vec3::new(0.0, 0.0, 0.02),
            Vec3::new(hx - 0.02, hy - 0.02, 0.02),
            Material::plain([0.1, 0.1, 0.1]),
        ),
    ];
    Piece { parts, half: [hx, hy], surfaces: vec![top(hx, hy, h, 1.2)] }
}

/// A counter.
pub(super) fn counter(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (0.3, rng.random_range(0.7..1.2), 0.9);
    let body = Material::plain(vary(rng, [0.85, 0.85, 0.82]));
    let slab = Material::patterned(vary(rng, [0.3, 0.3, 0.32]), Pattern::Checker);
    let parts = vec![
        Part::cuboid(
            Vec3::new(-0.02, 0.0, (h - 0.04) / 2.0),
            Vec3::new(hx - 0.02, hy, (h - 0.04) / 2.0),
            body,
        ),
        Part::cuboid(
            Vec3::new(0.0, 0.0, h - 0.02),
            Vec3::new(hx, hy, 0.02),
            Material { pattern_scale: 20.0, ..slab },
        ),
    ];
    Piece { parts, half: [hx, hy], surfaces: vec![top(hx, hy, h, 1.0)] }
}

/// A shelf.
pub(super) fn shelf(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (0.18, rng.random_range(0.4..0.6), 1.1);
    let m = wood(rng);
    let t = 0.015;
    let mut parts = vec![
        Part::cuboid(Vec3::new(-hx + t, 0.0, h / 2.0), Vec3::new(t, hy, h / 2.0), m),
        Part::cuboid(Vec3::new(0.0, -hy + t, h / 2.0), Vec3::new(hx, t, h / 2.0), m),
        Part::cuboid(Vec3::new(0.0, hy - t, h / 2.0), Vec3::new(hx, t, h / 2.0), m),
    ];
    let boards = [0.03, 0.4, 0.75, h - t];
    for z in boards {
        parts.push(Part::cuboid(Vec3::new(0.0, 0.0, z), Vec3::new(hx, hy, t), m));
    }
    let inner = |z0: f32, z1: f32| Surface {
        centre: Vec3::new(0.02, 0.0, z0 + t),
        half: [hx - 0.06, hy - 0.06],
        headroom: z1 - z0 - 2.0 * t,
    };
    let surfaces = vec![inner(0.4, 0.75), inner(0.75, h - t), top(hx, hy, h, 1.0)];
    Piece { parts, half: [hx, hy], surfaces }
}

/// A sofa.
pub(super) fn sofa(rng: &mut StreamRng) -> Piece {
    let (hx, hy) = (0.45, rng.random_range(0.8..1.1));
    let m = fabric(rng);
    let parts = vec![
        Part::cuboid(Vec3::new(0.05, 0.0, 0.22), Vec3::new(hx - 0.05, hy, 0.22), m),
        Part::cuboid(Vec3::new(-hx + 0.1, 0.0, 0.45), Vec3::new(0.1, hy, 0.35), m),
        Part::cuboid(Vec3::new(0.05, -hy + 0.08, 0.32), Vec3::new(hx - 0.05, 0.08, 0.32), m),
        Part::cuboid(Vec3::new(0.05, hy - 0.08, 0.32), Vec3::new(hx - 0.05, 0.08, 0.32), m),
    ];
    Piece { parts, half: [hx, hy], surfaces: Vec::new() }
}

/// A armchair.
pub(super) fn armchair(rng: &mut StreamRng) -> Piece {
    let (hx, hy) = (0.4, 0.42);
    let m = fabric(rng);
    let parts = vec![
        Part::cuboid(Vec3::new(0.05, 0.0, 0.22), Vec3::new(hx - 0.05, hy, 0.22), m),
        Part::cuboid(Vec3::new(-hx + 0.1, 0.0, 0.45), Vec3::new(0.1, hy, 0.35), m),
    ];
    Piece { parts, half: [hx, hy], surfaces: Vec::new() }
}

/// A bed.
pub(super) fn bed(rng: &mut StreamRng) -> Piece {
    let (hx, hy) = (1.0, rng.random_range(0.5..0.8));
    let frame = wood(rng);
    let cover = fabric(rng);
    let parts = vec![
        Part::cuboid(Vec3::new(0.0, 0.0, 0.15), Vec3::new(hx, hy, 0.15), frame),
        Part::cuboid(Vec3::new(0.02, 0.0, 0.38), Vec3::new(hx - 0.02, hy - 0.02, 0.08), cover),
        Part::cuboid(Vec3::new(-hx + 0.03, 0.0, 0.5), Vec3::new(0.03, hy, 0.5), frame),
        Part::cuboid(
            Vec3::new(-hx + 0.25, 0.0, 0.5),
            Vec3::new(0.15, hy - 0.12, 0.05),
            Material::plain([0.95, 0.95, 0.95]),
        ),
    ];
    Piece { parts, half: [hx, hy], surfaces: Vec::new() }
}

/// A fridge.
pub(super) fn fridge(rng: &mut StreamRng) -> Piece {
    let (hx, hy, h) = (0.35, 0.38, 1.8);
    let m = Material::patterned(vary(rng, [0.85, 0.86, 0.88]), Pattern::Metal);
    let parts = vec![
        Part::cuboid(Vec3::new(0.0, 0.0, h / 2.0), Vec3::new(hx, hy, h / 2.0), m),
        Part::cuboid(
            Vec3::new(hx + 0.01, hy - 0.08, 1.2),
            Vec3::new(0.015, 0.015, 0.2),
            Material::plain([0.2, 0.2, 0.2]),
        ),
    ];
    Piece { parts, half: [hx, hy], surfaces: Vec::new() }
}
