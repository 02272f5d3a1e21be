//! Browser frontend of the DA-MMP workbench: a wasm32 module that draws every view with
//! wgpu (WebGPU where the browser has it, WebGL2 otherwise) and drives plain HTML
//! controls through web-sys. It depends on `dammp-shared` only, never on the server.
//!
//! The pure parts (camera and picking math, meshes, plot scaling, colour maps, routes,
//! playback, API shapes, report rendering) build and are tested natively; the browser
//! parts live in `app` and build for wasm32 only.

pub mod api;
pub mod camera;
pub mod chart;
pub mod colormap;
pub mod frame_overlay;
pub mod job_form;
pub mod landing;
pub mod latent;
pub mod markdown;
pub mod mesh;
pub mod plot;
pub mod route;
pub mod scatter;
pub mod scene_model;
pub mod target;
pub mod timeline;
pub mod trajectory_plot;

#[cfg(target_arch = "wasm32")]
mod app;
