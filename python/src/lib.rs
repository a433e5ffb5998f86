//! `nfnav._nfnav`: the extension module under the Python package `nfnav`. It holds the
//! environments and the policies; `nfnav/__init__.py` makes them Gymnasium's classes.
//!
//! Every error is a Python exception with the Rust error's text (`ValueError`,
//! `FileNotFoundError`, `RuntimeError`); nothing here panics on what Python passes.

mod env;
mod render;

use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::robot::Driver;
use neurofuzzy_nav::sim::{Outcome, Plugin};
use neurofuzzy_nav::telemetry::Telemetry;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyFileNotFoundError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use env::{ActionMode, Config, Env, EnvError, OBS_LEN, Reward};

fn to_py(e: EnvError) -> PyErr {
    match e {
        EnvError::NotFound(_) => PyFileNotFoundError::new_err(e.to_string()),
        EnvError::State(_) => PyRuntimeError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A poisoned lock only means an earlier call panicked; the data is still whole.
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The settings every environment of a `NavEnv` or `VectorNavEnv` shares.
#[allow(clippy::too_many_arguments)]
fn config(
    world: Option<PathBuf>,
    suite: Option<PathBuf>,
    noise: Option<String>,
    action: &str,
    expert: Option<String>,
    time_limit: Option<f64>,
    physics: (f64, f64),
    reward: (f64, f64, f64, f64),
    keep_trail: bool,
) -> Result<Config, EnvError> {
    let path = match (world, suite) {
        (Some(w), None) => w,
        (None, Some(s)) => s,
        _ => return Err(EnvError::Option("give exactly one of world= and suite=".into())),
    };
    let action = ActionMode::named(action)?;
    let (worlds, mut sim) = Config::load(&path, noise.as_deref())?;
    if let Some(t) = time_limit {
        if !(t.is_finite() && t > 0.0) {
            return Err(EnvError::Option(format!("time_limit must be finite and > 0 s, got {t}")));
        }
        sim.time_limit = Some(t);
    }
    (sim.physics_dt, sim.wheel_axes_tolerance) = physics;
    // Checked on the first world: the settings are the same for all.
    neurofuzzy_nav::sim::Simulation::new(&worlds[0].1, sim.clone())?;
    let (progress, contact, reach, time) = reward;
    let reward = Reward { progress, contact, reach, time };
    if [progress, contact, reach, time].iter().any(|w| !w.is_finite()) {
        return Err(EnvError::Option(format!("the reward's weights must be finite, got {reward:?}")));
    }
    let expert = match expert {
        Some(name) => {
            let choice = Choice::named(&name);
            controllers::build_send(&choice)?;
            Some(choice)
        }
        None => None,
    };
    Ok(Config { worlds, sim, action, reward, expert, keep_trail })
}

fn two(action: &PyReadonlyArrayDyn<'_, f64>) -> Result<[f64; 2], EnvError> {
    let a = action.as_array();
    if a.shape() != [2] {
        return Err(EnvError::Action(format!("the action must have shape (2,), got {:?}", a.shape())));
    }
    Ok([a[0], a[1]])
}

/// The outcome's fields as a dict (those the JSON record has).
fn outcome_dict<'py>(py: Python<'py>, o: &Outcome, into: &Bound<'py, PyDict>) -> PyResult<()> {
    let value = serde_json::to_value(o).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if let serde_json::Value::Object(fields) = value {
        for (k, v) in fields {
            into.set_item(k, json_to_py(py, &v)?)?;
        }
    }
    // JSON writes an infinite clearance as null; Python has infinity.
    into.set_item("min_clearance_m", o.min_clearance_m)?;
    Ok(())
}

fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_bound_py_any(py)?,
            (None, Some(f)) => f.into_bound_py_any(py)?,
            _ => n.to_string().into_bound_py_any(py)?,
        },
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(a) => {
            let items = a.iter().map(|x| json_to_py(py, x)).collect::<PyResult<Vec<_>>>()?;
            items.into_bound_py_any(py)?
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// One environment (wrapped by `nfnav.NavEnv`).
#[pyclass(module = "nfnav._nfnav")]
struct CoreEnv {
    env: Mutex<Env>,
    #[cfg(feature = "rerun")]
    rerun: Mutex<Option<neurofuzzy_nav::rerun_log::RerunLogger>>,
    #[cfg(feature = "rerun")]
    rrd: Option<PathBuf>,
}

#[pymethods]
impl CoreEnv {
    #[new]
    #[pyo3(signature = (world=None, suite=None, noise=None, action="accelerations", expert=None,
        time_limit=None, physics_dt=0.01, wheel_axes_tolerance=0.001, reward_progress=10.0,
        reward_contact=10.0, reward_reach=10.0, reward_time=0.1, keep_trail=false, rrd=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        world: Option<PathBuf>,
        suite: Option<PathBuf>,
        noise: Option<String>,
        action: &str,
        expert: Option<String>,
        time_limit: Option<f64>,
        physics_dt: f64,
        wheel_axes_tolerance: f64,
        reward_progress: f64,
        reward_contact: f64,
        reward_reach: f64,
        reward_time: f64,
        keep_trail: bool,
        rrd: Option<PathBuf>,
    ) -> PyResult<Self> {
        let reward = (reward_progress, reward_contact, reward_reach, reward_time);
        let physics = (physics_dt, wheel_axes_tolerance);
        let cfg = config(world, suite, noise, action, expert, time_limit, physics, reward, keep_trail)
            .map_err(to_py)?;
        #[cfg(not(feature = "rerun"))]
        if rrd.is_some() {
            return Err(PyValueError::new_err(
                "render_mode=\"rerun\" needs nfnav built with Rerun: \
                 pip install ./python --config-settings=build-args=--features=rerun",
            ));
        }
        Ok(CoreEnv {
            env: Mutex::new(Env::new(Arc::new(cfg))),
            #[cfg(feature = "rerun")]
            rerun: Mutex::new(None),
            #[cfg(feature = "rerun")]
            rrd,
        })
    }

    /// Starts an episode (in world `world`, else the one the seed picks); returns the
    /// observation.
    #[pyo3(signature = (seed, world=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        world: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let mut env = lock(&self.env);
        env.reset_in(seed, world).map_err(to_py)?;
        #[cfg(feature = "rerun")]
        self.start_recording(&env)?;
        let mut obs = [0f32; OBS_LEN];
        env.observe(&mut obs);
        Ok(PyArray1::from_slice(py, &obs))
    }

    /// One control period: (observation, reward, terminated, truncated, info).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        action: PyReadonlyArrayDyn<'py, f64>,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, f64, bool, bool, Bound<'py, PyDict>)> {
        let action = two(&action).map_err(to_py)?;
        let mut env = lock(&self.env);
        #[cfg(feature = "rerun")]
        let r = {
            let mut rerun = lock(&self.rerun);
            let mut plugins: Vec<&mut dyn Plugin> = Vec::new();
            if let Some(l) = rerun.as_mut() {
                plugins.push(l);
            }
            env.step(action, &mut plugins).map_err(to_py)?
        };
        #[cfg(not(feature = "rerun"))]
        let r = env.step(action, &mut [] as &mut [&mut dyn Plugin]).map_err(to_py)?;
        let mut obs = [0f32; OBS_LEN];
        env.observe(&mut obs);
        let info = PyDict::new(py);
        if let Some(sim) = env.sim() {
            info.set_item("time_s", sim.time())?;
        }
        info.set_item("distance_m", env.distance())?;
        if env.cfg.expert.is_some() {
            info.set_item("expert_action", PyArray1::from_slice(py, &env.expert_action))?;
        }
        if let Some(o) = env.outcome() {
            outcome_dict(py, o, &info)?;
            info.set_item("seed", env.seed)?;
            #[cfg(feature = "rerun")]
            self.finish_recording()?;
        }
        Ok((PyArray1::from_slice(py, &obs), r.reward, r.terminated, r.truncated, info))
    }

    /// The expert's action for this period (NaN without an expert).
    fn expert_action<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &lock(&self.env).expert_action)
    }

    /// The world as it is now, `size` pixels on the longer side: a height × width × 3 array.
    #[pyo3(signature = (size=400))]
    fn render<'py>(&self, py: Python<'py>, size: usize) -> PyResult<Bound<'py, PyArray3<u8>>> {
        if !(16..=4096).contains(&size) {
            return Err(PyValueError::new_err(format!("size must be 16 to 4096 pixels, got {size}")));
        }
        let env = lock(&self.env);
        let sim = env.sim().ok_or_else(|| PyRuntimeError::new_err("render() before reset()"))?;
        let r = render::render(sim, &env.trail, size);
        let a = Array3::from_shape_vec((r.height, r.width, 3), r.pixels)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py))
    }

    /// The number of worlds.
    #[getter]
    fn num_worlds(&self) -> usize {
        lock(&self.env).cfg.worlds.len()
    }

    /// The episode's world (its file or generated name).
    #[getter]
    fn world_id(&self) -> Option<String> {
        let env = lock(&self.env);
        env.sim().map(|_| env.cfg.worlds[env.world].0.clone())
    }

    /// The episode's seed.
    #[getter]
    fn seed(&self) -> u64 {
        lock(&self.env).seed
    }

    /// Simulated time of the episode, s.
    #[getter]
    fn time(&self) -> f64 {
        lock(&self.env).sim().map_or(0.0, |s| s.time())
    }

    /// The true distance from the robot's centre to the target, m.
    #[getter]
    fn distance(&self) -> f64 {
        lock(&self.env).distance()
    }

    /// Each component's bound: ±1.5 m/s² or ±0.15 m/s.
    #[getter]
    fn action_bound(&self) -> f64 {
        lock(&self.env).cfg.action.bound()
    }

    /// The episode's outcome fields once it has ended, else None.
    fn outcome<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let env = lock(&self.env);
        match env.outcome() {
            Some(o) => {
                let d = PyDict::new(py);
                outcome_dict(py, o, &d)?;
                Ok(Some(d))
            }
            None => Ok(None),
        }
    }

    /// Ends a recording in progress.
    fn close(&self) -> PyResult<()> {
        #[cfg(feature = "rerun")]
        self.finish_recording()?;
        Ok(())
    }
}

#[cfg(feature = "rerun")]
impl CoreEnv {
    fn start_recording(&self, env: &Env) -> PyResult<()> {
        use neurofuzzy_nav::rerun_log::{self, RerunLogger};
        self.finish_recording()?;
        let Some(base) = &self.rrd else { return Ok(()) };
        // One recording per episode: OUT.rrd, then OUT-1.rrd, OUT-2.rrd…
        let path = match env.episode {
            1 => base.clone(),
            n => base.with_file_name(format!(
                "{}-{}.rrd",
                base.file_stem().and_then(|s| s.to_str()).unwrap_or("episode"),
                n - 1
            )),
        };
        let rec = rerun_log::save_to(&path, "nfnav").map_err(|e| PyValueError::new_err(e.to_string()))?;
        *lock(&self.rerun) = Some(RerunLogger::new(rec));
        Ok(())
    }

    fn finish_recording(&self) -> PyResult<()> {
        if let Some(l) = lock(&self.rerun).take() {
            l.finish().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        }
        Ok(())
    }
}

/// Many environments stepped together in Rust, in parallel (wrapped by `nfnav.VectorNavEnv`).
/// Autoreset is Gymnasium's next-step mode: the step after an episode's end resets that
/// environment (the seed after its last, `next_seed`) and ignores its action.
#[pyclass(module = "nfnav._nfnav")]
struct CoreVecEnv {
    envs: Mutex<Vec<Env>>,
    pending: Mutex<Vec<bool>>,
}

/// What one vector step returns besides the observations.
type VecStep<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyDict>,
);

#[pymethods]
impl CoreVecEnv {
    #[new]
    #[pyo3(signature = (num_envs, world=None, suite=None, noise=None, action="accelerations",
        expert=None, time_limit=None, physics_dt=0.01, wheel_axes_tolerance=0.001,
        reward_progress=10.0, reward_contact=10.0, reward_reach=10.0, reward_time=0.1))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_envs: usize,
        world: Option<PathBuf>,
        suite: Option<PathBuf>,
        noise: Option<String>,
        action: &str,
        expert: Option<String>,
        time_limit: Option<f64>,
        physics_dt: f64,
        wheel_axes_tolerance: f64,
        reward_progress: f64,
        reward_contact: f64,
        reward_reach: f64,
        reward_time: f64,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        let reward = (reward_progress, reward_contact, reward_reach, reward_time);
        let physics = (physics_dt, wheel_axes_tolerance);
        let cfg = config(world, suite, noise, action, expert, time_limit, physics, reward, false);
        let cfg = Arc::new(cfg.map_err(to_py)?);
        let envs = (0..num_envs).map(|_| Env::new(cfg.clone())).collect();
        Ok(CoreVecEnv { envs: Mutex::new(envs), pending: Mutex::new(vec![false; num_envs]) })
    }

    /// Starts an episode in every environment, environment i with `seeds[i]`.
    fn reset<'py>(&self, py: Python<'py>, seeds: Vec<u64>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let mut envs = lock(&self.envs);
        if seeds.len() != envs.len() {
            return Err(PyValueError::new_err(format!(
                "{} seeds for {} environments",
                seeds.len(),
                envs.len()
            )));
        }
        let all: &mut Vec<Env> = &mut envs;
        py.detach(|| all.par_iter_mut().zip(seeds).try_for_each(|(e, s)| e.reset(s))).map_err(to_py)?;
        lock(&self.pending).fill(false);
        Ok(observations(&envs).into_pyarray(py))
    }

    /// One control period in every environment: (observations, rewards, terminated,
    /// truncated, info) with info's arrays: `seed`, `expert_action` with an expert, and the
    /// outcome fields of the episodes that ended (`ended` marks them).
    fn step<'py>(&self, py: Python<'py>, actions: PyReadonlyArrayDyn<'py, f64>) -> PyResult<VecStep<'py>> {
        let mut envs = lock(&self.envs);
        let mut pending = lock(&self.pending);
        let a = actions.as_array();
        if a.shape() != [envs.len(), 2] {
            return Err(PyValueError::new_err(format!(
                "the actions must have shape ({}, 2), got {:?}",
                envs.len(),
                a.shape()
            )));
        }
        let actions: Vec<[f64; 2]> = a.outer_iter().map(|r| [r[[0]], r[[1]]]).collect();
        if let Some((i, bad)) = actions.iter().enumerate().find(|(_, x)| x.iter().any(|v| !v.is_finite())) {
            return Err(PyValueError::new_err(format!(
                "the action of environment {i} must be finite, got {bad:?}"
            )));
        }
        let (all, waiting): (&mut Vec<Env>, &mut Vec<bool>) = (&mut envs, &mut pending);
        let results: Vec<Result<env::StepResult, EnvError>> = py.detach(|| {
            all.par_iter_mut()
                .zip(waiting.par_iter_mut())
                .zip(actions)
                .map(|((e, p), action)| {
                    if *p {
                        *p = false;
                        e.reset(env::next_seed(e.seed))?;
                        return Ok(env::StepResult::default());
                    }
                    let r = e.step(action, &mut [])?;
                    *p = r.terminated || r.truncated;
                    Ok(r)
                })
                .collect()
        });
        let n = envs.len();
        let (mut reward, mut term, mut trunc) = (vec![0.0; n], vec![false; n], vec![false; n]);
        for (i, r) in results.into_iter().enumerate() {
            let r = r.map_err(to_py)?;
            (reward[i], term[i], trunc[i]) = (r.reward, r.terminated, r.truncated);
        }
        let info = PyDict::new(py);
        info.set_item("seed", PyArray1::from_iter(py, envs.iter().map(|e| e.seed)))?;
        if envs[0].cfg.expert.is_some() {
            let mut ex = Array2::<f64>::zeros((n, 2));
            for (i, e) in envs.iter().enumerate() {
                ex[[i, 0]] = e.expert_action[0];
                ex[[i, 1]] = e.expert_action[1];
            }
            info.set_item("expert_action", ex.into_pyarray(py))?;
        }
        let ended: Vec<bool> = (0..n).map(|i| term[i] || trunc[i]).collect();
        if ended.iter().any(|&x| x) {
            let field = |f: fn(&Outcome) -> f64| -> Vec<f64> {
                envs.iter()
                    .zip(&ended)
                    .map(|(e, &d)| if d { e.outcome().map_or(f64::NAN, f) } else { f64::NAN })
                    .collect()
            };
            let reached: Vec<bool> =
                envs.iter().zip(&ended).map(|(e, &d)| d && e.outcome().is_some_and(|o| o.reached)).collect();
            info.set_item("reached", PyArray1::from_vec(py, reached))?;
            info.set_item("collisions", PyArray1::from_vec(py, field(|o| o.collisions as f64)))?;
            info.set_item("time_s", PyArray1::from_vec(py, field(|o| o.time_s)))?;
            info.set_item("path_length_m", PyArray1::from_vec(py, field(|o| o.path_length_m)))?;
            info.set_item("final_distance_m", PyArray1::from_vec(py, field(|o| o.final_distance_m)))?;
            info.set_item("min_clearance_m", PyArray1::from_vec(py, field(|o| o.min_clearance_m)))?;
        }
        info.set_item("ended", PyArray1::from_vec(py, ended))?;
        Ok((
            observations(&envs).into_pyarray(py),
            PyArray1::from_vec(py, reward),
            PyArray1::from_vec(py, term),
            PyArray1::from_vec(py, trunc),
            info,
        ))
    }

    /// The experts' actions for this period, one row per environment.
    fn expert_actions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let envs = lock(&self.envs);
        let mut ex = Array2::<f64>::zeros((envs.len(), 2));
        for (i, e) in envs.iter().enumerate() {
            ex[[i, 0]] = e.expert_action[0];
            ex[[i, 1]] = e.expert_action[1];
        }
        ex.into_pyarray(py)
    }

    /// Each component's bound of an action.
    #[getter]
    fn action_bound(&self) -> f64 {
        lock(&self.envs)[0].cfg.action.bound()
    }

    /// The number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        lock(&self.envs).len()
    }
}

fn observations(envs: &[Env]) -> Array2<f32> {
    let mut obs = Array2::<f32>::zeros((envs.len(), OBS_LEN));
    for (e, mut row) in envs.iter().zip(obs.outer_iter_mut()) {
        if let Some(row) = row.as_slice_mut() {
            e.observe(row);
        }
    }
    obs
}

/// A controller of the crate as a policy: what it commands on an environment's robot this period,
/// from exactly what the simulator's driver plugin would hand it.
#[pyclass(module = "nfnav._nfnav")]
struct CorePolicy {
    choice: Choice,
    drivers: Mutex<Vec<Slot>>,
}

/// A policy's controller for one environment: the environment's identity and episode, the
/// controller, its telemetry.
type Slot = (u64, u64, Box<dyn Driver + Send>, Telemetry);

impl CorePolicy {
    fn act_on(&self, slot: usize, env: &Env) -> Result<[f64; 2], EnvError> {
        let sim = env.sim().ok_or(EnvError::State("the policy acts after reset()"))?;
        let mut drivers = lock(&self.drivers);
        if drivers.len() <= slot {
            for _ in drivers.len()..=slot {
                drivers.push((0, 0, controllers::build_send(&self.choice)?, Telemetry::default()));
            }
        }
        let d = &mut drivers[slot];
        // A fresh controller for every episode, as every run builds one.
        if (d.0, d.1) != (env.uid, env.episode) {
            *d = (env.uid, env.episode, controllers::build_send(&self.choice)?, Telemetry::default());
            env::start(d.2.as_mut(), sim);
        }
        let previous = sim.command();
        let command = env::drive(d.2.as_mut(), &mut d.3, sim);
        Ok(env.cfg.action.action(command, previous, sim.control_dt()))
    }
}

#[pymethods]
impl CorePolicy {
    #[new]
    #[pyo3(signature = (name, config_file=None))]
    fn new(name: &str, config_file: Option<PathBuf>) -> PyResult<Self> {
        let choice = Choice { config_file, ..Choice::named(name) };
        controllers::build_send(&choice).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(CorePolicy { choice, drivers: Mutex::new(Vec::new()) })
    }

    /// The action on one environment, in its action mode (float64, the command itself in
    /// `wheel_speeds` mode).
    fn act<'py>(&self, py: Python<'py>, env: PyRef<'py, CoreEnv>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let env = lock(&env.env);
        let a = self.act_on(0, &env).map_err(to_py)?;
        Ok(PyArray1::from_slice(py, &a))
    }

    /// The actions on every environment of a vector environment, one row each.
    fn act_vector<'py>(
        &self,
        py: Python<'py>,
        venv: PyRef<'py, CoreVecEnv>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let envs = lock(&venv.envs);
        let mut out = Array2::<f64>::zeros((envs.len(), 2));
        for (i, e) in envs.iter().enumerate() {
            let a = self.act_on(i, e).map_err(to_py)?;
            out[[i, 0]] = a[0];
            out[[i, 1]] = a[1];
        }
        Ok(out.into_pyarray(py))
    }

    /// The controller's name.
    #[getter]
    fn name(&self) -> String {
        self.choice.name.clone()
    }
}

/// The names of the controllers `policy()` takes.
#[pyfunction]
fn policy_names() -> Vec<&'static str> {
    controllers::names().collect()
}

/// The seed of the episode after one seeded `seed`: what a reset without a seed, or a vector
/// environment's autoreset, takes.
#[pyfunction]
fn next_seed(seed: u64) -> u64 {
    env::next_seed(seed)
}

/// Whether this build records for Rerun (`render_mode="rerun"`).
#[pyfunction]
fn has_rerun() -> bool {
    cfg!(feature = "rerun")
}

#[pymodule]
fn _nfnav(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CoreEnv>()?;
    m.add_class::<CoreVecEnv>()?;
    m.add_class::<CorePolicy>()?;
    m.add_function(wrap_pyfunction!(policy_names, m)?)?;
    m.add_function(wrap_pyfunction!(has_rerun, m)?)?;
    m.add_function(wrap_pyfunction!(next_seed, m)?)?;
    m.add("OBS_LEN", OBS_LEN)?;
    m.add("MAX_ACCELERATION", env::MAX_ACCELERATION)?;
    m.add("MAX_WHEEL_SPEED", neurofuzzy_nav::robot::MAX_WHEEL_SPEED)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
