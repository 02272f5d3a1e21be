//! The wgpu renderer: one surface on the page's canvas, three pipelines (triangles,
//! lines, instanced point sprites) sharing one unlit shader, and per-draw uniforms in a
//! dynamically offset buffer. Geometry lives in `Layer`s uploaded when it changes.
//!
//! Point clouds (`crate::scatter`) are read from textures by their own pipeline
//! (`cloud.wgsl`: one draw call, no vertex buffer) into a picture of the cloud's
//! viewport, kept with the layer and redrawn only when its matrix, viewport or point
//! size changes; every frame composites that picture (`blit.wgsl`). A frame with 90 000
//! static points thus costs one textured triangle, and one redraw of the cloud when it
//! changes.

use std::cell::RefCell;

use wgpu::util::DeviceExt;

use crate::mesh::{pack, Mesh, Vertex, VERTEX_FLOATS};
use crate::scatter::{Packed, LUT_SIZE};

/// Bytes between two draws' uniforms (WebGPU's minimum uniform offset alignment).
const UNIFORM_STRIDE: u64 = 256;
/// Most draws in one frame.
const MAX_DRAWS: u64 = 64;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Format of a cloud's cached picture.
const PICTURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What a cloud's picture was drawn for: matrix, picture size, point size.
type PictureKey = ([f32; 16], u32, u32, f32);

/// A cloud drawn into a texture, with the bind group that composites it.
struct Picture {
    key: PictureKey,
    view: wgpu::TextureView,
    bind: wgpu::BindGroup,
}

/// GPU buffers of one mesh (and optional point sprites).
#[derive(Default)]
pub struct Layer {
    tris: Option<(wgpu::Buffer, u32)>,
    lines: Option<(wgpu::Buffer, u32)>,
    points: Option<(wgpu::Buffer, u32)>,
    cloud: Option<(wgpu::BindGroup, u32)>,
    picture: RefCell<Option<Picture>>,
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
    cloud: wgpu::RenderPipeline,
    cloud_layout: wgpu::BindGroupLayout,
    blit: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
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
            ..Default::default()
        }
    }

    /// Uploads a point cloud (one texel per point) and its colour table.
    pub fn cloud(gpu: &Gpu, packed: &Packed, table: &[[u8; 4]]) -> Layer {
        if packed.count == 0 {
            return Layer::default();
        }
        let texture = |label, width: u32, height: u32, format, bytes: &[u8], texel: u32| {
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let t = gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &t,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytes,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(width * texel),
                    rows_per_image: Some(height),
                },
                size,
            );
            t.create_view(&Default::default())
        };
        let data = texture(
            "cloud",
            packed.width,
            packed.height,
            wgpu::TextureFormat::Rgba32Float,
            bytemuck::cast_slice(&packed.texels),
            16,
        );
        let lut_bytes: Vec<u8> = table.iter().take(LUT_SIZE).flatten().copied().collect();
        let lut = texture(
            "colour table",
            (lut_bytes.len() / 4) as u32,
            1,
            wgpu::TextureFormat::Rgba8Unorm,
            &lut_bytes,
            4,
        );
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cloud"),
            layout: &gpu.cloud_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&data),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&lut),
                },
            ],
        });
        Layer {
            cloud: Some((bind, packed.count)),
            ..Default::default()
        }
    }
}

/// A `w` x `h` texture of `format` the frame draws into (and, with `sampled`, reads).
fn target_view(
    device: &wgpu::Device,
    label: &str,
    (w, h): (u32, u32),
    format: wgpu::TextureFormat,
    sampled: bool,
) -> wgpu::TextureView {
    let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
    if sampled {
        usage |= wgpu::TextureUsages::TEXTURE_BINDING;
    }
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

fn depth_view(device: &wgpu::Device, w: u32, h: u32) -> wgpu::TextureView {
    target_view(device, "depth", (w, h), DEPTH_FORMAT, false)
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

/// A pipeline without vertex buffers: `vs`/`fs` of `source`, group 0 the uniforms,
/// group 1 `group1`.
struct BufferlessPipeline<'a> {
    label: &'a str,
    source: &'a str,
    vs: &'a str,
    fs: &'a str,
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
    depth: Option<wgpu::DepthStencilState>,
}

impl BufferlessPipeline<'_> {
    fn make(
        &self,
        device: &wgpu::Device,
        uniforms: &wgpu::BindGroupLayout,
        group1: &wgpu::BindGroupLayout,
    ) -> wgpu::RenderPipeline {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(self.label),
            source: wgpu::ShaderSource::Wgsl(self.source.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(self.label),
            bind_group_layouts: &[uniforms, group1],
            push_constant_ranges: &[],
        });
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(self.vs),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(self.fs),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: self.blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: Default::default(),
            depth_stencil: self.depth.clone(),
            multisample: Default::default(),
            multiview: None,
            cache: None,
        })
    }
}

fn picture_texture(device: &wgpu::Device, w: u32, h: u32) -> wgpu::TextureView {
    target_view(device, "cloud picture", (w, h), PICTURE_FORMAT, true)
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
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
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
        let texture_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let cloud_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cloud"),
            entries: &[texture_entry(0), texture_entry(1)],
        });
        let cloud = BufferlessPipeline {
            label: "cloud",
            source: include_str!("cloud.wgsl"),
            vs: "vs_cloud",
            fs: "fs_cloud",
            format: PICTURE_FORMAT,
            blend: None,
            depth: None,
        }
        .make(&device, &bgl, &cloud_layout);
        let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cloud picture"),
            entries: &[texture_entry(0)],
        });
        let blit = BufferlessPipeline {
            label: "blit",
            source: include_str!("blit.wgsl"),
            vs: "vs_blit",
            fs: "fs_blit",
            format,
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
            depth: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: false,
                depth_compare: wgpu::CompareFunction::Always,
                stencil: Default::default(),
                bias: Default::default(),
            }),
        }
        .make(&device, &bgl, &blit_layout);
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
            cloud,
            cloud_layout,
            blit,
            blit_layout,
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
        let (w, h) = (self.config.width as f32, self.config.height as f32);
        // Each draw's viewport inside the surface: x, y, width, height.
        let clamp_vp = |vp: [f32; 4]| {
            let (x0, y0) = (vp[0].clamp(0.0, w - 1.0), vp[1].clamp(0.0, h - 1.0));
            [
                x0,
                y0,
                vp[2].min(w - x0).max(1.0),
                vp[3].min(h - y0).max(1.0),
            ]
        };
        for (i, d) in draws[..n].iter().enumerate() {
            let vp = d.viewport;
            let c = clamp_vp(vp);
            let mut u = [0f32; 20];
            u[..16].copy_from_slice(&d.clip_from_world);
            u[16] = d.point_px / vp[2].max(1.0);
            u[17] = d.point_px / vp[3].max(1.0);
            u[18] = c[0];
            u[19] = c[1];
            self.queue.write_buffer(
                &self.uniforms,
                i as u64 * UNIFORM_STRIDE,
                bytemuck::cast_slice(&u),
            );
        }
        let mut enc = self.device.create_command_encoder(&Default::default());
        for (i, d) in draws[..n].iter().enumerate() {
            if let Some((bind, count)) = &d.layer.cloud {
                let c = clamp_vp(d.viewport);
                let key: PictureKey = (d.clip_from_world, c[2] as u32, c[3] as u32, d.point_px);
                self.redraw_picture(&mut enc, d.layer, key, bind, *count, i);
            }
        }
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
            for (i, d) in draws[..n].iter().enumerate() {
                let [x0, y0, vw, vh] = clamp_vp(d.viewport);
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
                if let Some(p) = d.layer.picture.borrow().as_ref() {
                    pass.set_pipeline(&self.blit);
                    pass.set_bind_group(1, &p.bind, &[]);
                    pass.draw(0..3, 0..1);
                }
            }
        }
        self.queue.submit([enc.finish()]);
        frame.present();
    }

    /// Draws a cloud into its layer's picture unless the picture already shows it for
    /// `key` (draw `slot`'s uniforms hold its matrix and point size).
    fn redraw_picture(
        &self,
        enc: &mut wgpu::CommandEncoder,
        layer: &Layer,
        key: PictureKey,
        cloud: &wgpu::BindGroup,
        count: u32,
        slot: usize,
    ) {
        let mut picture = layer.picture.borrow_mut();
        if picture.as_ref().is_some_and(|p| p.key == key) {
            return;
        }
        let (w, h) = (key.1.max(1), key.2.max(1));
        let view = match picture.take() {
            Some(p) if (p.key.1, p.key.2) == (w, h) => p.view,
            _ => picture_texture(&self.device, w, h),
        };
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("cloud picture"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
            });
            pass.set_pipeline(&self.cloud);
            pass.set_bind_group(0, &self.bind, &[(slot as u64 * UNIFORM_STRIDE) as u32]);
            pass.set_bind_group(1, cloud, &[]);
            pass.draw(0..6 * count, 0..1);
        }
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cloud picture"),
            layout: &self.blit_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&view),
            }],
        });
        *picture = Some(Picture { key, view, bind });
    }
}
