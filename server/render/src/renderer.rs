//! The GPU side: a wgpu device on Vulkan (lavapipe on a machine without a GPU), no window
//! and no surface, drawing into an offscreen texture that is read back row-padded.
//!
//! Frames are pipelined two deep: frame i+1 is submitted before frame i is read back, so the
//! rasteriser (lavapipe's threads) and the encoder (this thread) work at the same time.

use std::collections::VecDeque;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use glam::{Mat4, Vec3};
use signcast_clip::{Clip, Pose};
use wgpu::util::DeviceExt;

use crate::RenderError;
use crate::camera::Camera;
use crate::model::{GpuVertex, RenderModel};
use crate::sink::{FrameImage, FrameSink, VideoInfo};

/// How to open the GPU.
#[derive(Debug, Clone, Default)]
pub struct RenderOptions {
    /// Accept a non-Vulkan adapter when `WGPU_BACKEND` asks for one. Off by default: with
    /// every backend allowed wgpu silently falls back to a GL software adapter.
    pub allow_other_backends: bool,
}

/// What the background is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Background {
    /// An opaque sRGB colour.
    Colour([u8; 3]),
    /// Alpha 0 where nothing is drawn (PNG, APNG, GIF; MP4 shows black).
    Transparent,
}

impl Default for Background {
    fn default() -> Self {
        Background::Colour([214, 219, 226])
    }
}

/// One render's picture settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub fps: f32,
    pub camera: Camera,
    pub background: Background,
    /// MSAA sample count: 1 (off) or 4 (what lavapipe supports; others are refused). See
    /// [`RenderSettings::new`] for the default.
    pub msaa: u32,
}

/// The anti-aliasing of small renders. On lavapipe 4× MSAA costs 2.3–2.8× the CPU time of
/// a frame (benches/render.rs: 1280×720 ≈ 64 CPU-ms with 4× against ≈ 28 with 1×), so 4×
/// at 720p cannot reach the 50 fps (2× real time at 25 fps) a 2-core machine must give.
pub const DEFAULT_MSAA: u32 = 4;

/// Up to this many pixels the default is [`DEFAULT_MSAA`]; above it, 1×. At 640×360 a 4×
/// frame costs about what a 1280×720 1× frame does, so no default setting is slower than
/// the 720p one that meets the target.
pub const MSAA_PIXEL_BUDGET: u32 = 640 * 360;

impl RenderSettings {
    /// Settings for `width`×`height` at `fps` with the upper-body camera, the default
    /// background, and 4× MSAA up to [`MSAA_PIXEL_BUDGET`] pixels, 1× above.
    pub fn new(width: u32, height: u32, fps: f32) -> Self {
        let pixels = width.saturating_mul(height);
        Self {
            width,
            height,
            fps,
            camera: Camera::default(),
            background: Background::default(),
            msaa: if pixels <= MSAA_PIXEL_BUDGET {
                DEFAULT_MSAA
            } else {
                1
            },
        }
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self::new(1280, 720, 25.0)
    }
}

/// Counts from one render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderStats {
    pub frames: usize,
    pub seconds: f64,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [f32; 16],
    eye: [f32; 4],
    key_dir: [f32; 4],
    key_colour: [f32; 4],
    fill_dir: [f32; 4],
    fill_colour: [f32; 4],
    ambient: [f32; 4],
    vertex_count: u32,
    active_morphs: u32,
    pad: [u32; 2],
}

#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ActiveMorph {
    index: u32,
    weight: f32,
}

const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The model as uploaded to the GPU (kept for the next render of the same model).
struct GpuModel {
    model_id: u64,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    globals: wgpu::Buffer,
    bones: wgpu::Buffer,
    morphs: wgpu::Buffer,
    group0: wgpu::BindGroup,
    materials: Vec<(wgpu::BindGroup, bool)>,
}

/// Render targets for one size and sample count.
struct Targets {
    width: u32,
    height: u32,
    samples: u32,
    msaa_view: Option<wgpu::TextureView>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    padded_row: u32,
    readback: [wgpu::Buffer; 2],
}

/// An open GPU device with the avatar pipeline. Create once and reuse: opening the device
/// and compiling the shaders takes a while on lavapipe.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_info: wgpu::AdapterInfo,
    supported_samples: Vec<u32>,
    group0_layout: wgpu::BindGroupLayout,
    group1_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    shader: wgpu::ShaderModule,
    /// (samples, double sided) → pipeline.
    pipelines: Vec<((u32, bool), wgpu::RenderPipeline)>,
    model: Option<GpuModel>,
    targets: Option<Targets>,
    errors: Arc<Mutex<Vec<String>>>,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.adapter_info.name)
            .field("backend", &self.adapter_info.backend)
            .finish_non_exhaustive()
    }
}

impl Renderer {
    /// Open the Vulkan device. With no Vulkan driver this fails with
    /// [`RenderError::NoGpu`], whose message says what to install.
    pub fn new(options: &RenderOptions) -> Result<Renderer, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::VULKAN;
        let mut desc = desc.with_env();
        if !options.allow_other_backends {
            desc.backends &= wgpu::Backends::VULKAN;
        }
        if desc.backends.is_empty() {
            return Err(RenderError::NoGpu(
                "WGPU_BACKEND excludes Vulkan, the only backend the renderer uses".into(),
            ));
        }
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoGpu(e.to_string()))?;
        let adapter_info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("signcast-render"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| RenderError::Gpu(format!("opening {}: {e}", adapter_info.name)))?;
        // wgpu's default handler panics; collect the errors and report them per frame.
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&errors);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let features = adapter.get_texture_format_features(COLOUR_FORMAT);
        let supported_samples = [1, 2, 4, 8, 16]
            .into_iter()
            .filter(|s| features.flags.sample_count_supported(*s))
            .collect();

        let storage = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let group0_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                storage(1),
                storage(2),
                storage(3),
            ],
        });
        let group1_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("avatar"),
            bind_group_layouts: &[Some(&group0_layout), Some(&group1_layout)],
            immediate_size: 0,
        });
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("avatar.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("avatar.wgsl").into()),
        });
        let renderer = Renderer {
            device,
            queue,
            adapter_info,
            supported_samples,
            group0_layout,
            group1_layout,
            pipeline_layout,
            shader,
            pipelines: Vec::new(),
            model: None,
            targets: None,
            errors,
        };
        renderer.check_errors("creating the pipeline")?;
        Ok(renderer)
    }

    /// The adapter in use, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub fn adapter_name(&self) -> &str {
        &self.adapter_info.name
    }

    /// MSAA sample counts the adapter supports for the colour target.
    pub fn supported_msaa(&self) -> &[u32] {
        &self.supported_samples
    }

    fn check_errors(&self, during: &str) -> Result<(), RenderError> {
        let mut errors = self
            .errors
            .lock()
            .map_err(|_| RenderError::Gpu("error log poisoned".into()))?;
        if errors.is_empty() {
            return Ok(());
        }
        let all = errors.join("; ");
        errors.clear();
        Err(RenderError::Gpu(format!("{during}: {all}")))
    }

    fn pipeline(&mut self, samples: u32, double_sided: bool) -> usize {
        if let Some(i) = self
            .pipelines
            .iter()
            .position(|(k, _)| *k == (samples, double_sided))
        {
            return i;
        }
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Uint32x4, 4 => Float32x4
        ];
        let pipeline = self
            .device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("avatar"),
                layout: Some(&self.pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &self.shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<GpuVertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: if double_sided {
                        None
                    } else {
                        Some(wgpu::Face::Back)
                    },
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &self.shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOUR_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            });
        self.pipelines.push(((samples, double_sided), pipeline));
        self.pipelines.len() - 1
    }

    fn upload(&mut self, model: &RenderModel) -> Result<(), RenderError> {
        if self.model.as_ref().is_some_and(|m| m.model_id == model.id) {
            return Ok(());
        }
        self.model = None;
        let device = &self.device;
        let max_storage = device.limits().max_storage_buffer_binding_size;
        let delta_bytes = (model.morph_deltas.len() * 4) as u64;
        if delta_bytes > max_storage {
            return Err(RenderError::Gpu(format!(
                "the morph targets need {delta_bytes} bytes, the device binds at most {max_storage}"
            )));
        }
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let vertices = init(
            "vertices",
            bytemuck::cast_slice(&model.vertices),
            wgpu::BufferUsages::VERTEX,
        );
        let indices = init(
            "indices",
            bytemuck::cast_slice(&model.indices),
            wgpu::BufferUsages::INDEX,
        );
        // Storage bindings may not be empty: pad with one element.
        let deltas: &[f32] = if model.morph_deltas.is_empty() {
            &[0.0; 4]
        } else {
            &model.morph_deltas
        };
        let deltas = init(
            "morph deltas",
            bytemuck::cast_slice(deltas),
            wgpu::BufferUsages::STORAGE,
        );
        let dst = wgpu::BufferUsages::COPY_DST;
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | dst,
            mapped_at_creation: false,
        });
        let bones = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bones"),
            size: (model.joints.len().max(1) * 64) as u64,
            usage: wgpu::BufferUsages::STORAGE | dst,
            mapped_at_creation: false,
        });
        let morphs = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("active morphs"),
            size: (model.morph_names().len().max(1) * 8) as u64,
            usage: wgpu::BufferUsages::STORAGE | dst,
            mapped_at_creation: false,
        });
        let group0 = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &self.group0_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: bones.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: deltas.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: morphs.as_entire_binding(),
                },
            ],
        });
        let white = crate::model::Rgba8Image {
            width: 1,
            height: 1,
            pixels: vec![255; 4],
        };
        let mut textures = Vec::new();
        for image in &model.textures {
            textures.push(upload_texture(device, &self.queue, image));
        }
        let white_view = upload_texture(device, &self.queue, &white);
        let mut materials = Vec::new();
        for m in &model.materials {
            let address = if m.repeat {
                wgpu::AddressMode::Repeat
            } else {
                wgpu::AddressMode::ClampToEdge
            };
            let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("base colour"),
                address_mode_u: address,
                address_mode_v: address,
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                // Bilinear within the nearest mip: trilinear costs lavapipe a tenth of
                // the frame at 720p and the atlas is mostly flat colour.
                mipmap_filter: wgpu::MipmapFilterMode::Nearest,
                ..Default::default()
            });
            let factor = init(
                "material",
                bytemuck::cast_slice(&m.base_colour),
                wgpu::BufferUsages::UNIFORM,
            );
            let view = m
                .texture
                .and_then(|t| textures.get(t))
                .unwrap_or(&white_view);
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("material"),
                layout: &self.group1_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: factor.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&sampler),
                    },
                ],
            });
            materials.push((group, m.double_sided));
        }
        self.model = Some(GpuModel {
            model_id: model.id,
            vertices,
            indices,
            globals,
            bones,
            morphs,
            group0,
            materials,
        });
        self.check_errors("uploading the model")
    }

    fn targets(&mut self, width: u32, height: u32, samples: u32) {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| (t.width, t.height, t.samples) == (width, height, samples))
        {
            return;
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, samples, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let msaa_view = (samples > 1).then(|| {
            texture("msaa colour", COLOUR_FORMAT, samples, attach).create_view(&Default::default())
        });
        let resolve = texture(
            "colour",
            COLOUR_FORMAT,
            1,
            attach | wgpu::TextureUsages::COPY_SRC,
        );
        let resolve_view = resolve.create_view(&Default::default());
        let depth_view =
            texture("depth", DEPTH_FORMAT, samples, attach).create_view(&Default::default());
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = [0, 1].map(|_| {
            self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded_row) * u64::from(height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        });
        self.targets = Some(Targets {
            width,
            height,
            samples,
            msaa_view,
            resolve,
            resolve_view,
            depth_view,
            padded_row,
            readback,
        });
    }

    fn validate(&self, settings: &RenderSettings) -> Result<(), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if settings.width == 0
            || settings.height == 0
            || settings.width > max
            || settings.height > max
        {
            return Err(RenderError::Settings(format!(
                "size {}×{} is outside 1..={max}",
                settings.width, settings.height
            )));
        }
        if !(settings.fps.is_finite() && settings.fps > 0.0 && settings.fps <= 1000.0) {
            return Err(RenderError::Settings(format!(
                "frame rate {} is outside (0, 1000]",
                settings.fps
            )));
        }
        if !self.supported_samples.contains(&settings.msaa) {
            return Err(RenderError::Settings(format!(
                "MSAA {}× is not supported by {} (supported: {:?})",
                settings.msaa, self.adapter_info.name, self.supported_samples
            )));
        }
        Ok(())
    }

    /// Render every frame of `clip` at `settings.fps` into `sink`, then finish the sink.
    /// On error the sink is not finished, so file sinks leave nothing behind.
    pub fn render_clip(
        &mut self,
        model: &RenderModel,
        clip: &Clip,
        settings: &RenderSettings,
        sink: &mut dyn FrameSink,
    ) -> Result<RenderStats, RenderError> {
        let start = std::time::Instant::now();
        self.validate(settings)?;
        self.upload(model)?;
        self.targets(settings.width, settings.height, settings.msaa);
        let pipelines: Vec<usize> = model
            .materials
            .iter()
            .map(|m| self.pipeline(settings.msaa, m.double_sided))
            .collect();
        self.check_errors("building the pipeline")?;

        let binding = model.bind(clip);
        if !binding.unmatched_bones.is_empty() {
            tracing::debug!(
                "clip bones not in the model: {}",
                binding.unmatched_bones.join(" ")
            );
        }
        let view = model.camera_view(
            &settings.camera,
            settings.width as f32 / settings.height as f32,
        );
        let mut globals = Globals {
            view_proj: view.view_proj().to_cols_array(),
            eye: view.eye.extend(1.0).to_array(),
            vertex_count: model.vertices.len() as u32,
            active_morphs: 0,
            pad: [0; 2],
            ..lights(view.eye, view.target)
        };
        let frame_count = clip.frame_count(settings.fps);
        sink.begin(&VideoInfo {
            width: settings.width,
            height: settings.height,
            fps: settings.fps,
            frame_count,
            transparent: settings.background == Background::Transparent,
        })?;

        let mut frames = clip.frames(settings.fps);
        let mut pose = Pose::default();
        let mut world = Vec::new();
        let mut skin = Vec::new();
        let mut weights = Vec::new();
        let mut active = Vec::new();
        let mut tight = Vec::new();
        // Frames submitted and not yet read back, oldest first (at most two).
        let mut in_flight: VecDeque<Pending> = VecDeque::with_capacity(2);
        let mut slot = 0usize;
        let mut run = || -> Result<(), RenderError> {
            while let Some((index, _time)) = frames.next_into(&mut pose) {
                model.world_matrices(&binding, &pose, &mut world);
                model.skin_matrices(&world, &mut skin);
                model.morph_weights(&binding, &pose, &mut weights);
                active.clear();
                active.extend(
                    weights
                        .iter()
                        .enumerate()
                        .filter(|(_, w)| w.abs() > 1e-4)
                        .map(|(i, w)| ActiveMorph {
                            index: i as u32,
                            weight: *w,
                        }),
                );
                globals.active_morphs = active.len() as u32;
                let (submission, mapped) =
                    self.submit_frame(&globals, &skin, &active, settings, model, &pipelines, slot)?;
                in_flight.push_back(Pending {
                    index,
                    slot,
                    submission,
                    mapped,
                });
                slot ^= 1;
                // Read the previous frame while this one renders.
                if in_flight.len() > 1
                    && let Some(p) = in_flight.pop_front()
                {
                    self.deliver(p, &mut tight, sink)?;
                }
            }
            while let Some(p) = in_flight.pop_front() {
                self.deliver(p, &mut tight, sink)?;
            }
            sink.finish()
        };
        let result = run();
        if result.is_err() {
            // Leave no buffer mapped or pending, so the renderer serves the next render.
            for p in in_flight.drain(..) {
                self.abandon(p);
            }
            let _ = self.check_errors("abandoned render");
        }
        result?;
        Ok(RenderStats {
            frames: frame_count,
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    fn abandon(&self, p: Pending) {
        let _ = self.device.poll(wgpu::PollType::Wait {
            submission_index: Some(p.submission),
            timeout: None,
        });
        if let (Ok(Ok(())), Some(t)) = (p.mapped.recv(), &self.targets) {
            t.readback[p.slot].unmap();
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn submit_frame(
        &self,
        globals: &Globals,
        skin: &[[f32; 16]],
        active: &[ActiveMorph],
        settings: &RenderSettings,
        model: &RenderModel,
        pipelines: &[usize],
        slot: usize,
    ) -> Result<
        (
            wgpu::SubmissionIndex,
            mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
        ),
        RenderError,
    > {
        let (Some(gpu), Some(t)) = (&self.model, &self.targets) else {
            return Err(RenderError::Gpu("render state missing".into()));
        };
        self.queue
            .write_buffer(&gpu.globals, 0, bytemuck::bytes_of(globals));
        if !skin.is_empty() {
            self.queue
                .write_buffer(&gpu.bones, 0, bytemuck::cast_slice(skin));
        }
        if !active.is_empty() {
            self.queue
                .write_buffer(&gpu.morphs, 0, bytemuck::cast_slice(active));
        }
        let clear = match settings.background {
            Background::Transparent => wgpu::Color::TRANSPARENT,
            Background::Colour(c) => {
                let [r, g, b] = c.map(|v| f64::from(srgb_to_linear(f32::from(v) / 255.0)));
                wgpu::Color { r, g, b, a: 1.0 }
            }
        };
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        {
            let (view, resolve_target, store) = match &t.msaa_view {
                Some(m) => (m, Some(&t.resolve_view), wgpu::StoreOp::Discard),
                None => (&t.resolve_view, None, wgpu::StoreOp::Store),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("avatar"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth_view,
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
            pass.set_bind_group(0, &gpu.group0, &[]);
            pass.set_vertex_buffer(0, gpu.vertices.slice(..));
            pass.set_index_buffer(gpu.indices.slice(..), wgpu::IndexFormat::Uint32);
            for draw in &model.draws {
                let (Some((group, _)), Some(p)) = (
                    gpu.materials.get(draw.material),
                    pipelines
                        .get(draw.material)
                        .and_then(|p| self.pipelines.get(*p)),
                ) else {
                    continue;
                };
                pass.set_pipeline(&p.1);
                pass.set_bind_group(1, group, &[]);
                pass.draw_indexed(
                    draw.first_index..draw.first_index + draw.index_count,
                    0,
                    0..1,
                );
            }
        }
        let readback = &t.readback[slot];
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(t.padded_row),
                    rows_per_image: Some(t.height),
                },
            },
            wgpu::Extent3d {
                width: t.width,
                height: t.height,
                depth_or_array_layers: 1,
            },
        );
        let submission = self.queue.submit([encoder.finish()]);
        let (tx, rx) = mpsc::channel();
        readback.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        Ok((submission, rx))
    }

    fn deliver(
        &self,
        p: Pending,
        tight: &mut Vec<u8>,
        sink: &mut dyn FrameSink,
    ) -> Result<(), RenderError> {
        let t = self
            .targets
            .as_ref()
            .ok_or_else(|| RenderError::Gpu("render targets missing".into()))?;
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(p.submission),
                timeout: None,
            })
            .map_err(|e| RenderError::Gpu(format!("frame {}: {e}", p.index)))?;
        p.mapped
            .recv()
            .map_err(|_| RenderError::Gpu(format!("frame {}: readback lost", p.index)))?
            .map_err(|e| RenderError::Gpu(format!("frame {}: readback: {e}", p.index)))?;
        self.check_errors(&format!("frame {}", p.index))?;
        let buffer = &t.readback[p.slot];
        let result = {
            let data = buffer
                .get_mapped_range(..)
                .map_err(|e| RenderError::Gpu(format!("frame {}: {e}", p.index)))?;
            let row = t.width as usize * 4;
            // Rows are padded to 256 bytes; when they need no padding (widths that are a
            // multiple of 64, as 1280 and 1920) the mapped memory goes to the sink as is.
            let rgba: &[u8] = if row == t.padded_row as usize {
                data.get(..row * t.height as usize).unwrap_or(&data)
            } else {
                tight.clear();
                for r in data.chunks(t.padded_row as usize).take(t.height as usize) {
                    tight.extend_from_slice(r.get(..row).unwrap_or(r));
                }
                tight
            };
            sink.frame(&FrameImage {
                index: p.index,
                width: t.width,
                height: t.height,
                rgba,
            })
        };
        buffer.unmap();
        result
    }
}

struct Pending {
    index: usize,
    slot: usize,
    submission: wgpu::SubmissionIndex,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Key light from the camera's upper right, fill from the lower left, both moving with the
/// camera so that every preset is lit the same way.
fn lights(eye: Vec3, target: Vec3) -> Globals {
    let forward = (target - eye).normalize_or(Vec3::NEG_Z);
    let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
    let up = right.cross(forward);
    let key = (-forward * 1.0 + right * 0.6 + up * 0.7).normalize();
    let fill = (-forward * 1.0 - right * 0.8 - up * 0.1).normalize();
    Globals {
        view_proj: Mat4::IDENTITY.to_cols_array(),
        eye: eye.extend(1.0).to_array(),
        key_dir: key.extend(0.0).to_array(),
        key_colour: [1.0, 0.97, 0.92, 0.0],
        fill_dir: fill.extend(0.0).to_array(),
        fill_colour: [0.36, 0.39, 0.45, 0.0],
        ambient: [0.26, 0.26, 0.28, 0.0],
        vertex_count: 0,
        active_morphs: 0,
        pad: [0; 2],
    }
}

/// Upload an sRGB texture with a full mip chain (box-filtered on the CPU), so that a 2048²
/// atlas seen at video size does not shimmer.
fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    image: &crate::model::Rgba8Image,
) -> wgpu::TextureView {
    let levels = 32 - image.width.max(image.height).max(1).leading_zeros();
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("base colour"),
        size: wgpu::Extent3d {
            width: image.width,
            height: image.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let (mut w, mut h) = (image.width, image.height);
    let mut level = std::borrow::Cow::Borrowed(&image.pixels[..]);
    for mip in 0..levels {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: mip,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &level,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(w * 4),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        if mip + 1 < levels {
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            level = std::borrow::Cow::Owned(downsample(&level, w, h, nw, nh));
            (w, h) = (nw, nh);
        }
    }
    texture.create_view(&Default::default())
}

fn downsample(src: &[u8], w: u32, h: u32, nw: u32, nh: u32) -> Vec<u8> {
    let (w, h, nw, nh) = (w as usize, h as usize, nw as usize, nh as usize);
    let mut out = vec![0u8; nw * nh * 4];
    for y in 0..nh {
        for x in 0..nw {
            let mut acc = [0u32; 4];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let sx = (x * 2 + dx).min(w - 1);
                let sy = (y * 2 + dy).min(h - 1);
                let i = (sy * w + sx) * 4;
                for (c, a) in acc.iter_mut().enumerate() {
                    *a += u32::from(src.get(i + c).copied().unwrap_or(0));
                }
            }
            let o = (y * nw + x) * 4;
            if let Some(px) = out.get_mut(o..o + 4) {
                for (dst, a) in px.iter_mut().zip(acc) {
                    *dst = ((a + 2) / 4) as u8;
                }
            }
        }
    }
    out
}
