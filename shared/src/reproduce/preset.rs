//! The scales of a reproduction: every size, seed and name a preset uses. Names carry
//! the preset as a prefix, so a quick and a paper run share one data directory.

use serde::{Deserialize, Serialize};

use crate::vocab::Preset;

/// An autoencoder of Table II / III: trained on the first `rows` throws of the
/// preset's dataset, with the given capacity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AeSpec {
    pub rows: usize,
    pub hidden: Vec<usize>,
    pub latent_dim: usize,
}

/// Everything one preset runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ReproducePreset {
    /// `quick` or `paper`: the prefix of every name the preset makes.
    pub name: String,
    /// Dataset planned with `dataset_seed` (targets in 1.0-2.5 m); smaller training sets
    /// are its first rows (every throw has its own random stream, so the first N
    /// throws of a larger dataset are the N-throw dataset).
    pub dataset_seed: u64,
    /// Held-out throws planned with another seed.
    pub heldout_n: usize,
    pub heldout_seed: u64,
    /// Table II sizes (and capacities); the last drives nothing else.
    pub table2: Vec<AeSpec>,
    /// Table III sizes (a subset of Table II's rows, trained once more on waypoints).
    pub table3_rows: Vec<usize>,
    /// The autoencoder whose latent space DA-MMP uses in Table I and the ablation.
    pub policy_rows: usize,
    /// Training schedules.
    pub ae_schedule: Preset,
    pub flow_schedule: Preset,
    /// Flow epochs, when the schedule's budget is overridden.
    pub flow_epochs: Option<usize>,
    /// Executed trials per backend for the flow (targets in 1.5-2.0 m).
    pub collect_n: usize,
    pub collect_seed: u64,
    pub model_seed: u64,
    /// Table I: targets per seed and the seeds.
    pub targets: usize,
    pub seeds: Vec<u64>,
    /// Table I once more on each of these sets of seeds, reported set by set, so that
    /// its claims are checked on more than one draw of targets (none: `seeds` only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seed_sets: Vec<Vec<u64>>,
    /// DA-MMP candidates per target at most.
    pub max_samples: usize,
    /// Landing scatter: motion-planning throws to r = 1.8 m per backend.
    pub scatter_throws: usize,
    /// Generalization: DA-MMP throws to r = 1.2 m, per seed.
    pub generalization_targets: usize,
    /// Ablation: unconditional samples per flow.
    pub ablation_samples: usize,
    /// Autoencoders of Tables II / III on more throws than this are left out.
    pub max_train_rows: Option<usize>,
    /// Sample-efficiency study: trial counts, seeds, DA-MMP targets per band and seed.
    pub efficiency_sizes: Vec<usize>,
    pub efficiency_seeds: Vec<u64>,
    pub efficiency_targets: usize,
    /// Learning from throws: DA-MMP throws the model learns from.
    pub adaptation_throws: usize,
}

impl ReproducePreset {
    /// The paper's sizes: 90 / 900 / 9000 / 90 000 throws, 100 held out, 60 trials per
    /// backend, 3 seeds x 10 targets, 100 samples. Capacity is scaled down for the two
    /// small sets (the paper's network has far more weights than 90 throws have
    /// numbers). Schedules: the paper's for both networks: the autoencoder Adam 1e-4,
    /// weight decay 1e-5, batch 256, up to 30 000 epochs with early stopping (patience
    /// 300, the paper gives none); the flow 20 000 epochs. DA-MMP runs on the 90 000-throw
    /// autoencoder.
    pub fn paper() -> Self {
        let big = |rows| AeSpec {
            rows,
            hidden: vec![256, 512, 256],
            latent_dim: 64,
        };
        Self {
            name: "paper".into(),
            dataset_seed: 1,
            heldout_n: 100,
            heldout_seed: 1001,
            table2: vec![
                AeSpec {
                    rows: 90,
                    hidden: vec![64, 128, 64],
                    latent_dim: 16,
                },
                AeSpec {
                    rows: 900,
                    hidden: vec![128, 256, 128],
                    latent_dim: 32,
                },
                big(9000),
                big(90_000),
            ],
            table3_rows: vec![900, 9000, 90_000],
            policy_rows: 90_000,
            ae_schedule: Preset::Paper,
            flow_schedule: Preset::Paper,
            flow_epochs: None,
            collect_n: 60,
            collect_seed: 2,
            model_seed: 1,
            targets: 10,
            seeds: vec![1, 2, 3],
            seed_sets: vec![vec![1, 2, 3], vec![4, 5, 6], vec![7, 8, 9]],
            max_samples: 16,
            scatter_throws: 10,
            generalization_targets: 10,
            ablation_samples: 100,
            max_train_rows: None,
            efficiency_sizes: vec![10, 20, 30, 60, 120],
            efficiency_seeds: vec![1, 2, 3],
            efficiency_targets: 10,
            adaptation_throws: 20,
        }
    }

    /// Small sizes that run end to end in a few minutes (the test's scale).
    pub fn quick() -> Self {
        Self {
            name: "quick".into(),
            dataset_seed: 1,
            heldout_n: 20,
            heldout_seed: 1001,
            table2: vec![
                AeSpec {
                    rows: 40,
                    hidden: vec![32, 64, 32],
                    latent_dim: 8,
                },
                AeSpec {
                    rows: 200,
                    hidden: vec![64, 128, 64],
                    latent_dim: 16,
                },
            ],
            table3_rows: vec![200],
            policy_rows: 200,
            ae_schedule: Preset::Quick,
            flow_schedule: Preset::Quick,
            flow_epochs: Some(600),
            collect_n: 16,
            collect_seed: 2,
            model_seed: 1,
            targets: 3,
            seeds: vec![1],
            seed_sets: vec![vec![1]],
            max_samples: 4,
            scatter_throws: 3,
            generalization_targets: 2,
            ablation_samples: 6,
            max_train_rows: None,
            efficiency_sizes: vec![4, 8],
            efficiency_seeds: vec![1],
            efficiency_targets: 1,
            adaptation_throws: 4,
        }
    }

    pub fn by_name(name: Preset) -> Self {
        match name {
            Preset::Quick => Self::quick(),
            Preset::Paper => Self::paper(),
        }
    }

    /// The dataset all training sets are drawn from.
    pub fn dataset(&self) -> String {
        self.name.clone()
    }

    /// Whether the autoencoder on `rows` throws is within `max_train_rows`.
    pub fn trains(&self, rows: usize) -> bool {
        self.max_train_rows.is_none_or(|m| rows <= m)
    }

    pub fn heldout(&self) -> String {
        format!("{}-heldout", self.name)
    }

    /// The model trained on the first `rows` throws in a layout.
    pub fn ae_model(&self, rows: usize, waypoints: bool) -> String {
        format!(
            "{}-ae{}{}",
            self.name,
            size_label(rows),
            if waypoints { "-wp" } else { "" }
        )
    }

    /// The AE spec for `rows` (Table II's row of that size).
    pub fn ae_spec(&self, rows: usize) -> Option<&AeSpec> {
        self.table2.iter().find(|a| a.rows == rows)
    }

    /// The model (a copy of the policy autoencoder) whose flow is trained on one
    /// backend's trials. `label` is the backend's label: its
    /// name, and for `reality` the config version too (`reality-v2`), so that a
    /// recalibrated stand-in collects, trains and evaluates afresh.
    pub fn policy_model(&self, label: &str) -> String {
        format!("{}-{label}", self.name)
    }

    pub fn trials(&self, label: &str) -> String {
        format!("{}-{label}-trials", self.name)
    }
}

/// 90 -> "90", 900 -> "900", 9000 -> "9k", 90000 -> "90k".
pub fn size_label(rows: usize) -> String {
    if rows >= 1000 && rows.is_multiple_of(1000) {
        format!("{}k", rows / 1000)
    } else {
        rows.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_sizes_are_consistent() {
        for p in [ReproducePreset::quick(), ReproducePreset::paper()] {
            assert!(p.ae_spec(p.policy_rows).is_some(), "{}", p.name);
            for r in &p.table3_rows {
                assert!(p.ae_spec(*r).is_some(), "{} table 3 row {r}", p.name);
            }
            assert_ne!(p.heldout_seed, p.dataset_seed);
            assert!(crate::vocab::is_valid_name(&p.ae_model(90_000, true)));
            assert!(crate::vocab::is_valid_name(&p.trials("reality-v2")));
            // The settings a report records read back as the same preset.
            let text = serde_json::to_string(&p).unwrap();
            assert_eq!(serde_json::from_str::<ReproducePreset>(&text).unwrap(), p);
        }
        assert_eq!(size_label(9000), "9k");
        assert_eq!(size_label(900), "900");
    }
}
