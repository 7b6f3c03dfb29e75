//! What to draw: instances of primitive meshes with materials, lights, and cameras.

use glam::{Mat4, Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::mesh::MeshKind;
use crate::sim::shapes::Shape;

/// A procedural surface pattern, so Vis-OoD can vary looks without texture files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Pattern {
    /// Flat colour.
    #[default]
    Plain,
    /// Concentric rings with noise, like sawn wood.
    Wood,
    /// Alternating light and dark tiles.
    Checker,
    /// Brushed metal with a strong specular highlight.
    Metal,
    /// A fine woven texture with noise.
    Fabric,
    /// Parallel dark bands across the local x axis (a striped plate); not one of the five
    /// Vis-OoD materials.
    Stripes,
}

impl Pattern {
    /// The five materials Vis-OoD draws from.
    pub const ALL: [Pattern; 5] =
        [Pattern::Plain, Pattern::Wood, Pattern::Checker, Pattern::Metal, Pattern::Fabric];

    fn shader_index(self) -> f32 {
        match self {
            Pattern::Plain => 0.0,
            Pattern::Wood => 1.0,
            Pattern::Checker => 2.0,
            Pattern::Metal => 3.0,
            Pattern::Fabric => 4.0,
            Pattern::Stripes => 5.0,
        }
    }
}

/// A surface: base colour, pattern and how shiny it is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Base colour, RGB in 0..1.
    pub color: [f32; 3],
    /// Procedural pattern.
    #[serde(default)]
    pub pattern: Pattern,
    /// Pattern frequency in cycles per metre.
    #[serde(default = "default_pattern_scale")]
    pub pattern_scale: f32,
    /// Specular strength 0..1 (metal uses about 0.8).
    #[serde(default)]
    pub specular: f32,
}

/// Specular strength above which a material is shiny (`shader.wgsl` uses the same number).
pub const SHINY_SPECULAR: f32 = 0.2;

fn default_pattern_scale() -> f32 {
    10.0
}

impl Material {
    /// A plain, matte colour.
    pub fn plain(color: [f32; 3]) -> Self {
        Self { color, pattern: Pattern::Plain, pattern_scale: 10.0, specular: 0.05 }
    }

    /// Whether the material has a per-pixel specular highlight (the shader's test on the
    /// same `f32`: specular above 0.2); matte ones draw on a cheaper pipeline.
    pub fn is_shiny(&self) -> bool {
        self.specular > SHINY_SPECULAR
    }

    /// A colour with a pattern (metal gets its specular highlight).
    pub fn patterned(color: [f32; 3], pattern: Pattern) -> Self {
        let specular = if pattern == Pattern::Metal { 0.8 } else { 0.05 };
        Self { color, pattern, pattern_scale: 10.0, specular }
    }
}

/// One drawn primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Which mesh.
    pub mesh: MeshKind,
    /// Rigid placement (rotation + translation).
    pub transform: Mat4,
    /// Scale of the unit mesh (half extents, radius...).
    pub scale: Vec3,
    /// Surface.
    pub material: Material,
    /// Instance ID written to the segmentation output (0 = background).
    pub id: u32,
}

/// A light of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Light {
    /// Parallel light; `direction` points from the scene toward the light.
    Directional {
        /// Toward the light.
        direction: [f32; 3],
        /// RGB colour.
        color: [f32; 3],
        /// Intensity (1 = training light).
        intensity: f32,
    },
    /// A point light with quadratic falloff.
    Point {
        /// Position.
        position: [f32; 3],
        /// RGB colour.
        color: [f32; 3],
        /// Intensity.
        intensity: f32,
    },
}

/// Lights per scene the shader takes.
pub const MAX_LIGHTS: usize = 4;

/// A scene: instances, up to [`MAX_LIGHTS`] lights, ambient light and background colour.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Drawn primitives.
    pub instances: Vec<Instance>,
    /// Lights (extra ones beyond [`MAX_LIGHTS`] are ignored).
    pub lights: Vec<Light>,
    /// Ambient RGB.
    pub ambient: [f32; 3],
    /// Clear colour RGB.
    pub background: [f32; 3],
}

impl Scene {
    /// Adds every solid shape of a physics world, with the material `material(tag)` gives.
    pub fn add_physics(
        &mut self,
        physics: &crate::sim::Physics,
        material: impl Fn(u32) -> Material,
    ) {
        for (shape, pose, tag) in physics.shapes() {
            self.add_shape(
                shape,
                Mat4::from_rotation_translation(pose.rotation, pose.translation),
                material(tag),
                tag,
            );
        }
    }

    /// Adds a physics shape at `pose` as mesh instances (a capsule becomes a cylinder and two
    /// spheres).
    pub fn add_shape(&mut self, shape: Shape, pose: Mat4, material: Material, id: u32) {
        let mut push = |mesh, transform, scale| {
            self.instances.push(Instance { mesh, transform, scale, material, id })
        };
        match shape {
            Shape::Box { half } => push(MeshKind::Box, pose, Vec3::from(half)),
            Shape::Sphere { radius } => push(MeshKind::Sphere, pose, Vec3::splat(radius)),
            Shape::Cylinder { radius, half_length } => {
                push(MeshKind::Cylinder, pose, Vec3::new(radius, radius, half_length))
            }
            Shape::Capsule { radius, half_length } => {
                push(MeshKind::Cylinder, pose, Vec3::new(radius, radius, half_length));
                for z in [half_length, -half_length] {
                    push(
                        MeshKind::Sphere,
                        pose * Mat4::from_translation(Vec3::new(0.0, 0.0, z)),
                        Vec3::splat(radius),
                    );
                }
            }
        }
    }
}

/// A pinhole camera. It looks along its pose's +X with +Z up (the URDF/ROS convention for
/// camera frames), so a camera frame of a robot can be used as it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Position.
    pub position: Vec3,
    /// Orientation (+X forward, +Z up).
    pub rotation: Quat,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Near plane.
    pub near: f32,
    /// Far plane.
    pub far: f32,
}

impl Camera {
    /// A camera at `eye` looking at `target` with world +Z up.
    pub fn look_at(eye: Vec3, target: Vec3, fov_y_deg: f32, width: u32, height: u32) -> Self {
        let forward = (target - eye).normalize();
        let side = Vec3::Z.cross(forward).normalize_or(Vec3::Y);
        let up = forward.cross(side);
        let rotation = Quat::from_mat3(&glam::Mat3::from_cols(forward, side, up));
        Self { position: eye, rotation, fov_y_deg, width, height, near: 0.02, far: 30.0 }
    }

    /// View-projection matrix (depth 0..1).
    pub fn view_proj(&self) -> Mat4 {
        let forward = self.rotation * Vec3::X;
        let up = self.rotation * Vec3::Z;
        let view = glam::camera::rh::view::look_at_mat4(self.position, self.position + forward, up);
        let proj = glam::camera::rh::proj::directx::perspective(
            self.fov_y_deg.to_radians(),
            self.width as f32 / self.height as f32,
            self.near,
            self.far,
        );
        proj * view
    }
}

/// One image to render: a camera looking at scene `scene` of the batch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Index into the batch's scenes.
    pub scene: usize,
    /// The camera.
    pub camera: Camera,
}

/// Instance data as the shader reads it (one vertex-buffer entry per instance).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct InstanceRaw {
    pub model: [[f32; 4]; 4],
    pub color: [f32; 4],
    pub params: [f32; 4],
    pub scale: [f32; 4],
    pub id: u32,
    pub view: u32,
    pub _pad: [u32; 2],
}

impl InstanceRaw {
    /// The instance as drawn in view `view` of the batch.
    pub fn new(i: &Instance, view: u32) -> Self {
        let m = &i.material;
        Self {
            model: i.transform.to_cols_array_2d(),
            color: [m.color[0], m.color[1], m.color[2], m.specular],
            params: [
                m.pattern.shader_index(),
                m.pattern_scale,
                if m.pattern == Pattern::Metal { 64.0 } else { 16.0 },
                0.0,
            ],
            scale: [i.scale.x, i.scale.y, i.scale.z, 0.0],
            id: i.id,
            view,
            _pad: [0; 2],
        }
    }
}

/// Per-view uniform data: camera and the scene's lights.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct ViewRaw {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub ambient: [f32; 4],
    pub background: [f32; 4],
    pub region: [f32; 4],
    pub lights: [[f32; 8]; MAX_LIGHTS],
    pub light_count: [u32; 4],
}

impl ViewRaw {
    /// The view data of `camera` on `scene`, drawn into atlas rectangle `rect` (x, y, w, h) of
    /// an atlas of size `atlas`.
    pub fn new(camera: &Camera, scene: &Scene, rect: [u32; 4], atlas: (u32, u32)) -> Self {
        let [x, y, w, h] = rect.map(|v| v as f32);
        let (aw, ah) = (atlas.0 as f32, atlas.1 as f32);
        let region = [w / aw, (2.0 * x + w) / aw - 1.0, h / ah, 1.0 - (2.0 * y + h) / ah];
        let mut lights = [[0.0; 8]; MAX_LIGHTS];
        for (slot, l) in lights.iter_mut().zip(&scene.lights) {
            *slot = match *l {
                Light::Directional { direction: d, color: c, intensity } => {
                    [d[0], d[1], d[2], 0.0, c[0], c[1], c[2], intensity]
                }
                Light::Point { position: p, color: c, intensity } => {
                    [p[0], p[1], p[2], 1.0, c[0], c[1], c[2], intensity]
                }
            };
        }
        let a = scene.ambient;
        let b = scene.background;
        Self {
            view_proj: camera.view_proj().to_cols_array_2d(),
            eye: [camera.position.x, camera.position.y, camera.position.z, 1.0],
            ambient: [a[0], a[1], a[2], 0.0],
            background: [b[0], b[1], b[2], 1.0],
            region,
            lights,
            light_count: [scene.lights.len().min(MAX_LIGHTS) as u32, 0, 0, 0],
        }
    }
}
