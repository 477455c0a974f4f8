//! Vertical ground reaction forces of a walk against measured human ones (issue 6 asks
//! for the two humps of human walking): one stance's vertical force in body weights over
//! the stance's duration, from an OpenSim storage file of human walking and from a
//! simulated walk's per-foot loads, and the humps, valley and RMS difference between them.
//! Pure functions over plain data.
//!
//! The human file (`tests/data/referenceGRF.sto`) holds half a gait cycle starting
//! at a heel strike: the foot that strikes carries its stance to the file's end, and the
//! other foot's unloading at the start is, by left–right symmetry, how that stance ends.
//! The body weight is the mean total vertical force over the half cycle (a periodic gait
//! gains no vertical momentum).

use std::path::{Path, PathBuf};

/// Points a stance profile is sampled at, evenly from touchdown (0 %) to lift-off (100 %).
pub const PROFILE_POINTS: usize = 101;

/// A foot counts as on the ground above this fraction of body weight.
pub const CONTACT_BW: f64 = 0.03;

#[derive(Debug, thiserror::Error)]
pub enum GrfError {
    #[error("{file}: {what}")]
    File { file: String, what: String },
    #[error("{0}")]
    Data(String),
}

type Result<T> = std::result::Result<T, GrfError>;

/// Ground reaction forces read from an OpenSim storage file.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredGrf {
    pub source: PathBuf,
    pub time: Vec<f64>,
    /// Vertical force (N) under the left and the right foot.
    pub vertical: [Vec<f64>; 2],
}

/// One stance's vertical force (body weights) at [`PROFILE_POINTS`] instants from
/// touchdown to lift-off.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StanceProfile {
    pub duration_s: f64,
    pub force_bw: Vec<f64>,
}

/// The two humps and the valley of a stance profile: peaks over the first and the second
/// half of stance, the valley the least force between them; positions as fractions of
/// stance.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StanceShape {
    pub first_peak_bw: f64,
    pub first_peak_at: f64,
    pub valley_bw: f64,
    pub valley_at: f64,
    pub second_peak_bw: f64,
    pub second_peak_at: f64,
}

/// Reads an OpenSim `.sto` table (header lines up to `endheader`, then a tab- or
/// space-separated table with a `time` column) and its `ground_force_l_vy` and
/// `ground_force_r_vy` columns (y vertical, N).
pub fn read_sto(path: &Path) -> Result<MeasuredGrf> {
    let file = path.display().to_string();
    let bad = |what: String| GrfError::File { file: file.clone(), what };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let mut lines = text.lines().enumerate();
    lines.by_ref().find(|(_, l)| l.trim() == "endheader").ok_or_else(|| bad("no `endheader` line: not an OpenSim storage file".into()))?;
    let (_, header) = lines.next().ok_or_else(|| bad("no column header after `endheader`".into()))?;
    let names: Vec<&str> = header.split_whitespace().collect();
    let column = |name: &str| {
        names.iter().position(|n| *n == name).ok_or_else(|| bad(format!("no column `{name}` (columns: {})", names.join(", "))))
    };
    let (ct, cl, cr) = (column("time")?, column("ground_force_l_vy")?, column("ground_force_r_vy")?);
    let (mut time, mut left, mut right) = (Vec::new(), Vec::new(), Vec::new());
    for (i, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split_whitespace().collect();
        let value = |c: usize| -> Result<f64> {
            let cell =
                cells.get(c).ok_or_else(|| bad(format!("line {}: {} cells, no column {} (`{}`)", i + 1, cells.len(), c + 1, names[c])))?;
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("line {}, column `{}`: `{cell}` is not a number", i + 1, names[c])))
        };
        let t = value(ct)?;
        if time.last().is_some_and(|&last| t <= last) {
            return Err(bad(format!("line {}: time {t} does not increase", i + 1)));
        }
        time.push(t);
        left.push(value(cl)?);
        right.push(value(cr)?);
    }
    if time.len() < 3 {
        return Err(bad(format!("{} rows of data; a stance needs more", time.len())));
    }
    Ok(MeasuredGrf { source: path.to_path_buf(), time, vertical: [left, right] })
}

/// Trapezoidal mean of `f` over `t`.
fn mean(t: &[f64], f: &[f64]) -> f64 {
    let area: f64 = t.windows(2).zip(f.windows(2)).map(|(t, f)| 0.5 * (f[0] + f[1]) * (t[1] - t[0])).sum();
    area / (t[t.len() - 1] - t[0])
}

/// `f(t)` by linear interpolation (held at the ends).
fn interpolate(t: &[f64], f: &[f64], at: f64) -> f64 {
    let k = t.partition_point(|&x| x <= at);
    if k == 0 {
        return f[0];
    }
    if k == t.len() {
        return f[f.len() - 1];
    }
    let u = (at - t[k - 1]) / (t[k] - t[k - 1]);
    f[k - 1] + (f[k] - f[k - 1]) * u
}

/// The series `(t, f)` between `t0` and `t1` resampled at [`PROFILE_POINTS`], over `weight`.
fn profile(t: &[f64], f: &[f64], t0: f64, t1: f64, weight: f64) -> StanceProfile {
    let n = PROFILE_POINTS - 1;
    StanceProfile {
        duration_s: t1 - t0,
        force_bw: (0..=n).map(|i| interpolate(t, f, t0 + (t1 - t0) * i as f64 / n as f64) / weight).collect(),
    }
}

impl MeasuredGrf {
    /// The body weight (N): the mean total vertical force over the file.
    pub fn weight(&self) -> f64 {
        let total: Vec<f64> = self.vertical[0].iter().zip(&self.vertical[1]).map(|(l, r)| l + r).collect();
        mean(&self.time, &total)
    }

    /// The stance of a half gait cycle that starts at a heel strike: the striking foot's
    /// force to the end of the file, then the other foot's from the start until it leaves
    /// the ground (left–right symmetry). An error if the file does not start with one foot
    /// landing and the other leaving.
    pub fn half_cycle_stance(&self) -> Result<StanceProfile> {
        let w = self.weight();
        let v = &self.vertical;
        let on = |k: usize, i: usize| v[k][i] > CONTACT_BW * w;
        let bad = |what: &str| GrfError::File { file: self.source.display().to_string(), what: what.into() };
        let Some(strike) = (0..2).find(|&k| v[k][1] > v[k][0] && v[1 - k][1] < v[1 - k][0]) else {
            return Err(bad("the first rows do not show one foot landing while the other leaves: not a half cycle from a heel strike"));
        };
        let other = 1 - strike;
        let n = self.time.len();
        let landed = (0..n).find(|&i| on(strike, i)).ok_or_else(|| bad("the landing foot never carries load"))?;
        if (landed..n).any(|i| !on(strike, i)) {
            return Err(bad("the landing foot leaves the ground within the half cycle"));
        }
        let off = (0..n).find(|&i| !on(other, i)).ok_or_else(|| bad("the other foot never leaves the ground"))?;
        // One series: the striking foot over the file, then the other foot's unloading
        // shifted by the half cycle.
        let (t0, t_end) = (self.time[0], self.time[n - 1]);
        let mut t = self.time.clone();
        let mut f = v[strike].clone();
        for i in 1..=off {
            t.push(t_end + (self.time[i] - t0));
            f.push(v[other][i]);
        }
        Ok(profile(&t, &f, t0, t_end + (self.time[off] - t0), w))
    }
}

/// Mean of `f` over a centred window of `window` samples (edges: the samples there are).
pub fn smooth(f: &[f64], window: usize) -> Vec<f64> {
    let half = window / 2;
    (0..f.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(f.len()));
            f[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect()
}

/// Every complete stance of one foot in `(t, f)` (touchdown and lift-off inside the
/// series, the foot on the ground above [`CONTACT_BW`] of `weight`), as profiles, and
/// stances shorter than `min_s` dropped (a bounce is not a stance).
pub fn stances(t: &[f64], f: &[f64], weight: f64, min_s: f64) -> Vec<StanceProfile> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 1..t.len() {
        let (was, is) = (f[i - 1] > CONTACT_BW * weight, f[i] > CONTACT_BW * weight);
        if is && !was {
            start = Some(i - 1);
        }
        if was
            && !is
            && let Some(s) = start.take()
            && t[i] - t[s] >= min_s
        {
            out.push(profile(t, f, t[s], t[i], weight));
        }
    }
    out
}

/// The pointwise mean of profiles (and of their durations).
pub fn mean_profile(profiles: &[StanceProfile]) -> Option<StanceProfile> {
    let n = profiles.len();
    (n > 0).then(|| StanceProfile {
        duration_s: profiles.iter().map(|p| p.duration_s).sum::<f64>() / n as f64,
        force_bw: (0..PROFILE_POINTS).map(|i| profiles.iter().map(|p| p.force_bw[i]).sum::<f64>() / n as f64).collect(),
    })
}

/// The humps and valley of a profile (see [`StanceShape`]).
pub fn shape(p: &StanceProfile) -> StanceShape {
    let f = &p.force_bw;
    let n = f.len() - 1;
    let argmax = |range: std::ops::RangeInclusive<usize>| range.max_by(|&a, &b| f[a].total_cmp(&f[b])).expect("a range");
    let (i1, i2) = (argmax(0..=n / 2), argmax(n / 2..=n));
    let iv = (i1..=i2).min_by(|&a, &b| f[a].total_cmp(&f[b])).expect("a range");
    let at = |i: usize| i as f64 / n as f64;
    StanceShape {
        first_peak_bw: f[i1],
        first_peak_at: at(i1),
        valley_bw: f[iv],
        valley_at: at(iv),
        second_peak_bw: f[i2],
        second_peak_at: at(i2),
    }
}

/// RMS difference of two profiles over stance (body weights).
pub fn rms_difference(a: &StanceProfile, b: &StanceProfile) -> f64 {
    let n = a.force_bw.len().min(b.force_bw.len());
    (a.force_bw.iter().zip(&b.force_bw).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64).sqrt()
}

/// A simulated walk's stances against a measured human stance.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GrfComparison {
    pub reference_file: String,
    /// The reference's body weight, from its mean total vertical force (N).
    pub reference_weight_n: f64,
    pub reference_stance_s: f64,
    pub reference: StanceShape,
    /// Complete stances of either foot in the walk, and their mean's duration and shape.
    pub model_stances: usize,
    pub model_stance_s: f64,
    pub model: StanceShape,
    /// RMS over stance of the model's mean profile less the reference's (body weights).
    pub rms_difference_bw: f64,
}

/// Compares the walk's per-foot vertical loads `loads` (N, left and right, sampled at
/// `time`) with the human half cycle in `reference`: each foot's loads smoothed over
/// `smoothing_s`, its complete stances longer than 0.2 s taken, and their mean profile
/// set against the reference stance.
pub fn compare(reference: &MeasuredGrf, time: &[f64], loads: [&[f64]; 2], weight_n: f64, smoothing_s: f64) -> Result<GrfComparison> {
    let human = reference.half_cycle_stance()?;
    if time.len() < 2 || loads.iter().any(|l| l.len() != time.len()) || !(weight_n > 0.0) {
        return Err(GrfError::Data(format!(
            "{} times, {} and {} loads, weight {weight_n} N: nothing to compare",
            time.len(),
            loads[0].len(),
            loads[1].len()
        )));
    }
    let dt = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
    let window = ((smoothing_s / dt).round() as usize).max(1);
    let model: Vec<StanceProfile> = loads.iter().flat_map(|l| stances(time, &smooth(l, window), weight_n, 0.2)).collect();
    let mean =
        mean_profile(&model).ok_or_else(|| GrfError::Data("the walk has no complete stance (touchdown to lift-off) to compare".into()))?;
    Ok(GrfComparison {
        reference_file: reference.source.display().to_string(),
        reference_weight_n: reference.weight(),
        reference_stance_s: human.duration_s,
        reference: shape(&human),
        model_stances: model.len(),
        model_stance_s: mean.duration_s,
        model: shape(&mean),
        rms_difference_bw: rms_difference(&mean, &human),
    })
}
