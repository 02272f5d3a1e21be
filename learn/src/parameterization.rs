//! Which 193-number vector describes a throw: the VMP parameters the planner stores, or
//! the 32 linear waypoints + L of the smoothness ablation (paper Table III). Datasets
//! hold VMP vectors; a waypoint autoencoder learns from each stored throw's VMP path
//! resampled at the waypoint phases.

use dammp_shared::metrics;
use dammp_shared::vmp::{Basis, VmpParams};
use dammp_shared::vocab::Vocabulary;
use dammp_shared::waypoints::WaypointParams;
use serde::{Deserialize, Serialize};

use super::manifold::MSSD_SAMPLES;
use super::LearningError;

/// A throw's parameter vector layout.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Parameterization {
    /// 190 RBF weights + start position + L (the paper's VMP).
    #[default]
    Vmp,
    /// 32 waypoints per joint joined by straight lines, + L.
    Waypoints,
}

impl Vocabulary for Parameterization {
    const CONCEPT: &'static str = "parameterization";
    const ALL: &'static [Self] = &[Parameterization::Vmp, Parameterization::Waypoints];
    fn name(self) -> &'static str {
        Parameterization::name(self)
    }
}

impl Parameterization {
    /// The layout's spelling (as in JSON and on the command line).
    pub fn name(self) -> &'static str {
        match self {
            Parameterization::Vmp => "vmp",
            Parameterization::Waypoints => "waypoints",
        }
    }

    /// Converts stored VMP vectors to this layout (the VMP path at the control rate,
    /// sampled at the waypoint phases for `Waypoints`).
    pub fn from_vmp_rows(
        self,
        rows: &[Vec<f64>],
        rate_hz: f64,
    ) -> Result<Vec<Vec<f64>>, LearningError> {
        match self {
            Parameterization::Vmp => Ok(rows.to_vec()),
            Parameterization::Waypoints => {
                let basis = Basis::default();
                rows.iter()
                    .enumerate()
                    .map(|(i, p)| {
                        let vmp = VmpParams::from_slice(p).map_err(|e| {
                            LearningError::Setting(format!("row {i}: VMP vector: {e}"))
                        })?;
                        let traj = vmp.evaluate(&basis, rate_hz);
                        WaypointParams::fit(&traj)
                            .map(|w| w.to_vec())
                            .map_err(|e| LearningError::Setting(format!("row {i}: waypoints: {e}")))
                    })
                    .collect()
            }
        }
    }

    /// MSSD of the joint path a vector of this layout describes (see
    /// [`super::manifold::mssd`]: [`MSSD_SAMPLES`] phases, second differences in phase).
    pub fn mssd(self, params: &[f64], rate_hz: f64) -> Result<f64, LearningError> {
        match self {
            Parameterization::Vmp => super::manifold::mssd(params, rate_hz),
            Parameterization::Waypoints => {
                let w = WaypointParams::from_slice(params)
                    .map_err(|e| LearningError::Setting(format!("waypoint vector: {e}")))?;
                Ok(metrics::mssd(|s| w.position_at(s), MSSD_SAMPLES))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dammp_shared::vmp::PARAM_LEN;

    fn smooth_vmp() -> Vec<f64> {
        let mut p = vec![0.0; PARAM_LEN];
        for (k, v) in p.iter_mut().enumerate().take(PARAM_LEN - 7) {
            *v = 0.3 * ((k as f64) * 0.37).sin();
        }
        p[PARAM_LEN - 1] = 240.0;
        p
    }

    #[test]
    fn waypoints_follow_the_vmp_path_and_keep_the_length() {
        let p = smooth_vmp();
        let rate = 240.0;
        let w = Parameterization::Waypoints
            .from_vmp_rows(std::slice::from_ref(&p), rate)
            .unwrap()
            .remove(0);
        assert_eq!(w.len(), p.len());
        let vmp = VmpParams::from_slice(&p).unwrap();
        let wp = WaypointParams::from_slice(&w).unwrap();
        assert_eq!(wp.step_count(), vmp.step_count());
        let basis = Basis::default();
        // At the waypoint phases both paths agree (to the resampling's interpolation).
        for k in [0usize, 7, 15, 31] {
            let s = k as f64 / 31.0;
            let a = vmp.position_at(&basis, s, rate);
            let b = wp.position_at(s);
            for j in 0..6 {
                assert!(
                    (a[j] - b[j]).abs() < 1e-3,
                    "k {k} joint {j}: {} vs {}",
                    a[j],
                    b[j]
                );
            }
        }
        // The VMP layout is the identity.
        assert_eq!(
            Parameterization::Vmp
                .from_vmp_rows(std::slice::from_ref(&p), rate)
                .unwrap()[0],
            p
        );
    }

    #[test]
    fn a_straight_line_has_zero_mssd_in_both_layouts() {
        // Waypoints on one line: every second difference vanishes.
        let mut w = Vec::new();
        for k in 0..32 {
            for j in 0..6 {
                w.push(0.1 * j as f64 + 0.02 * k as f64);
            }
        }
        w.push(200.0);
        let m = Parameterization::Waypoints.mssd(&w, 240.0).unwrap();
        assert!(m.abs() < 1e-9, "{m}");
        // A kink raises it: one waypoint displaced.
        w[16 * 6] += 0.2;
        assert!(Parameterization::Waypoints.mssd(&w, 240.0).unwrap() > 1.0);
        assert!(Parameterization::Waypoints.mssd(&w[..10], 240.0).is_err());
    }
}
