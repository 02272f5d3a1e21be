//! Loading the scene configuration and the robot description from the assets
//! directory, with clear errors.

use std::path::{Path, PathBuf};

use dammp_shared::{Robot, SceneConfig};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// Errors while loading the assets.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path} is not valid TOML for the scene: {message}")]
    Toml { path: PathBuf, message: String },
    #[error("{path}: {source}")]
    Invalid {
        path: PathBuf,
        source: dammp_shared::scene::SceneConfigError,
    },
    #[error("robot description {path}: {source}")]
    Robot {
        path: PathBuf,
        source: dammp_shared::RobotError,
    },
}

/// Scene and robot, loaded and validated together.
#[derive(Debug, Clone)]
pub struct Setup {
    pub assets_dir: PathBuf,
    pub scene: SceneConfig,
    pub robot: Robot,
}

/// The assets directory: `DAMMP_ASSETS` if set, else `./assets` if it holds the scene,
/// else the repository's `assets/` next to this crate.
pub fn default_assets_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("DAMMP_ASSETS") {
        return PathBuf::from(dir);
    }
    let local = PathBuf::from("assets");
    if local.join("config/scene.toml").is_file() {
        return local;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

fn read(path: &Path) -> Result<String, ConfigError> {
    std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses and validates a scene file.
pub fn load_scene(path: &Path) -> Result<SceneConfig, ConfigError> {
    let text = read(path)?;
    let scene: SceneConfig = toml::from_str(&text).map_err(|e| ConfigError::Toml {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    scene.validate().map_err(|source| ConfigError::Invalid {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(scene)
}

/// Builds the robot model the scene describes.
pub fn robot_for_scene(assets_dir: &Path, scene: &SceneConfig) -> Result<Robot, ConfigError> {
    let path = assets_dir.join(&scene.robot.urdf);
    let urdf = read(&path)?;
    let [x, y, z] = scene.robot.base_xyz_m;
    let world_from_base =
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity());
    Robot::from_urdf_str(&urdf, &scene.robot.tcp_link, world_from_base)
        .map_err(|source| ConfigError::Robot { path, source })
}

impl Setup {
    /// Loads `config/scene.toml` and the robot from an assets directory.
    pub fn load(assets_dir: &Path) -> Result<Self, ConfigError> {
        let scene = load_scene(&assets_dir.join("config/scene.toml"))?;
        let robot = robot_for_scene(assets_dir, &scene)?;
        Ok(Self {
            assets_dir: assets_dir.to_path_buf(),
            scene,
            robot,
        })
    }

    /// Loads from [`default_assets_dir`].
    pub fn load_default() -> Result<Self, ConfigError> {
        Self::load(&default_assets_dir())
    }
}
