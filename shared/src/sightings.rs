//! What the camera step found in a trial's frames, as the API shows it and the page
//! draws it: the landing it measured, and per frame the ring's two edges and the peg's
//! top in pixels, with the fitted track of a flight projected into the frames.

use serde::{Deserialize, Serialize};

/// An ellipse in pixel coordinates (OpenCV's: pixel (0, 0) is the centre of the
/// top-left pixel): centre, semi-axes and the major axis' angle from +x, radians.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EllipsePx {
    pub cx: f64,
    pub cy: f64,
    pub a: f64,
    pub b: f64,
    pub angle: f64,
}

/// The ring as one frame shows it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RingInFrame {
    /// The band's inner and outer edge.
    pub inner: EllipsePx,
    pub outer: EllipsePx,
    /// The pixel of the ring's centre (the back-projected circle's, not the ellipses').
    pub centre_px: [f64; 2],
    /// The centre in the world, m.
    pub centre: [f64; 3],
    pub confidence: f64,
}

/// What one frame shows.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FrameSighting {
    pub ring: Option<RingInFrame>,
    /// The pixel of the peg's top.
    pub peg_top_px: Option<[f64; 2]>,
    /// Why the ring was not found in this frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// The ring's measured landing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DetectedRing {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    /// Standard uncertainty of the horizontal position, m.
    pub sigma_m: f64,
    /// 0-1: how much of the ring was seen and how well it matched.
    pub confidence: f64,
}

/// A trial's frames and what the detector found in them
/// (`GET /api/trials/{id}/frames`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FramesDetection {
    /// The frames' size, pixels.
    pub width: u32,
    pub height: u32,
    /// `plane` (one frame of a resting ring) or `track` (a flight).
    pub mode: String,
    /// Frames per second of a flight's frames.
    pub fps: Option<f64>,
    /// The resting ring's centre height of a single frame, m.
    pub plane_z: Option<f64>,
    /// Whether each frame came with a depth frame.
    pub with_depth: bool,
    pub ring: Option<DetectedRing>,
    /// The peg's axis, world x and y.
    pub target: Option<[f64; 2]>,
    /// Why no landing was found.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Frames in which the ring was seen.
    pub frames_with_ring: usize,
    /// One per frame, in order; frame `k` is served at `/api/trials/{id}/frames/{k}.png`.
    pub frames: Vec<FrameSighting>,
    /// The fitted track of a flight projected into the frames, pixels, from the first
    /// sighting to the crossing of the peg-top plane.
    pub track_px: Vec<[f64; 2]>,
}

/// `POST /api/trials/{id}/landing/frames`: the trial with its measured landing, and
/// the detection it came from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FramesLanding {
    pub trial: crate::api::MeasuredTrial,
    pub detection: FramesDetection,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_detection_reads_back_what_it_wrote_and_reads_with_defaults() {
        let d = FramesDetection {
            width: 640,
            height: 480,
            mode: "track".into(),
            fps: Some(60.0),
            ring: Some(DetectedRing {
                x: 1.7,
                y: 0.1,
                z: 0.1,
                sigma_m: 0.004,
                confidence: 0.9,
            }),
            frames: vec![FrameSighting {
                ring: None,
                peg_top_px: Some([320.0, 240.0]),
                reason: Some("no ring-coloured pixels".into()),
            }],
            track_px: vec![[1.0, 2.0]],
            ..FramesDetection::default()
        };
        let text = serde_json::to_string(&d).unwrap();
        assert_eq!(serde_json::from_str::<FramesDetection>(&text).unwrap(), d);
        let empty: FramesDetection = serde_json::from_str("{}").unwrap();
        assert!(empty.frames.is_empty() && empty.ring.is_none());
    }
}
