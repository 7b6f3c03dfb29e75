//! A render's frames as a task's observation takes them: the frames of `n` views, or the
//! task's error (a device lost mid-run, a missing frame), so that no observation is built on a
//! frame that was not rendered.

use spp_benchmark::TaskError;

use super::{Frame, RenderError};

/// The `n` frames of a render of `n` views, or a task error naming `what` (the cameras).
pub fn observed_frames(
    result: Result<Vec<Frame>, RenderError>,
    n: usize,
    what: &str,
) -> Result<Vec<Frame>, TaskError> {
    match result {
        Ok(frames) if frames.len() == n => Ok(frames),
        Ok(frames) => Err(TaskError::Other(format!(
            "{what}: the renderer returned {} frames for {n} views",
            frames.len()
        ))),
        Err(e) => Err(TaskError::Other(format!("{what}: {e}"))),
    }
}

/// The one frame of a render of one view (see [`observed_frames`]).
pub fn observed_frame(
    result: Result<Vec<Frame>, RenderError>,
    what: &str,
) -> Result<Frame, TaskError> {
    Ok(observed_frames(result, 1, what)?.swap_remove(0))
}
