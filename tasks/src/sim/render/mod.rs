//! Headless offscreen rendering on wgpu: instanced primitives, procedural materials, lights,
//! many cameras per submission, RGB8 and instance-ID readback, PNG output.

mod atlas;
mod batch;
pub mod gpu;
pub mod mesh;
mod observed;
mod pipelines;
pub mod png;
pub mod pool;
pub mod renderer;
pub mod scene;

pub use gpu::{AdapterFacts, Gpu, RenderError, ADAPTER_ENV};
pub use mesh::MeshKind;
pub use observed::{observed_frame, observed_frames};
pub use png::save_png;
pub use pool::{render_pool, RenderPool, RENDERERS_ENV};
pub use renderer::{Frame, Renderer};
pub use scene::{Camera, Instance, Light, Material, Pattern, Scene, View, MAX_LIGHTS};
