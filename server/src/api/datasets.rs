//! Datasets of planned throws: list, summary, pages, one throw with its evaluated
//! trajectory, export of a throw and of a whole dataset.

use axum::extract::{Path, State};
use axum::http::header;
use axum::response::IntoResponse;
use axum::Json;
use dammp_shared::api::{DatasetList, DatasetSummary, DatasetThrow, ThrowPage as ThrowPageBody};
use serde::Deserialize;
use utoipa::IntoParams;

use super::error::ApiQuery;
use super::npz::{self, Array};
use super::{ApiError, SharedState};
use dammp_app::throwing::trajectory_body;
use dammp_core::motion::request_from_vector;
use dammp_core::simulation::{export_document, ExportedThrow, ReleaseState, ThrowRequest};
use dammp_store::StorePool;

/// List all datasets.
#[utoipa::path(get, path = "/api/datasets", tag = "datasets",
    responses((status = 200, body = DatasetList)))]
pub async fn list_datasets(
    State(state): State<SharedState>,
) -> Result<Json<DatasetList>, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let datasets = stores.get()?.datasets()?;
            Ok(Json(DatasetList { datasets }))
        })
        .await
}

/// Summary of one dataset (counts, rejections, lengths, throughput).
#[utoipa::path(get, path = "/api/datasets/{name}", tag = "datasets",
    params(("name" = String, Path, description = "Dataset name")),
    responses((status = 200, body = DatasetSummary), (status = 404, body = super::error::ErrorBody)))]
pub async fn get_dataset(
    State(state): State<SharedState>,
    Path(name): Path<String>,
) -> Result<Json<DatasetSummary>, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || Ok(Json(stores.get()?.dataset_summary(&name)?)))
        .await
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct ThrowPage {
    /// First row (0-based).
    #[serde(default)]
    pub offset: Option<usize>,
    /// Rows per page, 1..=500 (default 50).
    #[serde(default)]
    pub limit: Option<usize>,
    /// Smallest target distance (m).
    #[serde(default)]
    pub r_min: Option<f64>,
    /// Largest target distance (m).
    #[serde(default)]
    pub r_max: Option<f64>,
}

pub(super) fn page_bounds(
    offset: Option<usize>,
    limit: Option<usize>,
) -> Result<(usize, usize), ApiError> {
    let limit = limit.unwrap_or(50);
    if !(1..=500).contains(&limit) {
        return Err(ApiError::invalid(format!(
            "limit must be in 1..=500 (got {limit})"
        )));
    }
    let offset = offset.unwrap_or(0);
    if offset > 10_000_000 {
        return Err(ApiError::invalid("offset is beyond any dataset"));
    }
    Ok((offset, limit))
}

/// A page of a dataset's throws, optionally filtered by target distance.
#[utoipa::path(get, path = "/api/datasets/{name}/throws", tag = "datasets",
    params(("name" = String, Path, description = "Dataset name"), ThrowPage),
    responses((status = 200, body = ThrowPageBody),
              (status = 400, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody)))]
pub async fn list_throws(
    State(state): State<SharedState>,
    Path(name): Path<String>,
    ApiQuery(q): ApiQuery<ThrowPage>,
) -> Result<Json<ThrowPageBody>, ApiError> {
    let (offset, limit) = page_bounds(q.offset, q.limit)?;
    for r in [q.r_min, q.r_max].into_iter().flatten() {
        if !r.is_finite() || !(0.0..=100.0).contains(&r) {
            return Err(ApiError::invalid(
                "r_min and r_max must be finite distances in 0..=100 m",
            ));
        }
    }
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let (total, throws) = stores
                .get()?
                .throw_page(&name, offset, limit, q.r_min, q.r_max)?;
            Ok(Json(ThrowPageBody {
                total,
                offset,
                limit,
                throws,
            }))
        })
        .await
}

/// A stored throw and the motion its parameters evaluate to (with the tail).
fn stored_motion(
    stores: &StorePool,
    setup: &dammp_core::config::Setup,
    name: &str,
    index: usize,
) -> Result<(dammp_store::StoredThrow, ThrowRequest, ReleaseState), ApiError> {
    let t = stores.get()?.throw(name, index)?;
    let (request, release) = request_from_vector(setup, &t.params, t.target)
        .map_err(|e| ApiError::internal(format!("stored parameters: {e}")))?;
    Ok((t, request, release))
}

/// One throw: its parameters and the trajectory they evaluate to (with the tail).
#[utoipa::path(get, path = "/api/datasets/{name}/throws/{index}", tag = "datasets",
    params(("name" = String, Path, description = "Dataset name"), ("index" = usize, Path, description = "Throw index")),
    responses((status = 200, body = DatasetThrow),
              (status = 404, body = super::error::ErrorBody)))]
pub async fn get_throw(
    State(state): State<SharedState>,
    Path((name, index)): Path<(String, usize)>,
) -> Result<Json<DatasetThrow>, ApiError> {
    let stores = state.stores.clone();
    let thrower = state.thrower.clone();
    state
        .blocking(move || {
            let (t, request, release) = stored_motion(&stores, thrower.setup(), &name, index)?;
            Ok(Json(DatasetThrow {
                index: t.index,
                target: t.target,
                r: t.target[0].hypot(t.target[1]),
                steps: t.steps,
                stable: t.stable,
                params: t.params,
                throw_state: t.throw_state,
                stats: t.stats,
                planned_release: release,
                trajectory: trajectory_body(&request.trajectory, request.release_step, false),
            }))
        })
        .await
}

/// One throw as a `dammp.joint_trajectory.v1` document (for another controller).
#[utoipa::path(get, path = "/api/datasets/{name}/throws/{index}/export", tag = "datasets",
    params(("name" = String, Path, description = "Dataset name"), ("index" = usize, Path, description = "Throw index")),
    responses((status = 200, description = "`dammp.joint_trajectory.v1`", body = ExportedThrow), (status = 404, body = super::error::ErrorBody)))]
pub async fn export_throw(
    State(state): State<SharedState>,
    Path((name, index)): Path<(String, usize)>,
) -> Result<Json<ExportedThrow>, ApiError> {
    let stores = state.stores.clone();
    let thrower = state.thrower.clone();
    state
        .blocking(move || {
            let setup = thrower.setup();
            let (_, request, release) = stored_motion(&stores, setup, &name, index)?;
            Ok(Json(export_document(
                &setup.robot,
                &setup.scene,
                &request,
                &release,
            )))
        })
        .await
}

/// The whole dataset as NumPy arrays: `params` (N, 193), `targets` (N, 2), `index` (N,).
#[utoipa::path(get, path = "/api/datasets/{name}/export.npz", tag = "datasets",
    params(("name" = String, Path, description = "Dataset name")),
    responses((status = 200, description = "NumPy .npz archive", content_type = "application/octet-stream"),
              (status = 404, body = super::error::ErrorBody)))]
pub async fn export_npz(
    State(state): State<SharedState>,
    Path(name): Path<String>,
) -> Result<impl IntoResponse, ApiError> {
    let stores = state.stores.clone();
    let safe: String = name
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || "_.-".contains(*c))
        .collect();
    let file = format!("attachment; filename=\"{safe}.npz\"");
    let bytes = state
        .blocking(move || {
            let rows = stores.get()?.all_params(&name)?;
            let n = rows.len();
            let width = rows
                .first()
                .map_or(dammp_shared::vmp::PARAM_LEN, |r| r.2.len());
            let params: Vec<f64> = rows.iter().flat_map(|r| r.2.iter().copied()).collect();
            let targets: Vec<f64> = rows.iter().flat_map(|r| r.1).collect();
            let index: Vec<i64> = rows.iter().map(|r| r.0 as i64).collect();
            npz::write(&[
                Array::F64("params", vec![n, width], &params),
                Array::F64("targets", vec![n, 2], &targets),
                Array::I64("index", vec![n], &index),
            ])
            .map_err(ApiError::internal)
        })
        .await?;
    Ok((
        [
            (header::CONTENT_TYPE, "application/octet-stream".to_string()),
            (header::CONTENT_DISPOSITION, file),
        ],
        bytes,
    ))
}
