//! The scene as a `foxglove.SceneUpdate` JSON message (cubes, spheres, cylinders), so Foxglove's
//! 3-D panel draws recorded MCAP episodes; capsules become a cylinder and two spheres.

use serde_json::{json, Value};

use crate::scene::{PrimitiveShape, ScenePrimitive};

/// JSON schema of the messages (the fields we write of Foxglove's `SceneUpdate`).
pub const SCENE_UPDATE_SCHEMA: &str = r#"{"type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":{"type":"object"},"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":{"type":"object"},"frame_locked":{"type":"boolean"},"metadata":{"type":"array"},"arrows":{"type":"array"},"cubes":{"type":"array"},"spheres":{"type":"array"},"cylinders":{"type":"array"},"lines":{"type":"array"},"triangles":{"type":"array"},"texts":{"type":"array"},"models":{"type":"array"}}}}}}"#;

fn pose(position: [f32; 3], q: [f32; 4]) -> Value {
    json!({
        "position": { "x": position[0], "y": position[1], "z": position[2] },
        "orientation": { "x": q[0], "y": q[1], "z": q[2], "w": q[3] },
    })
}

fn size(x: f32, y: f32, z: f32) -> Value {
    json!({ "x": x, "y": y, "z": z })
}

fn color(c: [u8; 3]) -> Value {
    let f = |v: u8| f64::from(v) / 255.0;
    json!({ "r": f(c[0]), "g": f(c[1]), "b": f(c[2]), "a": 1.0 })
}

/// A point along the primitive's local z axis at `offset`, in the world frame.
fn along_z(p: &ScenePrimitive, offset: f32) -> [f32; 3] {
    let [x, y, z, w] = p.rotation;
    // Third column of the rotation matrix: the image of local z.
    let axis = [2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)];
    std::array::from_fn(|k| p.position[k] + axis[k] * offset)
}

/// The `SceneUpdate` of `scene` at log time `t` (ns), as one entity `scene` in frame `world`.
pub fn scene_update(scene: &[ScenePrimitive], t: u64) -> Value {
    let (mut cubes, mut spheres, mut cylinders) = (Vec::new(), Vec::new(), Vec::new());
    for p in scene {
        let c = color(p.color);
        match p.shape {
            PrimitiveShape::Box { half_extents: h } => cubes.push(json!({
                "pose": pose(p.position, p.rotation),
                "size": size(2.0 * h[0], 2.0 * h[1], 2.0 * h[2]),
                "color": c,
            })),
            PrimitiveShape::Sphere { radius: r } => spheres.push(json!({
                "pose": pose(p.position, p.rotation),
                "size": size(2.0 * r, 2.0 * r, 2.0 * r),
                "color": c,
            })),
            PrimitiveShape::Cylinder { radius: r, half_length: h }
            | PrimitiveShape::Capsule { radius: r, half_length: h } => {
                cylinders.push(json!({
                    "pose": pose(p.position, p.rotation),
                    "size": size(2.0 * r, 2.0 * r, 2.0 * h),
                    "bottom_scale": 1.0,
                    "top_scale": 1.0,
                    "color": c,
                }));
                if matches!(p.shape, PrimitiveShape::Capsule { .. }) {
                    for end in [h, -h] {
                        spheres.push(json!({
                            "pose": pose(along_z(p, end), p.rotation),
                            "size": size(2.0 * r, 2.0 * r, 2.0 * r),
                            "color": c,
                        }));
                    }
                }
            }
        }
    }
    let stamp = json!({ "sec": t / 1_000_000_000, "nsec": t % 1_000_000_000 });
    json!({
        "deletions": [],
        "entities": [{
            "timestamp": stamp,
            "frame_id": "world",
            "id": "scene",
            "lifetime": { "sec": 0, "nsec": 0 },
            "frame_locked": false,
            "metadata": [],
            "arrows": [], "cubes": cubes, "spheres": spheres, "cylinders": cylinders,
            "lines": [], "triangles": [], "texts": [], "models": [],
        }],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsules_become_a_cylinder_and_two_end_spheres() {
        let capsule = ScenePrimitive {
            name: "robot/arm".into(),
            shape: PrimitiveShape::Capsule { radius: 0.1, half_length: 0.5 },
            position: [1.0, 0.0, 0.0],
            rotation: [0.0, 0.0, 0.0, 1.0],
            color: [255, 0, 0],
        };
        let v = scene_update(&[capsule], 1_500_000_000);
        let e = &v["entities"][0];
        assert_eq!(e["cylinders"].as_array().unwrap().len(), 1);
        let spheres = e["spheres"].as_array().unwrap();
        assert_eq!(spheres.len(), 2);
        assert!((spheres[0]["pose"]["position"]["z"].as_f64().unwrap() - 0.5).abs() < 1e-6);
        assert_eq!(e["timestamp"]["sec"], 1);
        assert!((e["cylinders"][0]["size"]["z"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    }
}
