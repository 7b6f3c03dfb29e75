//! The `camera_px` task option: the side, in pixels, the cameras render at natively (every
//! camera of a task is square). The official protocol keeps each task's paper size (SPP 224,
//! Sawyer-Peg 84); a visual learner that reads 64 px frames asks for them here instead of
//! rendering the paper's size and shrinking it.

use spp_benchmark::{TaskError, TaskOptionSpec};

/// The option's name, as `--option camera_px=64` and `options={"camera_px": 64}` spell it.
pub const CAMERA_PX: &str = "camera_px";
/// The smallest side a camera renders at.
pub const MIN_CAMERA_PX: u32 = 16;
/// The largest side a camera renders at (a 512 x 512 frame is 768 KiB per view and step).
pub const MAX_CAMERA_PX: u32 = 512;

/// The option's description for `spp-bench list`, with the task's `default` side.
pub fn camera_px_option(default: u32) -> TaskOptionSpec {
    TaskOptionSpec {
        name: CAMERA_PX.into(),
        description: format!(
            "side in pixels every camera renders at (rgb mode; the paper's is {default})"
        ),
        accepted: format!("an integer in {MIN_CAMERA_PX}..={MAX_CAMERA_PX}"),
        default: default.to_string(),
    }
}

/// Parses the option's value (`None`: the task's `default`), naming the accepted range when
/// it is bad.
pub fn parse_camera_px(value: Option<&String>, default: u32) -> Result<u32, TaskError> {
    let Some(text) = value else { return Ok(default) };
    match text.trim().parse::<u32>() {
        Ok(px) if (MIN_CAMERA_PX..=MAX_CAMERA_PX).contains(&px) => Ok(px),
        _ => Err(TaskError::Config(format!(
            "option `{CAMERA_PX}` has bad value `{text}`; accepted: an integer in \
             {MIN_CAMERA_PX}..={MAX_CAMERA_PX} (pixels per side; default {default})"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_applies_when_the_option_is_absent() {
        assert_eq!(parse_camera_px(None, 224).unwrap(), 224);
        assert_eq!(parse_camera_px(Some(&"64".to_string()), 224).unwrap(), 64);
        assert_eq!(parse_camera_px(Some(&" 16 ".to_string()), 84).unwrap(), 16);
    }

    #[test]
    fn a_bad_side_is_refused_naming_it_and_the_range() {
        for bad in ["0", "15", "513", "-64", "64.5", "big", ""] {
            let e = parse_camera_px(Some(&bad.to_string()), 84).unwrap_err().to_string();
            assert!(e.contains(&format!("`{bad}`")), "{e}");
            assert!(e.contains("16..=512"), "{e}");
        }
    }
}
