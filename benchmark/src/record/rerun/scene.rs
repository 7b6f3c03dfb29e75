//! The 3-D scene of an evaluation step as rerun primitives (boxes, ellipsoids, cylinders and
//! capsules), one entity per part and shape kind.

use rerun::RecordingStream;

use super::recorder::err;
use crate::record::RecordError;
use crate::scene::{PrimitiveShape, ScenePrimitive};

/// The label of each sphere of `group`: the goal's carries the prompt, the others none.
fn labels(group: &[ScenePrimitive], goal_label: &str) -> Vec<String> {
    group
        .iter()
        .map(|p| if p.name == "goal" { goal_label.to_string() } else { String::new() })
        .collect()
}

/// Logs `scene` under `prefix/world/<part>/<shape kind>`, one entity per run of primitives of
/// one part and shape kind; the goal's spheres carry `goal_label` (the prompt) as their label.
pub(super) fn log_scene(
    stream: &RecordingStream,
    prefix: &str,
    scene: &[ScenePrimitive],
    goal_label: &str,
) -> Result<(), RecordError> {
    let mut i = 0;
    while i < scene.len() {
        // Consecutive primitives of one part and shape kind go into one entity.
        let kind = std::mem::discriminant(&scene[i].shape);
        let mut j = i;
        while j < scene.len()
            && scene[j].name == scene[i].name
            && std::mem::discriminant(&scene[j].shape) == kind
        {
            j += 1;
        }
        let group = &scene[i..j];
        let path = format!("{}/world/{}/{}", prefix, scene[i].name, shape_name(&scene[i].shape));
        log_group(stream, path, group, goal_label)?;
        i = j;
    }
    Ok(())
}

/// One entity: primitives of one part and one shape kind.
fn log_group(
    stream: &RecordingStream,
    path: String,
    group: &[ScenePrimitive],
    goal_label: &str,
) -> Result<(), RecordError> {
    let centres: Vec<[f32; 3]> = group.iter().map(|p| p.position).collect();
    let quats: Vec<rerun::Quaternion> =
        group.iter().map(|p| rerun::Quaternion::from_xyzw(p.rotation)).collect();
    let colors: Vec<rerun::Color> =
        group.iter().map(|p| rerun::Color::from_rgb(p.color[0], p.color[1], p.color[2])).collect();
    let logged = match group[0].shape {
        PrimitiveShape::Box { .. } => {
            let half = group.iter().map(|p| match p.shape {
                PrimitiveShape::Box { half_extents } => half_extents,
                _ => [0.0; 3],
            });
            let boxes = rerun::Boxes3D::from_half_sizes(half)
                .with_centers(centres)
                .with_quaternions(quats)
                .with_colors(colors);
            stream.log(path, &boxes)
        }
        PrimitiveShape::Sphere { .. } => {
            let radii = group.iter().map(|p| match p.shape {
                PrimitiveShape::Sphere { radius } => radius,
                _ => 0.0,
            });
            let spheres = rerun::Ellipsoids3D::from_radii(radii)
                .with_centers(centres)
                .with_quaternions(quats)
                .with_colors(colors)
                .with_labels(labels(group, goal_label));
            stream.log(path, &spheres)
        }
        PrimitiveShape::Cylinder { .. } | PrimitiveShape::Capsule { .. } => {
            let (lengths, radii): (Vec<f32>, Vec<f32>) = group
                .iter()
                .map(|p| match p.shape {
                    PrimitiveShape::Cylinder { radius, half_length }
                    | PrimitiveShape::Capsule { radius, half_length } => {
                        (2.0 * half_length, radius)
                    }
                    _ => (0.0, 0.0),
                })
                .unzip();
            if matches!(group[0].shape, PrimitiveShape::Cylinder { .. }) {
                let cylinders = rerun::Cylinders3D::from_lengths_and_radii(lengths, radii)
                    .with_centers(centres)
                    .with_quaternions(quats)
                    .with_colors(colors);
                stream.log(path, &cylinders)
            } else {
                let capsules = rerun::Capsules3D::from_lengths_and_radii(lengths, radii)
                    .with_translations(capsule_starts(group))
                    .with_quaternions(quats)
                    .with_colors(colors);
                stream.log(path, &capsules)
            }
        }
    };
    logged.map_err(err)
}

/// rerun's capsules start at their translation; ours are centred: the start of each.
fn capsule_starts(group: &[ScenePrimitive]) -> Vec<[f32; 3]> {
    group
        .iter()
        .map(|p| {
            let half = match p.shape {
                PrimitiveShape::Capsule { half_length, .. } => half_length,
                _ => 0.0,
            };
            let axis = rotate(p.rotation, [0.0, 0.0, 1.0]);
            std::array::from_fn(|k| p.position[k] - axis[k] * half)
        })
        .collect()
}

fn shape_name(shape: &PrimitiveShape) -> &'static str {
    match shape {
        PrimitiveShape::Box { .. } => "boxes",
        PrimitiveShape::Sphere { .. } => "spheres",
        PrimitiveShape::Cylinder { .. } => "cylinders",
        PrimitiveShape::Capsule { .. } => "capsules",
    }
}

/// `v` rotated by the unit quaternion `q` (x, y, z, w).
fn rotate(q: [f32; 4], v: [f32; 3]) -> [f32; 3] {
    let (u, w) = ([q[0], q[1], q[2]], q[3]);
    let cross = |a: [f32; 3], b: [f32; 3]| {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    std::array::from_fn(|k| v[k] + w * t[k] + ut[k])
}

#[cfg(test)]
mod tests {
    use super::rotate;

    #[test]
    fn quaternion_rotation_turns_z_into_x_about_y() {
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let v = rotate([0.0, h, 0.0, h], [0.0, 0.0, 1.0]);
        assert!((v[0] - 1.0).abs() < 1e-6 && v[1].abs() < 1e-6 && v[2].abs() < 1e-6, "{v:?}");
    }
}
