//! The paper's camera step (section IV: "a RealSense D435i depth camera is used to
//! detect the x, y coordinates of the target and the ring position at z = 0.1 m. For
//! the ring, contours are extracted by OpenCV Canny edge detection and fitted with
//! ellipses for robust localization").
//!
//! - [`camera`]: the pinhole camera with OpenCV's distortion and conventions.
//! - [`conic`]: the direct least-squares ellipse fit and the back-projection of an image
//!   conic onto a plane.
//! - [`detect`]: the ring (Canny edges, contours, ellipse fits, the two edges of the
//!   ring's band paired, size checked at the range) and the peg in one frame.
//! - [`landing`]: the landing from frames: a ring lying in a known plane, or the track
//!   of a ring in flight crossing the peg-top plane.
//! - [`render`]: frames of the scene by ray casting, for tests and the `reality`
//!   stand-in.

pub mod accuracy;
pub mod camera;
pub mod conic;
pub mod detect;
pub mod landing;
pub mod pose;
pub mod render;

pub use camera::{Camera, CameraError};
pub use detect::{detect_frame, FrameDetection, PegSighting, RingSighting};
pub use landing::{
    landing_from_frames, FrameInput, Landing, LandingRequest, RingLanding, TargetSighting,
};

/// The sizes the detector looks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// The ring's radius to the middle of its tube, m (the paper's 0.075).
    pub ring_radius_m: f64,
    /// The tube's radius, m: the band seen from above is twice this wide.
    pub tube_radius_m: f64,
    pub peg_radius_m: f64,
    /// The peg's top, m above the floor (the success rule's plane).
    pub peg_height_m: f64,
}

impl Default for Geometry {
    /// The scene's ring and peg (`assets/config/scene.toml`).
    fn default() -> Self {
        Self {
            ring_radius_m: 0.075,
            tube_radius_m: 0.005,
            peg_radius_m: 0.005,
            peg_height_m: 0.1,
        }
    }
}

/// The image crate this one reads and writes frames with.
pub use image;
