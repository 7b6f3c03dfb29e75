//! The render pipelines: primitives and view backgrounds, each with and without the
//! instance-ID target (a frame nobody asked IDs of writes colour only: half the fragment
//! writes on llvmpipe).

use super::atlas::{COLOR_FORMAT, DEPTH_FORMAT, ID_FORMAT};
use super::mesh::Vertex;
use super::scene::{InstanceRaw, ViewRaw};

/// The pipelines of one set of colour targets.
pub(crate) struct PipelinePair {
    /// Instanced primitives of shiny materials (per-pixel specular).
    pub primitives: wgpu::RenderPipeline,
    /// Instanced primitives of matte materials.
    pub matte: wgpu::RenderPipeline,
    /// Full-view background triangles.
    pub background: wgpu::RenderPipeline,
}

/// Every pipeline the renderer draws with, and their shared bind group layout.
pub(crate) struct Pipelines {
    /// The per-view storage buffer's layout.
    pub view_layout: wgpu::BindGroupLayout,
    /// Colour and instance ID.
    pub with_ids: PipelinePair,
    /// Colour only.
    pub rgb_only: PipelinePair,
}

fn depth(write: bool, compare: wgpu::CompareFunction) -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: Default::default(),
        bias: Default::default(),
    })
}

fn target(format: wgpu::TextureFormat) -> Option<wgpu::ColorTargetState> {
    Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })
}

impl Pipelines {
    /// Compiles the shader and builds every pipeline.
    pub(crate) fn new(device: &wgpu::Device) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("spp-bench shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<ViewRaw>() as u64),
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("layout"),
            bind_group_layouts: &[Some(&view_layout)],
            immediate_size: 0,
        });
        let with_ids = [target(COLOR_FORMAT), target(ID_FORMAT)];
        let rgb_only = [target(COLOR_FORMAT)];
        let pair = |targets: &[Option<wgpu::ColorTargetState>],
                    [fs, fs_matte, fs_clear]: [&str; 3]| {
            PipelinePair {
                primitives: primitives(device, &layout, &shader, targets, ["vs_main", fs]),
                matte: primitives(device, &layout, &shader, targets, ["vs_matte", fs_matte]),
                background: background(device, &layout, &shader, targets, fs_clear),
            }
        };
        Self {
            with_ids: pair(&with_ids, ["fs_main", "fs_matte", "fs_clear"]),
            rgb_only: pair(&rgb_only, ["fs_rgb", "fs_matte_rgb", "fs_clear_rgb"]),
            view_layout,
        }
    }

    /// The pair for frames with or without instance IDs.
    pub(crate) fn pair(&self, ids: bool) -> &PipelinePair {
        if ids {
            &self.with_ids
        } else {
            &self.rgb_only
        }
    }
}

/// The parts in which the two kinds of pipeline differ.
struct Stages<'a> {
    label: &'a str,
    entry_points: [&'a str; 2],
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    primitive: wgpu::PrimitiveState,
    depth: Option<wgpu::DepthStencilState>,
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    targets: &[Option<wgpu::ColorTargetState>],
    stages: Stages<'_>,
) -> wgpu::RenderPipeline {
    let [vs, fs] = stages.entry_points;
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(stages.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(vs),
            compilation_options: Default::default(),
            buffers: stages.buffers,
        },
        primitive: stages.primitive,
        depth_stencil: stages.depth,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(fs),
            compilation_options: Default::default(),
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn primitives(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    targets: &[Option<wgpu::ColorTargetState>],
    entry_points: [&str; 2],
) -> wgpu::RenderPipeline {
    let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
    let instance_attrs = wgpu::vertex_attr_array![
        2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
        6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Uint32, 10 => Uint32
    ];
    let buffers = [
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &vertex_attrs,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<InstanceRaw>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &instance_attrs,
        }),
    ];
    let stages = Stages {
        label: "primitives",
        entry_points,
        buffers: &buffers,
        // Every mesh is closed with outward counter-clockwise faces and no camera sits inside
        // one: back faces are hidden, and culling them halves the fragments llvmpipe shades.
        primitive: wgpu::PrimitiveState { cull_mode: Some(wgpu::Face::Back), ..Default::default() },
        depth: depth(true, wgpu::CompareFunction::Less),
    };
    pipeline(device, layout, shader, targets, stages)
}

fn background(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    targets: &[Option<wgpu::ColorTargetState>],
    fs: &str,
) -> wgpu::RenderPipeline {
    let stages = Stages {
        label: "background",
        entry_points: ["vs_clear", fs],
        buffers: &[],
        primitive: Default::default(),
        depth: depth(false, wgpu::CompareFunction::Always),
    };
    pipeline(device, layout, shader, targets, stages)
}
