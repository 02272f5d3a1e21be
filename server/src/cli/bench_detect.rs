//! `dammp bench detect`: how fast and how accurate the camera step is. The time to
//! detect the ring and the peg in one 640x480 frame, and the errors against the truth
//! of rendered placements (single-frame mode) and flights (the peg-top crossing from a
//! sequence, with and without depth frames) over targets at 1.0-2.5 m and +-30 degrees.

use std::time::Instant;

use clap::Args;
use dammp_core::config::Setup;
use dammp_shared::stats::median;
use dammp_vision::accuracy::{flights, placements, single_frame, tracks};
use dammp_vision::detect::{detect_frame, Plane};
use dammp_vision::render::{render, Look, RingPose, Scene};
use dammp_vision::Camera;
use nalgebra::{Point3, Vector2};
use serde_json::json;

use super::output::{AppError, Report};

#[derive(Debug, Args)]
pub struct BenchDetectArgs {
    /// Timed detections of the 640x480 frame.
    #[arg(long, default_value_t = 30)]
    pub repeats: usize,
    /// Rendered placements of a resting ring.
    #[arg(long, default_value_t = 100)]
    pub placements: usize,
    /// Rendered flights.
    #[arg(long, default_value_t = 20)]
    pub flights: usize,
    /// Frames per flight and their rate.
    #[arg(long, default_value_t = 15)]
    pub frames: usize,
    #[arg(long, default_value_t = 60.0)]
    pub fps: f64,
    /// Seed of the placements and flights (the tests use others).
    #[arg(long, default_value_t = 2026)]
    pub seed: u64,
}

fn mm(v: f64) -> String {
    format!("{:.2} mm", v * 1e3)
}

/// `dammp bench detect`.
pub fn run(args: BenchDetectArgs) -> Result<Report, AppError> {
    if !(1..=10_000).contains(&args.repeats) || args.placements > 10_000 || args.flights > 1000 {
        return Err(AppError::invalid(
            "--repeats must be in 1..=10000, --placements at most 10000, --flights at most 1000",
        ));
    }
    if !((3..=240).contains(&args.frames) && args.fps > 0.0 && args.fps <= 1000.0) {
        return Err(AppError::invalid(
            "--frames must be in 3..=240 and --fps in (0, 1000]",
        ));
    }
    let g = dammp_core::simulation::vision_geometry(&Setup::load_default()?.scene);
    let look = Look::default();
    // One 640x480 frame: a ring near the peg, clutter, noise.
    let vga = Camera::vga();
    let scene = Scene {
        ring: Some(RingPose::flat(Point3::new(1.85, 0.05, g.tube_radius_m))),
        disc: None,
        peg: Some(Vector2::new(1.8, 0.0)),
        clutter: Some(args.seed),
    };
    let frame = render(&vga, &scene, &g, &look);
    let mut times = Vec::with_capacity(args.repeats);
    let mut found = 0;
    for _ in 0..args.repeats {
        let t = Instant::now();
        let d = detect_frame(&vga, &frame.rgb, &g, Plane::Known(g.tube_radius_m));
        times.push(t.elapsed().as_secs_f64() * 1e3);
        found += usize::from(d.ring.is_some());
    }
    let median_ms = median(&times);

    let cam = Camera::workbench();
    let t = Instant::now();
    let single = single_frame(&cam, &placements(args.seed, args.placements, &g), &g, &look);
    let single_s = t.elapsed().as_secs_f64();
    let fl = flights(args.seed + 1, args.flights, args.frames, args.fps, &g);
    let track = tracks(&cam, &fl, args.fps, false, &g, &look);
    let track_depth = tracks(&cam, &fl, args.fps, true, &g, &look);
    let text = format!(
        "detection of one 640x480 frame: median {median_ms:.1} ms over {} (ring found in {found})\n\
         single frame, {} placements at 1.0-2.5 m, +-30 deg ({}x{} camera): found {}, median {}, p95 {}, max {} \
         (error / sigma median {:.2}; the ellipses' centre would be {} off; {single_s:.1} s with rendering)\n\
         flights, peg-top crossing from {} frames at {} fps: found {}, median {}, p95 {}, max {}\n\
         with depth frames: found {}, median {}, p95 {}, max {}",
        args.repeats,
        single.cases,
        cam.width,
        cam.height,
        single.found,
        mm(single.median_m),
        mm(single.p95_m),
        mm(single.max_m),
        single.median_error_over_sigma,
        mm(single.median_ellipse_centre_offset_m.unwrap_or(f64::NAN)),
        args.frames,
        args.fps,
        track.found,
        mm(track.median_m),
        mm(track.p95_m),
        mm(track.max_m),
        track_depth.found,
        mm(track_depth.median_m),
        mm(track_depth.p95_m),
        mm(track_depth.max_m),
    );
    Ok(Report {
        json: json!({
            "frame_640x480": {"median_ms": median_ms, "repeats": args.repeats, "found": found},
            "single_frame": single,
            "flights": track,
            "flights_with_depth": track_depth,
            "frames_per_flight": args.frames,
            "fps": args.fps,
            "seed": args.seed,
        }),
        text,
    })
}
