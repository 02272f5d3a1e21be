//! The wgpu renderer: one surface on the page's canvas, three pipelines (triangles,
//! lines, instanced point sprites) sharing one unlit shader, and per-draw uniforms in a
//! dynamically offset buffer. Geometry lives in `Layer`s uploaded when it changes.

use wgpu::util::DeviceExt;

use crate::mesh::{pack, Mesh, Vertex, VERTEX_FLOATS};

/// Bytes between two draws' uniforms (WebGPU's minimum uniform offset alignment).
const UNIFORM_STRIDE: u64 = 256;
/// Most draws in one frame.
const MAX_DRAWS: u64 = 64;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// GPU buffers of one mesh (and optional point sprites).
#[derive(Default)]
pub struct Layer {
    tris: Option<(wgpu::Buffer, u32)>,
    lines: Option<(wgpu::Buffer, u32)>,
    points: Option<(wgpu::Buffer, u32)>,
}

/// One draw: a layer seen through a matrix inside a viewport (pixels x, y, w, h).
pub struct Draw<'a> {
    pub layer: &'a Layer,
    pub clip_from_world: [f32; 16],
    pub viewport: [f32; 4],
    /// Point sprite size, pixels.
    pub point_px: f32,
}

pub struct Gpu {
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    depth: wgpu::TextureView,
    tri: wgpu::RenderPipeline,
    line: wgpu::RenderPipeline,
    point: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind: wgpu::BindGroup,
    /// "WebGPU" or "WebGL2".
    pub backend: &'static str,
}

fn buffer(device: &wgpu::Device, v: &[Vertex]) -> Option<(wgpu::Buffer, u32)> {
    if v.is_empty() {
        return None;
    }
    let data = pack(v);
    let b = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: bytemuck::cast_slice(&data),
        usage: wgpu::BufferUsages::VERTEX,
    });
    Some((b, v.len() as u32))
}

impl Layer {
    /// Uploads a mesh, and optionally point sprites (centre and colour per point).
    pub fn new(gpu: &Gpu, mesh: &Mesh, points: &[Vertex]) -> Layer {
        Layer {
            tris: buffer(&gpu.device, &mesh.triangles),
            lines: buffer(&gpu.device, &mesh.lines),
            points: buffer(&gpu.device, points),
        }
    }
}

fn depth_view(device: &wgpu::Device, w: u32, h: u32) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("depth"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

fn vertex_layout(step: wgpu::VertexStepMode) -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
    wgpu::VertexBufferLayout {
        array_stride: (VERTEX_FLOATS * 4) as u64,
        step_mode: step,
        attributes: &ATTRS,
    }
}

struct PipelineParts<'a> {
    device: &'a wgpu::Device,
    module: &'a wgpu::ShaderModule,
    layout: &'a wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
}

impl PipelineParts<'_> {
    fn make(
        &self,
        topology: wgpu::PrimitiveTopology,
        vs: &str,
        step: wgpu::VertexStepMode,
    ) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(vs),
                layout: Some(self.layout),
                vertex: wgpu::VertexState {
                    module: self.module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &[vertex_layout(step)],
                },
                fragment: Some(wgpu::FragmentState {
                    module: self.module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: self.format,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                primitive: wgpu::PrimitiveState {
                    topology,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: true,
                    depth_compare: wgpu::CompareFunction::LessEqual,
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                multiview: None,
                cache: None,
            })
    }
}

impl Gpu {
    /// Opens the renderer on `canvas`: WebGPU if the browser offers a working adapter
    /// (and `webgl` is false), WebGL2 otherwise.
    pub async fn new(canvas: web_sys::HtmlCanvasElement, webgl: bool) -> Result<Gpu, String> {
        let (w, h) = (canvas.width().max(1), canvas.height().max(1));
        let mut backends = wgpu::Backends::GL | wgpu::Backends::BROWSER_WEBGPU;
        if webgl {
            backends = wgpu::Backends::GL;
        }
        let desc = wgpu::InstanceDescriptor {
            backends,
            ..Default::default()
        };
        let instance = wgpu::util::new_instance_with_webgpu_detection(&desc).await;
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| format!("cannot draw on the canvas: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
            })
            .await
            .map_err(|e| format!("no graphics adapter (WebGPU or WebGL2): {e}"))?;
        let backend = if adapter.get_info().backend == wgpu::Backend::BrowserWebGpu {
            "WebGPU"
        } else {
            "WebGL2"
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: None,
                required_features: wgpu::Features::empty(),
                required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                    .using_resolution(adapter.limits()),
                memory_hints: Default::default(),
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| format!("graphics device refused: {e}"))?;
        let caps = surface.get_capabilities(&adapter);
        // Colours are given as display values (like CSS), so prefer a non-sRGB target.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .unwrap_or(caps.formats[0]);
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: w,
            height: h,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
        };
        surface.configure(&device, &config);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(80),
                },
                count: None,
            }],
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("uniforms"),
            size: UNIFORM_STRIDE * MAX_DRAWS,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &uniforms,
                    offset: 0,
                    size: wgpu::BufferSize::new(80),
                }),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[&bgl],
            push_constant_ranges: &[],
        });
        let parts = PipelineParts {
            device: &device,
            module: &module,
            layout: &layout,
            format,
        };
        use wgpu::{PrimitiveTopology as T, VertexStepMode as S};
        let tri = parts.make(T::TriangleList, "vs_main", S::Vertex);
        let line = parts.make(T::LineList, "vs_main", S::Vertex);
        let point = parts.make(T::TriangleList, "vs_point", S::Instance);
        let depth = depth_view(&device, w, h);
        Ok(Gpu {
            surface,
            device,
            queue,
            config,
            depth,
            tri,
            line,
            point,
            uniforms,
            bind,
            backend,
        })
    }

    /// Size of the drawing surface, pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Follows a canvas resize.
    pub fn resize(&mut self, w: u32, h: u32) {
        let (w, h) = (w.clamp(1, 8192), h.clamp(1, 8192));
        if (w, h) == self.size() {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.device, &self.config);
        self.depth = depth_view(&self.device, w, h);
    }

    /// Clears the canvas to `clear` and runs the draws in order.
    pub fn render(&mut self, clear: [f64; 3], draws: &[Draw]) {
        let frame = match self.surface.get_current_texture() {
            Ok(f) => f,
            Err(_) => {
                self.surface.configure(&self.device, &self.config);
                return;
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let n = draws.len().min(MAX_DRAWS as usize);
        for (i, d) in draws[..n].iter().enumerate() {
            let vp = d.viewport;
            let mut u = [0f32; 20];
            u[..16].copy_from_slice(&d.clip_from_world);
            u[16] = d.point_px / vp[2].max(1.0);
            u[17] = d.point_px / vp[3].max(1.0);
            self.queue.write_buffer(
                &self.uniforms,
                i as u64 * UNIFORM_STRIDE,
                bytemuck::cast_slice(&u),
            );
        }
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: clear[0],
                            g: clear[1],
                            b: clear[2],
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
            });
            let (w, h) = (self.config.width as f32, self.config.height as f32);
            for (i, d) in draws[..n].iter().enumerate() {
                let [x, y, vw, vh] = d.viewport;
                let (x0, y0) = (x.clamp(0.0, w - 1.0), y.clamp(0.0, h - 1.0));
                let (vw, vh) = (vw.min(w - x0).max(1.0), vh.min(h - y0).max(1.0));
                pass.set_viewport(x0, y0, vw, vh, 0.0, 1.0);
                pass.set_bind_group(0, &self.bind, &[(i as u64 * UNIFORM_STRIDE) as u32]);
                if let Some((b, count)) = &d.layer.tris {
                    pass.set_pipeline(&self.tri);
                    pass.set_vertex_buffer(0, b.slice(..));
                    pass.draw(0..*count, 0..1);
                }
                if let Some((b, count)) = &d.layer.lines {
                    pass.set_pipeline(&self.line);
                    pass.set_vertex_buffer(0, b.slice(..));
                    pass.draw(0..*count, 0..1);
                }
                if let Some((b, count)) = &d.layer.points {
                    pass.set_pipeline(&self.point);
                    pass.set_vertex_buffer(0, b.slice(..));
                    pass.draw(0..6, 0..*count);
                }
            }
        }
        self.queue.submit([enc.finish()]);
        frame.present();
    }
}
