//! Headless offscreen rendering on wgpu: instanced primitives, procedural materials, lights,
//! many cameras per submission, RGB8 and instance-ID readback, PNG output.

mod atlas;
pub mod gpu;
pub mod mesh;
pub mod png;
pub mod renderer;
pub mod scene;
mod shared;

pub use gpu::{AdapterFacts, Gpu, RenderError, ADAPTER_ENV};
pub use mesh::MeshKind;
pub use png::save_png;
pub use renderer::{Frame, Renderer};
pub use scene::{Camera, Instance, Light, Material, Pattern, Scene, View, MAX_LIGHTS};
pub use shared::shared_renderer;
