//! The task's vocabulary: one type per concept that the command line, the HTTP API,
//! the jobs and the page all name (execution backend, air drag, throw method, preset),
//! each with its one spelling (serde, `FromStr`, [`Display`](std::fmt::Display)), and the task rules
//! and defaults every caller shares (the throwable range, the planning and evaluation
//! ranges, the name rule of stored things).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A closed set of names: every value, its spelling, and parsing back.
pub trait Vocabulary: Copy + Eq + fmt::Debug + Sized + 'static {
    /// What the set names, for error messages ("backend", "method").
    const CONCEPT: &'static str;
    /// Every value, in the order lists show them.
    const ALL: &'static [Self];
    /// The one spelling of a value (lower case, as in JSON and on the command line).
    fn name(self) -> &'static str;

    /// Every spelling, in the order of [`Vocabulary::ALL`].
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|v| v.name()).collect()
    }

    /// The value spelled `s`.
    fn from_name(s: &str) -> Result<Self, UnknownName> {
        Self::ALL
            .iter()
            .copied()
            .find(|v| v.name() == s)
            .ok_or_else(|| UnknownName {
                concept: Self::CONCEPT,
                given: s.chars().take(64).collect(),
                expected: Self::names().join(", "),
            })
    }
}

/// A name that is not in its vocabulary.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {concept} {given:?} (expected one of: {expected})")]
pub struct UnknownName {
    pub concept: &'static str,
    pub given: String,
    pub expected: String,
}

macro_rules! vocabulary {
    (
        $(#[$meta:meta])*
        $name:ident, $concept:literal {
            // `tt`, not `literal`: a literal fragment reaches derive macros wrapped in an
            // invisible group, which utoipa's schema derive does not read as a rename.
            $( $(#[$vmeta:meta])* $variant:ident => $spelling:tt ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
        pub enum $name {
            $( $(#[$vmeta])* #[serde(rename = $spelling)] $variant ),+
        }

        impl $name {
            /// Every value, in the order lists show them.
            pub const ALL: &'static [Self] = &[$($name::$variant),+];

            /// The one spelling of the value.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $spelling),+
                }
            }

            /// Every spelling, in the order of `ALL`.
            pub fn names() -> Vec<&'static str> {
                Self::ALL.iter().map(|v| v.name()).collect()
            }
        }

        impl Vocabulary for $name {
            const CONCEPT: &'static str = $concept;
            const ALL: &'static [Self] = $name::ALL;
            fn name(self) -> &'static str {
                $name::name(self)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $name {
            type Err = UnknownName;
            fn from_str(s: &str) -> Result<Self, UnknownName> {
                Self::from_name(s)
            }
        }
    };
}

vocabulary! {
    /// Where a throw is executed.
    Backend, "backend" {
        /// Tracks the planned motion exactly; the ring flies drag-free.
        Kinematic => "kinematic",
        /// The rapier3d simulator of the arm, gripper and ring.
        Sim => "sim",
        /// The stand-in for the real arm: the simulator with hidden gaps.
        Reality => "reality",
    }
}

vocabulary! {
    /// Air drag on the ring's flight: off only inside planning (the stability filter),
    /// on for every executed throw (collected trials and evaluations alike, so the flow
    /// learns the dynamics it is judged on).
    Drag, "drag" {
        Off => "off",
        On => "on",
    }
}

impl Drag {
    /// The setting of every executed throw (collection, evaluation, single throws).
    pub const EXECUTED: Drag = Drag::On;
    /// The setting inside planning (the stability filter's executions).
    pub const PLANNING: Drag = Drag::Off;
}

vocabulary! {
    /// How a throw's motion is found (the rows of the paper's Table I).
    Method, "method" {
        /// One motion-planning throw per target.
        Planning => "planning",
        /// Motion planning with a second planned throw for the same target after a miss.
        Planning2 => "planning2",
        /// Motion planning with a second throw aimed against the first one's error.
        Residual => "residual",
        /// DA-MMP: flow samples conditioned on the target, decoded by the autoencoder.
        Dammp => "dammp",
    }
}

vocabulary! {
    /// How DA-MMP's generator turns joint 1 onto the target.
    Aim, "aim" {
        /// By the angle between the target and the conditioned azimuth (the paper).
        Condition => "condition",
        /// Per candidate, onto its predicted landing azimuth.
        Release => "release",
    }
}

vocabulary! {
    /// Which of the generator's candidates is executed.
    Selection, "selection" {
        /// The first sample that passes the safety check (the paper).
        First => "first",
        /// The safe sample whose predicted landing is closest to the target.
        Predicted => "predicted",
        /// `predicted`, then a latent search from the flow's samples and planned throws'
        /// codes while no safe candidate is predicted within the tolerance.
        Search => "search",
    }
}

vocabulary! {
    /// How a throw's landing point was found on the ring's flight path.
    LandingKind, "landing kind" {
        /// The centre crossed the peg-top plane going down (the paper's measure).
        PegPlane => "peg_plane",
        /// It never did; the first point touching the floor.
        Floor => "floor",
        /// Neither: the last simulated point (e.g. the ring came to rest on the table).
        LastPoint => "last_point",
    }
}

vocabulary! {
    /// Scale of a training run or a reproduction.
    Preset, "preset" {
        /// Small budgets so the whole pipeline runs in minutes.
        Quick => "quick",
        /// The paper's sizes and budgets (section IV-A).
        Paper => "paper",
    }
}

vocabulary! {
    /// A part of `dammp reproduce` (its `--only` list, the reproduce job's `only`), in the
    /// order a reproduction runs them: the autoencoder tables first, whose models the
    /// rest use.
    ReproducePart, "reproduce part" {
        /// Table II: reconstruction of the autoencoders by training-set size.
        Table2 => "table2",
        /// Table III: the smoothness ablation (VMP vs waypoints).
        Table3 => "table3",
        /// Table I: success rates of DA-MMP and the motion-planning baselines.
        Table1 => "table1",
        /// The raw-parameter flow against the latent flow.
        Ablation => "ablation",
        /// Landings against targets.
        Scatter => "scatter",
        /// Targets outside the trials' band.
        Generalization => "generalization",
        /// Success against the number of trials the flow learned from.
        Efficiency => "efficiency",
        /// Learning from executed throws.
        Adaptation => "adaptation",
    }
}

impl ReproducePart {
    /// Parses a comma-separated list of parts (`--only`, the job's `only`), each part
    /// once in the order given; `None` is every part.
    pub fn parse_list(text: Option<&str>) -> Result<Vec<Self>, String> {
        let Some(text) = text else {
            return Ok(Self::ALL.to_vec());
        };
        let mut parts = Vec::new();
        for key in text.split(',').map(str::trim) {
            let part = key.parse::<Self>().map_err(|e| e.to_string())?;
            if !parts.contains(&part) {
                parts.push(part);
            }
        }
        Ok(parts)
    }
}

vocabulary! {
    /// What a caller of a shared server may do ([`crate::access`]); each role may do
    /// everything the roles before it may.
    Role, "role" {
        /// Reads: datasets, models, trials, jobs, reports.
        Viewer => "viewer",
        /// Throws, executes uploaded trajectories, stores measured landings.
        Operator => "operator",
        /// Starts jobs (plan, train, collect, evaluate, reproduce) and controls its own.
        Researcher => "researcher",
        /// Cancels and resumes anyone's job, deletes stored throws.
        Admin => "admin",
    }
}

// The vocabulary macro derives a fixed set of traits; `Default` is written out. A
// backend, method or drag a record leaves out reads as what a request leaves out gets.
#[allow(clippy::derivable_impls)]
impl Default for Backend {
    fn default() -> Self {
        Backend::Sim
    }
}

#[allow(clippy::derivable_impls)]
impl Default for Method {
    fn default() -> Self {
        Method::Dammp
    }
}

#[allow(clippy::derivable_impls)]
impl Default for Drag {
    fn default() -> Self {
        Drag::EXECUTED
    }
}

#[allow(clippy::derivable_impls)]
impl Default for AuthMode {
    fn default() -> Self {
        AuthMode::None
    }
}

impl Role {
    /// Position in the order viewer < operator < researcher < admin.
    pub fn rank(self) -> usize {
        Role::ALL.iter().position(|r| *r == self).unwrap_or(0)
    }

    /// Whether this role may do what `needed` may.
    pub fn at_least(self, needed: Role) -> bool {
        self.rank() >= needed.rank()
    }
}

vocabulary! {
    /// How a server knows its callers.
    AuthMode, "auth mode" {
        /// No token: every caller may do everything (a loopback workbench for one user).
        None => "none",
        /// One bearer token (`--token`) for every request that changes state; reads are open.
        Token => "token",
        /// A token file of users and roles (`--tokens`): every API request but health,
        /// session and the OpenAPI document names its user.
        Users => "users",
    }
}

impl Method {
    /// Executed attempts per target: two for the methods with a second throw.
    pub fn attempts(self) -> usize {
        match self {
            Method::Dammp | Method::Planning => 1,
            Method::Planning2 | Method::Residual => 2,
        }
    }
}

/// Target distances a throw may ask for (m from the base axis), for every method,
/// every command and every route.
pub const THROW_RANGE_M: (f64, f64) = (0.5, 3.0);
/// Default target range of a planned dataset (the paper's 1.0-2.5 m).
pub const PLAN_RANGE_M: (f64, f64) = (1.0, 2.5);
/// Default target range of collected trials and of evaluations (Table I's 1.5-2.0 m).
pub const EVALUATION_RANGE_M: (f64, f64) = (1.5, 2.0);

/// Checks a target range: finite, `lo <= r_min <= r_max <= hi` of [`THROW_RANGE_M`].
pub fn check_range(r_min: f64, r_max: f64) -> Result<(), String> {
    let (lo, hi) = THROW_RANGE_M;
    if r_min.is_finite() && r_max.is_finite() && lo <= r_min && r_min <= r_max && r_max <= hi {
        Ok(())
    } else {
        Err(format!(
            "r_min and r_max must satisfy {lo} <= r_min <= r_max <= {hi} m (got {r_min}, {r_max})"
        ))
    }
}

/// Longest name of a dataset, model, trial set or flow.
pub const MAX_NAME_LEN: usize = 64;

/// The name rule of everything stored under a name (datasets, models, trial sets):
/// 1 to 64 characters of ASCII letters, digits, `_`, `.` and `-`, not starting with `.`.
pub fn is_valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= MAX_NAME_LEN
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c))
}

/// [`is_valid_name`] as a result with the rule in the message.
pub fn check_name(what: &str, name: &str) -> Result<(), String> {
    if is_valid_name(name) {
        Ok(())
    } else {
        Err(format!(
            "{what} name must be 1-{MAX_NAME_LEN} characters of letters, digits, '_', '.' or '-', not starting with '.' (got {:?})",
            name.chars().take(80).collect::<String>()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trips<T>()
    where
        T: Vocabulary + FromStr<Err = UnknownName> + Serialize + fmt::Display,
        for<'de> T: Deserialize<'de>,
    {
        for &v in T::ALL {
            assert_eq!(v.name().parse::<T>().unwrap(), v);
            assert_eq!(v.to_string(), v.name());
            let json = serde_json::to_string(&v).unwrap();
            assert_eq!(json, format!("\"{}\"", v.name()));
            assert_eq!(serde_json::from_str::<T>(&json).unwrap(), v);
        }
        let e = "nonsense".parse::<T>().unwrap_err();
        assert!(e.to_string().contains(T::CONCEPT), "{e}");
        assert!(e.to_string().contains(T::ALL[0].name()), "{e}");
    }

    #[test]
    fn every_vocabulary_round_trips_its_names() {
        round_trips::<Backend>();
        round_trips::<Drag>();
        round_trips::<Method>();
        round_trips::<Preset>();
        round_trips::<Aim>();
        round_trips::<Selection>();
        round_trips::<LandingKind>();
    }

    #[test]
    fn ranges_and_names_follow_their_rules() {
        assert!(check_range(PLAN_RANGE_M.0, PLAN_RANGE_M.1).is_ok());
        assert!(check_range(EVALUATION_RANGE_M.0, EVALUATION_RANGE_M.1).is_ok());
        assert!(check_range(2.5, 1.0).is_err());
        assert!(check_range(0.4, 1.0).is_err());
        assert!(check_range(1.0, f64::NAN).is_err());
        assert!(is_valid_name("quick-sim.v1_2") && !is_valid_name(".hidden"));
        assert!(!is_valid_name(&"a".repeat(65)) && is_valid_name(&"a".repeat(64)));
        assert!(check_name("dataset", "a b")
            .unwrap_err()
            .contains("dataset name"));
    }
}
