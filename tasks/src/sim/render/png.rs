//! PNG output of rendered images, for documentation and debugging.

use std::path::Path;

use spp_benchmark::Image;

/// Writes `image` as an RGB PNG.
pub fn save_png(image: &Image, path: &Path) -> Result<(), image::ImageError> {
    image::save_buffer(path, &image.rgb, image.width, image.height, image::ExtendedColorType::Rgb8)
}

/// Reads an RGB PNG back (golden-image tests).
pub fn load_png(path: &Path) -> Result<Image, image::ImageError> {
    let img = image::open(path)?.to_rgb8();
    Ok(Image { width: img.width(), height: img.height(), rgb: img.into_raw() })
}
