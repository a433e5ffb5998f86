//! The controllers a run or a benchmark can choose by name: the paper's navigator, the robust
//! navigator and the classical baselines, all driving the same robot through the same
//! [`Driver`] interface with the same sensors. Adding one is a file (its driver) and a line in
//! [`REGISTRY`].

use std::path::PathBuf;

use serde::de::DeserializeOwned;

use crate::baselines::{apf::Apf, bug2::Bug2, dwa::Dwa, vfh::Vfh};
use crate::fuzzy::Controller;
use crate::nav::{Navigator, NavigatorConfig, RobustConfig, RobustNavigator};
use crate::robot::Driver;
use crate::ron_file::{self, FileError};

/// What a controller is built from: the fuzzy controller and the paper navigator's settings
/// (for the neurofuzzy ones), and a RON file of the chosen controller's own settings.
#[derive(Clone, Debug)]
pub struct Choice {
    /// The controller's name in [`REGISTRY`].
    pub name: String,
    /// The neurofuzzy controller (parameters and rules).
    pub fuzzy: Controller,
    /// The paper navigator's settings (memory, wheel model).
    pub paper: NavigatorConfig,
    /// The robust navigator's strategies to switch off.
    pub without: Vec<String>,
    /// A RON file with the controller's settings (its defaults otherwise).
    pub config_file: Option<PathBuf>,
}

impl Choice {
    /// The paper's navigator with its defaults.
    pub fn paper() -> Self {
        Choice::named("paper")
    }

    /// A controller with the default fuzzy controller and settings.
    pub fn named(name: &str) -> Self {
        Choice {
            name: name.to_string(),
            fuzzy: Controller::default(),
            paper: NavigatorConfig::default(),
            without: Vec::new(),
            config_file: None,
        }
    }

    /// The controller's settings: from its file, or its defaults.
    pub fn settings<T: DeserializeOwned + Default>(&self) -> Result<T, ControllerError> {
        match &self.config_file {
            Some(path) => Ok(ron_file::load(path)?),
            None => Ok(T::default()),
        }
    }
}

/// Why a controller cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum ControllerError {
    /// No controller of that name.
    #[error("no controller `{0}` (there are: {names})", names = names().collect::<Vec<_>>().join(", "))]
    Unknown(String),
    /// The settings file is unreadable or wrong.
    #[error(transparent)]
    File(#[from] FileError),
    /// A strategy to switch off that the robust navigator does not have.
    #[error("the robust navigator has no strategy `{0}` (it has: {list})", list = RobustConfig::STRATEGIES.join(", "))]
    UnknownStrategy(String),
    /// The robust navigator's strategies do not fit together.
    #[error(transparent)]
    Robust(#[from] crate::nav::robust::ConfigError),
    /// Options that apply to another controller.
    #[error("{0}")]
    Misplaced(String),
    /// One robot's controller (of a world with several) cannot be built.
    #[error("robot `{name}`: {source}")]
    Robot {
        /// The robot's name.
        name: String,
        /// Why.
        source: Box<ControllerError>,
    },
}

/// One registered controller.
pub struct Entry {
    /// Its name, as `--controller` takes it.
    pub name: &'static str,
    /// One line on what it is.
    pub about: &'static str,
    build: fn(&Choice) -> Result<Box<dyn Driver + Send>, ControllerError>,
}

fn paper(c: &Choice) -> Result<Box<dyn Driver + Send>, ControllerError> {
    if c.config_file.is_some() {
        return Err(ControllerError::Misplaced(
            "the paper navigator takes its settings as options (--no-memory, --wheel-model…), not a file"
                .into(),
        ));
    }
    Ok(Box::new(Navigator::new(c.fuzzy.clone(), c.paper.clone())))
}

fn robust(c: &Choice) -> Result<Box<dyn Driver + Send>, ControllerError> {
    let mut config: RobustConfig = c.settings()?;
    for s in &c.without {
        config = config.without(s).ok_or_else(|| ControllerError::UnknownStrategy(s.clone()))?;
    }
    Ok(Box::new(RobustNavigator::new(c.fuzzy.clone(), config)?))
}

/// Every controller, by name.
pub const REGISTRY: &[Entry] = &[
    Entry {
        name: "paper",
        about: "Zhu & Yang's neurofuzzy navigator with the state memory (the default)",
        build: paper,
    },
    Entry {
        name: "robust",
        about: "the paper's controller with beyond-the-paper strategies (route, pursuit, stall, approach, retreat, graze, guard, dropout)",
        build: robust,
    },
    Entry {
        name: "bug2",
        about: "Bug2 (Lumelsky & Stepanov): M-line, boundary following, leave rule",
        build: |c| Ok(Box::new(Bug2::new(c.settings()?))),
    },
    Entry {
        name: "vfh",
        about: "VFH+ (Ulrich & Borenstein): certainty grid, polar histogram, valleys",
        build: |c| Ok(Box::new(Vfh::new(c.settings()?))),
    },
    Entry {
        name: "dwa",
        about: "Dynamic Window Approach (Fox, Burgard & Thrun) on sonar echo points",
        build: |c| Ok(Box::new(Dwa::new(c.settings()?))),
    },
    Entry {
        name: "apf",
        about: "artificial potential field (Khatib): attraction and echo repulsion",
        build: |c| Ok(Box::new(Apf::new(c.settings()?))),
    },
];

/// The registered names.
pub fn names() -> impl Iterator<Item = &'static str> {
    REGISTRY.iter().map(|e| e.name)
}

/// Robot `robot`'s controller in `world`: its own when the world names one (with its settings
/// file, relative to `world_dir`), the run's `choice` otherwise. The fuzzy controller and the
/// paper navigator's options are the run's; `--without` applies when the robot's controller is
/// the run's.
pub fn choice_for(choice: &Choice, robot: &crate::world::RobotEntry, world_dir: &std::path::Path) -> Choice {
    let mut c = choice.clone();
    if let Some(name) = &robot.controller {
        if *name != choice.name {
            c.without.clear();
            c.config_file = None;
        }
        c.name = name.clone();
    }
    if let Some(file) = &robot.controller_config {
        c.config_file = Some(world_dir.join(file));
    }
    c
}

/// One fresh controller per robot of `world` (see [`choice_for`]), in its order, for a
/// [`FleetPlugin`](crate::sim::FleetPlugin). An unknown name or a bad settings file says which
/// robot it is.
pub fn build_fleet(
    choice: &Choice,
    world: &crate::world::World,
    world_dir: &std::path::Path,
) -> Result<Vec<Box<dyn Driver + Send>>, ControllerError> {
    world
        .robot_entries()
        .iter()
        .map(|r| {
            build_send(&choice_for(choice, r, world_dir))
                .map_err(|e| ControllerError::Robot { name: r.name.clone(), source: Box::new(e) })
        })
        .collect()
}

/// Builds the chosen controller (a fresh one, for one episode).
pub fn build(choice: &Choice) -> Result<Box<dyn Driver>, ControllerError> {
    Ok(build_send(choice)?)
}

/// Builds the chosen controller as one that may move to another thread (every registered
/// controller can): for environments stepped in parallel, each with its own.
pub fn build_send(choice: &Choice) -> Result<Box<dyn Driver + Send>, ControllerError> {
    if !choice.without.is_empty() && choice.name != "robust" {
        return Err(ControllerError::Misplaced(
            "--without switches off strategies of the robust navigator only".into(),
        ));
    }
    let entry = REGISTRY
        .iter()
        .find(|e| e.name == choice.name)
        .ok_or_else(|| ControllerError::Unknown(choice.name.clone()))?;
    (entry.build)(choice)
}
