//! `dammp detect-landing`: the ring's landing and the peg from camera frames (the
//! paper's camera step, [`dammp_vision`]).

use std::path::{Path, PathBuf};

use clap::Args;
use dammp_vision::image::{self, DynamicImage};
use dammp_vision::landing::{landing_from_frames, FrameInput, LandingRequest};
use dammp_vision::Camera;

use super::output::{AppError, Report};
use dammp_core::config::Setup;
use dammp_core::simulation::vision_geometry;

#[derive(Debug, Args)]
pub struct DetectLandingArgs {
    /// A colour frame (PNG or JPEG); once for a resting ring, once per frame, in order,
    /// for a flight.
    #[arg(long = "image", required = true)]
    pub images: Vec<PathBuf>,
    /// The camera: `{"width", "height", "fx", "fy", "cx", "cy", "distortion": [k1, k2,
    /// p1, p2, k3], "world_from_camera": 4x4 row-major}` (OpenCV conventions).
    #[arg(long)]
    pub camera: PathBuf,
    /// A single frame's ring lies flat with its centre at this height, m (on the floor:
    /// the tube's radius, 0.005).
    #[arg(long)]
    pub plane_z: Option<f64>,
    /// A 16-bit depth frame (camera z) per colour frame, in the same order.
    #[arg(long = "depth")]
    pub depths: Vec<PathBuf>,
    /// Metres per depth unit.
    #[arg(long, default_value_t = 0.001)]
    pub depth_scale: f64,
    /// Frames per second of a flight's frames.
    #[arg(long)]
    pub fps: Option<f64>,
}

fn read_image(path: &Path) -> Result<DynamicImage, AppError> {
    image::open(path)
        .map_err(|e| AppError::invalid(format!("cannot read the frame {}: {e}", path.display())))
}

/// `dammp detect-landing`.
pub fn run(args: DetectLandingArgs) -> Result<Report, AppError> {
    let text = std::fs::read_to_string(&args.camera).map_err(|e| {
        AppError::invalid(format!(
            "cannot read the camera {}: {e}",
            args.camera.display()
        ))
    })?;
    let camera = Camera::from_json(&text)
        .map_err(|e| AppError::invalid(format!("{}: {e}", args.camera.display())))?;
    if !args.depths.is_empty() && args.depths.len() != args.images.len() {
        return Err(AppError::invalid(format!(
            "{} depth frames for {} colour frames: give one per frame or none",
            args.depths.len(),
            args.images.len()
        )));
    }
    let mut frames = Vec::with_capacity(args.images.len());
    for (k, path) in args.images.iter().enumerate() {
        let rgb = read_image(path)?.to_rgb8();
        let depth = match args.depths.get(k) {
            Some(p) => match read_image(p)? {
                DynamicImage::ImageLuma16(d) => Some((d, args.depth_scale)),
                other => {
                    return Err(AppError::invalid(format!(
                        "{}: a depth frame must be 16-bit grey, this one is {:?}",
                        p.display(),
                        other.color()
                    )))
                }
            },
            None => None,
        };
        frames.push(FrameInput { rgb, depth });
    }
    let request = LandingRequest {
        camera,
        frames,
        plane_z: args.plane_z,
        fps: args.fps,
        geometry: vision_geometry(&Setup::load_default()?.scene),
    };
    let landing = landing_from_frames(&request).map_err(|e| AppError::invalid(e.to_string()))?;
    let mut text = match &landing.ring {
        Some(r) => format!(
            "ring at x {:.4} y {:.4} z {:.3} m (sigma {:.1} mm, confidence {:.2}; {} mode, seen in {} of {} frames)",
            r.x,
            r.y,
            r.z,
            r.sigma_m * 1e3,
            r.confidence,
            landing.mode,
            landing.frames_with_ring,
            request.frames.len()
        ),
        None => format!("no landing: {}", landing.reason.as_deref().unwrap_or("not found")),
    };
    match &landing.target {
        Some(t) => text += &format!("\npeg at x {:.4} y {:.4} m", t.x, t.y),
        None => text += "\nno peg in the frames",
    }
    Ok(Report {
        json: serde_json::to_value(&landing).expect("plain data"),
        text,
    })
}
