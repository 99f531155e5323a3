//! The car, sensor and coding configuration across the boundary: flat keyword
//! arguments ↔ `rrl_sim::CarConfig` and `rrl_sim::Coding` (mirrors the sim's `config`).
//!
//! The Rust defaults stay the one source of truth; this module only applies keywords
//! over them, in a fixed order, then validates:
//!
//! 1. `length`, `width`: the body (the default sonar mounts follow it);
//! 2. the other car fields (`speed`, `steering_deg`, ...);
//! 3. `sonar_*`: one value for all five sonars (`sonar_cone_deg`, `sonar_noise`, ...);
//! 4. `d_max`: the coding's last centre and, unless `sonar_d_max` is given, every
//!    sonar's farthest range (`CarConfig::with_coding_range`, MODEL.md §2);
//! 5. `units_per_sonar`: the coding's K;
//! 6. `sonars`: per-sonar overrides, a list of five dicts or a dict by sonar name,
//!    with `SonarConfig`'s field names.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use rrl_sim::{CarConfig, Coding, N_SONARS, SONAR_NAMES, SonarConfig, SonarLayer};

use crate::error::{IntoPyResult, Kind, raise};

type CarFloat = (&'static str, fn(&mut CarConfig) -> &mut f32);
type SonarFloat = (&'static str, &'static str, fn(&mut SonarConfig) -> &mut f32);

/// Car fields that are numbers (m, degrees, m/s, s).
const CAR_FLOATS: [CarFloat; 8] = [
    ("length", |c| &mut c.length),
    ("width", |c| &mut c.width),
    ("wheelbase", |c| &mut c.wheelbase),
    ("steering_deg", |c| &mut c.steering_deg),
    ("speed", |c| &mut c.speed),
    ("step_duration", |c| &mut c.step_duration),
    ("skin", |c| &mut c.skin),
    ("bumper_friction", |c| &mut c.bumper_friction),
];

/// Sonar float fields: (flat keyword for all five, or "" for per-sonar only;
/// `SonarConfig` field; setter).
const SONAR_FLOATS: [SonarFloat; 10] = [
    ("", "mount_x", |s| &mut s.mount_x),
    ("", "mount_y", |s| &mut s.mount_y),
    ("", "mount_deg", |s| &mut s.mount_deg),
    ("sonar_cone_deg", "cone_deg", |s| &mut s.cone_deg),
    ("sonar_d_min", "d_min", |s| &mut s.d_min),
    ("sonar_d_max", "d_max", |s| &mut s.d_max),
    ("sonar_incidence_deg", "incidence_limit_deg", |s| {
        &mut s.incidence_limit_deg
    }),
    ("sonar_noise", "noise_sigma", |s| &mut s.noise_sigma),
    ("sonar_dropout", "dropout", |s| &mut s.dropout),
    ("sonar_thin_ref_width", "thin_ref_width", |s| {
        &mut s.thin_ref_width
    }),
];

/// Keywords that are not in the tables above.
const OTHER: [&str; 6] = [
    "segments",
    "slide",
    "sonar_rays",
    "d_max",
    "units_per_sonar",
    "sonars",
];

/// Every keyword the world accepts, in the order they are applied.
pub fn names() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = CAR_FLOATS.iter().map(|f| f.0).collect();
    v.extend(["segments", "slide"]);
    v.extend(SONAR_FLOATS.iter().map(|f| f.0).filter(|k| !k.is_empty()));
    v.extend(OTHER.iter().skip(2));
    v
}

fn bad(py: Python<'_>, key: &str, what: &str) -> PyErr {
    raise(
        py,
        Kind::InvalidConfig,
        format!("invalid keyword `{key}`: {what}"),
    )
}

fn float(py: Python<'_>, key: &str, v: &Bound<'_, PyAny>) -> PyResult<f32> {
    if v.is_instance_of::<PyBool>() {
        return Err(bad(py, key, "expected a number, got a bool"));
    }
    let x: f64 = v.extract().map_err(|_| bad(py, key, "expected a number"))?;
    Ok(x as f32)
}

fn integer(py: Python<'_>, key: &str, v: &Bound<'_, PyAny>) -> PyResult<u32> {
    if v.is_instance_of::<PyBool>() {
        return Err(bad(py, key, "expected an integer, got a bool"));
    }
    let n: i64 = v
        .extract()
        .map_err(|_| bad(py, key, "expected an integer"))?;
    u32::try_from(n).map_err(|_| bad(py, key, &format!("must be in 0..={}, got {n}", u32::MAX)))
}

/// Applies one `SonarConfig` field given by its own name (for `sonars=`).
fn set_sonar_field(
    py: Python<'_>,
    path: &str,
    s: &mut SonarConfig,
    field: &str,
    v: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let key = format!("{path}.{field}");
    if let Some((_, _, set)) = SONAR_FLOATS.iter().find(|f| f.1 == field) {
        *set(s) = float(py, &key, v)?;
    } else if field == "n_rays" {
        s.n_rays = integer(py, &key, v)?;
    } else if field == "layer" {
        let layer: String = v
            .extract()
            .map_err(|_| bad(py, &key, "expected \"floor\" or \"tall\""))?;
        s.layer = match layer.as_str() {
            "floor" => SonarLayer::Floor,
            "tall" => SonarLayer::Tall,
            _ => return Err(bad(py, &key, "expected \"floor\" or \"tall\"")),
        };
    } else {
        let known: Vec<&str> = SONAR_FLOATS
            .iter()
            .map(|f| f.1)
            .chain(["n_rays", "layer"])
            .collect();
        let msg = format!(
            "unknown sonar field `{key}`; expected one of: {}",
            known.join(", ")
        );
        return Err(raise(py, Kind::InvalidConfig, msg));
    }
    Ok(())
}

/// Applies `sonars=`: a list of five dicts, or a dict keyed by sonar name.
fn set_sonars(py: Python<'_>, c: &mut CarConfig, v: &Bound<'_, PyAny>) -> PyResult<()> {
    let mut apply = |i: usize, d: &Bound<'_, PyAny>| -> PyResult<()> {
        let path = format!("sonars[{}]", SONAR_NAMES[i]);
        let d = d
            .cast::<PyDict>()
            .map_err(|_| bad(py, &path, "expected a dict of sonar fields"))?;
        for (field, value) in d.iter() {
            let field: String = field.extract()?;
            set_sonar_field(py, &path, &mut c.sonars[i], &field, &value)?;
        }
        Ok(())
    };
    if let Ok(d) = v.cast::<PyDict>() {
        for (name, fields) in d.iter() {
            let name: String = name.extract()?;
            let Some(i) = SONAR_NAMES.iter().position(|n| *n == name) else {
                let msg = format!(
                    "unknown sonar `{name}`; expected {}",
                    SONAR_NAMES.join(", ")
                );
                return Err(bad(py, "sonars", &msg));
            };
            apply(i, &fields)?;
        }
        return Ok(());
    }
    let items: Vec<Bound<'_, PyAny>> = v.extract().map_err(|_| {
        bad(
            py,
            "sonars",
            "expected a list of five dicts or a dict by sonar name",
        )
    })?;
    if items.len() != N_SONARS {
        let msg = format!("expected {N_SONARS} sonars, got {}", items.len());
        return Err(bad(py, "sonars", &msg));
    }
    for (i, d) in items.iter().enumerate() {
        apply(i, d)?;
    }
    Ok(())
}

/// Resolves keyword arguments into a validated car config and coding. Unknown
/// names, wrong types and out-of-range values raise `InvalidConfig` naming the field.
pub fn from_kwargs(
    py: Python<'_>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<(CarConfig, Coding)> {
    let get = |key: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        match kwargs {
            Some(kw) => kw.get_item(key),
            None => Ok(None),
        }
    };
    if let Some(kw) = kwargs {
        let known = names();
        for key in kw.keys() {
            let key: String = key.extract()?;
            if !known.contains(&key.as_str()) {
                let msg = format!(
                    "unknown keyword `{key}`; expected one of: {}",
                    known.join(", ")
                );
                return Err(raise(py, Kind::InvalidConfig, msg));
            }
        }
    }
    let base = CarConfig::default();
    let length = get("length")?.map_or(Ok(base.length), |v| float(py, "length", &v))?;
    let width = get("width")?.map_or(Ok(base.width), |v| float(py, "width", &v))?;
    let mut c = CarConfig::with_body(length, width);
    for (key, set) in CAR_FLOATS.iter().skip(2) {
        if let Some(v) = get(key)? {
            *set(&mut c) = float(py, key, &v)?;
        }
    }
    if let Some(v) = get("segments")? {
        c.segments = integer(py, "segments", &v)?;
    }
    if let Some(v) = get("slide")? {
        c.slide = v
            .cast::<PyBool>()
            .map_err(|_| bad(py, "slide", "expected a bool"))?
            .is_true();
    }
    for (key, _, set) in SONAR_FLOATS.iter().filter(|f| !f.0.is_empty()) {
        if let Some(v) = get(key)? {
            let x = float(py, key, &v)?;
            c.sonars.iter_mut().for_each(|s| *set(s) = x);
        }
    }
    if let Some(v) = get("sonar_rays")? {
        let n = integer(py, "sonar_rays", &v)?;
        c.sonars.iter_mut().for_each(|s| s.n_rays = n);
    }
    let mut coding = Coding::default();
    if let Some(v) = get("d_max")? {
        coding.d_max = float(py, "d_max", &v)?;
        if get("sonar_d_max")?.is_none() {
            c = c.with_coding_range(&coding); // MODEL.md §2: one d_max for both
        }
    }
    if let Some(v) = get("units_per_sonar")? {
        coding.k = integer(py, "units_per_sonar", &v)? as usize;
    }
    if let Some(v) = get("sonars")? {
        set_sonars(py, &mut c, &v)?;
    }
    c.validate().py()?;
    coding.validate().py()?;
    Ok((c, coding))
}

/// The resolved configuration as keywords that rebuild it (`World(**world.config)`):
/// the car fields, the flat `sonar_*` keys where the five sonars agree, the coding's
/// `d_max` and `units_per_sonar`, and `sonars`, every sonar in full (applied last).
pub fn to_dict<'py>(
    py: Python<'py>,
    c: &CarConfig,
    coding: &Coding,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut c = c.clone();
    for (name, field) in CAR_FLOATS {
        d.set_item(name, f64::from(*field(&mut c)))?;
    }
    d.set_item("segments", c.segments)?;
    d.set_item("slide", c.slide)?;
    // A flat `sonar_*` key where all five sonars agree (always, unless `sonars=` set one).
    for (key, _, set) in SONAR_FLOATS.iter().filter(|f| !f.0.is_empty()) {
        let first = *set(&mut c.sonars[0]);
        if c.sonars
            .iter_mut()
            .all(|s| set(s).to_bits() == first.to_bits())
        {
            d.set_item(*key, f64::from(first))?;
        }
    }
    if c.sonars.iter().all(|s| s.n_rays == c.sonars[0].n_rays) {
        d.set_item("sonar_rays", c.sonars[0].n_rays)?;
    }
    d.set_item("d_max", f64::from(coding.d_max))?;
    d.set_item("units_per_sonar", coding.k)?;
    let sonars = PyList::empty(py);
    for s in c.sonars.iter_mut() {
        let sd = PyDict::new(py);
        for (_, field, set) in SONAR_FLOATS {
            sd.set_item(field, f64::from(*set(s)))?;
        }
        sd.set_item("n_rays", s.n_rays)?;
        let layer = match s.layer {
            SonarLayer::Floor => "floor",
            SonarLayer::Tall => "tall",
        };
        sd.set_item("layer", layer)?;
        sonars.append(sd)?;
    }
    d.set_item("sonars", sonars)?;
    Ok(d)
}

/// `car_config_names() -> list[str]`: every keyword `World` accepts for the car.
#[pyfunction]
pub fn car_config_names() -> Vec<&'static str> {
    names()
}

/// `validate_car_config(**config) -> dict`: the resolved, validated car config.
#[pyfunction]
#[pyo3(signature = (**config))]
pub fn validate_car_config<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (c, coding) = from_kwargs(py, config)?;
    to_dict(py, &c, &coding)
}

/// Register the car-config helpers.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(car_config_names, m)?)?;
    m.add_function(wrap_pyfunction!(validate_car_config, m)?)
}
