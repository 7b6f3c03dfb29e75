//! Unit primitive meshes (box, sphere, cylinder, plane) in one vertex/index buffer.
//!
//! Every mesh is centred on its origin with unit half extents; an instance's scale stretches it
//! to size, so one mesh serves every box, sphere or cylinder in a scene. Cylinders stand along
//! +Z; the plane lies in XY facing +Z. A capsule is drawn exactly as a cylinder and two spheres
//! (see `scene::Scene::add_shape`), which non-uniform scaling of one mesh could not do.

use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use serde::{Deserialize, Serialize};

/// The primitive meshes the renderer draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshKind {
    /// Cube with half extent 1.
    Box,
    /// Sphere of radius 1.
    Sphere,
    /// Cylinder of radius 1 from z = -1 to 1.
    Cylinder,
    /// Square of half extent 1 in XY, facing +Z.
    Plane,
}

impl MeshKind {
    /// Every mesh, in buffer order.
    pub const ALL: [MeshKind; 4] =
        [MeshKind::Box, MeshKind::Sphere, MeshKind::Cylinder, MeshKind::Plane];

    /// Position in [`MeshKind::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// One vertex: position and normal.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Vertex {
    /// Position.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
}

/// All meshes: vertices, indices and each mesh's index range.
pub struct MeshSet {
    /// Vertices of every mesh.
    pub vertices: Vec<Vertex>,
    /// Indices (absolute into `vertices`).
    pub indices: Vec<u32>,
    /// Index range of each mesh, by [`MeshKind::index`].
    pub ranges: Vec<Range<u32>>,
}

const SEGMENTS: u32 = 12;
const RINGS: u32 = 6;

struct Builder<'a> {
    set: &'a mut MeshSet,
}

impl Builder<'_> {
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3]) -> u32 {
        self.set.vertices.push(Vertex { position: p, normal: n });
        self.set.vertices.len() as u32 - 1
    }
    fn tri(&mut self, a: u32, b: u32, c: u32) {
        self.set.indices.extend_from_slice(&[a, b, c]);
    }
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.tri(a, b, c);
        self.tri(a, c, d);
    }
}

fn cuboid(b: &mut Builder<'_>) {
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = [0.0; 3];
            n[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |su: f32, sv: f32| {
                let mut p = [0.0; 3];
                p[axis] = sign;
                p[u] = su;
                p[v] = sv * sign;
                p
            };
            let i = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)]
                .map(|p| b.vertex(p, n));
            b.quad(i[0], i[1], i[2], i[3]);
        }
    }
}

/// A UV sphere of radius 1.
fn sphere(b: &mut Builder<'_>) {
    let rows: Vec<Vec<u32>> = (0..=RINGS)
        .map(|r| {
            let phi = std::f32::consts::PI * r as f32 / RINGS as f32;
            (0..=SEGMENTS)
                .map(|s| {
                    let theta = std::f32::consts::TAU * s as f32 / SEGMENTS as f32;
                    let n = [phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos()];
                    b.vertex(n, n)
                })
                .collect()
        })
        .collect();
    for r in 0..RINGS as usize {
        for s in 0..SEGMENTS as usize {
            b.quad(rows[r][s], rows[r + 1][s], rows[r + 1][s + 1], rows[r][s + 1]);
        }
    }
}

fn cylinder(b: &mut Builder<'_>) {
    let ring = |b: &mut Builder<'_>, z: f32, side: bool| -> Vec<u32> {
        (0..=SEGMENTS)
            .map(|s| {
                let t = std::f32::consts::TAU * s as f32 / SEGMENTS as f32;
                let n = if side { [t.cos(), t.sin(), 0.0] } else { [0.0, 0.0, z] };
                b.vertex([t.cos(), t.sin(), z], n)
            })
            .collect()
    };
    let (bottom, top) = (ring(b, -1.0, true), ring(b, 1.0, true));
    for s in 0..SEGMENTS as usize {
        b.quad(bottom[s], bottom[s + 1], top[s + 1], top[s]);
    }
    for z in [1.0f32, -1.0] {
        let rim = ring(b, z, false);
        let centre = b.vertex([0.0, 0.0, z], [0.0, 0.0, z]);
        for s in 0..SEGMENTS as usize {
            if z > 0.0 {
                b.tri(centre, rim[s], rim[s + 1]);
            } else {
                b.tri(centre, rim[s + 1], rim[s]);
            }
        }
    }
}

fn plane(b: &mut Builder<'_>) {
    let n = [0.0, 0.0, 1.0];
    let i = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]]
        .map(|p| b.vertex(p, n));
    b.quad(i[0], i[1], i[2], i[3]);
}

impl MeshSet {
    /// Builds every primitive mesh.
    pub fn primitives() -> Self {
        let mut set = MeshSet { vertices: Vec::new(), indices: Vec::new(), ranges: Vec::new() };
        for kind in MeshKind::ALL {
            let start = set.indices.len() as u32;
            let mut b = Builder { set: &mut set };
            match kind {
                MeshKind::Box => cuboid(&mut b),
                MeshKind::Sphere => sphere(&mut b),
                MeshKind::Cylinder => cylinder(&mut b),
                MeshKind::Plane => plane(&mut b),
            }
            set.ranges.push(start..set.indices.len() as u32);
        }
        set
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mesh_has_unit_extent_and_unit_normals() {
        let set = MeshSet::primitives();
        assert_eq!(set.ranges.len(), MeshKind::ALL.len());
        for (kind, range) in MeshKind::ALL.iter().zip(&set.ranges) {
            assert!(range.end > range.start, "{kind:?} is empty");
            let idx = &set.indices[range.start as usize..range.end as usize];
            let max = idx
                .iter()
                .map(|&i| set.vertices[i as usize].position[0].abs())
                .fold(0.0f32, f32::max);
            assert!((max - 1.0).abs() < 1e-5, "{kind:?} x extent {max}");
            for &i in idx {
                let n = set.vertices[i as usize].normal;
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-5);
            }
        }
    }
}
