//! `beliefnav._native`: the engine behind `import beliefnav`.
//!
//! Every answer is the engine's own serde output (`eval --format json`, [`Versioned`]) turned
//! into Python objects by `json.loads`, so the Python package and the CLI cannot drift apart.
//! Work runs with the GIL released and inside `catch_unwind`: a bug in the engine is a
//! `beliefnav.Error`, never a crash of the interpreter.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::{Arc, RwLock};

use beliefnav_engine::check::{self, Severity};
use beliefnav_engine::map::{LoadOptions, Map};
use beliefnav_engine::plan::Planner;
use beliefnav_engine::pose::Versioned;
use beliefnav_engine::pose::{self, Frame};
use beliefnav_engine::result::SCHEMA_VERSION;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::{limits, Engine, GroundError, MatcherChoice, Pose, Query};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

create_exception!(
    beliefnav,
    Error,
    PyException,
    "Any beliefnav failure. Attributes: `message`, `help` (how to fix it, or None), `span` \
     (`(start, end)` byte offsets into the phrase or file, or None) and `code` \
     (e.g. `beliefnav::map::io`, or None)."
);
create_exception!(
    beliefnav,
    ParseError,
    Error,
    "The phrase could not be read; `span` points into it."
);
create_exception!(
    beliefnav,
    MapError,
    Error,
    "The map could not be loaded, or an area id is not on it."
);
create_exception!(
    beliefnav,
    RulesError,
    Error,
    "The rule file could not be loaded; `span` points into it."
);

// The Python `Engine` is shared between threads: the engine must be too.
const _: fn() = || {
    fn shared<T: Send + Sync>() {}
    shared::<Engine>();
};

/// Which Python exception a failure becomes.
#[derive(Clone, Copy)]
enum Kind {
    Parse,
    Map,
    Rules,
    Value,
    Other,
}

/// A failure on the way out to Python, built without the GIL.
struct Failure {
    kind: Kind,
    message: String,
    help: Option<String>,
    span: Option<(usize, usize)>,
    code: Option<String>,
}

impl Failure {
    fn of(kind: Kind, d: &dyn miette::Diagnostic) -> Self {
        let span = d
            .labels()
            .and_then(|mut labels| labels.next())
            .map(|l| (l.offset(), l.offset() + l.len()));
        Failure {
            kind,
            message: d.to_string(),
            help: d.help().map(|h| h.to_string()),
            span,
            code: d.code().map(|c| c.to_string()),
        }
    }

    fn plain(kind: Kind, message: impl Into<String>) -> Self {
        Failure {
            kind,
            message: message.into(),
            help: None,
            span: None,
            code: None,
        }
    }

    fn into_py(self, py: Python<'_>) -> PyErr {
        let err = match self.kind {
            Kind::Parse => ParseError::new_err(self.message.clone()),
            Kind::Map => MapError::new_err(self.message.clone()),
            Kind::Rules => RulesError::new_err(self.message.clone()),
            Kind::Value => return PyValueError::new_err(self.message),
            Kind::Other => Error::new_err(self.message.clone()),
        };
        let value = err.value(py);
        let set = || -> PyResult<()> {
            value.setattr("message", &self.message)?;
            value.setattr("help", &self.help)?;
            value.setattr("span", self.span)?;
            value.setattr("code", &self.code)?;
            Ok(())
        };
        match set() {
            Ok(()) => err,
            Err(e) => e,
        }
    }
}

/// Runs `f`, turning a panic into a `beliefnav.Error`.
fn guarded<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            let mut f = Failure::plain(Kind::Other, format!("internal error: {what}"));
            f.help = Some(
                "this is a bug in beliefnav; please report it with the phrase and the input files"
                    .into(),
            );
            f.code = Some("beliefnav::internal".into());
            Err(f)
        }
    }
}

/// Releases the GIL, runs `f` guarded, and raises its failure.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Failure> + Send) -> PyResult<T> {
    py.allow_threads(|| guarded(f)).map_err(|e| e.into_py(py))
}

fn from_json(py: Python<'_>, text: &str) -> PyResult<PyObject> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Failure> {
    serde_json::to_string(value).map_err(|e| {
        Failure::plain(
            Kind::Other,
            format!("internal error: cannot serialise: {e}"),
        )
    })
}

/// What an engine is built from; kept to rebuild it on `reload()`.
#[derive(Clone)]
struct Config {
    rules: PathBuf,
    map: PathBuf,
    level: Option<String>,
    lang: Option<String>,
    embedder: String,
}

impl Config {
    fn load_options(&self) -> LoadOptions<'_> {
        LoadOptions {
            level: self.level.as_deref(),
            language: self.lang.as_deref(),
            osm_tags: None,
        }
    }

    /// Reads the rules and the map and builds the engine, as `beliefnav eval` does.
    fn build(&self) -> Result<Engine, Failure> {
        let rules = Rules::load_limited(&self.rules, limits::DEFAULT_MAX_FILE_BYTES)
            .map_err(|e| Failure::of(Kind::Rules, &e))?;
        let map = Map::load_with(&self.map, &self.load_options(), &rules.file.map)
            .map_err(|e| Failure::of(Kind::Map, &e))?;
        // "lexical", "minilm", and anything else as "auto": minilm when its model is there.
        let choice = MatcherChoice::named(&self.embedder).unwrap_or(MatcherChoice::Auto {
            model_dir: None,
            cache_dir: None,
        });
        Engine::build(map, rules, choice).map_err(|e| Failure::of(Kind::Other, &e))
    }
}

/// Grounds like `beliefnav eval --format json`: the grounding, its plan and its nav2 pose.
fn ground_json(
    engine: &Engine,
    phrase: &str,
    at: Option<(f64, f64, f64)>,
    from: Option<&str>,
) -> Result<String, Failure> {
    let pose = match at {
        Some((x, y, h)) if [x, y, h].iter().all(|v| v.is_finite()) => Some(Pose {
            x,
            y,
            heading_deg: h,
        }),
        Some(_) => {
            return Err(Failure::plain(
                Kind::Value,
                "`at` must be three finite numbers (x, y, heading_deg)",
            ))
        }
        None => None,
    };
    if let Some(f) = from {
        engine
            .map
            .require(f, "from_area")
            .map_err(|e| Failure::of(Kind::Map, &e))?;
    }
    let query = Query::new(phrase)
        .from_opt(from)
        .at_opt(pose)
        .plan(Planner::Shortest);
    let g = engine.ground(query).map_err(|e| match &e {
        GroundError::Parse(p) => Failure::of(Kind::Parse, p),
        GroundError::Start(m) => Failure::of(Kind::Map, m),
        GroundError::Outside { .. } => Failure::of(Kind::Value, &e),
    })?;
    if let Some(e) = engine.matcher.take_failure() {
        return Err(Failure::of(Kind::Other, &*e));
    }
    let mut out = Versioned::new(&g, None);
    out.pose = pose::goal_pose(&engine.map, &g, &Frame::default());
    to_json(&out)
}

/// One diagnostic of `Engine.check()`, as JSON.
fn finding_json(f: &check::Finding) -> serde_json::Value {
    serde_json::json!({
        "severity": match f.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        },
        "code": f.code,
        "message": f.message,
        "help": f.help,
        "span": f.span.map(|s| [s.offset(), s.offset() + s.len()]),
        "area": f.area,
        "file": f.source.as_ref().map(|s| s.name().to_string()),
    })
}

/// A map and a rule set, ready to ground phrases.
///
/// `Engine(rules, map, level=None, lang=None, embedder="auto")` reads the rule file (RON) and the
/// map (`.ron`, `.geojson`/`.json`, `.osm` or an IMDF folder). `embedder` is `"lexical"` (exact
/// words, synonyms, typos), `"minilm"` (word embeddings; run `scripts/fetch-model.sh` once) or
/// `"auto"` (minilm when the model folder is found, else lexical); `matcher` says which.
///
/// One engine may be shared by any number of threads; grounding releases the GIL.
#[pyclass(name = "Engine", module = "beliefnav", frozen)]
struct PyEngine {
    config: Config,
    current: RwLock<Arc<Engine>>,
}

impl PyEngine {
    fn engine(&self) -> Arc<Engine> {
        match self.current.read() {
            Ok(e) => e.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }
}

#[pymethods]
impl PyEngine {
    #[new]
    #[pyo3(signature = (rules, map, level=None, lang=None, embedder="auto"))]
    fn new(
        py: Python<'_>,
        rules: PathBuf,
        map: PathBuf,
        level: Option<String>,
        lang: Option<String>,
        embedder: &str,
    ) -> PyResult<Self> {
        if !matches!(embedder, "lexical" | "minilm" | "auto") {
            return Err(PyValueError::new_err(format!(
                "embedder must be \"lexical\", \"minilm\" or \"auto\", not {embedder:?}"
            )));
        }
        let config = Config {
            rules,
            map,
            level,
            lang,
            embedder: embedder.to_string(),
        };
        let engine = detached(py, || config.build())?;
        Ok(PyEngine {
            config,
            current: RwLock::new(Arc::new(engine)),
        })
    }

    /// Grounds a destination phrase; returns the object `beliefnav eval --format json` prints
    /// (`schema_version`, `status`, `goal`, `top`, `question`, `plan`, `pose`, `trace`, ...).
    ///
    /// `at=(x, y, heading_deg)` is the robot's pose in map metres and degrees counter-clockwise
    /// from +x (the frame of "on your left"); `from_area` the area id it stands in (default: the
    /// area at `at`, else the map's start). Raises `ParseError` for a phrase that cannot be
    /// read, `MapError` for an unknown `from_area`.
    #[pyo3(signature = (phrase, at=None, from_area=None))]
    fn ground(
        &self,
        py: Python<'_>,
        phrase: &str,
        at: Option<(f64, f64, f64)>,
        from_area: Option<&str>,
    ) -> PyResult<PyObject> {
        let engine = self.engine();
        let json = detached(py, || ground_json(&engine, phrase, at, from_area))?;
        from_json(py, &json)
    }

    /// The shortest door path from area `from_area` (None: the map's start) to area `to_area`,
    /// as the `plan` of a grounding (`planner`, `from`, `areas`, `waypoints`, `length`), or
    /// None when no door path joins them. Raises `MapError` for an unknown id.
    #[pyo3(signature = (from_area, to_area))]
    fn plan(&self, py: Python<'_>, from_area: Option<&str>, to_area: &str) -> PyResult<PyObject> {
        let engine = self.engine();
        let json = detached(py, || {
            let map_err = |e: beliefnav_engine::map::MapError| Failure::of(Kind::Map, &e);
            let from = match from_area {
                Some(id) => engine.map.require(id, "from_area").map_err(map_err)?,
                None => engine.map.start.ok_or_else(|| {
                    Failure::plain(Kind::Map, "the map has no start area: give from_area")
                })?,
            };
            let to = engine.map.require(to_area, "to_area").map_err(map_err)?;
            to_json(&engine.plan_between(from, to, Planner::Shortest))
        })?;
        from_json(py, &json)
    }

    /// Validates the rule file and the map as `beliefnav check --rules R --map M` does: a list
    /// of dicts with `severity` ("error" or "warning"), `code`, `message`, `help`, `span`
    /// (`[start, end]` byte offsets into `file`, or None), `area` and `file`. Empty when all is
    /// well. Reads the files again (they may have changed since the engine was built).
    fn check(&self, py: Python<'_>) -> PyResult<PyObject> {
        let config = self.config.clone();
        let json = detached(py, move || {
            let max = limits::DEFAULT_MAX_FILE_BYTES;
            let mut findings: Vec<serde_json::Value> =
                check::check_rules_file_with(&config.rules, max)
                    .findings
                    .iter()
                    .map(finding_json)
                    .collect();
            let loaded = Rules::load_limited(&config.rules, max).ok();
            let params = loaded
                .as_ref()
                .map(|r| r.file.map.clone())
                .unwrap_or_default();
            let known = check::known_categories(loaded.as_ref().map(|r| &r.file));
            let report =
                check::check_map_file_with(&config.map, &config.load_options(), &params, &known);
            findings.extend(report.findings.iter().map(finding_json));
            to_json(&findings)
        })?;
        from_json(py, &json)
    }

    /// Reads the rule file and the map again and swaps the new engine in; groundings already
    /// running finish on the old one. When loading fails the old engine stays and the error
    /// (`RulesError`, `MapError`) is raised.
    fn reload(&self, py: Python<'_>) -> PyResult<()> {
        let engine = detached(py, || self.config.build())?;
        let mut slot = match self.current.write() {
            Ok(s) => s,
            Err(poisoned) => poisoned.into_inner(),
        };
        *slot = Arc::new(engine);
        Ok(())
    }

    /// The word matcher in use: "lexical" or "minilm".
    #[getter]
    fn matcher(&self) -> &'static str {
        self.engine().matcher.name()
    }

    /// The ids of the map's areas, in map order.
    #[getter]
    fn areas(&self) -> Vec<String> {
        self.engine()
            .map
            .areas
            .iter()
            .map(|a| a.id.clone())
            .collect()
    }

    /// The rule file path given.
    #[getter]
    fn rules_path(&self) -> String {
        self.config.rules.display().to_string()
    }

    /// The map path given.
    #[getter]
    fn map_path(&self) -> String {
        self.config.map.display().to_string()
    }

    fn __repr__(&self) -> String {
        let e = self.engine();
        format!(
            "beliefnav.Engine({:?}, {:?}, areas={}, matcher={:?})",
            self.config.rules.display().to_string(),
            self.config.map.display().to_string(),
            e.map.areas.len(),
            e.matcher.name()
        )
    }
}

/// Whether the minilm model folder is there (what `embedder="auto"` looks for).
#[pyfunction]
fn minilm_available() -> bool {
    // `$BELIEFNAV_MODEL_DIR`, else `${XDG_CACHE_HOME:-~/.cache}/beliefnav/minilm`, complete.
    beliefnav_embed::ModelDir::locate().is_ok()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyEngine>()?;
    m.add_function(wrap_pyfunction!(minilm_available, m)?)?;
    m.add("Error", py.get_type::<Error>())?;
    m.add("ParseError", py.get_type::<ParseError>())?;
    m.add("MapError", py.get_type::<MapError>())?;
    m.add("RulesError", py.get_type::<RulesError>())?;
    m.add("SCHEMA_VERSION", SCHEMA_VERSION)?;
    Ok(())
}
