//! The DA-MMP generator (the paper's section III-C at inference): a target -> a sampled,
//! decoded, checked motion.
//!
//! Candidates come from the flow conditioned on the target's distance on the training
//! landings' mean azimuth ([`LatentPolicy::condition_at`]); each is decoded to its 193
//! VMP parameters and evaluated at the control rate. Off-axis targets are reached by
//! turning joint 1, which rotates the whole throw about the base axis. Two choices
//! make up the generator, each selectable so the paper's method stays reproducible:
//!
//! - [`Aim`]: how far joint 1 turns. `condition` (the paper's use of the symmetry): by
//!   the angle between the target and the conditioned azimuth, assuming every sample
//!   lands on its condition's azimuth. `release`: per candidate, by the angle between
//!   the target and the candidate's own predicted landing azimuth (its planned release
//!   state through FK and the Jacobian, the drag-free flight, and the trials' executed
//!   offset: [`crate::landing_model`]).
//! - [`Selection`]: which candidate is executed. `first` (the paper): the first sample
//!   that passes the safety check. `predicted`: a batch of candidates is drawn in one
//!   integration, ranked by the distance of their predicted landing from the target,
//!   and the best-ranked one that passes the safety check is kept; while the best kept
//!   candidate's prediction is farther than `tolerance_m` from the target, another
//!   batch is drawn (at most `max_batches`), and the best safe candidate of all is
//!   executed. Many candidates of a batch can fail the safety check, so one batch may
//!   hold no safe candidate near the target even when the flow can produce one.
//!   `search`: `predicted`, and when no safe candidate is predicted within the
//!   tolerance, a latent search seeded with the flow's samples and the codes of
//!   planned throws near the target's distance ([`search`]): the flow only knows its
//!   trials' band, the latent space the whole planned range.
//!
//! Nothing here reads the execution backend: the landing model is fitted on the
//! trials' stored parameters and measured landings only.

use dammp_shared::vmp::{Basis, VmpParams};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::collision::CollisionModel;
use crate::config::Setup;
use crate::landing_model::{ballistic, wrap_angle, LandingModel};
use crate::planning::with_tail;
use crate::simulation::ThrowRequest;
use dammp_learn::{LatentPolicy, LearningError};

pub mod search;
pub use search::{LatentBank, SearchConfig};

pub use dammp_shared::vocab::{Aim, Selection};

/// The generator's choices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeneratorConfig {
    pub aim: Aim,
    pub selection: Selection,
    /// Candidates drawn at most (`first`), or drawn and ranked per batch (`predicted`).
    pub candidates: usize,
    /// Batches drawn at most (`predicted`).
    pub max_batches: usize,
    /// A safe candidate predicted this close to the target (m) ends the search
    /// (`predicted`).
    pub tolerance_m: f64,
}

impl Default for GeneratorConfig {
    /// The improved generator: per-candidate aim, predicted-landing selection among
    /// batches of 16 until a safe candidate is predicted within 2 cm (at most 4 batches;
    /// the landing model's own error is about 1 cm, the success radius 7 cm), then the
    /// latent search while none is.
    fn default() -> Self {
        Self {
            aim: Aim::Release,
            selection: Selection::Search,
            candidates: 16,
            max_batches: 4,
            tolerance_m: 0.02,
        }
    }
}

impl GeneratorConfig {
    /// The paper's generator: condition-azimuth turn, first safe sample.
    pub fn paper(candidates: usize) -> Self {
        Self {
            aim: Aim::Condition,
            selection: Selection::First,
            candidates,
            max_batches: 1,
            tolerance_m: 0.0,
        }
    }

    /// Whether the configuration needs a landing model.
    pub fn needs_landing_model(&self) -> bool {
        self.aim == Aim::Release || self.selection != Selection::First
    }
}

/// Why no motion came out.
#[derive(Debug, thiserror::Error)]
pub enum GeneratorError {
    #[error("all {drawn} sampled throws violated the safety check; last: {last}")]
    Unsafe { drawn: usize, last: String },
    #[error("the flow's trials give no landing model: {0}")]
    NoLandingModel(String),
    #[error(transparent)]
    Learning(#[from] LearningError),
}

/// The accepted candidate.
#[derive(Debug, Clone)]
pub struct GeneratedThrow {
    pub request: ThrowRequest,
    /// The executed throw's 193 VMP parameters: the decoded candidate with the joint-1
    /// turn applied ([`VmpParams::turned`]), so they and the landing belong together.
    pub params: Vec<f64>,
    /// Candidates drawn from the flow.
    pub candidates_drawn: usize,
    /// Candidates refused (safety check or undecodable) before the accepted one.
    pub candidates_refused: usize,
    /// The refusals' reasons, in order.
    pub refusals: Vec<String>,
    /// Joint-1 turn applied, rad.
    pub turn_rad: f64,
    /// The landing model's prediction for the executed motion (world x, y), if used.
    pub predicted: Option<[f64; 2]>,
}

/// A loaded policy with its landing model and choices.
pub struct Generator {
    pub policy: LatentPolicy,
    pub landing: Result<LandingModel, String>,
    pub config: GeneratorConfig,
    /// Codes of the autoencoder's planned throws (`search`); `None` leaves the search
    /// to the flow's samples.
    pub bank: Option<LatentBank>,
    pub search: SearchConfig,
}

/// What a latent search found.
struct SearchResult {
    best: Option<(Candidate, ThrowRequest)>,
    drawn: usize,
    refused: usize,
}

struct Candidate {
    params: VmpParams,
    turn_rad: f64,
    predicted: Option<[f64; 2]>,
    score: f64,
}

impl Generator {
    /// A motion for a landing at `target` (world x, y, m).
    pub fn generate(
        &self,
        setup: &Setup,
        collision: &CollisionModel,
        target: [f64; 2],
        rng: &mut ChaCha8Rng,
    ) -> Result<GeneratedThrow, GeneratorError> {
        let landing = if self.config.needs_landing_model() {
            Some(
                self.landing
                    .as_ref()
                    .map_err(|e| GeneratorError::NoLandingModel(e.clone()))?,
            )
        } else {
            None
        };
        let r = target[0].hypot(target[1]);
        let cond = self.policy.condition_at(r);
        let n = self.config.candidates.max(1);
        let mut refusals = Vec::new();
        let mut drawn = 0;
        match self.config.selection {
            Selection::First => {
                for _ in 0..n {
                    let p = self.policy.sample_params(cond, 1, rng)?.remove(0);
                    drawn += 1;
                    match self.candidate(setup, landing, &p, target) {
                        Ok(c) => match self.check(setup, collision, &c, target) {
                            Ok(request) => {
                                return Ok(accepted(c, request, drawn, refusals));
                            }
                            Err(why) => refusals.push(why),
                        },
                        Err(why) => refusals.push(why),
                    }
                }
            }
            Selection::Predicted | Selection::Search => {
                let mut best: Option<(Candidate, ThrowRequest)> = None;
                let mut seeds: Vec<Vec<f64>> = Vec::new();
                for _ in 0..self.config.max_batches.max(1) {
                    let mut ranked = Vec::new();
                    let z = self.policy.sample_latents(cond, n, rng)?;
                    for p in self.policy.decode(&z)? {
                        drawn += 1;
                        match self.candidate(setup, landing, &p, target) {
                            Ok(c) => ranked.push(c),
                            Err(why) => refusals.push(why),
                        }
                    }
                    seeds.extend(z);
                    ranked.sort_by(|a, b| a.score.total_cmp(&b.score));
                    for c in ranked {
                        if best.as_ref().is_some_and(|b| b.0.score <= c.score) {
                            break;
                        }
                        match self.check(setup, collision, &c, target) {
                            Ok(request) => {
                                best = Some((c, request));
                                break;
                            }
                            Err(why) => refusals.push(why),
                        }
                    }
                    if best
                        .as_ref()
                        .is_some_and(|b| b.0.score <= self.config.tolerance_m)
                    {
                        break;
                    }
                }
                let settled = best
                    .as_ref()
                    .is_some_and(|b| b.0.score <= self.config.tolerance_m);
                let mut searched = 0;
                if self.config.selection == Selection::Search && !settled {
                    if let Some(landing) = landing {
                        let found = self.latent_search(
                            setup,
                            collision,
                            landing,
                            target,
                            seeds,
                            best.as_ref().map_or(f64::INFINITY, |b| b.0.score),
                            rng,
                        )?;
                        drawn += found.drawn;
                        searched = found.refused;
                        if let Some(b) = found.best {
                            best = Some(b);
                        }
                    }
                }
                if let Some((c, request)) = best {
                    let mut g = accepted(c, request, drawn, refusals);
                    g.candidates_refused += searched;
                    if searched > 0 {
                        g.refusals
                            .push(format!("latent search: {searched} candidates refused"));
                    }
                    return Ok(g);
                }
                // No safe candidate at all: the error names the flow's last refusal,
                // and its count includes the search's candidates.
            }
        }
        Err(GeneratorError::Unsafe {
            drawn,
            last: refusals.last().cloned().unwrap_or_default(),
        })
    }

    /// The cross-entropy search over raw latents ([`search`]): the first generation
    /// is the flow's samples `seeds` and the bank's codes nearest the target's
    /// distance; it returns the best safe candidate predicted closer than `beat`.
    #[allow(clippy::too_many_arguments)]
    fn latent_search(
        &self,
        setup: &Setup,
        collision: &CollisionModel,
        landing: &LandingModel,
        target: [f64; 2],
        mut seeds: Vec<Vec<f64>>,
        beat: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<SearchResult, GeneratorError> {
        use search::{sample_generation, Fitness};
        let cfg = self.search;
        let r = target[0].hypot(target[1]);
        let floor = match &self.bank {
            Some(bank) if !bank.is_empty() => {
                seeds.extend(bank.nearest(r, cfg.bank_seeds));
                bank.floor(cfg.min_std_fraction)
            }
            _ => self
                .policy
                .z_norm
                .std
                .iter()
                .map(|s| cfg.min_std_fraction * s)
                .collect(),
        };
        let mut out = SearchResult {
            best: None,
            drawn: 0,
            refused: 0,
        };
        let mut best_score = beat;
        let mut pool: Vec<(Vec<f64>, Fitness)> = Vec::new();
        let mut generation = seeds;
        for g in 0..=cfg.generations {
            if g > 0 {
                pool.sort_by(|a, b| a.1.rank(&b.1));
                pool.truncate(cfg.elites.max(1));
                let elites: Vec<Vec<f64>> = pool.iter().map(|p| p.0.clone()).collect();
                generation = sample_generation(&elites, &floor, cfg.population, rng);
            }
            out.drawn += generation.len();
            let params = self.policy.decode(&generation)?;
            let mut scored: Vec<(usize, Option<Candidate>, f64)> = params
                .iter()
                .enumerate()
                .map(
                    |(i, p)| match self.candidate(setup, Some(landing), p, target) {
                        Ok(c) => {
                            let e = c.score;
                            (i, Some(c), e)
                        }
                        Err(_) => (i, None, f64::INFINITY),
                    },
                )
                .collect();
            scored.sort_by(|a, b| a.2.total_cmp(&b.2));
            // Safety is checked in order of predicted error until enough safe
            // candidates are known to choose the elites; the rest cannot rank higher.
            let mut safe_found = 0;
            for (i, c, e) in scored {
                let z = generation[i].clone();
                let Some(c) = c else {
                    out.refused += 1;
                    pool.push((z, Fitness::Unsafe(f64::INFINITY)));
                    continue;
                };
                if safe_found >= cfg.elites {
                    // Not checked: it ranks behind the safe ones found, as it could
                    // not be chosen among the elites anyway.
                    pool.push((z, Fitness::Unsafe(e)));
                    continue;
                }
                match self.check(setup, collision, &c, target) {
                    Ok(request) => {
                        safe_found += 1;
                        pool.push((z, Fitness::Safe(e)));
                        if e < best_score {
                            best_score = e;
                            out.best = Some((c, request));
                        }
                    }
                    Err(_) => {
                        out.refused += 1;
                        pool.push((z, Fitness::Unsafe(e)));
                    }
                }
            }
            if best_score <= self.config.tolerance_m {
                break;
            }
        }
        Ok(out)
    }

    /// Decodes one sample, turns it and predicts its landing.
    fn candidate(
        &self,
        setup: &Setup,
        landing: Option<&LandingModel>,
        p: &[f64],
        target: [f64; 2],
    ) -> Result<Candidate, String> {
        let params = VmpParams::from_slice(p).map_err(|e| format!("decoded parameters: {e}"))?;
        let angle = target[1].atan2(target[0]);
        let prediction = match landing {
            Some(m) => {
                let b = ballistic(setup, &params)
                    .ok_or("the release never comes down through the peg-top plane")?;
                Some(m.predict(&b))
            }
            None => None,
        };
        let turn_rad = match (self.config.aim, prediction) {
            (Aim::Release, Some(pred)) => wrap_angle(angle - pred.azimuth_rad),
            _ => angle - self.policy.landing_azimuth(),
        };
        let predicted = prediction.map(|pred| {
            let phi = pred.azimuth_rad + turn_rad;
            [pred.r_m * phi.cos(), pred.r_m * phi.sin()]
        });
        let score = predicted.map_or(0.0, |xy| dammp_shared::task::landing_error(xy, target));
        Ok(Candidate {
            params,
            turn_rad,
            predicted,
            score,
        })
    }

    /// The candidate's motion (turned, with the settle-and-brake tail) if it passes the
    /// safety check.
    fn check(
        &self,
        setup: &Setup,
        collision: &CollisionModel,
        c: &Candidate,
        target: [f64; 2],
    ) -> Result<ThrowRequest, String> {
        let scene = &setup.scene;
        let mut traj = c.params.evaluate(&Basis::default(), scene.control.rate_hz);
        for q in traj.q.iter_mut() {
            q[0] += c.turn_rad;
        }
        let motion = with_tail(&traj, scene);
        let release = c.params.step_count();
        crate::safety::check_motion(setup, collision, release, &motion)
            .map_err(|v| v.to_string())?;
        Ok(ThrowRequest {
            trajectory: motion,
            release_step: release,
            target,
        })
    }
}

fn accepted(
    c: Candidate,
    request: ThrowRequest,
    drawn: usize,
    refusals: Vec<String>,
) -> GeneratedThrow {
    GeneratedThrow {
        request,
        params: c.params.turned(c.turn_rad).to_vec(),
        candidates_drawn: drawn,
        candidates_refused: refusals.len(),
        refusals,
        turn_rad: c.turn_rad,
        predicted: c.predicted,
    }
}
