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
    pub color_read: wgpu::Buffer,
    pub ids_read: wgpu::Buffer,
    /// Views of the three targets, made once (not per frame); the depth target is only ever
    /// used through its view (which keeps it alive).
    pub color_view: wgpu::TextureView,
    pub ids_view: wgpu::TextureView,
    pub depth_view: wgpu::TextureView,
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
        let color = tex(COLOR_FORMAT, target, "color");
        let ids = tex(ID_FORMAT, target, "ids");
        let depth = tex(DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT, "depth");
        Self {
            width,
            height,
            color_view: color.create_view(&Default::default()),
            ids_view: ids.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
            color,
            ids,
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

/// Where one view's pixels sit in a mapped atlas readback (4 bytes per pixel).
pub(crate) struct Region {
    /// Byte offset of the view's first pixel.
    pub start: usize,
    /// Bytes per atlas row (padded).
    pub row: usize,
    /// View width in pixels.
    pub width: usize,
    /// View height in pixels.
    pub height: usize,
}

impl Region {
    fn rows<'a>(&'a self, bytes: &'a [u8]) -> impl Iterator<Item = &'a [u8]> + 'a {
        (0..self.height).map(move |r| {
            let at = self.start + r * self.row;
            &bytes[at..at + self.width * 4]
        })
    }

    /// The view's RGB8 pixels, row-major, from RGBA8 atlas bytes.
    pub fn rgb(&self, bytes: &[u8]) -> Vec<u8> {
        let mut out = vec![0u8; self.width * self.height * 3];
        for (dst, src) in out.chunks_exact_mut(self.width * 3).zip(self.rows(bytes)) {
            for (d, s) in dst.chunks_exact_mut(3).zip(src.chunks_exact(4)) {
                d.copy_from_slice(&s[..3]);
            }
        }
        out
    }

    /// The view's instance IDs, row-major, from R32Uint atlas bytes.
    pub fn ids(&self, bytes: &[u8]) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.width * self.height);
        for src in self.rows(bytes) {
            out.extend(src.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])));
        }
        out
    }
}

/// Maps `buffer`, waits for the GPU and hands its bytes to `read` (no copy of the whole
/// atlas: `read` takes out only the views' pixels).
pub(crate) fn read_back<R>(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    read: impl FnOnce(&[u8]) -> R,
) -> Result<R, RenderError> {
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
    let out = {
        let mapped =
            buffer.get_mapped_range(..).map_err(|e| RenderError::Readback(e.to_string()))?;
        read(&mapped)
    };
    buffer.unmap();
    Ok(out)
}
