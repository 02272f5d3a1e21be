//! The training loop shared by the autoencoder and the flow: seeded mini-batch epochs
//! with [`Adam`], optional early stopping on a held-out loss, checkpoints and resume.
//!
//! Epoch e shuffles the training rows (and draws any noise) from the ChaCha stream
//! (seed, e), so an interrupted run resumed from its last checkpoint computes exactly
//! what the uninterrupted run would have. A checkpoint directory holds:
//! - `weights-a.safetensors` / `weights-b.safetensors`: the variables after a
//!   checkpointed epoch, in two slots used in turn,
//! - `adam-a.safetensors` / `adam-b.safetensors`: the optimizer moments at that point,
//! - `best.safetensors`: the variables at the best held-out loss so far (when there is a
//!   held-out split),
//! - `state.json`: [`TrainState`] (epochs done, optimizer steps, best loss, patience)
//!   and the slot it belongs to.
//!
//! A checkpoint writes the slot that `state.json` does not name, then replaces
//! `state.json` (write and rename). That rename is the commit: a process killed at any
//! moment leaves a `state.json` whose slot is complete, so a resume never pairs the
//! weights of one epoch with the state of another. (Checkpoints without a slot name,
//! written before slots existed, read `weights.safetensors` and `adam.safetensors`.)
//!
//! Each finished epoch is reported to a callback (the CLI writes it to the database and
//! the progress bar), so loss curves are complete even for epochs after the last
//! checkpoint; resuming replays those epochs and overwrites their records.

use std::path::{Path, PathBuf};
use std::time::Instant;

use candle_core::Tensor;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::adam::{Adam, AdamConfig};
use super::fused::pool;
use super::mlp::ParamSet;
use super::LearningError;

/// Loop settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    pub max_epochs: usize,
    pub batch_size: usize,
    pub adam: AdamConfig,
    /// Stop after this many epochs without a better held-out loss (None: never).
    pub patience: Option<usize>,
    /// Write a checkpoint every this many epochs (and at the end).
    pub checkpoint_every: usize,
    /// Seed of the shuffles and the noise (the weights have their own seed).
    pub seed: u64,
    /// Learning-rate reduction when the held-out loss stalls (None: constant rate).
    #[serde(default)]
    pub lr_decay: Option<PlateauDecay>,
    /// With fewer rows than `batch_size`, fill each epoch's single batch to
    /// `batch_size` rows by repeating further shuffles of the rows (each repeat draws
    /// its own noise), instead of stepping on a batch of all rows once.
    #[serde(default)]
    pub fill_batch: bool,
    /// Cosine learning-rate schedule over `max_epochs`, from the initial rate down to
    /// this fraction of it (None: no schedule).
    #[serde(default)]
    pub cosine_final_fraction: Option<f64>,
}

/// Multiplies the learning rate by `factor` after `patience` epochs without a better
/// held-out loss, down to `min_lr` (PyTorch's `ReduceLROnPlateau` in "min" mode with a
/// zero threshold). The stall counter restarts after every reduction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlateauDecay {
    pub factor: f64,
    pub patience: usize,
    pub min_lr: f64,
}

/// One finished epoch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// 1-based.
    pub epoch: usize,
    /// Mean of the batch losses.
    pub train_loss: f64,
    pub val_loss: Option<f64>,
    pub seconds: f64,
    /// Learning rate of the epoch.
    pub lr: f64,
}

/// What `state.json` holds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TrainState {
    pub epochs_done: usize,
    pub steps: u64,
    pub best_val: Option<f64>,
    pub best_epoch: usize,
    pub epochs_since_best: usize,
    pub stopped_early: bool,
    /// Learning rate in use (None: the configured initial rate).
    #[serde(default)]
    pub lr: Option<f64>,
    /// Epochs without a better held-out loss since the last rate reduction.
    #[serde(default)]
    pub epochs_since_decay: usize,
    /// The slot (`a` or `b`) holding this state's weights and moments (None: the
    /// unslotted files of older checkpoints).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slot: Option<String>,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainOutcome {
    pub state: TrainState,
    /// Epochs this call ran (0 when the checkpoint was already finished).
    pub epochs_run: usize,
    pub resumed_from_epoch: usize,
    pub seconds: f64,
}

/// A model and its data, as the loop sees them.
pub trait Objective: Sync {
    fn params(&self) -> &ParamSet;
    /// Number of training rows.
    fn rows(&self) -> usize;
    /// Loss of the rows `batch` (a graph on the variables), drawing any noise from `rng`.
    fn batch_loss(&self, batch: &[usize], rng: &mut ChaCha8Rng) -> Result<Tensor, LearningError>;
    /// Held-out loss with the current variables, if there is a held-out split.
    fn validation_loss(&self) -> Result<Option<f64>, LearningError>;
    /// The loss of the rows `batch` and its gradient by the fused kernels
    /// ([`super::fused`]): one buffer per variable, in `params().vars()` order, drawing
    /// the same random numbers from `rng` as [`Objective::batch_loss`]. None where the
    /// objective has no fused path (the loop then differentiates `batch_loss`).
    fn fused_batch(
        &self,
        _batch: &[usize],
        _rng: &mut ChaCha8Rng,
        _grads: &mut Vec<Vec<f32>>,
    ) -> Option<Result<f64, LearningError>> {
        None
    }
}

/// One optimizer step on the rows `batch`: the fused gradients where the objective has
/// them, else candle's autograd of its loss graph. Returns the batch loss.
pub fn optimizer_step(
    objective: &dyn Objective,
    adam: &mut Adam,
    batch: &[usize],
    rng: &mut ChaCha8Rng,
    grads: &mut Vec<Vec<f32>>,
) -> Result<f64, LearningError> {
    if let Some(loss) = objective.fused_batch(batch, rng, grads) {
        let loss = loss?;
        adam.step_flat(objective.params(), grads)?;
        return Ok(loss);
    }
    let loss = objective.batch_loss(batch, rng)?;
    adam.step(objective.params(), &loss.backward()?)?;
    Ok(loss.to_dtype(candle_core::DType::F64)?.to_scalar::<f64>()?)
}

/// Files of a checkpoint directory.
#[derive(Debug, Clone)]
pub struct CheckpointDir(pub PathBuf);

impl CheckpointDir {
    pub fn best(&self) -> PathBuf {
        self.0.join("best.safetensors")
    }
    fn slot_file(&self, what: &str, slot: Option<&str>) -> PathBuf {
        match slot {
            Some(slot) => self.0.join(format!("{what}-{slot}.safetensors")),
            None => self.0.join(format!("{what}.safetensors")),
        }
    }
    fn state(&self) -> PathBuf {
        self.0.join("state.json")
    }

    /// The saved state, if a checkpoint exists.
    pub fn load_state(&self) -> Result<Option<TrainState>, LearningError> {
        let path = self.state();
        if !path.is_file() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path).map_err(|e| io(&path, e))?;
        let state: TrainState =
            serde_json::from_str(&text).map_err(|e| LearningError::Checkpoint {
                path: path.clone(),
                reason: e.to_string(),
            })?;
        match state.slot.as_deref() {
            None | Some("a") | Some("b") => Ok(Some(state)),
            Some(other) => Err(LearningError::Checkpoint {
                path,
                reason: format!("unknown slot `{other}`"),
            }),
        }
    }

    /// Loads the variables and moments `state` names.
    fn restore(
        &self,
        params: &ParamSet,
        adam: &mut Adam,
        state: &TrainState,
    ) -> Result<(), LearningError> {
        let slot = state.slot.as_deref();
        params.load(&self.slot_file("weights", slot))?;
        adam.load(params, &self.slot_file("adam", slot), state.steps)
    }

    /// Writes a checkpoint into the slot `state` does not name yet and commits it by
    /// replacing `state.json`; `state.slot` names the new slot afterwards.
    fn save(
        &self,
        params: &ParamSet,
        adam: &Adam,
        state: &mut TrainState,
    ) -> Result<(), LearningError> {
        let slot = if state.slot.as_deref() == Some("a") {
            "b"
        } else {
            "a"
        };
        params.save(&self.slot_file("weights", Some(slot)))?;
        adam.save(params, &self.slot_file("adam", Some(slot)))?;
        let mut committed = state.clone();
        committed.slot = Some(slot.to_string());
        let path = self.state();
        let tmp = path.with_extension("json.tmp");
        let text = serde_json::to_string_pretty(&committed).expect("plain data");
        std::fs::write(&tmp, text).map_err(|e| io(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| io(&path, e))?;
        state.slot = committed.slot;
        Ok(())
    }
}

fn io(path: &Path, e: std::io::Error) -> LearningError {
    LearningError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// The random stream of epoch `epoch` (1-based) of a run with `seed`.
pub fn epoch_rng(seed: u64, epoch: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(epoch as u64);
    rng
}

/// Trains `objective` from the checkpoint in `dir` (or from scratch) until
/// `config.max_epochs`, early stopping, or `stop_after` epochs of this call. At the end
/// the variables hold the best held-out weights when there is a held-out split.
pub fn train(
    objective: &dyn Objective,
    config: &TrainConfig,
    dir: &CheckpointDir,
    stop_after: Option<usize>,
    on_epoch: &mut dyn FnMut(&EpochRecord, &TrainState) -> Result<(), LearningError>,
) -> Result<TrainOutcome, LearningError> {
    validate(config, objective.rows())?;
    std::fs::create_dir_all(&dir.0).map_err(|e| io(&dir.0, e))?;
    let params = objective.params();
    let mut adam = Adam::new(params, config.adam)?;
    let mut state = dir.load_state()?.unwrap_or_default();
    if state.epochs_done > 0 {
        dir.restore(params, &mut adam, &state)?;
    }
    if let Some(lr) = state.lr {
        adam.config.lr = lr;
    }
    let resumed_from_epoch = state.epochs_done;
    let start = Instant::now();
    // The starting point is a candidate too: a model started at a good fit (the
    // autoencoder's linear path at the principal axes) keeps it unless training
    // betters it on the held-out rows.
    if state.epochs_done == 0 && state.best_val.is_none() {
        if let Some(val) = objective.validation_loss()? {
            state.best_val = Some(val);
            state.best_epoch = 0;
            params.save(&dir.best())?;
        }
    }
    let mut epochs_run = 0;
    let finished = |s: &TrainState| s.stopped_early || s.epochs_done >= config.max_epochs;
    while !finished(&state) && stop_after.is_none_or(|n| epochs_run < n) {
        let record = run_epoch(objective, config, &mut adam, state.epochs_done + 1)?;
        state.epochs_done = record.epoch;
        state.steps = adam.step;
        epochs_run += 1;
        if let Some(val) = record.val_loss {
            if state.best_val.is_none_or(|b| val < b) {
                state.best_val = Some(val);
                state.best_epoch = record.epoch;
                state.epochs_since_best = 0;
                state.epochs_since_decay = 0;
                params.save(&dir.best())?;
            } else {
                state.epochs_since_best += 1;
                state.epochs_since_decay += 1;
            }
            if let Some(decay) = config.lr_decay {
                if state.epochs_since_decay >= decay.patience && adam.config.lr > decay.min_lr {
                    adam.config.lr = (adam.config.lr * decay.factor).max(decay.min_lr);
                    state.epochs_since_decay = 0;
                }
            }
            state.lr = Some(adam.config.lr);
            if config
                .patience
                .is_some_and(|p| state.epochs_since_best >= p)
            {
                state.stopped_early = true;
            }
        }
        on_epoch(&record, &state)?;
        let last = finished(&state) || stop_after.is_some_and(|n| epochs_run >= n);
        if last || record.epoch % config.checkpoint_every == 0 {
            dir.save(params, &adam, &mut state)?;
        }
    }
    if state.best_val.is_some() && finished(&state) {
        params.load(&dir.best())?;
    }
    Ok(TrainOutcome {
        state,
        epochs_run,
        resumed_from_epoch,
        seconds: start.elapsed().as_secs_f64(),
    })
}

fn validate(config: &TrainConfig, rows: usize) -> Result<(), LearningError> {
    if rows == 0 {
        return Err(LearningError::EmptyData);
    }
    if config.batch_size == 0 || config.checkpoint_every == 0 || config.max_epochs == 0 {
        return Err(LearningError::Setting(
            "batch size, checkpoint interval and epochs must be positive".into(),
        ));
    }
    if let Some(f) = config.cosine_final_fraction {
        if !(f.is_finite() && (0.0..=1.0).contains(&f)) || config.lr_decay.is_some() {
            return Err(LearningError::Setting(format!(
                "cosine final fraction {f} must be in [0, 1] and excludes plateau decay"
            )));
        }
    }
    if let Some(d) = config.lr_decay {
        if !(d.factor > 0.0 && d.factor < 1.0 && d.patience > 0 && d.min_lr >= 0.0) {
            return Err(LearningError::Setting(format!(
                "rate decay factor {} must be in (0, 1), patience {} positive, minimum {} >= 0",
                d.factor, d.patience, d.min_lr
            )));
        }
    }
    let a = config.adam;
    if !(a.lr > 0.0 && a.lr.is_finite() && a.weight_decay >= 0.0 && a.weight_decay.is_finite()) {
        return Err(LearningError::Setting(format!(
            "learning rate {} / weight decay {} out of range",
            a.lr, a.weight_decay
        )));
    }
    Ok(())
}

/// The cosine schedule's rate at `epoch` (1-based) of `max_epochs`: `lr0` at the first
/// epoch, `lr0 * final_fraction` at the last.
pub fn cosine_lr(lr0: f64, final_fraction: f64, epoch: usize, max_epochs: usize) -> f64 {
    let progress = if max_epochs > 1 {
        (epoch.saturating_sub(1)) as f64 / (max_epochs - 1) as f64
    } else {
        1.0
    };
    let floor = lr0 * final_fraction;
    floor + 0.5 * (lr0 - floor) * (1.0 + (std::f64::consts::PI * progress.min(1.0)).cos())
}

fn run_epoch(
    objective: &dyn Objective,
    config: &TrainConfig,
    adam: &mut Adam,
    epoch: usize,
) -> Result<EpochRecord, LearningError> {
    let t0 = Instant::now();
    let mut rng = epoch_rng(config.seed, epoch);
    let rows = objective.rows();
    let mut order: Vec<usize> = (0..rows).collect();
    order.shuffle(&mut rng);
    if config.fill_batch && rows < config.batch_size {
        while order.len() < config.batch_size {
            let mut more: Vec<usize> = (0..rows).collect();
            more.shuffle(&mut rng);
            order.extend(more);
        }
        order.truncate(config.batch_size);
    }
    if let Some(f) = config.cosine_final_fraction {
        adam.config.lr = cosine_lr(config.adam.lr, f, epoch, config.max_epochs);
    }
    // The whole epoch runs on the learning pool, so the kernels inside split their work
    // without a hand-off from this thread each time.
    let (sum, batches) = pool::install(|| -> Result<(f64, usize), LearningError> {
        let mut grads = Vec::new();
        let (mut sum, mut batches) = (0.0, 0usize);
        for batch in order.chunks(config.batch_size) {
            sum += optimizer_step(objective, adam, batch, &mut rng, &mut grads)?;
            batches += 1;
        }
        Ok((sum, batches))
    })?;
    let train_loss = sum / batches as f64;
    let lr = adam.config.lr;
    if !train_loss.is_finite() {
        return Err(LearningError::Diverged { epoch });
    }
    Ok(EpochRecord {
        epoch,
        train_loss,
        val_loss: objective.validation_loss()?,
        seconds: t0.elapsed().as_secs_f64(),
        lr,
    })
}

#[cfg(test)]
mod tests {
    use super::cosine_lr;

    #[test]
    fn the_cosine_schedule_runs_from_the_initial_rate_to_its_floor() {
        // lr(e) = f lr0 + (1 - f) lr0 (1 + cos(pi (e - 1) / (E - 1))) / 2.
        assert!((cosine_lr(1e-3, 0.01, 1, 101) - 1e-3).abs() < 1e-15);
        assert!((cosine_lr(1e-3, 0.01, 101, 101) - 1e-5).abs() < 1e-15);
        let mid = 1e-5 + 0.5 * (1e-3 - 1e-5);
        assert!((cosine_lr(1e-3, 0.01, 51, 101) - mid).abs() < 1e-15);
        // Past the budget (a resumed run with more epochs) it stays at the floor.
        assert!((cosine_lr(1e-3, 0.01, 300, 101) - 1e-5).abs() < 1e-15);
    }
}
