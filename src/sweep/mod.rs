//! Sweeps: one base scenario and axes over any of its keys, every point run on all cores,
//! the results written as they come so that an interrupted sweep resumes where it stopped.
//!
//! A spec (TOML):
//!
//! ```toml
//! base_file = "walk-default.toml"   # or an inline [base] table with `command = ...`
//! combine = "grid"                  # every combination of the axes; "zip": row by row
//! [[axes]]
//! key = "speed"
//! values = [0.6, 0.7]
//! [[axes]]
//! key = "slip.stiffness"
//! range = { from = 25000, to = 35000, steps = 3 }
//! [[axes]]
//! key = "slip.leg_angle"
//! random = { min = 0.28, max = 0.34, count = 4, seed = 7 }
//! ```
//!
//! Output, in the sweep's directory: `points.jsonl`, one line per point (`index`, its
//! `point` values, the effective `scenario` and the `summary`, or `error`), appended as
//! points finish; `results.csv`, a table of them by index. A point already in
//! `points.jsonl` is not run again; `shard = (i, n)` runs the points whose index is `i`
//! modulo `n`. `scripts/ray_sweep.py` runs the same points on a Ray cluster and writes the
//! same files.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

pub mod pattern;

use crate::scenario::{self, Override, ScenarioError};

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{file}: {message}")]
    Spec { file: String, message: String },
    #[error("{file}: {message}")]
    Io { file: String, message: String },
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

pub type Result<T> = std::result::Result<T, SweepError>;

/// How the axes combine into points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Combine {
    /// Every combination (the first axis varies slowest).
    #[default]
    Grid,
    /// The i-th value of every axis together (all axes of one length).
    Zip,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linspace {
    pub from: f64,
    pub to: f64,
    /// Values from `from` to `to` inclusive (2 or more).
    pub steps: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Random {
    pub min: f64,
    pub max: f64,
    pub count: usize,
    pub seed: u64,
}

/// One key and the values it takes: a list, an inclusive linear range, or seeded uniform
/// samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub key: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<toml::Value>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<Linspace>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random: Option<Random>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The base scenario's file, relative to the spec.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_file: Option<PathBuf>,
    /// Or the base scenario inline (with its `command`).
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub base: toml::Table,
    #[serde(default)]
    pub combine: Combine,
    pub axes: Vec<Axis>,
}

/// xorshift64*: reproducible samples without a dependency.
fn uniform(seed: u64, count: usize, min: f64, max: f64) -> Vec<f64> {
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    (0..count)
        .map(|_| {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            let u = (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
            min + (max - min) * u
        })
        .collect()
}

impl Axis {
    /// The values of this axis.
    pub fn values(&self, file: &str) -> Result<Vec<toml::Value>> {
        let bad = |message: String| SweepError::Spec { file: file.to_string(), message: format!("axis `{}`: {message}", self.key) };
        match (&self.values, &self.range, &self.random) {
            (Some(v), None, None) if !v.is_empty() => Ok(v.clone()),
            (None, Some(r), None) => {
                if r.steps < 2 || !r.from.is_finite() || !r.to.is_finite() {
                    return Err(bad(format!("a range needs finite ends and 2 or more steps, got {r:?}")));
                }
                Ok((0..r.steps).map(|i| toml::Value::Float(r.from + (r.to - r.from) * i as f64 / (r.steps - 1) as f64)).collect())
            }
            (None, None, Some(r)) => {
                if r.count == 0 || !(r.min.is_finite() && r.max.is_finite() && r.min <= r.max) {
                    return Err(bad(format!("random samples need min <= max and a count, got {r:?}")));
                }
                Ok(uniform(r.seed, r.count, r.min, r.max).into_iter().map(toml::Value::Float).collect())
            }
            _ => Err(bad("give exactly one of `values` (a non-empty list), `range` or `random`".into())),
        }
    }
}

/// A spec's base scenario, as its text and its name in messages: the file `base_file`
/// (relative to the spec) or the inline `[base]` table, one of them.
pub(crate) fn base_of(spec: &Path, file: &str, base_file: Option<&PathBuf>, base: &toml::Table) -> Result<(String, String)> {
    match (base_file, base.is_empty()) {
        (Some(b), true) => {
            let p = spec.parent().unwrap_or(Path::new(".")).join(b);
            let name = p.display().to_string();
            Ok((
                std::fs::read_to_string(&p).map_err(|e| SweepError::Io { file: name.clone(), message: format!("cannot read: {e}") })?,
                name,
            ))
        }
        (None, false) => Ok((toml::to_string(base).unwrap_or_default(), format!("{file} [base]"))),
        _ => Err(SweepError::Spec {
            file: file.to_string(),
            message: "give the base scenario as `base_file` or as a [base] table, one of them".into(),
        }),
    }
}

/// One point of a sweep: its index and the value of each axis key.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub index: usize,
    pub values: Vec<(String, toml::Value)>,
}

impl Point {
    pub fn overrides(&self) -> Vec<Override> {
        self.values.iter().map(|(k, v)| Override { key: k.clone(), value: v.clone(), text: format!("{k}={v}") }).collect()
    }
}

/// A spec read from its file, with its base scenario's text.
pub struct Sweep {
    pub spec: Spec,
    pub file: String,
    pub base_text: String,
    pub base_name: String,
}

impl Sweep {
    pub fn read(path: &Path) -> Result<Sweep> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| SweepError::Io { file: file.clone(), message: format!("cannot read: {e}") })?;
        let spec: Spec = toml::from_str(&text).map_err(|e| SweepError::Spec { file: file.clone(), message: e.to_string() })?;
        let (base_text, base_name) = base_of(path, &file, spec.base_file.as_ref(), &spec.base)?;
        if spec.axes.is_empty() {
            return Err(SweepError::Spec { file, message: "no [[axes]]".into() });
        }
        Ok(Sweep { spec, file, base_text, base_name })
    }

    /// Every point, in index order.
    pub fn points(&self) -> Result<Vec<Point>> {
        let axes: Vec<Vec<toml::Value>> = self.spec.axes.iter().map(|a| a.values(&self.file)).collect::<Result<_>>()?;
        let keys: Vec<String> = self.spec.axes.iter().map(|a| a.key.clone()).collect();
        let combos: Vec<Vec<toml::Value>> = match self.spec.combine {
            Combine::Zip => {
                let n = axes[0].len();
                if axes.iter().any(|a| a.len() != n) {
                    return Err(SweepError::Spec {
                        file: self.file.clone(),
                        message: "`combine = \"zip\"` needs axes of one length".into(),
                    });
                }
                (0..n).map(|i| axes.iter().map(|a| a[i].clone()).collect()).collect()
            }
            Combine::Grid => axes.iter().fold(vec![Vec::new()], |acc, axis| {
                acc.iter().flat_map(|prefix| axis.iter().map(move |v| [prefix.clone(), vec![v.clone()]].concat())).collect()
            }),
        };
        Ok(combos.into_iter().enumerate().map(|(index, vals)| Point { index, values: keys.iter().cloned().zip(vals).collect() }).collect())
    }

    /// Runs one point in this process: its JSON line.
    pub fn run_point(&self, p: &Point) -> serde_json::Value {
        let values: serde_json::Map<String, serde_json::Value> =
            p.values.iter().map(|(k, v)| (k.clone(), serde_json::to_value(v).unwrap_or_default())).collect();
        let mut line = serde_json::json!({ "index": p.index, "point": values });
        match scenario::run_text(&self.base_text, &self.base_name, &p.overrides()) {
            Ok((scenario, summary)) => {
                line["scenario"] = scenario;
                line["summary"] = summary;
            }
            Err(e) => line["error"] = serde_json::Value::String(e.to_string()),
        }
        line
    }
}

/// The indices already in a `points.jsonl`, and its lines.
pub fn done(jsonl: &Path) -> Result<BTreeMap<usize, serde_json::Value>> {
    let mut out = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(jsonl) else { return Ok(out) };
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        // A line cut by an interruption is run again.
        let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else { continue };
        if let Some(i) = v.get("index").and_then(|i| i.as_u64()) {
            out.insert(i as usize, v);
        }
    }
    Ok(out)
}

/// What a run of a sweep did.
#[derive(Clone, Debug, Serialize)]
pub struct SweepSummary {
    pub points: usize,
    /// Points of this shard run now.
    pub ran: usize,
    /// Points found done in `points.jsonl` and not run again.
    pub resumed: usize,
    /// Points (of all done) whose run failed.
    pub errors: usize,
    pub wall_s: f64,
    pub points_per_second: f64,
    pub threads: usize,
    pub out: PathBuf,
}

/// Runs the points of `shard` (`(i, n)`: index ≡ i mod n) not yet in `out/points.jsonl`
/// on `threads` threads (0: all cores), calling `progress(done, total)` as they finish;
/// then writes `out/results.csv` from every line.
pub fn run(
    sweep: &Sweep,
    out: &Path,
    shard: (usize, usize),
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepSummary> {
    use rayon::prelude::*;
    let io = |p: &Path, e: std::io::Error| SweepError::Io { file: p.display().to_string(), message: e.to_string() };
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let jsonl = out.join("points.jsonl");
    let already = done(&jsonl)?;
    let points = sweep.points()?;
    let mine: Vec<&Point> = points.iter().filter(|p| p.index % shard.1 == shard.0 && !already.contains_key(&p.index)).collect();
    let mut file = std::fs::OpenOptions::new().create(true).append(true).open(&jsonl).map_err(|e| io(&jsonl, e))?;
    // A line cut by an interruption ends here: the next line starts on its own.
    if std::fs::read(&jsonl).map_err(|e| io(&jsonl, e))?.last().is_some_and(|&b| b != b'\n') {
        writeln!(file).map_err(|e| io(&jsonl, e))?;
    }
    let file = Mutex::new(std::io::BufWriter::new(file));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Spec { file: sweep.file.clone(), message: e.to_string() })?;
    let count = AtomicUsize::new(0);
    let wall = std::time::Instant::now();
    let write_error = Mutex::new(None);
    pool.install(|| {
        mine.par_iter().for_each(|p| {
            let line = sweep.run_point(p);
            let mut f = file.lock().expect("the output lock");
            if let Err(e) = writeln!(f, "{line}").and_then(|()| f.flush()) {
                write_error.lock().expect("the error lock").get_or_insert(e);
            }
            drop(f);
            progress(count.fetch_add(1, Ordering::SeqCst) + 1, mine.len());
        })
    });
    if let Some(e) = write_error.into_inner().expect("the error lock") {
        return Err(io(&jsonl, e));
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let all = done(&jsonl)?;
    write_csv(sweep, &all, &out.join("results.csv"))?;
    Ok(SweepSummary {
        points: points.len(),
        ran: mine.len(),
        resumed: points.iter().filter(|p| p.index % shard.1 == shard.0).count() - mine.len(),
        errors: all.values().filter(|v| v.get("error").is_some()).count(),
        wall_s,
        points_per_second: mine.len() as f64 / wall_s.max(1e-9),
        threads: pool.current_num_threads(),
        out: out.to_path_buf(),
    })
}

fn csv_field(v: &serde_json::Value) -> String {
    let s = match v {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Null => String::new(),
        other => other.to_string(),
    };
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s }
}

/// `results.csv`: the index, each axis value, every top-level number, bool or string of
/// the summaries, and the error.
pub fn write_csv(sweep: &Sweep, lines: &BTreeMap<usize, serde_json::Value>, path: &Path) -> Result<()> {
    let axes: Vec<&String> = sweep.spec.axes.iter().map(|a| &a.key).collect();
    let mut columns = BTreeSet::new();
    for v in lines.values() {
        if let Some(m) = v.get("summary").and_then(|s| s.as_object()) {
            for (k, x) in m {
                if x.is_number() || x.is_boolean() || x.is_string() {
                    columns.insert(k.clone());
                }
            }
        }
    }
    let mut text = std::iter::once("index".to_string())
        .chain(axes.iter().map(|a| a.to_string()))
        .chain(columns.iter().cloned())
        .chain(["error".into()])
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for (i, v) in lines {
        let mut row = vec![i.to_string()];
        row.extend(axes.iter().map(|a| v.get("point").and_then(|p| p.get(a.as_str())).map(csv_field).unwrap_or_default()));
        row.extend(columns.iter().map(|c| v.get("summary").and_then(|s| s.get(c)).map(csv_field).unwrap_or_default()));
        row.push(v.get("error").map(csv_field).unwrap_or_default());
        text += &row.join(",");
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| SweepError::Io { file: path.display().to_string(), message: e.to_string() })
}
