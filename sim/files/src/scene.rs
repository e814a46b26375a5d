//! Scenes (`scenes/*.ron`): which maze, which robot, which algorithm, how
//! many runs, the seed and the time limit. Paths are relative to the scene
//! file. `scenes/default.ron` and the files it names are also built into
//! the binary, so that `mousetwin run` works from anywhere.

use std::path::{Path, PathBuf};

use firmware_core::Strategy;
use serde::{Deserialize, Serialize};

use crate::fault::Faults;
use crate::mazefile::{self, MazeFile};
use crate::robot::{FirmwareParams, Robot};
use crate::ron_file::{self, RonError};

/// A scene file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Maze file (any format `mousetwin maze` reads).
    pub maze: String,
    /// Robot file.
    pub robot: String,
    /// The robot's firmware profile to flash (`thesis` when not given).
    #[serde(default = "thesis")]
    pub profile: String,
    /// Search strategy: dfs, bfs, flood-frl, flood-centripetal or optimal.
    pub algorithm: String,
    /// Most start-to-goal trips of the search run before the fast runs
    /// (a strategy may stop sooner).
    pub search_runs: u8,
    /// Fast runs after the search.
    pub fast_runs: u8,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Competition time limit, s (15 minutes in the IEEE rules).
    pub time_limit_s: f64,
    /// Placement error at the start: offset from the start cell's centre
    /// (mm, along and across the heading) and heading error (degrees).
    #[serde(default)]
    pub start_error: (f64, f64, f64),
    /// Physics steps per second.
    pub physics_hz: f64,
    /// Times the handler may touch the mouse (IEEE rules, thesis §5): after
    /// a crash, a stall, or a stop the firmware makes when it finds itself
    /// lost, the mouse is put back in the start cell and the start key
    /// pressed; the firmware keeps its map, and later runs lose the 10 s
    /// bonus. 0: the first such failure ends the competition.
    #[serde(default)]
    pub touches: u8,
    /// Faults injected on the board's side (none by default).
    #[serde(default)]
    pub faults: Faults,
}

fn thesis() -> String {
    "thesis".into()
}

/// A scene with its maze and robot loaded.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// Where the scene came from.
    pub path: PathBuf,
    /// The scene.
    pub scene: Scene,
    /// The maze.
    pub maze: MazeFile,
    /// The robot.
    pub robot: Robot,
    /// The strategy.
    pub strategy: Strategy,
}

impl Loaded {
    /// The firmware profile the scene flashes (checked at load, by
    /// [`check_profile`]).
    pub fn firmware(&self) -> &FirmwareParams {
        &self.robot.profiles[&self.scene.profile]
    }
}

/// Whether `robot` has the profile `scene` asks for, else what was expected.
pub fn check_profile(scene: &Scene, robot: &Robot) -> Result<(), String> {
    if robot.profiles.contains_key(&scene.profile) {
        return Ok(());
    }
    let names: Vec<&str> = robot.profiles.keys().map(String::as_str).collect();
    Err(format!("one of the robot's profiles: {}", names.join(", ")))
}

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene or robot file.
    #[error(transparent)]
    Ron(#[from] RonError),
    /// The maze file.
    #[error(transparent)]
    Maze(#[from] mazefile::ReadError),
}

/// The built-in default scene's name.
pub const DEFAULT: &str = "scenes/default.ron";
const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.ron");
const DEFAULT_ROBOT: &str = include_str!("../../../scenes/robots/thesis-stepper.ron");
const DEFAULT_MAZE: &str = include_str!("../../../scenes/mazes/twin-2013.txt");

impl Scene {
    /// Parses and checks scene text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<(Scene, Strategy), RonError> {
        let scene: Scene = ron_file::parse(path, text)?;
        let field = |f: &'static str, e: String| RonError::field(path, text, f, e);
        let strategy = Strategy::from_name(&scene.algorithm).ok_or_else(|| {
            let names: Vec<_> = Strategy::ALL.iter().map(|s| s.name()).collect();
            field("algorithm", format!("one of {}", names.join(", ")))
        })?;
        if scene.search_runs == 0 {
            return Err(field("search_runs", "1 or more".into()));
        }
        if !(scene.time_limit_s.is_finite() && scene.time_limit_s > 0.0) {
            return Err(field("time_limit_s", "a positive number of seconds".into()));
        }
        if !(scene.physics_hz >= 200.0 && scene.physics_hz <= 20_000.0) {
            return Err(field("physics_hz", "200 to 20 000 steps per second".into()));
        }
        let (a, b, c) = scene.start_error;
        if !(a.abs() <= 30.0 && b.abs() <= 30.0 && c.abs() <= 20.0) {
            return Err(field(
                "start_error",
                "offsets within ±30 mm and a heading error within ±20°".into(),
            ));
        }
        Ok((scene, strategy))
    }
}

/// Loads a scene file with the maze and robot it names.
pub fn load(path: &Path) -> Result<Loaded, SceneError> {
    let text = ron_file::read_text(path)?;
    let (scene, strategy) = Scene::parse(path, &text)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let robot = Robot::read(&dir.join(&scene.robot))?;
    scene.faults.check(path, &text, &robot)?;
    check_profile(&scene, &robot).map_err(|e| RonError::field(path, &text, "profile", e))?;
    let maze = mazefile::read(&dir.join(&scene.maze))?;
    Ok(Loaded {
        path: path.to_path_buf(),
        scene,
        maze,
        robot,
        strategy,
    })
}

/// The built-in default scene.
pub fn builtin() -> Loaded {
    let path = PathBuf::from(DEFAULT);
    let (scene, strategy) =
        Scene::parse(&path, DEFAULT_SCENE).expect("the built-in scene is checked by a test");
    let robot = Robot::parse(Path::new("scenes/robots/thesis-stepper.ron"), DEFAULT_ROBOT)
        .expect("the built-in robot is checked by a test");
    let format = mazefile::sniff(DEFAULT_MAZE);
    let maze = mazefile::parse(DEFAULT_MAZE, "scenes/mazes/twin-2013.txt", format)
        .expect("the built-in maze is checked by a test");
    Loaded {
        path,
        scene,
        maze,
        robot,
        strategy,
    }
}
