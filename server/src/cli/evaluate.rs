//! `dammp evaluate`: success rates of DA-MMP and the motion-planning baseline on the
//! same random targets, over several seeds (the paper's Table I protocol, one attempt
//! per target).
//!
//! For seed S, target i has r uniform in [r_min, r_max] (angle 0) from the ChaCha stream
//! (S, 0), identical for every method. Each method's throw for target i draws its own
//! randomness from the stream (S, 1 + i) (DA-MMP: noise of the flow; planning: the
//! planner's sampling), and the throw is executed with backend seed
//! `S * 1_000_003 + i`, so both methods meet the same execution randomness. Every
//! executed throw is stored as a trial in the set `MODEL.eval.METHOD.sS`; rerunning the
//! command resumes the missing targets and recomputes the rates from the store. A
//! target for which a method produces no throw (planning finds no plan, or every DA-MMP
//! candidate fails the safety check) counts as a miss and is reported as such.

use std::path::Path;

use clap::Args;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::execute::{backend, BackendArg, DragArg};
use super::learn::store_err;
use super::output::{CliError, Report};
use super::throw::{load_policy, planner_parts, sample_safe_throw};
use crate::config::Setup;
use crate::planning::{with_tail, PipelineConfig, Planner};
use crate::simulation::{SimStability, ThrowRequest};
use crate::store::{Store, StoredTrial};

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Model with a trained flow (needed for the `dammp` method).
    #[arg(long)]
    pub model: String,
    /// Methods to compare, comma-separated (dammp, planning).
    #[arg(long, default_value = "dammp,planning")]
    pub methods: String,
    #[arg(long, value_enum)]
    pub backend: BackendArg,
    /// Air drag; default on (an evaluation).
    #[arg(long, value_enum, default_value = "on")]
    pub drag: DragArg,
    /// Targets per seed.
    #[arg(long, default_value_t = 10)]
    pub n: usize,
    /// Seeds, comma-separated.
    #[arg(long, default_value = "1,2,3")]
    pub seeds: String,
    #[arg(long, default_value_t = 1.5)]
    pub r_min: f64,
    #[arg(long, default_value_t = 2.0)]
    pub r_max: f64,
    /// DA-MMP candidates drawn at most per target when samples fail the safety check.
    #[arg(long, default_value_t = 16)]
    pub max_samples: usize,
    /// Override the guidance weight recorded with the flow.
    #[arg(long)]
    pub guidance: Option<f64>,
}

/// The target radii of seed `seed`.
pub fn evaluation_radii(seed: u64, n: usize, r_min: f64, r_max: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(0);
    (0..n).map(|_| rng.random_range(r_min..=r_max)).collect()
}

struct Thrower<'a> {
    setup: &'a Setup,
    planner: Planner<'a>,
    collision: &'a crate::planning::CollisionModel,
    policy: Option<crate::learning::LatentPolicy>,
    max_samples: usize,
}

impl Thrower<'_> {
    /// The throw of `method` for radius `r` (angle 0) and its parameters, or (inner
    /// error) why the method produced none.
    fn throw(
        &self,
        method: &str,
        r: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<Result<(ThrowRequest, Vec<f64>), String>, CliError> {
        let target = [r, 0.0];
        match method {
            "dammp" => {
                let policy = self.policy.as_ref().expect("loaded for dammp");
                match sample_safe_throw(
                    self.setup,
                    self.collision,
                    policy,
                    target,
                    self.max_samples,
                    rng,
                ) {
                    Ok(s) => Ok(Ok((s.request, s.params))),
                    Err(e) if e.kind == "unsafe" => Ok(Err(e.message)),
                    Err(e) => Err(e),
                }
            }
            _ => {
                let plan = match self.planner.plan_target(r, 0.0, rng) {
                    Ok(p) => p,
                    Err(e) => return Ok(Err(e.to_string())),
                };
                let request = ThrowRequest {
                    trajectory: with_tail(&plan.trajectory, &self.setup.scene),
                    release_step: plan.params.step_count(),
                    target,
                };
                Ok(Ok((request, plan.params.to_vec())))
            }
        }
    }
}

/// `dammp evaluate`.
pub fn run(data: &Path, args: EvaluateArgs) -> Result<Report, CliError> {
    super::learn::check_name("model", &args.model)?;
    let methods: Vec<String> = args
        .methods
        .split(',')
        .map(|m| m.trim().to_string())
        .collect();
    if let Some(m) = methods
        .iter()
        .find(|m| !["dammp", "planning"].contains(&m.as_str()))
    {
        return Err(CliError::invalid(format!(
            "unknown method `{m}` (dammp, planning)"
        )));
    }
    let seeds: Vec<u64> = args
        .seeds
        .split(',')
        .map(|s| s.trim().parse::<u64>())
        .collect::<Result<_, _>>()
        .map_err(|e| CliError::invalid(format!("--seeds: {e} in `{}`", args.seeds)))?;
    if args.n == 0 || args.n > 10_000 || seeds.is_empty() {
        return Err(CliError::invalid(
            "--n must be in 1..=10000 and --seeds non-empty",
        ));
    }
    if !(args.r_min.is_finite() && args.r_max.is_finite() && 0.5 <= args.r_min)
        || args.r_min > args.r_max
        || args.r_max > 3.0
    {
        return Err(CliError::invalid("need 0.5 <= --r-min <= --r-max <= 3.0"));
    }
    let setup = Setup::load_default()?;
    let (collision, sim) = planner_parts(&setup)?;
    let stability = SimStability { backend: &sim };
    let planner = Planner::new(
        &setup,
        &collision,
        PipelineConfig::default(),
        Some(&stability),
    )
    .map_err(|e| CliError::new("config", e.to_string()))?;
    let mut store = Store::open(data).map_err(store_err)?;
    let policy = if methods.iter().any(|m| m == "dammp") {
        let (mut p, _) = load_policy(data, &store, &args.model)?;
        if let Some(w) = args.guidance {
            p.sampler.guidance_weight = w;
        }
        p.sampler.steps().map_err(super::learn::learn_err)?;
        Some(p)
    } else {
        None
    };
    let thrower = Thrower {
        setup: &setup,
        planner,
        collision: &collision,
        policy,
        max_samples: args.max_samples,
    };
    let exec = backend(&setup, args.backend)?;
    let drag = super::throw::drag_name(args.drag);
    let mut rows = Vec::new();
    let mut text = String::new();
    for method in &methods {
        let mut rates = Vec::new();
        for &seed in &seeds {
            let set = format!("{}.eval.{method}.s{seed}", args.model);
            let settings = json!({"model": args.model, "method": method, "seed": seed,
                "backend": exec.name(), "drag": drag, "r_min": args.r_min, "r_max": args.r_max,
                "max_samples": args.max_samples, "guidance": thrower.policy.as_ref().map(|p| p.sampler.guidance_weight)});
            store
                .create_or_resume_trials(&set, &settings, args.n)
                .map_err(store_err)?;
            let done = store.trial_indices(&set).map_err(store_err)?;
            let radii = evaluation_radii(seed, args.n, args.r_min, args.r_max);
            let mut no_throw = Vec::new();
            for (i, &r) in radii.iter().enumerate() {
                if done.contains(&i) {
                    continue;
                }
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(1 + i as u64);
                let (request, params) = match thrower.throw(method, r, &mut rng)? {
                    Ok(t) => t,
                    Err(why) => {
                        no_throw.push(json!({"index": i, "r": r, "reason": why}));
                        continue;
                    }
                };
                let exec_seed = seed.wrapping_mul(1_000_003).wrapping_add(i as u64);
                let e = exec
                    .execute(&request, exec_seed, args.drag.into())
                    .map_err(|e| CliError::new("execution", e.to_string()))?;
                let trial = StoredTrial {
                    index: i,
                    backend: e.backend.clone(),
                    seed: exec_seed,
                    drag: drag.into(),
                    target: e.target,
                    landing: e.landing.xy,
                    error_m: e.error_m,
                    success: e.success,
                    steps: request.release_step,
                    params,
                };
                store.insert_trials(&set, &[trial]).map_err(store_err)?;
            }
            let trials = store.trials(&set).map_err(store_err)?.unwrap_or_default();
            let hits = trials.iter().filter(|t| t.success).count();
            let mean_err =
                trials.iter().map(|t| t.error_m).sum::<f64>() / trials.len().max(1) as f64;
            let rate = hits as f64 / args.n as f64;
            rates.push(rate);
            text += &format!(
                "{method:<9} seed {seed}: {hits}/{} successes ({:.1} %), mean landing error {:.3} m over {} executed{}\n",
                args.n,
                100.0 * rate,
                mean_err,
                trials.len(),
                if no_throw.is_empty() { String::new() } else { format!(", {} targets without a throw", no_throw.len()) }
            );
            rows.push(
                json!({"method": method, "seed": seed, "trial_set": set, "successes": hits,
                "targets": args.n, "executed": trials.len(), "success_rate": rate,
                "mean_error_m": mean_err, "no_throw": no_throw}),
            );
        }
        let mean = rates.iter().sum::<f64>() / rates.len() as f64;
        text += &format!(
            "{method:<9} mean success {:.1} % over {} seeds\n",
            100.0 * mean,
            rates.len()
        );
        rows.push(json!({"method": method, "mean_success_rate": mean, "seeds": seeds}));
    }
    Ok(Report {
        json: json!({"model": args.model, "backend": exec.name(), "drag": drag, "results": rows}),
        text: text.trim_end().to_string(),
    })
}
