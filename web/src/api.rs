//! JSON shapes of the workbench REST API (see the server's OpenAPI document), as the
//! page reads them. Fields the page does not use are ignored; optional ones default so
//! that an older or newer server still loads.

use serde::{Deserialize, Serialize};

/// A joint trajectory sampled at the control rate.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
pub struct Trajectory {
    pub rate_hz: f64,
    pub release_step: usize,
    pub q: Vec<[f64; 6]>,
    pub qd: Vec<[f64; 6]>,
}

impl Trajectory {
    pub fn duration_s(&self) -> f64 {
        self.q.len().saturating_sub(1) as f64 / self.rate_hz.max(1.0)
    }
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Release {
    pub position_m: [f64; 3],
    pub velocity_m_per_s: [f64; 3],
    #[serde(default)]
    pub time_s: f64,
}

/// A stored trial: summary fields and, from `GET /api/trials/{id}`, the motion.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Trial {
    pub id: i64,
    #[serde(default)]
    pub created_at: String,
    #[serde(default)]
    pub method: String,
    #[serde(default)]
    pub backend: String,
    #[serde(default)]
    pub seed: i64,
    #[serde(default)]
    pub model: Option<String>,
    pub target: [f64; 2],
    #[serde(default)]
    pub r: f64,
    #[serde(default)]
    pub landing: Option<[f64; 2]>,
    #[serde(default)]
    pub error_m: Option<f64>,
    #[serde(default)]
    pub success: Option<bool>,
    #[serde(default)]
    pub planned: Option<Trajectory>,
    #[serde(default)]
    pub executed: Option<Trajectory>,
    #[serde(default)]
    pub flight_path: Vec<[f64; 3]>,
    #[serde(default)]
    pub release: Option<Release>,
    #[serde(default)]
    pub measured_landing: Option<[f64; 2]>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct TrialPage {
    pub total: usize,
    pub trials: Vec<Trial>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct DatasetSummary {
    pub name: String,
    #[serde(default)]
    pub target_count: usize,
    #[serde(default)]
    pub accepted: usize,
    #[serde(default)]
    pub created_at: String,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct DatasetList {
    pub datasets: Vec<DatasetSummary>,
}

/// A dataset throw: summary row, or with `trajectory` from the single-throw route.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct DatasetThrow {
    pub index: i64,
    pub target: [f64; 2],
    pub r: f64,
    #[serde(default)]
    pub steps: usize,
    #[serde(default)]
    pub stable: Option<bool>,
    #[serde(default)]
    pub trajectory: Option<Trajectory>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ThrowPage {
    pub total: usize,
    pub offset: usize,
    pub throws: Vec<DatasetThrow>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ModelSummary {
    pub name: String,
    #[serde(default)]
    pub dataset: String,
    #[serde(default)]
    pub status: String,
    #[serde(default)]
    pub flow: Option<serde_json::Value>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ModelList {
    pub models: Vec<ModelSummary>,
}

/// Latent codes of a dataset projected to 2-D (flat arrays of equal length).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Latents {
    #[serde(default)]
    pub model: String,
    #[serde(default)]
    pub dataset: String,
    pub count: usize,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub r: Vec<f64>,
    pub index: Vec<i64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Samples {
    pub count: usize,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Progress {
    #[serde(default)]
    pub done: f64,
    #[serde(default)]
    pub total: f64,
    #[serde(default)]
    pub fraction: f64,
    #[serde(default)]
    pub message: Option<String>,
    #[serde(default)]
    pub stage: Option<String>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct LossPoint {
    pub epoch: f64,
    pub train_loss: f64,
    #[serde(default)]
    pub val_loss: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Job {
    pub id: i64,
    pub kind: String,
    #[serde(default)]
    pub params: serde_json::Value,
    pub status: String,
    #[serde(default)]
    pub progress: Progress,
    #[serde(default)]
    pub losses: Vec<LossPoint>,
    #[serde(default)]
    pub error: Option<String>,
    #[serde(default)]
    pub created_at: String,
}

impl Job {
    /// Whether the job can change any more.
    pub fn finished(&self) -> bool {
        matches!(
            self.status.as_str(),
            "done" | "failed" | "cancelled" | "interrupted"
        )
    }
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct JobList {
    pub jobs: Vec<Job>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Report {
    pub name: String,
    #[serde(default)]
    pub created_at: String,
    pub markdown: String,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ReportList {
    pub reports: Vec<Report>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Pose {
    pub translation: [f64; 3],
    pub rotation_xyzw: [f64; 4],
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct RobotDescription {
    pub urdf: String,
    pub tcp_link: String,
    pub world_from_base: Pose,
}

/// The error body of every 4xx/5xx answer.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ApiError {
    pub error: ApiErrorBody,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct ApiErrorBody {
    pub kind: String,
    pub message: String,
}

/// Words for a failed request: the server's message if the body is an API error,
/// else the status and body text.
pub fn error_words(status: u16, body: &str) -> String {
    match serde_json::from_str::<ApiError>(body) {
        Ok(e) => format!("{} ({}): {}", e.error.kind, status, e.error.message),
        Err(_) if body.trim().is_empty() => format!("HTTP {status}"),
        Err(_) => format!(
            "HTTP {status}: {}",
            body.chars().take(200).collect::<String>()
        ),
    }
}

/// Body of `POST /api/throws`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrowRequest {
    pub x: f64,
    pub y: f64,
    pub method: String,
    pub backend: String,
    pub seed: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
}

impl RobotDescription {
    /// The robot model with the shared crate's URDF parser.
    pub fn robot(&self) -> Result<dammp_shared::Robot, dammp_shared::RobotError> {
        let t = self.world_from_base.translation;
        let r = self.world_from_base.rotation_xyzw;
        let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            r[3], r[0], r[1], r[2],
        ));
        let pose =
            nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(t[0], t[1], t[2]), rot);
        dammp_shared::Robot::from_urdf_str(&self.urdf, &self.tcp_link, pose)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_words_use_the_api_message() {
        let body = r#"{"error":{"kind":"invalid_input","message":"r = 9 m is out of range"}}"#;
        assert_eq!(
            error_words(400, body),
            "invalid_input (400): r = 9 m is out of range"
        );
        assert_eq!(error_words(502, ""), "HTTP 502");
        assert!(error_words(500, "oops").contains("oops"));
    }

    #[test]
    fn trial_with_motion_parses_and_duration_follows_rate() {
        let body = r#"{"id":4,"created_at":"t","method":"dammp","backend":"sim","drag":"on","seed":1,
          "model":null,"target":[1.8,0],"r":1.8,"landing":[1.79,0.01],"error_m":0.014,"success":true,
          "planned":{"rate_hz":240.0,"release_step":1,"q":[[0,0,0,0,0,0],[0,0,0,0,0,0.1],[0,0,0,0,0,0.2]],"qd":[[0,0,0,0,0,0],[0,0,0,0,0,1],[0,0,0,0,0,1]]},
          "flight_path":[[0,0,1],[1,0,0.5]],"release":{"position_m":[0,0,1],"velocity_m_per_s":[3,0,0],"time_s":0.5},
          "landing_kind":"crossing","measured_landing":null}"#;
        let t: Trial = serde_json::from_str(body).unwrap();
        assert_eq!(t.id, 4);
        let p = t.planned.unwrap();
        assert!((p.duration_s() - 2.0 / 240.0).abs() < 1e-12);
        assert_eq!(t.flight_path.len(), 2);
        assert_eq!(t.success, Some(true));
    }

    #[test]
    fn throw_request_serialises_the_contract_keys() {
        let r = ThrowRequest {
            x: 1.5,
            y: 0.2,
            method: "dammp".into(),
            backend: "sim".into(),
            seed: 3,
            model: None,
        };
        let v: serde_json::Value = serde_json::to_value(&r).unwrap();
        assert_eq!(v["x"], 1.5);
        assert_eq!(v["backend"], "sim");
        assert!(v.get("model").is_none());
    }
}
