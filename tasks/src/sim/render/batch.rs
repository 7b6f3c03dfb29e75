//! The batch's draws, built on the CPU: every view's instances culled to its frustum, sorted
//! nearest first and grouped by mesh kind and matte or shiny, one instanced draw per group for
//! the whole batch.

use std::ops::Range;

use glam::Vec4;

use super::mesh::MeshKind;
use super::scene::{Camera, Instance, InstanceRaw, Scene, View};

/// One instanced draw: a mesh, its pipeline (matte or shiny) and a run of instances.
pub(super) struct Draw {
    /// The mesh's index in [`MeshKind::ALL`].
    pub mesh: usize,
    /// Whether it draws with the shiny pipeline.
    pub shiny: bool,
    /// Its run of instances in the instance buffer.
    pub instances: Range<u32>,
}

/// The instance buffer's contents and the draws over it. Instances wholly outside a view's
/// frustum would draw no pixel: skipping them saves llvmpipe their vertex and clipping work and
/// changes no pixel. The rest go nearest first (a stable sort, so each group keeps that order),
/// so llvmpipe's early depth test skips most hidden fragments.
pub(super) fn batch_draws(scenes: &[Scene], views: &[View]) -> (Vec<InstanceRaw>, Vec<Draw>) {
    let group_of = |inst: &Instance| inst.mesh.index() * 2 + usize::from(inst.material.is_shiny());
    let mut groups: Vec<Vec<InstanceRaw>> = vec![Vec::new(); MeshKind::ALL.len() * 2];
    for (i, v) in views.iter().enumerate() {
        let planes = frustum_planes(&v.camera);
        let eye = v.camera.position;
        let mut visible: Vec<(f32, &Instance)> = scenes[v.scene]
            .instances
            .iter()
            .filter(|inst| may_be_visible(inst, &planes))
            .map(|inst| (inst.transform.w_axis.truncate().distance_squared(eye), inst))
            .collect();
        visible.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, inst) in visible {
            groups[group_of(inst)].push(InstanceRaw::new(inst, i as u32));
        }
    }
    let mut raw: Vec<InstanceRaw> = Vec::with_capacity(groups.iter().map(Vec::len).sum());
    let mut draws: Vec<Draw> = Vec::new();
    for (g, group) in groups.iter().enumerate() {
        if !group.is_empty() {
            let start = raw.len() as u32;
            raw.extend_from_slice(group);
            draws.push(Draw { mesh: g / 2, shiny: g % 2 == 1, instances: start..raw.len() as u32 });
        }
    }
    (raw, draws)
}

/// The six planes (normal xyz, offset w; inside where `dot >= 0`) of a camera's frustum, from
/// its view-projection matrix (depth 0..1), normalised.
fn frustum_planes(camera: &Camera) -> [Vec4; 6] {
    let m = camera.view_proj();
    let (r0, r1, r2, r3) = (m.row(0), m.row(1), m.row(2), m.row(3));
    [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| p / p.truncate().length())
}

/// Whether an instance's bounding sphere reaches into the frustum (conservative).
fn may_be_visible(inst: &Instance, planes: &[Vec4; 6]) -> bool {
    let centre = inst.transform.w_axis.truncate();
    let radius = inst.scale.length();
    planes.iter().all(|p| p.truncate().dot(centre) + p.w >= -radius)
}
