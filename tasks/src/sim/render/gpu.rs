//! The GPU device: a hardware adapter if there is one, else lavapipe (llvmpipe) on the CPU.

use thiserror::Error;

/// Environment variable that selects an adapter by (part of) its name.
pub const ADAPTER_ENV: &str = "SPP_BENCH_ADAPTER";

/// Rendering failures.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No Vulkan adapter at all.
    #[error(
        "no Vulkan adapter found: install Mesa's Vulkan driver (on Debian/Ubuntu: \
         `apt-get install mesa-vulkan-drivers libvulkan1`) or a GPU driver"
    )]
    NoAdapter,
    /// `SPP_BENCH_ADAPTER` names no adapter.
    #[error("{ADAPTER_ENV}=`{wanted}` matches no adapter; available: {available}")]
    UnknownAdapter {
        /// The requested name.
        wanted: String,
        /// Adapter names found.
        available: String,
    },
    /// The device could not be created.
    #[error("cannot open the GPU device: {0}")]
    Device(String),
    /// Reading the rendered image back failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    /// The process's shared renderer failed to open (the first error, repeated).
    #[error("{0}")]
    Shared(String),
    /// A view or scene is unusable.
    #[error("invalid render request: {0}")]
    Request(String),
}

/// Facts about the adapter, for result provenance.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterFacts {
    /// Adapter name (`llvmpipe (LLVM 15.0.6, 256 bits)`).
    pub name: String,
    /// Driver name and version.
    pub driver: String,
    /// `cpu`, `discrete-gpu`, ...
    pub device_type: String,
}

/// An open device and queue.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter facts.
    pub facts: AdapterFacts,
}

/// llvmpipe's own variable: rasterizer threads per device.
pub const LLVMPIPE_THREADS_ENV: &str = "LP_NUM_THREADS";
/// The rasterizer threads each llvmpipe device gets when the user has not set
/// `LP_NUM_THREADS` (measured in `spp-bench bench`: see docs/speed.md).
pub const DEFAULT_LLVMPIPE_THREADS: &str = "0";

/// The folder Mesa's loader wants in `XDG_RUNTIME_DIR`.
pub const RUNTIME_DIR_ENV: &str = "XDG_RUNTIME_DIR";

/// Sets `LP_NUM_THREADS` to [`DEFAULT_LLVMPIPE_THREADS`] once, before the first Vulkan instance
/// of the process loads the driver, unless the user has set it (hardware drivers ignore it);
/// and, where `XDG_RUNTIME_DIR` is unset or not a folder, points it at a private one
/// ([`private_runtime_dir`]), so lavapipe does not print `error: XDG_RUNTIME_DIR is invalid or
/// not set` from the CLI or a Python process.
fn default_driver_environment() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if std::env::var_os(LLVMPIPE_THREADS_ENV).is_none() {
            std::env::set_var(LLVMPIPE_THREADS_ENV, DEFAULT_LLVMPIPE_THREADS);
        }
        let usable = std::env::var_os(RUNTIME_DIR_ENV)
            .is_some_and(|d| !d.is_empty() && std::path::Path::new(&d).is_dir());
        if !usable {
            if let Some(dir) = private_runtime_dir() {
                std::env::set_var(RUNTIME_DIR_ENV, dir);
            }
        }
    });
}

/// `<temp>/spp-bench-xdg-<uid>`, created with mode 0700 (as `scripts/test-all` makes
/// `/tmp/spp-bench-xdg`), or `None` if it cannot be made (the driver then only warns).
pub fn private_runtime_dir() -> Option<std::path::PathBuf> {
    use std::os::unix::fs::{MetadataExt, PermissionsExt};
    let uid = std::fs::metadata("/proc/self").map(|m| m.uid()).unwrap_or(0);
    let dir = std::env::temp_dir().join(format!("spp-bench-xdg-{uid}"));
    std::fs::create_dir_all(&dir).ok()?;
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).ok()?;
    Some(dir)
}

fn rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

impl Gpu {
    /// Opens the best adapter (or the one `SPP_BENCH_ADAPTER` names). Takes about 0.2 s on
    /// lavapipe: open one per process.
    pub fn open() -> Result<Self, RenderError> {
        default_driver_environment();
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::VULKAN;
        let instance = wgpu::Instance::new(desc);
        let mut adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
        if adapters.is_empty() {
            return Err(RenderError::NoAdapter);
        }
        adapters.sort_by_key(|a| rank(a.get_info().device_type));
        let adapter = match std::env::var(ADAPTER_ENV) {
            Ok(wanted) if !wanted.is_empty() => {
                let lower = wanted.to_lowercase();
                let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
                let pos = names.iter().position(|n| n.to_lowercase().contains(&lower));
                match pos {
                    Some(i) => adapters.swap_remove(i),
                    None => {
                        return Err(RenderError::UnknownAdapter {
                            wanted,
                            available: names.join(", "),
                        })
                    }
                }
            }
            _ => adapters.remove(0),
        };
        let info = adapter.get_info();
        if !adapter.features().contains(wgpu::Features::CLIP_DISTANCES) {
            return Err(RenderError::Device(format!(
                "adapter `{}` lacks clip distances (Vulkan shaderClipDistance), which batched views need",
                info.name
            )));
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("spp-bench"),
            required_features: wgpu::Features::CLIP_DISTANCES,
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        let facts = AdapterFacts {
            name: info.name.clone(),
            driver: format!("{} {}", info.driver, info.driver_info).trim().to_string(),
            device_type: format!("{:?}", info.device_type).to_lowercase(),
        };
        Ok(Self { device, queue, facts })
    }
}
