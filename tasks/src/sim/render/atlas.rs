//! The atlas all views of a batch are drawn into, its packing, and reading it back.

use super::gpu::RenderError;
use super::scene::View;

/// Colour target format.
pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Instance-ID target format.
pub(crate) const ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// Depth format.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Widest atlas row (and largest camera side).
const ATLAS_MAX_WIDTH: u32 = 2048;

/// Colour, ID and depth targets and their readback buffers.
pub(crate) struct Atlas {
    pub width: u32,
    pub height: u32,
    pub color: wgpu::Texture,
    pub ids: wgpu::Texture,
    pub depth: wgpu::Texture,
    pub color_read: wgpu::Buffer,
    pub ids_read: wgpu::Buffer,
}

pub(crate) fn padded_row(width: u32) -> u32 {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (width * 4).div_ceil(align) * align
}

impl Atlas {
    pub(crate) fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let tex = |format, usage, label| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let target = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let read = |label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: u64::from(padded_row(width)) * u64::from(height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        };
        Self {
            width,
            height,
            color: tex(COLOR_FORMAT, target, "color"),
            ids: tex(ID_FORMAT, target, "ids"),
            depth: tex(DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT, "depth"),
            color_read: read("color readback"),
            ids_read: read("id readback"),
        }
    }
}

/// Where each view sits in the atlas, and the atlas size.
pub(crate) struct Layout {
    pub offsets: Vec<(u32, u32)>,
    pub width: u32,
    pub height: u32,
}

/// Packs views left to right in rows no wider than the atlas limit.
pub(crate) fn pack(views: &[View]) -> Result<Layout, RenderError> {
    let (mut x, mut y, mut row_h, mut width) = (0u32, 0u32, 0u32, 0u32);
    let mut offsets = Vec::with_capacity(views.len());
    for v in views {
        let (w, h) = (v.camera.width, v.camera.height);
        if w == 0 || h == 0 || w > ATLAS_MAX_WIDTH || h > ATLAS_MAX_WIDTH {
            return Err(RenderError::Request(format!(
                "camera size {w}x{h} must be in 1..={ATLAS_MAX_WIDTH}"
            )));
        }
        if x + w > ATLAS_MAX_WIDTH {
            y += row_h;
            x = 0;
            row_h = 0;
        }
        offsets.push((x, y));
        x += w;
        row_h = row_h.max(h);
        width = width.max(x);
    }
    Ok(Layout { offsets, width, height: y + row_h })
}

/// Maps `buffer`, waits for the GPU and copies its bytes out.
pub(crate) fn read_back(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
) -> Result<Vec<u8>, RenderError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let bytes =
        buffer.get_mapped_range(..).map_err(|e| RenderError::Readback(e.to_string()))?.to_vec();
    buffer.unmap();
    Ok(bytes)
}
