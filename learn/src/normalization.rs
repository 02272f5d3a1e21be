//! Per-feature standardisation: x_n = (x - mean) / std, with mean and std taken from
//! the training split and stored with the model (the paper: "all neural network inputs
//! are normalized by subtracting the mean and dividing by the standard deviation").
//!
//! Statistics are accumulated in f64. A feature whose spread is below
//! [`Normalizer::MIN_STD`] (constant in the training data) keeps std 1, so it maps to
//! an exact 0 offset instead of dividing by zero.

use serde::{Deserialize, Serialize};

use super::LearningError;

/// Mean and standard deviation of every feature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Normalizer {
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
}

impl Normalizer {
    /// Spread below which a feature counts as constant.
    pub const MIN_STD: f64 = 1e-9;

    /// Per-feature means with one common scale, the largest feature's standard
    /// deviation: distances keep their proportions (used for landing conditions, whose
    /// sideways spread is a small fraction of the distance spread, so a per-axis scale
    /// would stretch it many times over).
    pub fn fit_isotropic(rows: &[Vec<f64>]) -> Result<Self, LearningError> {
        let mut n = Self::fit(rows)?;
        let s = n.std.iter().copied().fold(0.0, f64::max);
        n.std.iter_mut().for_each(|v| *v = s);
        Ok(n)
    }

    /// Population mean and standard deviation of `rows` (all of one width).
    pub fn fit(rows: &[Vec<f64>]) -> Result<Self, LearningError> {
        let width = rows.first().map(Vec::len).ok_or(LearningError::EmptyData)?;
        if let Some(i) = rows.iter().position(|r| r.len() != width) {
            return Err(LearningError::Width {
                row: i,
                width: rows[i].len(),
                expected: width,
            });
        }
        if let Some(i) = rows.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
            return Err(LearningError::NotFinite { row: i });
        }
        let n = rows.len() as f64;
        let mut mean = vec![0.0; width];
        for r in rows {
            for (m, v) in mean.iter_mut().zip(r) {
                *m += v / n;
            }
        }
        let mut var = vec![0.0; width];
        for r in rows {
            for ((s, v), m) in var.iter_mut().zip(r).zip(&mean) {
                *s += (v - m).powi(2) / n;
            }
        }
        let std = var
            .into_iter()
            .map(|v: f64| {
                if v.sqrt() < Self::MIN_STD {
                    1.0
                } else {
                    v.sqrt()
                }
            })
            .collect();
        Ok(Self { mean, std })
    }

    pub fn width(&self) -> usize {
        self.mean.len()
    }

    fn check(&self, x: &[f64]) -> Result<(), LearningError> {
        if x.len() != self.width() {
            return Err(LearningError::Width {
                row: 0,
                width: x.len(),
                expected: self.width(),
            });
        }
        Ok(())
    }

    /// Standardises one row, as f32 for the networks.
    pub fn normalize(&self, x: &[f64]) -> Result<Vec<f32>, LearningError> {
        self.check(x)?;
        Ok(x.iter()
            .zip(&self.mean)
            .zip(&self.std)
            .map(|((v, m), s)| ((v - m) / s) as f32)
            .collect())
    }

    /// Standardises many rows into one row-major buffer.
    pub fn normalize_rows(&self, rows: &[Vec<f64>]) -> Result<Vec<f32>, LearningError> {
        let mut out = Vec::with_capacity(rows.len() * self.width());
        for r in rows {
            out.extend(self.normalize(r)?);
        }
        Ok(out)
    }

    /// Undoes [`Normalizer::normalize`].
    pub fn denormalize(&self, x: &[f32]) -> Result<Vec<f64>, LearningError> {
        if x.len() != self.width() {
            return Err(LearningError::Width {
                row: 0,
                width: x.len(),
                expected: self.width(),
            });
        }
        Ok(x.iter()
            .zip(&self.mean)
            .zip(&self.std)
            .map(|((v, m), s)| *v as f64 * s + m)
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standardised_rows_have_zero_mean_unit_spread_and_round_trip() {
        // Feature 0: 1, 2, 3, 4 (mean 2.5, population std sqrt(1.25)); feature 1 constant.
        let rows: Vec<Vec<f64>> = (1..=4).map(|i| vec![i as f64, 7.0]).collect();
        let n = Normalizer::fit(&rows).unwrap();
        assert!((n.mean[0] - 2.5).abs() < 1e-12);
        assert!((n.std[0] - 1.25f64.sqrt()).abs() < 1e-12);
        assert_eq!(n.std[1], 1.0);
        let z = n.normalize_rows(&rows).unwrap();
        let f0: Vec<f64> = z.chunks(2).map(|r| r[0] as f64).collect();
        let mean: f64 = f0.iter().sum::<f64>() / 4.0;
        let var: f64 = f0.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 4.0;
        assert!(mean.abs() < 1e-6 && (var - 1.0).abs() < 1e-6);
        assert!(z.chunks(2).all(|r| r[1] == 0.0));
        let back = n.denormalize(&z[2..4]).unwrap();
        assert!((back[0] - 2.0).abs() < 1e-6 && (back[1] - 7.0).abs() < 1e-12);
    }

    #[test]
    fn bad_rows_are_refused() {
        assert!(matches!(
            Normalizer::fit(&[]),
            Err(LearningError::EmptyData)
        ));
        let ragged = vec![vec![1.0, 2.0], vec![1.0]];
        assert!(matches!(
            Normalizer::fit(&ragged),
            Err(LearningError::Width { row: 1, .. })
        ));
        let nan = vec![vec![1.0], vec![f64::NAN]];
        assert!(matches!(
            Normalizer::fit(&nan),
            Err(LearningError::NotFinite { row: 1 })
        ));
        let n = Normalizer::fit(&[vec![1.0, 2.0]]).unwrap();
        assert!(n.normalize(&[1.0]).is_err());
    }
}
