//! Variable-length via-point movement primitive (VMP) parameterization of a throw
//! (the paper's section III-C, after Zhou et al. 2019).
//!
//! Per joint, over the phase s in [0, 1]:
//!
//! ```text
//! q(s)   = psi(s) + w^T Phi(s)
//! psi(s) = q_r + T q̇_r (s^3 - s^2)            cubic Hermite: psi(0) = psi(1) = q_r,
//!                                               psi'(0) = 0, psi'(1) = T q̇_r
//! Phi_i  = (s (1 - s))^2 kappa_i / sum_j kappa_j,  kappa_i = exp(-(s - c_i)^2 / h)
//! ```
//!
//! The trajectory has L control steps up to release at f_ctrl, so it lasts T = L / f_ctrl
//! seconds and step l sits at s = l / L. The time-to-phase factor is exact:
//! ds/dt = 1 / T, hence dq/ds = T q̇ and q̇ = (dq/ds) / T. The gate has zero value and
//! zero slope at both ends, so the boundary conditions hold exactly whatever w is.
//!
//! # Parameter vector layout (193 numbers)
//!
//! | index       | content                                             |
//! |-------------|-----------------------------------------------------|
//! | 0..180      | w, basis-major: `p[k * 6 + j]` = weight k of joint j |
//! | 180..186    | q(1) = q_release, rad                               |
//! | 186..192    | q̇(1) = q̇_release, rad/s                            |
//! | 192         | L, control steps up to release (real-valued)        |

use nalgebra::{DMatrix, SMatrix};
use serde::{Deserialize, Serialize};

use crate::robot::{JointVector, DOF};
use crate::trajectory::JointTrajectory;

/// Number of basis functions per joint (the paper: K = 30).
pub const K_BASIS: usize = 30;
/// Length of the parameter vector: K * DOF weights, q(1), q̇(1), L.
pub const PARAM_LEN: usize = K_BASIS * DOF + 2 * DOF + 1;
/// Offset of q(1) in the parameter vector.
pub const Q_RELEASE_OFFSET: usize = K_BASIS * DOF;
/// Offset of q̇(1) in the parameter vector.
pub const QD_RELEASE_OFFSET: usize = Q_RELEASE_OFFSET + DOF;
/// Offset of L in the parameter vector.
pub const STEPS_OFFSET: usize = QD_RELEASE_OFFSET + DOF;
/// Shortest trajectory a parameter vector may describe, in control steps.
pub const MIN_STEPS: usize = 2;

/// Errors of the parameterization.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum VmpError {
    #[error("parameter vector has {0} numbers, expected {PARAM_LEN}")]
    WrongLength(usize),
    #[error("parameter vector holds a non-finite number at index {0}")]
    NotFinite(usize),
    #[error(
        "trajectory length L = {0} is out of range (at least {MIN_STEPS} steps, at most 100000)"
    )]
    BadSteps(f64),
    #[error("trajectory to fit needs at least {MIN_STEPS} steps and matching q and q̇ rows")]
    BadInput,
}

/// The gated, normalized Gaussian basis.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    centers: [f64; K_BASIS],
    /// Bandwidth h of kappa_i = exp(-(s - c_i)^2 / h).
    bandwidth: f64,
}

impl Default for Basis {
    /// Centres evenly spaced over [0, 1]; h = 2 (1 / (K - 1))^2, i.e. each Gaussian's
    /// standard deviation equals the centre spacing (the paper leaves h open).
    fn default() -> Self {
        let spacing = 1.0 / (K_BASIS - 1) as f64;
        Self {
            centers: std::array::from_fn(|i| i as f64 * spacing),
            bandwidth: 2.0 * spacing * spacing,
        }
    }
}

impl Basis {
    /// Gated basis values Phi(s) and their phase derivatives Phi'(s).
    pub fn eval(&self, s: f64) -> ([f64; K_BASIS], [f64; K_BASIS]) {
        let mut kappa = [0.0; K_BASIS];
        let mut dkappa = [0.0; K_BASIS];
        let (mut sum, mut dsum) = (0.0, 0.0);
        for i in 0..K_BASIS {
            let d = s - self.centers[i];
            kappa[i] = (-d * d / self.bandwidth).exp();
            dkappa[i] = kappa[i] * (-2.0 * d / self.bandwidth);
            sum += kappa[i];
            dsum += dkappa[i];
        }
        let u = s * (1.0 - s);
        let gate = u * u;
        let dgate = 2.0 * u * (1.0 - 2.0 * s);
        let mut phi = [0.0; K_BASIS];
        let mut dphi = [0.0; K_BASIS];
        for i in 0..K_BASIS {
            let n = kappa[i] / sum;
            let dn = (dkappa[i] * sum - kappa[i] * dsum) / (sum * sum);
            phi[i] = gate * n;
            dphi[i] = dgate * n + gate * dn;
        }
        (phi, dphi)
    }
}

/// A throw in the VMP parameterization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VmpParams {
    /// `weights[k][j]`: weight of basis k for joint j.
    pub weights: Vec<JointVector>,
    pub q_release: JointVector,
    pub qd_release: JointVector,
    /// Control steps up to release (real-valued: a decoder may return a fraction).
    pub steps: f64,
}

impl VmpParams {
    /// The 193-number vector (layout in the module documentation).
    pub fn to_vec(&self) -> Vec<f64> {
        let mut p = Vec::with_capacity(PARAM_LEN);
        for row in &self.weights {
            p.extend_from_slice(row);
        }
        p.extend_from_slice(&self.q_release);
        p.extend_from_slice(&self.qd_release);
        p.push(self.steps);
        p
    }

    /// Reads a 193-number vector, refusing wrong lengths, NaN and absurd L.
    pub fn from_slice(p: &[f64]) -> Result<Self, VmpError> {
        if p.len() != PARAM_LEN {
            return Err(VmpError::WrongLength(p.len()));
        }
        if let Some(i) = p.iter().position(|v| !v.is_finite()) {
            return Err(VmpError::NotFinite(i));
        }
        let steps = p[STEPS_OFFSET];
        if !(MIN_STEPS as f64 - 0.5..=100_000.0).contains(&steps) {
            return Err(VmpError::BadSteps(steps));
        }
        let row = |o: usize| -> JointVector { std::array::from_fn(|j| p[o + j]) };
        Ok(Self {
            weights: (0..K_BASIS).map(|k| row(k * DOF)).collect(),
            q_release: row(Q_RELEASE_OFFSET),
            qd_release: row(QD_RELEASE_OFFSET),
            steps,
        })
    }

    /// The same throw with joint 1 (the base) turned by `angle_rad`: a constant offset
    /// of a joint is an offset of its release position, since q(s) - q_r does not
    /// depend on q_r. The whole throw rotates about the base axis.
    pub fn turned(&self, angle_rad: f64) -> Self {
        let mut p = self.clone();
        p.q_release[0] += angle_rad;
        p
    }

    /// Integer number of control steps used when evaluating.
    pub fn step_count(&self) -> usize {
        (self.steps.round() as usize).max(MIN_STEPS)
    }

    /// Duration up to release, T = L / f_ctrl, seconds.
    pub fn duration_s(&self, rate_hz: f64) -> f64 {
        self.step_count() as f64 / rate_hz
    }

    /// Position and phase derivative dq/ds at phase s for a trajectory of duration T.
    fn at(&self, basis: &Basis, s: f64, duration_s: f64) -> (JointVector, JointVector) {
        let (phi, dphi) = basis.eval(s);
        let mut q = [0.0; DOF];
        let mut dq = [0.0; DOF];
        for j in 0..DOF {
            let slope = duration_s * self.qd_release[j];
            q[j] = self.q_release[j] + slope * (s * s * s - s * s);
            dq[j] = slope * (3.0 * s * s - 2.0 * s);
            for k in 0..K_BASIS {
                q[j] += self.weights[k][j] * phi[k];
                dq[j] += self.weights[k][j] * dphi[k];
            }
        }
        (q, dq)
    }

    /// Joint positions at phase s (for smoothness metrics).
    pub fn position_at(&self, basis: &Basis, s: f64, rate_hz: f64) -> JointVector {
        self.at(basis, s, self.duration_s(rate_hz)).0
    }

    /// q and q̇ at every control step 0..=L.
    pub fn evaluate(&self, basis: &Basis, rate_hz: f64) -> JointTrajectory {
        let steps = self.step_count();
        let duration = steps as f64 / rate_hz;
        let mut traj = JointTrajectory::with_capacity(rate_hz, steps + 1);
        for l in 0..=steps {
            let (q, dq) = self.at(basis, l as f64 / steps as f64, duration);
            traj.push(q, std::array::from_fn(|j| dq[j] / duration));
        }
        traj
    }

    /// Least-squares fit of the weights to a trajectory sampled at every control step
    /// 0..=L (positions in rad, velocities in rad/s), positions and phase velocities
    /// equally weighted. The release state is taken from the last sample.
    pub fn fit(basis: &Basis, traj: &JointTrajectory) -> Result<Self, VmpError> {
        let n = traj.len();
        if n < MIN_STEPS + 1 || traj.qd.len() != n {
            return Err(VmpError::BadInput);
        }
        let steps = n - 1;
        let duration = steps as f64 / traj.rate_hz;
        let q_release = traj.q[steps];
        let qd_release = traj.qd[steps];
        let mut a = DMatrix::<f64>::zeros(2 * n, K_BASIS);
        let mut b = DMatrix::<f64>::zeros(2 * n, DOF);
        for l in 0..n {
            let s = l as f64 / steps as f64;
            let (phi, dphi) = basis.eval(s);
            for k in 0..K_BASIS {
                a[(2 * l, k)] = phi[k];
                a[(2 * l + 1, k)] = dphi[k];
            }
            for j in 0..DOF {
                let slope = duration * qd_release[j];
                let psi = q_release[j] + slope * (s * s * s - s * s);
                let dpsi = slope * (3.0 * s * s - 2.0 * s);
                b[(2 * l, j)] = traj.q[l][j] - psi;
                b[(2 * l + 1, j)] = duration * traj.qd[l][j] - dpsi;
            }
        }
        let w = solve_least_squares(a, b);
        Ok(Self {
            weights: (0..K_BASIS)
                .map(|k| std::array::from_fn(|j| w[(k, j)]))
                .collect(),
            q_release,
            qd_release,
            steps: steps as f64,
        })
    }
}

/// Solves min |A x - B| column by column through the normal equations with a
/// Cholesky factorization (A is tall and well conditioned for the default basis), and
/// falls back to an SVD if the factorization fails.
fn solve_least_squares(a: DMatrix<f64>, b: DMatrix<f64>) -> DMatrix<f64> {
    let ata: SMatrix<f64, K_BASIS, K_BASIS> =
        SMatrix::from_iterator((a.transpose() * &a).iter().copied());
    let atb = a.transpose() * &b;
    if let Some(chol) = ata.cholesky() {
        let mut x = DMatrix::zeros(K_BASIS, b.ncols());
        for c in 0..b.ncols() {
            let col = SMatrix::<f64, K_BASIS, 1>::from_iterator(atb.column(c).iter().copied());
            x.set_column(c, &chol.solve(&col));
        }
        x
    } else {
        a.svd(true, true)
            .solve(&b, 1e-12)
            .expect("SVD with both factors")
    }
}
