//! The latent-space view's data: a model's latent codes of a dataset projected to 2-D
//! by PCA (computed once, then cached in the database), and flow samples for a target
//! projected the same way, each with the landing distance the flow's landing model
//! predicts for it.

use axum::extract::{Path, State};
use axum::Json;
use dammp_shared::api::{LatentProjection, Latents, Samples};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use utoipa::IntoParams;

use super::error::ApiQuery;
use super::{ApiError, SharedState};
use dammp_app::models::load_autoencoder;
use dammp_app::ErrorKind;
use dammp_core::landing_model::ballistic;
use dammp_learn::encode_latents;
use dammp_shared::vmp::{VmpParams, STEPS_OFFSET};
use dammp_store::StorePool;

/// Rows encoded per batch (bounds memory for 90 000-throw datasets).
const ENCODE_BATCH: usize = 4096;

/// Principal axes of `rows` (all the same width, at least one row): mean and the two
/// leading unit directions, each with its largest component positive.
pub fn fit_projection(rows: &[Vec<f64>]) -> LatentProjection {
    let d = rows[0].len();
    let n = rows.len() as f64;
    let mut mean = vec![0.0; d];
    for r in rows {
        for (m, v) in mean.iter_mut().zip(r) {
            *m += v / n;
        }
    }
    let mut cov = DMatrix::<f64>::zeros(d, d);
    for r in rows {
        let c = DVector::from_iterator(d, r.iter().zip(&mean).map(|(v, m)| v - m));
        cov.ger(1.0 / n, &c, &c, 1.0);
    }
    let eig = SymmetricEigen::new(cov);
    let mut order: Vec<usize> = (0..d).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let axis = |k: usize| -> Vec<f64> {
        let i = order[k.min(d - 1)];
        let col = eig.eigenvectors.column(i);
        // A fixed sign: the largest component positive.
        let big = col
            .iter()
            .copied()
            .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
        let s = if big < 0.0 { -1.0 } else { 1.0 };
        col.iter().map(|v| v * s).collect()
    };
    let var = |k: usize| eig.eigenvalues[order[k.min(d - 1)]].max(0.0);
    LatentProjection {
        mean,
        axes: [axis(0), axis(1)],
        variance: [var(0), var(1)],
    }
}

fn round5(v: f64) -> f64 {
    (v * 1e5).round() / 1e5
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct LatentQuery {
    /// Dataset to encode (default: the model's own).
    pub dataset: Option<String>,
    /// A trial set to encode instead (its executed motions), projected along the
    /// model's dataset axes.
    pub trials: Option<String>,
}

/// The projection of a model's latents of a dataset, computing and caching it once.
fn projection_of(
    stores: &StorePool,
    model: &str,
    dataset: Option<String>,
) -> Result<Latents, ApiError> {
    let store = stores.get()?;
    let rec = store
        .model(model)?
        .ok_or_else(|| ApiError::not_found(format!("no model named `{model}`")))?;
    let dataset = dataset.unwrap_or(rec.dataset.clone());
    if let Some(cached) = store.latent_projection(model, &dataset)? {
        return serde_json::from_value(cached)
            .map_err(|e| ApiError::internal(format!("cached projection is malformed: {e}")));
    }
    let (_, ae, p_norm) =
        load_autoencoder(stores.home(), &*store, model).map_err(|e| match e.kind {
            // A model without an autoencoder yet: the request is fine, the model is not ready.
            ErrorKind::InvalidInput => ApiError::conflict(e.message),
            _ => ApiError::from(e),
        })?;
    let rows = store.all_params(&dataset)?;
    if rows.is_empty() {
        return Err(ApiError::conflict(format!(
            "dataset `{dataset}` has no throws yet"
        )));
    }
    let mut latents = Vec::with_capacity(rows.len());
    for chunk in rows.chunks(ENCODE_BATCH) {
        let params: Vec<Vec<f64>> = chunk.iter().map(|r| r.2.clone()).collect();
        latents.extend(
            encode_latents(&ae, &p_norm, &params).map_err(|e| ApiError::internal(e.to_string()))?,
        );
    }
    let projection = fit_projection(&latents);
    let xy: Vec<[f64; 2]> = latents.iter().map(|z| projection.project(z)).collect();
    let out = Latents {
        model: model.to_string(),
        dataset: dataset.clone(),
        count: rows.len(),
        x: xy.iter().map(|p| round5(p[0])).collect(),
        y: xy.iter().map(|p| round5(p[1])).collect(),
        r: rows.iter().map(|r| round5(r.1[0].hypot(r.1[1]))).collect(),
        index: rows.iter().map(|r| r.0 as i64).collect(),
        steps: rows
            .iter()
            .map(|r| r.2.get(STEPS_OFFSET).copied().unwrap_or(f64::NAN).round())
            .collect(),
        trials: None,
        success: Vec::new(),
        projection,
    };
    store.put_latent_projection(
        model,
        &dataset,
        &serde_json::to_value(&out).expect("plain data"),
    )?;
    Ok(out)
}

/// Latent codes of a dataset projected to 2-D (PCA), with each throw's target distance
/// and L; with `trials`, the codes of a trial set's executed motions on the same axes,
/// with each trial's landing distance and success.
#[utoipa::path(get, path = "/api/models/{name}/latents", tag = "models",
    params(("name" = String, Path, description = "Model name"), LatentQuery),
    responses((status = 200, body = Latents),
              (status = 404, body = super::error::ErrorBody), (status = 409, body = super::error::ErrorBody)))]
pub async fn latents(
    State(state): State<SharedState>,
    Path(name): Path<String>,
    ApiQuery(q): ApiQuery<LatentQuery>,
) -> Result<Json<Latents>, ApiError> {
    let stores = state.stores.clone();
    state
        .blocking(move || {
            let cached = projection_of(&stores, &name, q.dataset)?;
            if let Some(set) = q.trials {
                return trial_latents(&stores, &name, &set, &cached).map(Json);
            }
            Ok(Json(cached))
        })
        .await
}

/// The latent codes of a trial set's executed motions, projected like `base` (the
/// model's dataset projection), with each trial's landing distance and success.
fn trial_latents(
    stores: &StorePool,
    model: &str,
    set: &str,
    base: &Latents,
) -> Result<Latents, ApiError> {
    let proj = &base.projection;
    let store = stores.get()?;
    let trials = store
        .trials(set)?
        .ok_or_else(|| ApiError::not_found(format!("no trial set named `{set}`")))?;
    let (_, ae, p_norm) = load_autoencoder(stores.home(), &*store, model)?;
    let mut xy = Vec::with_capacity(trials.len());
    for chunk in trials.chunks(ENCODE_BATCH) {
        let params: Vec<Vec<f64>> = chunk.iter().map(|t| t.params.clone()).collect();
        let z =
            encode_latents(&ae, &p_norm, &params).map_err(|e| ApiError::internal(e.to_string()))?;
        xy.extend(z.iter().map(|z| proj.project(z)));
    }
    Ok(Latents {
        model: model.to_string(),
        dataset: base.dataset.clone(),
        count: trials.len(),
        x: xy.iter().map(|p| round5(p[0])).collect(),
        y: xy.iter().map(|p| round5(p[1])).collect(),
        r: trials
            .iter()
            .map(|t| round5(t.landing[0].hypot(t.landing[1])))
            .collect(),
        index: trials.iter().map(|t| t.index as i64).collect(),
        steps: trials.iter().map(|t| t.steps as f64).collect(),
        trials: Some(set.to_string()),
        success: trials.iter().map(|t| t.success).collect(),
        projection: base.projection.clone(),
    })
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
pub struct SampleQuery {
    /// Target distance (m), default 1.8.
    pub r: Option<f64>,
    /// Number of samples, 1..=64 (default 8).
    pub n: Option<usize>,
    #[serde(default)]
    pub seed: Option<u64>,
}

/// Flow samples for a target (on the x axis), re-encoded and projected like the
/// model's latents of its own dataset, with each one's predicted landing distance.
#[utoipa::path(get, path = "/api/models/{name}/samples", tag = "models",
    params(("name" = String, Path, description = "Model name"), SampleQuery),
    responses((status = 200, body = Samples),
              (status = 400, body = super::error::ErrorBody), (status = 404, body = super::error::ErrorBody),
              (status = 409, description = "unavailable: the model has no trained flow yet", body = super::error::ErrorBody)))]
pub async fn samples(
    State(state): State<SharedState>,
    Path(name): Path<String>,
    ApiQuery(q): ApiQuery<SampleQuery>,
) -> Result<Json<Samples>, ApiError> {
    let r = q.r.unwrap_or(1.8);
    let n = q.n.unwrap_or(8);
    dammp_shared::target::check_distance(r).map_err(|e| ApiError::invalid(format!("r: {e}")))?;
    if !(1..=64).contains(&n) {
        return Err(ApiError::invalid("n must be in 1..=64"));
    }
    let data = state.data_dir.clone();
    let stores = state.stores.clone();
    let thrower = state.thrower.clone();
    state
        .cpu(move || {
            let base = projection_of(&stores, &name, None)?;
            let proj = &base.projection;
            let store = stores.get()?;
            let generator = thrower.generator(&*store, &name)?;
            let policy = &generator.policy;
            let mut rng = ChaCha8Rng::seed_from_u64(q.seed.unwrap_or(0));
            let params = policy
                .sample_params(policy.condition_at(r), n, &mut rng)
                .map_err(|e| ApiError::internal(e.to_string()))?;
            let (_, ae, p_norm) = load_autoencoder(&data, &*store, &name)?;
            let z = encode_latents(&ae, &p_norm, &params)
                .map_err(|e| ApiError::internal(e.to_string()))?;
            let xy: Vec<[f64; 2]> = z.iter().map(|z| proj.project(z)).collect();
            let landing = generator.landing.as_ref().ok();
            let predicted_r = params
                .iter()
                .map(|p| {
                    let vmp = VmpParams::from_slice(p).ok()?;
                    let b = ballistic(thrower.setup(), &vmp)?;
                    Some(round5(landing?.predict(&b).r_m))
                })
                .collect();
            Ok(Json(Samples {
                count: n,
                r,
                x: xy.iter().map(|p| round5(p[0])).collect(),
                y: xy.iter().map(|p| round5(p[1])).collect(),
                predicted_r,
            }))
        })
        .await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pca_finds_the_axis_of_a_stretched_cloud() {
        // Points along (1, 2, 2)/3 with a small spread across it.
        let dir = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
        let across = [2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0];
        let rows: Vec<Vec<f64>> = (0..200)
            .map(|i| {
                let t = i as f64 / 20.0 - 5.0;
                let s = ((i * 7) % 11) as f64 / 11.0 - 0.5;
                (0..3)
                    .map(|k| 1.0 + t * dir[k] + 0.1 * s * across[k])
                    .collect()
            })
            .collect();
        let p = fit_projection(&rows);
        let dot: f64 = p.axes[0].iter().zip(dir).map(|(a, b)| a * b).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-9, "{:?}", p.axes[0]);
        let dot2: f64 = p.axes[1].iter().zip(across).map(|(a, b)| a * b).sum();
        assert!((dot2.abs() - 1.0).abs() < 1e-6);
        assert!(p.variance[0] > 100.0 * p.variance[1]);
        // The mean projects to the origin; a point one unit along the axis to ±1.
        assert!(p.project(&p.mean).iter().all(|v| v.abs() < 1e-12));
        let one: Vec<f64> = (0..3).map(|k| p.mean[k] + dir[k]).collect();
        assert!((p.project(&one)[0].abs() - 1.0).abs() < 1e-9);
        // What the cache stores reads back as the same projection.
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<LatentProjection>(&text).unwrap(), p);
    }
}
