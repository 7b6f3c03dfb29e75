//! The 3-D scene of an evaluation step as rerun primitives (boxes, ellipsoids, cylinders and
//! capsules), one entity per part and shape kind.

use rerun::RecordingStream;

use super::err;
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
        let centres: Vec<[f32; 3]> = group.iter().map(|p| p.position).collect();
        let quats: Vec<rerun::Quaternion> =
            group.iter().map(|p| rerun::Quaternion::from_xyzw(p.rotation)).collect();
        let colors: Vec<rerun::Color> = group
            .iter()
            .map(|p| rerun::Color::from_rgb(p.color[0], p.color[1], p.color[2]))
            .collect();
        let logged = match scene[i].shape {
            PrimitiveShape::Box { .. } => {
                let half = group.iter().map(|p| match p.shape {
                    PrimitiveShape::Box { half_extents } => half_extents,
                    _ => [0.0; 3],
                });
                stream.log(
                    path,
                    &rerun::Boxes3D::from_half_sizes(half)
                        .with_centers(centres)
                        .with_quaternions(quats)
                        .with_colors(colors),
                )
            }
            PrimitiveShape::Sphere { .. } => {
                let radii = group.iter().map(|p| match p.shape {
                    PrimitiveShape::Sphere { radius } => radius,
                    _ => 0.0,
                });
                stream.log(
                    path,
                    &rerun::Ellipsoids3D::from_radii(radii)
                        .with_centers(centres)
                        .with_quaternions(quats)
                        .with_colors(colors)
                        .with_labels(labels(group, goal_label)),
                )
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
                if matches!(scene[i].shape, PrimitiveShape::Cylinder { .. }) {
                    stream.log(
                        path,
                        &rerun::Cylinders3D::from_lengths_and_radii(lengths, radii)
                            .with_centers(centres)
                            .with_quaternions(quats)
                            .with_colors(colors),
                    )
                } else {
                    // rerun's capsules start at their translation; ours are centred.
                    let starts: Vec<[f32; 3]> = group
                        .iter()
                        .map(|p| {
                            let half = match p.shape {
                                PrimitiveShape::Capsule { half_length, .. } => half_length,
                                _ => 0.0,
                            };
                            let axis = rotate(p.rotation, [0.0, 0.0, 1.0]);
                            std::array::from_fn(|k| p.position[k] - axis[k] * half)
                        })
                        .collect();
                    stream.log(
                        path,
                        &rerun::Capsules3D::from_lengths_and_radii(lengths, radii)
                            .with_translations(starts)
                            .with_quaternions(quats)
                            .with_colors(colors),
                    )
                }
            }
        };
        logged.map_err(err)?;
        i = j;
    }
    Ok(())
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
