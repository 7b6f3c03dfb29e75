//! One renderer per process, shared by every env that renders (opening a device per env
//! would cost seconds and memory; the renderer serialises submissions anyway).

use std::sync::{Mutex, OnceLock};

use super::gpu::RenderError;
use super::renderer::Renderer;

static SHARED: OnceLock<Result<Mutex<Renderer>, String>> = OnceLock::new();

/// The process's shared renderer, opened on first use; the open error is kept and returned to
/// every caller.
pub fn shared_renderer() -> Result<&'static Mutex<Renderer>, RenderError> {
    SHARED
        .get_or_init(|| Renderer::new().map(Mutex::new).map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| RenderError::Shared(e.clone()))
}
