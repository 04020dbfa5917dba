//! `heavecomp._heavecomp`: the Rust library seen from Python. The Python package
//! (`python/heavecomp/`) wraps it in documented classes; this layer converts values, releases
//! the interpreter lock while Rust works, and turns Ctrl-C into the library's own interruption.
//!
//! Values cross as JSON text (`json.loads` on the Python side gives every number the bits
//! Rust's shortest round-trip digits name), time series as one NumPy array per column (one copy
//! from the rows into the array's own buffer).

use heavecomp::study::keypath::{KeyPath, Target};
use heavecomp::study::{Study, StudyError};
use numpy::IntoPyArray;
use pyo3::exceptions::{PyKeyboardInterrupt, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// An exception of the Python package's own (`heavecomp._errors`): `StudyError` for input the
/// study cannot take (the CLI's exit code 2), `RunError` for work that failed (exit 1).
fn raise(py: Python<'_>, class: &str, message: String, file: Option<String>, errors: Vec<(String, String)>) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let cls = py.import("heavecomp._errors")?.getattr(class)?;
        let e = cls.call1((message.clone(), file, errors))?;
        Ok(PyErr::from_value(e))
    })();
    made.unwrap_or_else(|e| e)
}

/// The Python exception of a library error.
fn py_error(py: Python<'_>, e: heavecomp::Error) -> PyErr {
    match e.exit_code() {
        130 => PyKeyboardInterrupt::new_err(e.to_string()),
        2 => {
            let (file, errors) = match &e {
                heavecomp::Error::Study(s) => study_error_parts(s),
                _ => (None, Vec::new()),
            };
            raise(py, "StudyError", e.to_string(), file, errors)
        }
        _ => raise(py, "RunError", e.to_string(), None, Vec::new()),
    }
}

fn study_error_parts(s: &StudyError) -> (Option<String>, Vec<(String, String)>) {
    (Some(s.file.display().to_string()), s.errors.iter().map(|k| (k.key.clone(), k.message.clone())).collect())
}

fn study_error(py: Python<'_>, s: StudyError) -> PyErr {
    let (file, errors) = study_error_parts(&s);
    raise(py, "StudyError", s.to_string(), file, errors)
}

/// `json.loads(text)`.
fn from_json<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python value as a TOML value (a number, a flag, a name, a list of them).
fn to_toml(v: &Bound<'_, PyAny>, existing: Option<&toml::Value>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract()?;
        return Ok(match existing {
            Some(toml::Value::Float(_)) => toml::Value::Float(i as f64),
            _ => toml::Value::Integer(i),
        });
    }
    if v.is_instance_of::<PyFloat>() {
        let f: f64 = v.extract()?;
        return Ok(match existing {
            Some(toml::Value::Integer(_)) if f.fract() == 0.0 => toml::Value::Integer(f as i64),
            _ => toml::Value::Float(f),
        });
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        return Ok(toml::Value::Array(items.iter().map(|x| to_toml(x, None)).collect::<PyResult<_>>()?));
    }
    Err(PyTypeError::new_err(format!(
        "a study value is a bool, int, float, str or a list of them, not {}",
        v.get_type().name()?
    )))
}

/// Runs `work` with the interpreter lock released, on a thread of its own, while this thread
/// watches for Ctrl-C (and calls `on_tick` every 50 ms with the lock held). Ctrl-C asks every
/// run to stop (the CLI's interruption path: nothing half-done is written) and raises
/// `KeyboardInterrupt` once the work has stopped.
fn interruptible<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce() -> heavecomp::Result<T> + Send,
    mut on_tick: impl FnMut(Python<'_>) -> PyResult<()>,
) -> PyResult<T> {
    heavecomp::interrupt::clear();
    let done = AtomicBool::new(false);
    let mut interrupted: Option<PyErr> = None;
    let mut callback_error: Option<PyErr> = None;
    let result = std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let r = match threads {
                Some(n) => match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
                    Ok(pool) => pool.install(work),
                    Err(e) => Err(heavecomp::Error::Invalid(format!("threads = {n}: {e}"))),
                },
                None => work(),
            };
            done.store(true, Ordering::SeqCst);
            r
        });
        while !done.load(Ordering::SeqCst) {
            if let Err(e) = py.check_signals() {
                heavecomp::interrupt::request();
                interrupted.get_or_insert(e);
            }
            if callback_error.is_none()
                && interrupted.is_none()
                && let Err(e) = on_tick(py)
            {
                // a failing progress callback stops the work as Ctrl-C does
                heavecomp::interrupt::request();
                callback_error = Some(e);
            }
            py.detach(|| std::thread::sleep(std::time::Duration::from_millis(50)));
        }
        // the last tick sees the finished work
        if callback_error.is_none()
            && interrupted.is_none()
            && let Err(e) = on_tick(py)
        {
            callback_error = Some(e);
        }
        py.detach(|| worker.join())
    });
    heavecomp::interrupt::clear();
    let result = result.unwrap_or_else(|p| std::panic::resume_unwind(p));
    if let Some(e) = callback_error {
        return Err(e);
    }
    match (result, interrupted) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        (Err(e), None) => Err(py_error(py, e)),
    }
}

/// A loaded, checked study.
#[pyclass(module = "heavecomp._heavecomp", name = "Study", frozen)]
struct PyStudy {
    study: Study,
}

/// The table a key path's key is declared in, and the key (`design.cylinder`, `bore_mm`).
fn declared_table(k: &KeyPath) -> (String, String) {
    let (prefix, parts): (&str, &[String]) = match &k.target {
        Target::Design(p) => ("design", p),
        Target::Case(_, p) => ("case", p),
        Target::Study(p) => ("", p),
    };
    let (last, head) = parts.split_last().expect("a key path has a key");
    let mut table: Vec<&str> = Vec::new();
    if !prefix.is_empty() {
        table.push(prefix);
    }
    table.extend(head.iter().map(String::as_str));
    (table.join("."), last.clone())
}

#[pymethods]
impl PyStudy {
    /// Loads a study from a file (a path, or a string naming an existing `.toml` file) or from
    /// TOML text (named `<string>.toml` in messages; relative paths in it resolve from the
    /// working folder).
    #[staticmethod]
    fn load(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text: Option<String> = source.extract::<String>().ok();
        let path: Option<PathBuf> = match &text {
            Some(t) if !t.contains('\n') && (t.ends_with(".toml") || Path::new(t).is_file()) => Some(PathBuf::from(t)),
            Some(_) => None,
            None => Some(source.extract::<PathBuf>()?),
        };
        let loaded = match (&path, &text) {
            (Some(p), _) => heavecomp::study::load(p),
            (None, Some(t)) => heavecomp::study::parse(Path::new("<string>.toml"), t),
            (None, None) => unreachable!("a path or text"),
        };
        loaded.map(|study| PyStudy { study }).map_err(|e| study_error(py, e))
    }

    /// The study's name (`[study] name`).
    #[getter]
    fn name(&self) -> String {
        self.study.meta.name.clone()
    }

    /// Where the study came from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.study.path.clone()
    }

    /// The designs' names, in the file's order.
    #[getter]
    fn designs(&self) -> Vec<String> {
        self.study.designs.iter().map(|d| d.head.name.clone()).collect()
    }

    /// The load cases' names.
    #[getter]
    fn cases(&self) -> Vec<String> {
        self.study.cases.iter().map(|c| c.spec.name.clone()).collect()
    }

    /// The study's tasks.
    #[getter]
    fn tasks(&self) -> Vec<String> {
        self.study.meta.tasks.iter().map(|t| t.name().to_string()).collect()
    }

    /// The study as TOML text (with any values set from Python).
    fn to_toml(&self) -> String {
        toml::to_string(&self.study.document).unwrap_or_default()
    }

    /// The value of `key` (a `[[variable]]` key path) in design `design`: as the study file
    /// sets it, else its declared default (`None` when the key is unset by default).
    fn get<'py>(&self, py: Python<'py>, key: &str, design: &str) -> PyResult<Bound<'py, PyAny>> {
        let k = KeyPath::parse(key).map_err(|e| py_error(py, e.into()))?;
        if let Some(v) = k.get_value(&self.study.document, design) {
            return from_json(py, &v);
        }
        check_entry(py, &self.study, &k, design)?;
        let (table, name) = declared_table(&k);
        let tables = heavecomp::study::schema::all_tables();
        let p =
            tables.iter().find(|t| t.table == table).and_then(|t| t.params.iter().find(|p| p.key == name)).ok_or_else(
                || {
                    raise(
                        py,
                        "StudyError",
                        format!("`{key}`: no such key (`{name}` is not a key of [{table}])"),
                        Some(self.study.path.display().to_string()),
                        vec![(key.to_string(), format!("`{name}` is not a key of [{table}]"))],
                    )
                },
            )?;
        match p.default {
            None => Err(raise(
                py,
                "StudyError",
                format!("`{key}` is required and the study does not set it"),
                Some(self.study.path.display().to_string()),
                vec![(key.to_string(), "required; not set".into())],
            )),
            Some("None") => Ok(py.None().into_bound(py)),
            Some(d) => {
                let pretty = heavecomp::study::params::pretty_default(d);
                match toml::from_str::<toml::Table>(&format!("v = {pretty}")) {
                    Ok(t) => from_json(py, &t["v"]),
                    Err(_) => Ok(PyString::new(py, pretty.trim_matches('"')).into_any()),
                }
            }
        }
    }

    /// A copy of the study with `key` (a `[[variable]]` key path) set to `value` in design
    /// `design`, checked as the study file would be: a key or value the study cannot take
    /// raises `StudyError` naming the key, and this study is unchanged.
    fn with_value(&self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>, design: &str) -> PyResult<Self> {
        let k = KeyPath::parse(key).map_err(|e| py_error(py, e.into()))?;
        check_entry(py, &self.study, &k, design)?;
        let existing = k.get_value(&self.study.document, design);
        let v = to_toml(value, existing.as_ref())?;
        let mut doc = self.study.document.clone();
        k.set_value(&mut doc, design, v).map_err(|e| py_error(py, e.into()))?;
        heavecomp::study::from_document(&self.study.path, doc)
            .map(|study| PyStudy { study })
            .map_err(|e| study_error(py, e))
    }

    /// Simulates design × case (all, or the one named) and gives, per run, a dict: `design`,
    /// `case`, `sea`, `summary` (as `summary.json`), `columns` and `series` (one NumPy array
    /// per column, full precision).
    #[pyo3(signature = (design=None, case=None, threads=None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        design: Option<String>,
        case: Option<String>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyList>> {
        let sel = heavecomp::runs::Selection { design, case };
        let study = &self.study;
        let runs = interruptible(
            py,
            threads,
            || heavecomp::runs::simulate(study, &sel, false).map_err(heavecomp::Error::from),
            |_| Ok(()),
        )?;
        let out = PyList::empty(py);
        for f in &runs {
            let d = PyDict::new(py);
            d.set_item("design", &f.design)?;
            d.set_item("case", &f.case)?;
            d.set_item("sea", &f.sea)?;
            d.set_item("summary", from_json(py, &f.summary_json())?)?;
            d.set_item("columns", f.result.columns.clone())?;
            let series = PyDict::new(py);
            for (k, c) in f.result.columns.iter().enumerate() {
                let col = f
                    .result
                    .rows
                    .column_from(k, 0)
                    .map_err(|e| py_error(py, heavecomp::Error::Failed(e.to_string())))?;
                series.set_item(*c, col.into_pyarray(py))?;
            }
            d.set_item("series", series)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// The linear figures of every design × case (as `inspect.json`).
    fn inspect<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let study = &self.study;
        let figures = interruptible(py, None, || heavecomp::analysis::inspect(study).map_err(Into::into), |_| Ok(()))?;
        from_json(py, &figures)
    }

    /// Runs one task of the study (`size`, `optimise`, `tune`, `sweep`, …) into `out` as
    /// `heavecomp run` would, with `progress(evaluations)` called as an optimiser's evaluations
    /// finish; gives the lines the CLI prints.
    #[pyo3(signature = (task, out, progress=None, threads=None))]
    fn run_task(
        &self,
        py: Python<'_>,
        task: &str,
        out: PathBuf,
        progress: Option<Bound<'_, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<Vec<String>> {
        let t: heavecomp::study::schema::Task = serde_json::from_value(serde_json::Value::String(task.into()))
            .map_err(|_| {
                raise(py, "StudyError", format!("`{task}` is not a task"), None, vec![("task".into(), task.into())])
            })?;
        let mut doc = self.study.document.clone();
        if let Some(s) = doc.get_mut("study").and_then(|s| s.as_table_mut()) {
            s.insert("tasks".into(), toml::Value::Array(vec![toml::Value::String(t.name().into())]));
        }
        let study = heavecomp::study::from_document(&self.study.path, doc).map_err(|e| study_error(py, e))?;
        run_study(py, &study, &out, progress, threads)
    }
}

/// `heavecomp run`'s work on `study` into `out`, interruptible, with an optimiser's progress.
fn run_study(
    py: Python<'_>,
    study: &Study,
    out: &Path,
    progress: Option<Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Vec<String>> {
    let counter = indicatif::ProgressBar::hidden();
    let opts = heavecomp::optimise::RunOptions { evaluation_counter: Some(counter.clone()), ..Default::default() };
    let mut shown = 0u64;
    interruptible(
        py,
        threads,
        || heavecomp::tasks::run_all(study, out, &opts),
        |_| {
            let n = counter.position();
            if let Some(cb) = &progress
                && n != shown
            {
                shown = n;
                cb.call1((n,))?;
            }
            Ok(())
        },
    )
}

/// The design or case a key path names must be in the study.
fn check_entry(py: Python<'_>, s: &Study, k: &KeyPath, design: &str) -> PyResult<()> {
    let (what, name, have): (&str, &str, Vec<String>) = match &k.target {
        Target::Design(_) => ("design", design, s.designs.iter().map(|d| d.head.name.clone()).collect()),
        Target::Case(c, _) => ("case", c.as_str(), s.cases.iter().map(|c| c.spec.name.clone()).collect()),
        Target::Study(_) => return Ok(()),
    };
    if have.iter().any(|n| n == name) {
        return Ok(());
    }
    Err(raise(
        py,
        "StudyError",
        format!("`{}`: no {what} named `{name}`; the study has {}", k.key, have.join(", ")),
        Some(s.path.display().to_string()),
        vec![(k.key.clone(), format!("no {what} named `{name}`"))],
    ))
}

/// `heavecomp run STUDY --out OUT`: every task of the study file, the report included.
#[pyfunction]
#[pyo3(signature = (path, out=None, progress=None, threads=None))]
fn run(
    py: Python<'_>,
    path: PathBuf,
    out: Option<PathBuf>,
    progress: Option<Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Vec<String>> {
    let study = heavecomp::study::load(&path).map_err(|e| study_error(py, e))?;
    let out = out.unwrap_or_else(|| PathBuf::from("reports").join(&study.stem));
    run_study(py, &study, &out, progress, threads)
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _heavecomp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyStudy>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
