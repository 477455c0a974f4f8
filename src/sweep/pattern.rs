//! The greedy pattern search of thesis Sec. 3.5 over any numeric keys of a scenario: for
//! each parameter in turn, `+Δ` and `−Δ` are tried (side by side, on two threads); an
//! improving change is taken at once and pushed on in its direction while it keeps
//! improving; when a whole pass improves nothing, every `Δ` is halved, down to its
//! `min_step`. A run that fails or falls (`fell` in its summary) does not improve,
//! unless a `shortfall` prices it. Only the ±Δ pair of a greedy step is independent, so
//! two evaluations run at once: the search is inherently sequential (many searches, e.g.
//! from several starts, are what a sweep spreads over cores or a cluster).
//!
//! ```toml
//! base_file = "trajectory-walk.toml"
//! cost = "cost"          # the summary key to minimise
//! evaluations = 1000     # the budget, the first run included
//! [[parameters]]
//! key = "gait.legs.hip.a1"
//! step = 0.02
//! min_step = 0.00125
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{Result, SweepError};
use crate::scenario::{self, Override};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    pub key: String,
    /// The first grid size Δ.
    pub step: f64,
    /// The search stops halving below this.
    pub min_step: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatternSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_file: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub base: toml::Table,
    /// The summary key minimised.
    pub cost: String,
    /// At most this many evaluations, the starting point's included.
    pub evaluations: usize,
    pub parameters: Vec<Parameter>,
    /// Count runs that fall short of targets (falls included) at a price instead of
    /// refusing them, so that a search can climb from a start that falls.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shortfall: Vec<Shortfall>,
}

/// `cost + Σ per_unit × max(0, target − summary[key])`, e.g. per step short of the walk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shortfall {
    pub key: String,
    pub target: f64,
    pub per_unit: f64,
}

/// One evaluation: where, what it cost (`None`: it failed or fell), and why.
#[derive(Clone, Debug, Serialize)]
pub struct Evaluation {
    pub index: usize,
    pub values: Vec<f64>,
    pub cost: Option<f64>,
    /// The run fell (or failed), whether or not a shortfall priced it.
    pub fell: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// What a search found.
#[derive(Clone, Debug, Serialize)]
pub struct PatternSummary {
    pub evaluations: usize,
    /// Evaluations that failed or fell.
    pub falls: usize,
    /// Whether the best point walks without falling.
    pub best_fell: bool,
    pub initial_cost: f64,
    /// Whether the start fell (its cost then priced by the shortfall).
    pub initial_fell: bool,
    pub best_cost: f64,
    /// The best's cost below the start's; none when the start fell, whose priced cost is
    /// not a cost of walking.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub improvement_percent: Option<f64>,
    /// Passes over the parameters, and how often the grid was halved.
    pub passes: usize,
    pub halvings: usize,
    pub wall_s: f64,
    pub simulations_per_second: f64,
    /// The best point's parameter values, by key.
    pub best: Vec<(String, f64)>,
    /// The best scenario, a file `gaitlab run` and `--config` read.
    pub best_scenario: PathBuf,
    pub log: PathBuf,
}

/// A spec read from its file, with its base scenario's text.
pub struct Pattern {
    pub spec: PatternSpec,
    pub file: String,
    pub base_text: String,
    pub base_name: String,
}

impl Pattern {
    pub fn read(path: &Path) -> Result<Pattern> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| SweepError::Io { file: file.clone(), message: format!("cannot read: {e}") })?;
        let spec: PatternSpec = toml::from_str(&text).map_err(|e| SweepError::Spec { file: file.clone(), message: e.to_string() })?;
        let (text, base_name) = super::base_of(path, &file, spec.base_file.as_ref(), &spec.base)?;
        // The search moves the effective settings (a designed gait included): its base is
        // the base scenario's echo, complete.
        let (echo, _) = scenario::echo_text(&text, &base_name)?;
        let base_text = toml::to_string(&echo).map_err(|e| SweepError::Spec { file: base_name.clone(), message: e.to_string() })?;
        let bad = |message: String| SweepError::Spec { file: file.clone(), message };
        if spec.parameters.is_empty() {
            return Err(bad("no [[parameters]]".into()));
        }
        for p in &spec.parameters {
            if !(p.step > 0.0 && p.min_step > 0.0 && p.min_step <= p.step && p.step.is_finite()) {
                return Err(bad(format!(
                    "parameter `{}`: need 0 < min_step <= step, got step {} and min_step {}",
                    p.key, p.step, p.min_step
                )));
            }
        }
        crate::range::count("evaluations", spec.evaluations, 1, 1_000_000).map_err(|e| bad(e.to_string()))?;
        Ok(Pattern { spec, file, base_text, base_name })
    }

    /// The base scenario's values of the parameters.
    pub fn start(&self) -> Result<Vec<f64>> {
        let (echo, _) = scenario::echo_text(&self.base_text, &self.base_name)?;
        self.spec
            .parameters
            .iter()
            .map(|p| {
                p.key.split('.').try_fold(&echo, |v, k| v.get(k)).and_then(|v| v.as_f64()).ok_or_else(|| SweepError::Spec {
                    file: self.file.clone(),
                    message: format!("parameter `{}` is not a number of the scenario", p.key),
                })
            })
            .collect()
    }

    fn evaluate(&self, index: usize, values: &[f64]) -> (Evaluation, Option<serde_json::Value>) {
        let overrides: Vec<Override> = self
            .spec
            .parameters
            .iter()
            .zip(values)
            .map(|(p, v)| Override { key: p.key.clone(), value: toml::Value::Float(*v), text: format!("{}={v}", p.key) })
            .collect();
        let mut fell = false;
        let number = |summary: &serde_json::Value, key: &str| summary.get(key).and_then(|v| v.as_f64());
        let (cost, failure, scenario) = match scenario::run_text(&self.base_text, &self.base_name, &overrides) {
            Err(e) => (None, Some(e.to_string()), None),
            Ok((echo, summary)) if !self.spec.shortfall.is_empty() => {
                fell = summary.get("fell").and_then(|f| f.as_bool()) == Some(true);
                let priced = self.spec.shortfall.iter().try_fold(0.0, |sum, s| {
                    number(&summary, &s.key).map(|reached| sum + s.per_unit * (s.target - reached).max(0.0)).ok_or(&s.key)
                });
                match (number(&summary, &self.spec.cost), priced) {
                    (Some(c), Ok(price)) => (Some(c + price), None, Some(echo)),
                    (None, _) => (None, Some(format!("no number `{}` in the summary", self.spec.cost)), None),
                    (_, Err(key)) => (None, Some(format!("no number `{key}` in the summary")), None),
                }
            }
            Ok((echo, summary)) => {
                if summary.get("fell").and_then(|f| f.as_bool()) == Some(true) {
                    (None, Some(summary.get("stop_reason").and_then(|r| r.as_str()).unwrap_or("fell").to_string()), None)
                } else {
                    match summary.get(&self.spec.cost).and_then(|c| c.as_f64()) {
                        Some(c) => (Some(c), None, Some(echo)),
                        None => (None, Some(format!("no number `{}` in the summary", self.spec.cost)), None),
                    }
                }
            }
        };
        let fell = cost.is_none() || fell;
        (Evaluation { index, values: values.to_vec(), cost, fell, failure }, scenario)
    }
}

/// The evaluations so far, each written to the log as it is made.
struct Log<'a> {
    count: usize,
    falls: usize,
    budget: usize,
    writer: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
    progress: &'a (dyn Fn(usize, usize) + Sync),
}

impl Log<'_> {
    fn record(&mut self, e: &Evaluation) -> Result<()> {
        use std::io::Write;
        self.count += 1;
        if e.fell {
            self.falls += 1;
        }
        writeln!(self.writer, "{}", serde_json::to_string(e).unwrap_or_default())
            .map_err(|err| SweepError::Io { file: self.path.display().to_string(), message: err.to_string() })?;
        (self.progress)(self.count, self.budget);
        Ok(())
    }
}

/// An objective: `(index, x)` to the evaluation and what to keep if it is the best.
pub type Objective<'a, S> = dyn Fn(usize, &[f64]) -> (Evaluation, Option<S>) + Sync + 'a;

/// Where a descent ended: the best point, its cost and what came with it (the scenario).
pub struct Descent<S> {
    pub best: Vec<f64>,
    pub best_cost: f64,
    pub best_extra: S,
    pub best_fell: bool,
    pub initial_cost: f64,
    pub initial_fell: bool,
    pub evaluations: usize,
    pub passes: usize,
    pub halvings: usize,
}

/// The greedy search itself, over any objective: `evaluate(index, x)` gives the
/// evaluation (its cost `None` if refused) and what to keep of the best; `record` sees
/// every evaluation in order. The ±Δ pair of each parameter runs side by side.
pub fn descend<S: Send + Default>(
    start: Vec<f64>,
    parameters: &[Parameter],
    budget: usize,
    evaluate: &Objective<S>,
    record: &mut dyn FnMut(&Evaluation) -> Result<()>,
) -> Result<std::result::Result<Descent<S>, Evaluation>> {
    let mut count = 0usize;
    let mut note = |e: &Evaluation, count: &mut usize| {
        *count += 1;
        record(e)
    };
    let mut x = start;
    let mut steps: Vec<f64> = parameters.iter().map(|q| q.step).collect();
    let (mut passes, mut halvings) = (0usize, 0usize);
    let (first, first_extra) = evaluate(0, &x);
    note(&first, &mut count)?;
    let Some(initial) = first.cost else { return Ok(Err(first)) };
    let (mut best, mut best_extra, mut best_fell) = (initial, first_extra.unwrap_or_default(), first.fell);
    let first_fell = first.fell;
    'search: while count < budget {
        passes += 1;
        let mut improved = false;
        for i in 0..x.len() {
            if budget - count < 2 {
                break 'search;
            }
            let trial = |sign: f64| {
                let mut y = x.clone();
                y[i] += sign * steps[i];
                y
            };
            let (up, down) = (trial(1.0), trial(-1.0));
            let ((a, sa), (b, sb)) = rayon::join(|| evaluate(count, &up), || evaluate(count + 1, &down));
            note(&a, &mut count)?;
            note(&b, &mut count)?;
            let better = [(a, sa, 1.0), (b, sb, -1.0)]
                .into_iter()
                .filter(|(e, _, _)| e.cost.is_some_and(|c| c < best))
                .min_by(|u, v| u.0.cost.partial_cmp(&v.0.cost).expect("finite costs"));
            let Some((e, s, sign)) = better else { continue };
            (x, best, best_extra, best_fell, improved) = (e.values, e.cost.expect("improving"), s.unwrap_or_default(), e.fell, true);
            // Keep pushing this parameter while it improves.
            while count < budget {
                let mut y = x.clone();
                y[i] += sign * steps[i];
                let (e, s) = evaluate(count, &y);
                note(&e, &mut count)?;
                match e.cost {
                    Some(c) if c < best => (x, best, best_extra, best_fell) = (y, c, s.unwrap_or_default(), e.fell),
                    _ => break,
                }
            }
        }
        if !improved {
            if steps.iter().zip(parameters).all(|(s, q)| 0.5 * s < q.min_step) {
                break;
            }
            for (s, q) in steps.iter_mut().zip(parameters) {
                *s = (0.5 * *s).max(q.min_step);
            }
            halvings += 1;
        }
    }
    Ok(Ok(Descent {
        best: x,
        best_cost: best,
        best_extra,
        best_fell,
        initial_cost: initial,
        initial_fell: first_fell,
        evaluations: count,
        passes,
        halvings,
    }))
}

/// Runs the search, its evaluations logged to `out/evaluations.jsonl` and the best
/// scenario written to `out/best.toml`; `progress(evaluations, budget)` after each.
pub fn search(p: &Pattern, out: &Path, budget: Option<usize>, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<PatternSummary> {
    use std::io::Write;
    let io = |path: &Path, e: std::io::Error| SweepError::Io { file: path.display().to_string(), message: e.to_string() };
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let path = out.join("evaluations.jsonl");
    let writer = std::io::BufWriter::new(std::fs::File::create(&path).map_err(|e| io(&path, e))?);
    let budget = budget.unwrap_or(p.spec.evaluations).min(p.spec.evaluations);
    let mut log = Log { count: 0, falls: 0, budget, writer, path, progress };
    let wall = std::time::Instant::now();
    let d = match descend(p.start()?, &p.spec.parameters, budget, &|i, x| p.evaluate(i, x), &mut |e| log.record(e))? {
        Ok(d) => d,
        Err(first) => {
            return Err(SweepError::Spec {
                file: p.file.clone(),
                message: format!("the starting point fails: {}", first.failure.unwrap_or_default()),
            });
        }
    };
    log.writer.flush().map_err(|e| io(&log.path, e))?;
    let best_path = out.join("best.toml");
    let toml_text = toml::to_string(&d.best_extra).unwrap_or_default();
    std::fs::write(&best_path, toml_text).map_err(|e| io(&best_path, e))?;
    let wall_s = wall.elapsed().as_secs_f64();
    Ok(PatternSummary {
        evaluations: d.evaluations,
        falls: log.falls,
        best_fell: d.best_fell,
        initial_cost: d.initial_cost,
        best_cost: d.best_cost,
        initial_fell: d.initial_fell,
        improvement_percent: (!d.initial_fell).then(|| 100.0 * (d.initial_cost - d.best_cost) / d.initial_cost),
        passes: d.passes,
        halvings: d.halvings,
        wall_s,
        simulations_per_second: d.evaluations as f64 / wall_s.max(1e-9),
        best: p.spec.parameters.iter().map(|q| q.key.clone()).zip(d.best).collect(),
        best_scenario: best_path,
        log: log.path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quadratic(centre: &[f64]) -> impl Fn(usize, &[f64]) -> (Evaluation, Option<()>) + Sync + '_ {
        move |index, x| {
            let cost = x.iter().zip(centre).map(|(a, c)| (a - c) * (a - c)).sum::<f64>();
            (Evaluation { index, values: x.to_vec(), cost: Some(cost), fell: false, failure: None }, Some(()))
        }
    }

    fn parameters(n: usize, step: f64, min_step: f64) -> Vec<Parameter> {
        (0..n).map(|i| Parameter { key: format!("x{i}"), step, min_step }).collect()
    }

    /// A separable quadratic whose minimum lies off the grid: the search ends within the
    /// last grid size of it in every coordinate, having halved down to `min_step`.
    #[test]
    fn the_greedy_search_finds_a_quadratic_minimum_to_its_grid() {
        let centre = [0.37, -1.21, 2.05];
        let params = parameters(3, 0.5, 0.01);
        let mut seen = Vec::new();
        let d = descend(vec![0.0; 3], &params, 10_000, &quadratic(&centre), &mut |e| {
            seen.push(e.index);
            Ok(())
        })
        .unwrap()
        .ok()
        .unwrap();
        for (x, c) in d.best.iter().zip(centre) {
            assert!((x - c).abs() <= 0.01, "{x} against {c}");
        }
        assert!(d.halvings >= 5, "0.5 halves to under 0.02 in six halvings, got {}", d.halvings);
        assert_eq!(d.evaluations, seen.len());
        assert!(d.best_cost < d.initial_cost);
    }

    /// The budget bounds the evaluations, and refused points never become the best.
    #[test]
    fn the_budget_holds_and_refused_points_never_win() {
        let centre = [3.0, 3.0];
        let q = quadratic(&centre);
        // Refuse everything beyond x0 = 1: the best stays at or below it.
        let refusing = |i: usize, x: &[f64]| {
            let (mut e, s) = q(i, x);
            if x[0] > 1.0 + 1e-12 {
                e.cost = None;
                e.fell = true;
            }
            (e, s)
        };
        let params = parameters(2, 0.25, 0.25);
        let d = descend(vec![0.0, 0.0], &params, 25, &refusing, &mut |_| Ok(())).unwrap().ok().unwrap();
        assert!(d.evaluations <= 25);
        assert!(d.best[0] <= 1.0 + 1e-12, "{:?}", d.best);
        // Coordinate 1 is free: with the budget left it walks on toward 3.
        assert!(d.best[1] > 0.0);
    }
}
