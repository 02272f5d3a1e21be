//! A dataset of planned throws as the API, the store and `dammp plan` report it: its
//! identity and progress, and the aggregates over its throws.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// A dataset's identity and progress.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct DatasetInfo {
    pub name: String,
    pub created_at: String,
    /// The settings it was generated with (command parameters and planner config).
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub settings: Value,
    /// Number of throws the dataset is meant to hold.
    pub target_count: usize,
    /// Number of throws stored so far.
    pub stored: usize,
}

/// `GET /api/datasets/{name}`: aggregates over a dataset.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct DatasetSummary {
    #[serde(flatten)]
    pub info: DatasetInfo,
    /// Throws stored (each passed every filter).
    pub accepted: usize,
    /// Candidates rejected on the way, by reason.
    pub rejected: BTreeMap<String, u64>,
    /// Throws added per second of wall-clock time over all runs.
    pub throws_per_s: Option<f64>,
    pub steps_min: Option<usize>,
    pub steps_mean: Option<f64>,
    pub steps_max: Option<usize>,
}
