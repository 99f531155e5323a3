//! `run_loop`: the closed loop of `rrl_sim::closed_loop` over a `World`, a `Network`
//! and a teacher schedule, with the GIL released. No loop logic lives here.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrl_sim::Demonstrator;
use rrl_sim::closed_loop::{self, Demonstration, LoopConfig, LoopError};
use rrl_sim::schedule::{Schedule, Stage, Until};

use crate::core::network::PyNetwork;
use crate::error::{Kind, raise, sim_to_py, to_py};
use crate::sim::teacher::PyTeacher;
use crate::sim::world::PyWorld;

/// `None` → forever; `{"steps": n}`; `{"hit_rate_below": {"rate": r, "window": w}}`.
fn until(py: Python<'_>, i: usize, spec: Option<&Bound<'_, PyDict>>) -> PyResult<Until> {
    let Some(d) = spec else {
        return Ok(Until::Forever);
    };
    let bad = |what: &str| {
        raise(
            py,
            Kind::InvalidConfig,
            format!("stages[{i}].until: {what}"),
        )
    };
    if d.len() != 1 {
        return Err(bad(
            "expected one of {steps = n} or {hit_rate_below = {rate, window}}",
        ));
    }
    if let Some(n) = d.get_item("steps")? {
        let n: usize = n
            .extract()
            .map_err(|_| bad("`steps` must be a non-negative integer"))?;
        return Ok(Until::Steps(n));
    }
    if let Some(h) = d.get_item("hit_rate_below")? {
        let h = h
            .cast_into::<PyDict>()
            .map_err(|_| bad("`hit_rate_below` must be a table"))?;
        let rate: f32 = h
            .get_item("rate")?
            .ok_or_else(|| bad("`hit_rate_below.rate` is missing"))?
            .extract()
            .map_err(|_| bad("`hit_rate_below.rate` must be a number"))?;
        let window: usize = h
            .get_item("window")?
            .ok_or_else(|| bad("`hit_rate_below.window` is missing"))?
            .extract()
            .map_err(|_| bad("`hit_rate_below.window` must be a positive integer"))?;
        return Ok(Until::HitRateBelow { rate, window });
    }
    Err(bad("expected `steps` or `hit_rate_below`"))
}

/// A demonstrator from a shipped name (`wander`) or the TOML text of its rules.
fn demonstrator_of(spec: &str) -> PyResult<Demonstrator> {
    let found = if Demonstrator::builtin_names().contains(&spec.to_ascii_lowercase().as_str())
        || !spec.contains('=')
    {
        Demonstrator::builtin(spec)
    } else {
        Demonstrator::from_toml_str(spec)
    };
    found.map_err(sim_to_py)
}

/// Check a demonstrator (a shipped name or TOML rules); returns its rules as JSON.
#[pyfunction]
pub fn demonstrator_rules(spec: &str) -> PyResult<String> {
    let d = demonstrator_of(spec)?;
    serde_json::to_string(&d).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Run `steps` control steps; returns the per-step log as numpy arrays (`reward`,
/// `r_internal`, `prediction`, `action`, `hit`, `bumper_front`, `bumper_rear`, `x`,
/// `y`, `heading`, `sonar` (steps × 5, flat), `stage`, `episode`, `n_winners`,
/// `demonstrated`, `g`). `demonstration = (demonstrator, steps, reward, seed)`: the
/// first `steps` steps are driven by the demonstrator (a shipped name or TOML rules)
/// and learnt by MODEL.md §1.3's demonstrated step with ρ = `reward`.
#[pyfunction]
#[pyo3(signature = (world, network, stages, steps, episode_steps=None, record_g=false, demonstration=None))]
#[allow(clippy::too_many_arguments)]
pub fn run_loop<'py>(
    py: Python<'py>,
    world: &Bound<'py, PyWorld>,
    network: &Bound<'py, PyNetwork>,
    stages: Vec<(PyRef<'py, PyTeacher>, Option<Bound<'py, PyDict>>)>,
    steps: usize,
    episode_steps: Option<usize>,
    record_g: bool,
    demonstration: Option<(String, usize, f32, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let demo = match demonstration {
        Some((spec, steps, reward, seed)) => Some(Demonstration {
            demonstrator: demonstrator_of(&spec)?,
            steps,
            reward,
            seed,
        }),
        None => None,
    };
    let mut schedule = Schedule {
        stages: Vec::with_capacity(stages.len()),
    };
    for (i, (teacher, spec)) in stages.iter().enumerate() {
        let until = until(py, i, spec.as_ref())?;
        schedule.stages.push(Stage {
            teacher: teacher.inner.clone(),
            until,
        });
    }
    let cfg = LoopConfig {
        steps,
        episode_steps,
        record_g,
    };
    let mut w = world.try_borrow_mut()?;
    let mut n = network.try_borrow_mut()?;
    let w = &mut *w;
    let (sim, coding) = (&mut w.inner, &w.coding);
    let net = n.inner_mut();
    let log = py
        .detach(|| closed_loop::run_demonstrated(sim, net, coding, &schedule, &cfg, demo.as_ref()))
        .map_err(|e| match e {
            LoopError::Sim(e) => sim_to_py(e),
            LoopError::Network(e) => to_py(e),
            other => raise(py, Kind::Base, other.to_string()),
        })?;
    let d = PyDict::new(py);
    d.set_item("reward", PyArray1::from_vec(py, log.reward))?;
    d.set_item("r_internal", PyArray1::from_vec(py, log.r_internal))?;
    d.set_item("prediction", PyArray1::from_vec(py, log.prediction))?;
    d.set_item("action", PyArray1::from_vec(py, log.action))?;
    d.set_item("hit", PyArray1::from_vec(py, log.hit))?;
    d.set_item("bumper_front", PyArray1::from_vec(py, log.bumper_front))?;
    d.set_item("bumper_rear", PyArray1::from_vec(py, log.bumper_rear))?;
    d.set_item("x", PyArray1::from_vec(py, log.x))?;
    d.set_item("y", PyArray1::from_vec(py, log.y))?;
    d.set_item("heading", PyArray1::from_vec(py, log.heading))?;
    d.set_item("sonar", PyArray1::from_vec(py, log.sonar))?;
    d.set_item("stage", PyArray1::from_vec(py, log.stage))?;
    d.set_item("episode", PyArray1::from_vec(py, log.episode))?;
    d.set_item("n_winners", PyArray1::from_vec(py, log.n_winners))?;
    d.set_item("demonstrated", PyArray1::from_vec(py, log.demonstrated))?;
    let n_feat = n.n_features();
    let g = PyArray1::from_vec(py, log.g);
    d.set_item(
        "g",
        if record_g {
            g.reshape([steps, n_feat])?.into_any()
        } else {
            g.into_any()
        },
    )?;
    Ok(d)
}

/// Register `run_loop`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_loop, m)?)?;
    m.add_function(wrap_pyfunction!(demonstrator_rules, m)?)
}
