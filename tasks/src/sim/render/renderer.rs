//! The batched offscreen renderer: many views (cameras of many envs) in one submission.
//!
//! Views are packed into one atlas texture (colour + instance ID + depth) and drawn in one
//! render pass, one region each (clip distances keep a view inside its own); one copy and one
//! map bring every image back. On lavapipe a frame's cost is mostly fragment shading (docs/speed.md
//! "Camera speed"): frames without instance IDs and matte materials get cheaper pipelines, and
//! envs on several threads render on the pool's several renderers (`pool.rs`).

use std::ops::Range;

use spp_benchmark::Image;
use wgpu::util::DeviceExt;

use super::atlas::{pack, padded_row, read_back, Atlas, Layout, Region};
use super::batch::{batch_draws, Draw};
use super::gpu::{Gpu, RenderError};
use super::mesh::MeshSet;
use super::pipelines::Pipelines;
use super::scene::{InstanceRaw, Scene, View, ViewRaw};

/// One rendered view: the RGB image and, when asked for, the instance ID of every pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// RGB8 image.
    pub image: Image,
    /// Instance ID per pixel, row-major (0 = background).
    pub ids: Option<Vec<u32>>,
}

impl Frame {
    /// Number of pixels showing instance `id`.
    pub fn pixels_of(&self, id: u32) -> usize {
        self.ids.as_ref().map_or(0, |ids| ids.iter().filter(|&&i| i == id).count())
    }
}

/// A batched renderer on one GPU device.
pub struct Renderer {
    gpu: Gpu,
    pipelines: Pipelines,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    ranges: Vec<Range<u32>>,
    uniform_stride: u64,
    uniforms: Option<(wgpu::Buffer, wgpu::BindGroup, u64)>,
    instances: Option<(wgpu::Buffer, u64)>,
    atlas: Option<Atlas>,
}

impl Renderer {
    /// Opens the GPU and builds the pipelines.
    pub fn new() -> Result<Self, RenderError> {
        let gpu = Gpu::open()?;
        let device = &gpu.device;
        let pipelines = Pipelines::new(device);
        let meshes = MeshSet::primitives();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&meshes.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(&meshes.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let uniform_stride = std::mem::size_of::<ViewRaw>() as u64;
        Ok(Self {
            gpu,
            pipelines,
            vertices,
            indices,
            ranges: meshes.ranges,
            uniform_stride,
            uniforms: None,
            instances: None,
            atlas: None,
        })
    }

    /// The adapter's name, driver and type.
    pub fn adapter(&self) -> &super::gpu::AdapterFacts {
        &self.gpu.facts
    }

    fn ensure_buffers(&mut self, views: usize, instances: usize, width: u32, height: u32) {
        let device = &self.gpu.device;
        let need_u = self.uniform_stride * views as u64;
        if self.uniforms.as_ref().is_none_or(|u| u.2 < need_u) {
            let size = need_u.next_power_of_two().max(self.uniform_stride * 4);
            let buf = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("views"),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("views"),
                layout: &self.pipelines.view_layout,
                entries: &[wgpu::BindGroupEntry { binding: 0, resource: buf.as_entire_binding() }],
            });
            self.uniforms = Some((buf, bind, size));
        }
        let need_i = (std::mem::size_of::<InstanceRaw>() * instances.max(1)) as u64;
        if self.instances.as_ref().is_none_or(|i| i.1 < need_i) {
            let size = need_i.next_power_of_two();
            let buf = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("instances"),
                size,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.instances = Some((buf, size));
        }
        if self.atlas.as_ref().is_none_or(|a| a.width != width || a.height != height) {
            self.atlas = Some(Atlas::new(device, width, height));
        }
    }

    /// Renders every view of the batch in one submission; `ids` also reads instance IDs back.
    pub fn render(
        &mut self,
        scenes: &[Scene],
        views: &[View],
        ids: bool,
    ) -> Result<Vec<Frame>, RenderError> {
        if views.is_empty() {
            return Ok(Vec::new());
        }
        if let Some(v) = views.iter().find(|v| v.scene >= scenes.len()) {
            return Err(RenderError::Request(format!(
                "view names scene {} of {}",
                v.scene,
                scenes.len()
            )));
        }
        let Layout { offsets, width, height } = pack(views)?;
        let (raw, draws) = batch_draws(scenes, views);
        self.ensure_buffers(views.len(), raw.len(), width, height);
        self.upload(scenes, views, &offsets, (width, height), &raw);
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        self.encode_pass(&mut encoder, scenes, views, &draws, ids);
        let atlas = self.atlas.as_ref().expect("allocated by ensure_buffers");
        copy_to_readback(&mut encoder, &atlas.color, &atlas.color_read, width, height);
        if ids {
            copy_to_readback(&mut encoder, &atlas.ids, &atlas.ids_read, width, height);
        }
        self.gpu.queue.submit([encoder.finish()]);
        self.read_frames(views, &offsets, width, ids)
    }

    /// Writes the views' uniforms and the batch's instances to their buffers.
    fn upload(
        &self,
        scenes: &[Scene],
        views: &[View],
        offsets: &[(u32, u32)],
        atlas_size: (u32, u32),
        raw: &[InstanceRaw],
    ) {
        let (ubuf, _, _) = self.uniforms.as_ref().expect("allocated by ensure_buffers");
        let (ibuf, _) = self.instances.as_ref().expect("allocated by ensure_buffers");
        let view_data: Vec<ViewRaw> = views
            .iter()
            .zip(offsets)
            .map(|(v, &(x, y))| {
                let rect = [x, y, v.camera.width, v.camera.height];
                ViewRaw::new(&v.camera, &scenes[v.scene], rect, atlas_size)
            })
            .collect();
        self.gpu.queue.write_buffer(ubuf, 0, bytemuck::cast_slice(&view_data));
        if !raw.is_empty() {
            self.gpu.queue.write_buffer(ibuf, 0, bytemuck::cast_slice(raw));
        }
    }

    /// The one render pass: clear, the backgrounds that differ from the first view's, then one
    /// instanced draw per group.
    fn encode_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scenes: &[Scene],
        views: &[View],
        draws: &[Draw],
        ids: bool,
    ) {
        let (_, bind, _) = self.uniforms.as_ref().expect("allocated by ensure_buffers");
        let (ibuf, _) = self.instances.as_ref().expect("allocated by ensure_buffers");
        let atlas = self.atlas.as_ref().expect("allocated by ensure_buffers");
        // The pass clears to the first view's background; only views with another background
        // draw their own (a full-viewport triangle costs a shading pass on lavapipe).
        let clear = scenes[views[0].scene].background;
        let clear_color = wgpu::Color {
            r: f64::from(clear[0]),
            g: f64::from(clear[1]),
            b: f64::from(clear[2]),
            a: 1.0,
        };
        let color = wgpu::RenderPassColorAttachment {
            view: &atlas.color_view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear_color),
                store: wgpu::StoreOp::Store,
            },
        };
        let id = wgpu::RenderPassColorAttachment {
            view: &atlas.ids_view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                store: wgpu::StoreOp::Store,
            },
        };
        let with_ids = [Some(color.clone()), Some(id)];
        let rgb_only = [Some(color)];
        let pipelines = self.pipelines.pair(ids);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("views"),
            color_attachments: if ids { &with_ids } else { &rgb_only },
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &atlas.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, ibuf.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.set_bind_group(0, bind, &[]);
        pass.set_pipeline(&pipelines.background);
        for (i, v) in views.iter().enumerate() {
            if scenes[v.scene].background != clear {
                pass.draw(0..3, i as u32..i as u32 + 1);
            }
        }
        for d in draws {
            pass.set_pipeline(if d.shiny { &pipelines.primitives } else { &pipelines.matte });
            pass.draw_indexed(self.ranges[d.mesh].clone(), 0, d.instances.clone());
        }
    }

    /// Maps the submitted copies back and cuts each view's region out (RGB, and IDs when asked).
    fn read_frames(
        &self,
        views: &[View],
        offsets: &[(u32, u32)],
        width: u32,
        ids: bool,
    ) -> Result<Vec<Frame>, RenderError> {
        let atlas = self.atlas.as_ref().expect("allocated by ensure_buffers");
        let row = padded_row(width) as usize;
        let regions: Vec<Region> = views
            .iter()
            .zip(offsets)
            .map(|(v, &(x, y))| Region {
                start: y as usize * row + x as usize * 4,
                row,
                width: v.camera.width as usize,
                height: v.camera.height as usize,
            })
            .collect();
        let device = &self.gpu.device;
        let images = read_back(device, &atlas.color_read, |bytes| {
            regions.iter().map(|r| r.rgb(bytes)).collect::<Vec<_>>()
        })?;
        let id_maps = if ids {
            let maps = read_back(device, &atlas.ids_read, |bytes| {
                regions.iter().map(|r| r.ids(bytes)).collect::<Vec<_>>()
            })?;
            maps.into_iter().map(Some).collect()
        } else {
            vec![None; regions.len()]
        };
        let frames = images
            .into_iter()
            .zip(id_maps)
            .zip(&regions)
            .map(|((rgb, ids), r)| Frame {
                image: Image { width: r.width as u32, height: r.height as u32, rgb },
                ids,
            })
            .collect();
        Ok(frames)
    }
}

/// Copies the atlas texture `tex` into its readback buffer `buf`.
fn copy_to_readback(
    encoder: &mut wgpu::CommandEncoder,
    tex: &wgpu::Texture,
    buf: &wgpu::Buffer,
    width: u32,
    height: u32,
) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: tex,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: buf,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row(width)),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
}
