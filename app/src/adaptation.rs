//! Online adaptation (`dammp adapt`): executed throws with measured landings join a
//! model's flow trials, the landing model refits at once, and the flow fine-tunes.
//!
//! The paper trains the flow once, on the trials of one band of distances. A workbench
//! keeps throwing after that, and every throw with a measured landing is a trial: a
//! motion and where it landed. Adapting a model
//! 1. turns the new throws into trials (a stored throw's planned motion fitted in the
//!    VMP parameterization, its landing as measured: the camera's when one was
//!    imported, else the backend's crossing of the peg-top plane), checks that they come
//!    from the backend and air the flow learned from, and drops the ones it already has;
//! 2. stores the flow's trials with the new ones as the trial set `MODEL.adapted` and
//!    points the flow at it: from then on every generator loaded for the model fits its
//!    landing model on all of them (the next throw uses it, before any fine-tuning);
//! 3. fine-tunes the flow from its weights on the whole set, old trials replayed in
//!    every batch, so the band it had stays in its training data (no forgetting by
//!    construction), at a lower learning rate, with the flow's normalization kept, so
//!    the latent and landing scales it learned do not move.
//!
//! The fine-tune resumes after an interruption (its checkpoints live in
//! `DATA/models/MODEL/flow-adapt/`); its epochs continue the flow's loss curve. Rerunning
//! the same command adds nothing twice.

use candle_core::DType;
use serde_json::json;

use super::models::{learn_err, load_autoencoder, model_dir, model_files_err, require_vmp};
use super::request::check_name;
use super::settings::FlowSettings;
use super::training::run_loop;
use super::{AppError, ErrorKind, Progress};
use dammp_core::config::Setup;
use dammp_core::landing_model::{ballistic, wrap_angle, LandingModel};
use dammp_learn::policy::encode_latents;
use dammp_learn::{CheckpointDir, FlowObjective, Normalizer, VelocityNet};
use dammp_shared::api::TrialDetail;
use dammp_shared::vmp::{Basis, VmpParams, PARAM_LEN};
#[cfg(test)]
use dammp_shared::vocab::{Backend, Drag, Method};
use dammp_shared::vocab::{LandingKind, Preset};
use dammp_shared::JointTrajectory;
use dammp_store::{DataHome, StoredTrial, ThrowTrialRecord};

/// Largest number of stored throws one adaptation takes.
pub use dammp_shared::jobs::MAX_ADAPT_THROWS;
/// Largest azimuth gap (rad) between a trial's drag-free landing and its measured one:
/// beyond it the motion and the landing do not belong together (a record whose motion
/// was stored before the joint-1 turn, or a landing attached to the wrong throw).
pub const MAX_AZIMUTH_GAP_RAD: f64 = 0.15;

#[derive(Debug, Clone)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct AdaptRequest {
    /// Model with a trained flow to adapt.
    #[cfg_attr(feature = "cli", arg(long))]
    pub model: String,
    /// Trial set whose executed trials join (a `collect`, `evaluate` or `import` set).
    #[cfg_attr(feature = "cli", arg(long))]
    pub trials: Option<String>,
    /// Stored throws (ids of `POST /api/throws`, comma-separated) whose landings join.
    #[cfg_attr(feature = "cli", arg(long, value_delimiter = ','))]
    pub throws: Vec<i64>,
    /// Fine-tuning epochs (default: 1500 for a quick flow, 3000 for a paper flow).
    #[cfg_attr(feature = "cli", arg(long))]
    pub epochs: Option<usize>,
    /// Only refit the landing model: add the trials, leave the flow's weights as they are.
    #[cfg_attr(feature = "cli", arg(long))]
    pub no_fine_tune: bool,
    /// End this run after N epochs (resume later with the same command).
    #[cfg_attr(feature = "cli", arg(long))]
    pub stop_after: Option<usize>,
}

pub use dammp_shared::training::{AdaptationRun, AdaptationState};
use dammp_shared::training::{FlowMetrics, LandingModelFit};

pub use dammp_shared::outputs::{Adapted, Skipped};

/// The name of a model's adapted trial set.
pub fn adapted_set_name(model: &str) -> String {
    format!("{model}.adapted")
}

/// A stored throw as a trial: its planned motion up to release fitted as VMP
/// parameters, its measured landing (the imported one when there is one, then the
/// backend is `hardware`). A throw whose ring never crossed the peg-top plane has no
/// landing to learn from.
pub fn trial_from_throw(
    rec: &ThrowTrialRecord,
    detail: &TrialDetail,
) -> Result<StoredTrial, String> {
    let (landing, backend) = match rec.measured_landing {
        Some(m) => (m, "hardware".to_string()),
        None => {
            if detail.landing_kind != Some(LandingKind::PegPlane) {
                return Err(format!(
                    "the ring never crossed the peg-top plane ({})",
                    detail.landing_kind.map_or("no landing", LandingKind::name)
                ));
            }
            (rec.landing, rec.backend.name().to_string())
        }
    };
    let planned = detail.planned.as_ref().ok_or("no planned motion stored")?;
    let release = planned.release_step;
    if release + 1 > planned.q.len() || planned.q.len() != planned.qd.len() {
        return Err("the planned motion ends before its release".into());
    }
    let mut traj = JointTrajectory::with_capacity(planned.rate_hz, release + 1);
    for (q, qd) in planned.q.iter().zip(&planned.qd).take(release + 1) {
        traj.push(*q, *qd);
    }
    let params = VmpParams::fit(&Basis::default(), &traj).map_err(|e| e.to_string())?;
    Ok(StoredTrial {
        index: 0,
        backend,
        seed: rec.seed,
        drag: rec.drag.name().to_string(),
        target: rec.target,
        landing,
        error_m: dammp_shared::task::landing_error(landing, rec.target),
        success: rec.success,
        steps: params.step_count(),
        params: params.to_vec(),
        ..Default::default()
    })
}

/// Why a trial cannot join a flow that learned from `kinds` (backend, air), if it
/// cannot.
fn unfit(setup: &Setup, t: &StoredTrial, kinds: &[(String, String)]) -> Option<String> {
    if !kinds.iter().any(|(b, d)| *b == t.backend && *d == t.drag) {
        let learned: Vec<String> = kinds
            .iter()
            .map(|(b, d)| format!("{b}, drag {d}"))
            .collect();
        return Some(format!(
            "it ran on {}, drag {}; the flow learned from {}",
            t.backend,
            t.drag,
            learned.join(" / ")
        ));
    }
    if t.params.len() != PARAM_LEN || !t.landing.iter().all(|v| v.is_finite()) {
        return Some("no motion or landing stored".into());
    }
    let params = match VmpParams::from_slice(&t.params) {
        Ok(p) => p,
        Err(e) => return Some(format!("its motion is unreadable ({e})")),
    };
    let Some(b) = ballistic(setup, &params) else {
        return Some("its release never comes down through the peg-top plane".into());
    };
    let gap = wrap_angle(t.landing[1].atan2(t.landing[0]) - b.azimuth_rad).abs();
    (gap > MAX_AZIMUTH_GAP_RAD).then(|| {
        format!(
            "its motion and landing disagree by {:.1} deg of azimuth",
            gap.to_degrees()
        )
    })
}

fn adaptation_state(metrics: &Option<FlowMetrics>) -> AdaptationState {
    metrics
        .as_ref()
        .and_then(|m| m.adaptation.clone())
        .unwrap_or_default()
}

fn range_of(trials: &[StoredTrial]) -> (f64, f64) {
    trials
        .iter()
        .map(|t| t.landing[0].hypot(t.landing[1]))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        })
}

/// Adapts a model to new throws (`dammp adapt`, the `adapt` job).
pub fn adapt(
    data: &DataHome,
    progress: Progress,
    args: &AdaptRequest,
) -> Result<Adapted, AppError> {
    let started = std::time::Instant::now();
    check_name("model", &args.model)?;
    if args.trials.is_none() && args.throws.is_empty() {
        return Err(AppError::invalid(
            "give the throws to learn from: --trials SET and/or --throws ID,...",
        ));
    }
    if args.throws.len() > MAX_ADAPT_THROWS {
        return Err(AppError::invalid(format!(
            "--throws: at most {MAX_ADAPT_THROWS} throws at once"
        )));
    }
    if args.epochs.is_some_and(|e| !(1..=100_000).contains(&e)) {
        return Err(AppError::invalid("--epochs must be in 1..=100000"));
    }
    let merged_name = adapted_set_name(&args.model);
    check_name("model", &merged_name)
        .map_err(|_| AppError::invalid("--model: the name is too long to adapt"))?;
    let mut store = dammp_store::open(data).map_err(AppError::from)?;
    let (rec, ae, p_norm) = load_autoencoder(data, &*store, &args.model)?;
    require_vmp(&rec)?;
    let flow = store
        .flow(&args.model)
        .map_err(AppError::from)?
        .filter(|f| f.status == "ready")
        .ok_or_else(|| {
            AppError::new(
                ErrorKind::Unavailable,
                format!("model `{}` has no trained flow (run train-fm)", args.model),
            )
        })?;
    let setup = Setup::load_default()?;
    let mut state = adaptation_state(&flow.metrics);
    let current = store
        .trials(&flow.trials)
        .map_err(AppError::from)?
        .unwrap_or_default();
    let mut kinds: Vec<(String, String)> = Vec::new();
    for t in &current {
        let k = (t.backend.clone(), t.drag.clone());
        if !kinds.contains(&k) {
            kinds.push(k);
        }
    }

    // 1. The offered trials.
    let mut offered: Vec<(String, StoredTrial)> = Vec::new();
    let mut skipped = Vec::new();
    if let Some(set) = &args.trials {
        check_name("trials", set)?;
        let trials = store.trials(set).map_err(AppError::from)?.ok_or_else(|| {
            AppError::new(ErrorKind::NotFound, format!("no trial set named `{set}`"))
        })?;
        offered.extend(
            trials
                .into_iter()
                .map(|t| (format!("trial {} of {set}", t.index), t)),
        );
    }
    for &id in &args.throws {
        let (r, detail) = store
            .throw_trial(id)
            .map_err(AppError::from)?
            .ok_or_else(|| AppError::new(ErrorKind::NotFound, format!("no throw with id {id}")))?;
        match trial_from_throw(&r, &detail) {
            Ok(t) => offered.push((format!("throw {id}"), t)),
            Err(reason) => skipped.push(Skipped {
                source: format!("throw {id}"),
                reason,
            }),
        }
    }
    let mut new: Vec<StoredTrial> = Vec::new();
    for (source, t) in offered {
        let known = current
            .iter()
            .chain(&new)
            .any(|o| o.params == t.params && o.landing == t.landing);
        let reason = if known {
            Some("the flow has it already".to_string())
        } else {
            unfit(&setup, &t, &kinds)
        };
        match reason {
            Some(reason) => skipped.push(Skipped { source, reason }),
            None => new.push(t),
        }
    }

    // 2. The adapted trial set, and the flow pointed at it (the landing model refits).
    let settings: FlowSettings = serde_json::from_value(flow.config["settings"].clone())
        .map_err(|e| AppError::new(ErrorKind::Store, format!("flow settings: {e}")))?;
    let preset: Preset =
        serde_json::from_value(flow.config["preset"].clone()).unwrap_or(Preset::Quick);
    let epochs = if args.no_fine_tune {
        0
    } else {
        args.epochs.unwrap_or(match preset {
            Preset::Quick => 1500,
            Preset::Paper => 3000,
        })
    };
    let flow_epochs = store
        .loss_curve(&args.model, "flow")
        .map_err(AppError::from)?
        .last()
        .map_or(0, |r| r.epoch);
    let adapt_dir = CheckpointDir(model_dir(data, &args.model).join("flow-adapt"));
    let mut all = current.clone();
    if !new.is_empty() {
        if state.base_trials.is_empty() {
            state.base_trials = flow.trials.clone();
        }
        let before = current.len();
        for (i, t) in new.iter_mut().enumerate() {
            t.index = before + i;
        }
        all.extend(new.iter().cloned());
        let range = range_of(&all);
        state.pending = Some(AdaptationRun {
            trials_before: state.pending.as_ref().map_or(before, |p| p.trials_before),
            trials_after: all.len(),
            epochs,
            start_epoch: flow_epochs,
            seconds: 0.0,
            landing_range_m: range,
        });
        if adapt_dir.0.exists() {
            std::fs::remove_dir_all(&adapt_dir.0).map_err(|e| {
                AppError::new(ErrorKind::Io, format!("{}: {e}", adapt_dir.0.display()))
            })?;
        }
        if flow.trials != merged_name {
            // First adaptation (or a flow retrained since): a fresh copy of its trials.
            store
                .delete_trial_set(&merged_name)
                .map_err(AppError::from)?;
            let settings = json!({"adapted": args.model, "base": flow.trials});
            store
                .create_or_resume_trials(&merged_name, &settings, all.len())
                .map_err(AppError::from)?;
            let copies: Vec<StoredTrial> = current
                .iter()
                .enumerate()
                .map(|(i, t)| StoredTrial {
                    index: i,
                    ..t.clone()
                })
                .collect();
            store
                .insert_trials(&merged_name, &copies)
                .map_err(AppError::from)?;
        }
        store
            .insert_trials(&merged_name, &new)
            .map_err(AppError::from)?;
        store
            .update_flow(
                &args.model,
                &merged_name,
                &with_state(&flow.metrics, &state, landing_fit(&setup, &all), all.len()),
            )
            .map_err(AppError::from)?;
        progress.stage(
            "adapt",
            &format!(
                "{} new trials, {} in all; the landing model refits on them",
                new.len(),
                all.len()
            ),
        );
    }
    let trial_set = if new.is_empty() {
        flow.trials.clone()
    } else {
        merged_name
    };

    // 3. The fine-tune (also one left pending by an interrupted run).
    let mut epochs_run = 0;
    let mut finished = true;
    if let Some(mut run) = state.pending.clone() {
        if run.epochs > 0 {
            let z_norm: Normalizer = serde_json::from_value(flow.normalization["latent"].clone())
                .map_err(|e| AppError::from_source(ErrorKind::Store, e))?;
            let c_norm: Normalizer = serde_json::from_value(flow.normalization["landing"].clone())
                .map_err(|e| AppError::from_source(ErrorKind::Store, e))?;
            let net = VelocityNet::new(&settings.flow, flow.seed, DType::F32).map_err(learn_err)?;
            let weights = model_dir(data, &args.model).join("flow.safetensors");
            net.params
                .load(&weights)
                .map_err(|e| model_files_err(&args.model, e))?;
            let params: Vec<Vec<f64>> = all.iter().map(|t| t.params.clone()).collect();
            let landings: Vec<Vec<f64>> = all.iter().map(|t| t.landing.to_vec()).collect();
            let latents = encode_latents(&ae, &p_norm, &params).map_err(learn_err)?;
            let objective = FlowObjective::new(&net, &z_norm, &c_norm, &latents, &landings)
                .map_err(learn_err)?;
            let mut training = settings.training.clone();
            training.max_epochs = run.epochs;
            training.adam.lr *= 0.3;
            training.patience = None;
            training.lr_decay = None;
            training.cosine_final_fraction = Some(0.1);
            training.seed = flow.seed.wrapping_add(1 + state.runs.len() as u64);
            let out = run_loop(
                &mut *store,
                &args.model,
                "flow",
                run.start_epoch,
                &objective,
                &training,
                &adapt_dir,
                args.stop_after,
                progress,
            )?;
            epochs_run = out.epochs_run;
            finished = out.state.epochs_done >= run.epochs;
            if finished {
                net.params.save(&weights).map_err(learn_err)?;
                run.seconds = out.seconds;
            }
        }
        if finished {
            state.runs.push(run);
            state.pending = None;
            let flow_now = store
                .flow(&args.model)
                .map_err(AppError::from)?
                .expect("the flow exists");
            let fit = flow_now.metrics.as_ref().and_then(|m| m.landing_model);
            store
                .update_flow(
                    &args.model,
                    &flow_now.trials,
                    &with_state(&flow_now.metrics, &state, fit, all.len()),
                )
                .map_err(AppError::from)?;
            if adapt_dir.0.exists() {
                let _ = std::fs::remove_dir_all(&adapt_dir.0);
            }
        }
    }
    // The landing model's figures as stored with the flow (fitted once, when its trials
    // last changed).
    let fit = store
        .flow(&args.model)
        .map_err(AppError::from)?
        .and_then(|f| f.metrics)
        .and_then(|m| m.landing_model);
    Ok(Adapted {
        model: args.model.clone(),
        trial_set,
        added: new.len(),
        skipped,
        trials: all.len(),
        epochs_run,
        status: if finished { "ready" } else { "interrupted" }.to_string(),
        seconds: started.elapsed().as_secs_f64(),
        landing_model: fit,
        landing_range_m: range_of(&all),
    })
}

fn landing_fit(setup: &Setup, trials: &[StoredTrial]) -> Option<LandingModelFit> {
    let pairs: Vec<(Vec<f64>, [f64; 2])> = trials
        .iter()
        .map(|t| (t.params.clone(), t.landing))
        .collect();
    LandingModel::fit(setup, &pairs).ok().map(|m| m.fit)
}

/// The flow's metrics with the adaptation state, the number of trials and the landing
/// model's figures on them (the generator cache keys on the metrics, so a change
/// reloads it).
fn with_state(
    metrics: &Option<FlowMetrics>,
    state: &AdaptationState,
    landing_model: Option<LandingModelFit>,
    trials: usize,
) -> FlowMetrics {
    FlowMetrics {
        adaptation: Some(state.clone()),
        trials,
        landing_model,
        ..metrics.clone().unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> Setup {
        Setup::load_default().unwrap()
    }

    /// A planned-looking throw record with a VMP motion and its drag-free landing.
    fn throw_of(
        params: &VmpParams,
        landing: [f64; 2],
        kind: LandingKind,
    ) -> (ThrowTrialRecord, TrialDetail) {
        let traj = params.evaluate(&Basis::default(), 240.0);
        let release = traj.q.len() - 1;
        let detail = TrialDetail {
            planned: Some(dammp_shared::api::Trajectory {
                rate_hz: 240.0,
                release_step: release,
                q: traj.q.clone(),
                qd: traj.qd.clone(),
            }),
            landing_kind: Some(kind),
            ..Default::default()
        };
        let rec = ThrowTrialRecord {
            id: 1,
            method: Method::Planning,
            backend: Backend::Sim,
            drag: Drag::On,
            target: landing,
            landing,
            ..Default::default()
        };
        (rec, detail)
    }

    fn planned_params() -> VmpParams {
        // A hand-built throw to 1.6 m: its motion up to release is a VMP.
        let setup = setup();
        let t = &dammp_core::simulation::test_throws::build_throws(
            &setup.robot,
            &setup.scene,
            1.6,
            1,
            5,
        )[0];
        let r = t.request.release_step;
        let traj = JointTrajectory {
            rate_hz: t.request.trajectory.rate_hz,
            q: t.request.trajectory.q[..=r].to_vec(),
            qd: t.request.trajectory.qd[..=r].to_vec(),
        };
        VmpParams::fit(&Basis::default(), &traj).unwrap()
    }

    #[test]
    fn a_stored_throw_becomes_the_trial_of_its_motion() {
        let setup = setup();
        let p = planned_params();
        let b = ballistic(&setup, &p).unwrap();
        let landing = [b.r_m * b.azimuth_rad.cos(), b.r_m * b.azimuth_rad.sin()];
        let (rec, detail) = throw_of(&p, landing, LandingKind::PegPlane);
        let t = trial_from_throw(&rec, &detail).unwrap();
        // Fit of an evaluated VMP motion: the same parameters back.
        let back = VmpParams::from_slice(&t.params).unwrap();
        let a = p.evaluate(&Basis::default(), 240.0);
        let c = back.evaluate(&Basis::default(), 240.0);
        let worst =
            a.q.iter()
                .zip(&c.q)
                .flat_map(|(x, y)| x.iter().zip(y).map(|(u, v)| (u - v).abs()))
                .fold(0.0, f64::max);
        assert!(worst < 1e-6, "refit motion differs by {worst} rad");
        assert_eq!(t.landing, landing);
        assert_eq!(t.backend, "sim");
        let kinds = vec![("sim".to_string(), "on".to_string())];
        assert_eq!(unfit(&setup, &t, &kinds), None);
        // Another backend or air is refused with the reason.
        let other = vec![("reality".to_string(), "on".to_string())];
        assert!(unfit(&setup, &t, &other)
            .unwrap()
            .contains("learned from reality"));
        // A motion that does not belong to the landing (turned by 0.4 rad) is refused.
        let mut turned = t.clone();
        turned.params = back.turned(0.4).to_vec();
        assert!(unfit(&setup, &turned, &kinds)
            .unwrap()
            .contains("disagree by 22.9 deg"));
        // The same turn on both sides belongs together again.
        let phi = 0.4f64;
        turned.landing = [
            landing[0] * phi.cos() - landing[1] * phi.sin(),
            landing[0] * phi.sin() + landing[1] * phi.cos(),
        ];
        assert_eq!(unfit(&setup, &turned, &kinds), None);
    }

    #[test]
    fn throws_without_a_landing_or_with_a_camera_landing() {
        let p = planned_params();
        let (rec, detail) = throw_of(&p, [1.5, 0.0], LandingKind::Floor);
        let e = trial_from_throw(&rec, &detail).unwrap_err();
        assert!(e.contains("never crossed the peg-top plane (floor)"), "{e}");
        // A measured landing counts whatever the backend saw, as a hardware trial.
        let mut rec = rec;
        rec.measured_landing = Some([1.61, 0.02]);
        let t = trial_from_throw(&rec, &detail).unwrap();
        assert_eq!(t.landing, [1.61, 0.02]);
        assert_eq!(t.backend, "hardware");
        // A throw stored without its planned motion has nothing to learn from.
        let e = trial_from_throw(
            &rec,
            &TrialDetail {
                landing_kind: Some(LandingKind::PegPlane),
                ..TrialDetail::default()
            },
        )
        .unwrap_err();
        assert!(e.contains("no planned motion"), "{e}");
    }
}
