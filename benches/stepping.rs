//! Speed of humanoid3d push recovery (issue 7): one 1 kHz control step — telemetry,
//! stance or swing controller, pads, Rapier — standing, during a swing, and for 1, 4 and
//! 16 humanoids side by side in one world, each against baselines timed in the same run:
//!
//! * `stepping/stand` — `Stepper::step` standing, after 0.5 s of settling.
//! * `stepping/swing` — `Stepper::step` while a foot swings after a 40 N s push at 90°.
//!   `World` is not `Clone`, so each episode is set up afresh (settle, push) untimed and
//!   only the steps with `Stepper::swinging()` set are timed (`iter_custom`).
//! * `stepping/crowd/N` — every humanoid's `Stepper::control`, then one `World::step`.
//! * `stepping/crowd_world_step/N` — baseline: the same worlds, only `World::step` timed
//!   (contact pass, joint springs, Rapier); the controllers run untimed and their share is
//!   recorded separately.
//! * `stepping/reference_lu23` — a fixed workload (LU solve of a 23×23 matrix) that does
//!   not change with the crate, to compare runs on a shared machine.
//!
//! After the benchmarks a summary reads this run's criterion estimates and prints step
//! rates and ratios, plus one `stepping-summary-json:` line for `scripts/`. Benchmarks run
//! one after another, so a change of machine load between them shows up in their ratios;
//! the crowd ratios are therefore also timed interleaved (rounds of N = 1, 4, 16 and the
//! reference, median of the per-round ratios) when the crowd benchmarks run.
//!
//! With `GAITLAB_STEPPING_SERVE=1` the binary instead reads `<workload> <steps>` lines
//! (`crowd1`, `crowd4`, `crowd16`, `swing`, `reference`) from stdin and answers each with the
//! seconds those steps took, so that `scripts/bench_humanoid_vs_mujoco.py` can alternate it
//! with MuJoCo in one run.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::hint::black_box;
use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime};

use criterion::{BenchmarkId, Criterion, Throughput};
use gaitlab::model::Model;
use gaitlab::sim::dim3::World;
use gaitlab::sim::{DEFAULT_DT, GroundKind};
use gaitlab::stepping::push::horizontal_impulse;
use gaitlab::stepping::{Humanoid, Stepper, load_humanoid, standing_joints};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};

/// Quiet standing before anything is timed (steps of 1 ms).
const SETTLE_STEPS: usize = 500;
/// Humanoids stand this far apart along y (m).
const SPACING: f64 = 2.0;
/// The push that makes humanoid3d step (N s, degrees from forward).
const PUSH_NS: f64 = 40.0;
const PUSH_DEG: f64 = 90.0;
/// An episode after the push is abandoned after this many steps.
const EPISODE_STEPS: usize = 1500;
const CROWDS: [usize; 3] = [1, 4, 16];

/// Humanoids standing side by side in one world, each with its own stepper.
struct Crowd {
    world: World,
    humans: Vec<(Humanoid, Stepper)>,
    com_start: Vec<f64>,
}

impl Crowd {
    fn new(model: &Model, n: usize) -> Crowd {
        let mut world = World::new(DEFAULT_DT).unwrap();
        world.add_ground(GroundKind::HalfSpace);
        let mut humans = Vec::new();
        let mut com_start = Vec::new();
        for k in 0..n {
            let offset = Vector2::new(0.0, SPACING * k as f64);
            let h = Humanoid::spawn_at(&mut world, model, standing_joints(), offset).unwrap();
            let (q, _) = h.state(&world).unwrap();
            let stepper = Stepper::new(&h, &q).unwrap();
            com_start.push(h.dynamics.center_of_mass(&q).unwrap().z);
            humans.push((h, stepper));
        }
        let mut crowd = Crowd { world, humans, com_start };
        for _ in 0..SETTLE_STEPS {
            crowd.step();
        }
        crowd.check(&format!("{n} humanoid(s) after {} s", SETTLE_STEPS as f64 * DEFAULT_DT));
        crowd
    }

    fn control(&mut self) {
        for (h, s) in &mut self.humans {
            s.control(&mut self.world, h).unwrap();
        }
    }

    fn step(&mut self) {
        self.control();
        self.world.step().unwrap();
    }

    /// Everyone still standing in place, and nobody stepped: otherwise the timing is not
    /// of quiet standing.
    fn check(&self, when: &str) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut steps = 0;
        for ((h, s), z0) in self.humans.iter().zip(&self.com_start) {
            let (q, _) = h.state(&self.world).unwrap();
            let dz = h.dynamics.center_of_mass(&q).unwrap().z - z0;
            lo = lo.min(dz);
            hi = hi.max(dz);
            steps += s.steps.len();
        }
        eprintln!("{when}: COM height change {:.1} to {:.1} mm, steps taken {steps}", lo * 1e3, hi * 1e3);
        assert!(lo > -0.05, "{when}: a humanoid sank {:.3} m, not standing", -lo);
    }
}

/// Where the world step goes, summed over the steps of the `crowd_world_step` benches.
#[derive(Default)]
struct Split {
    steps: u64,
    control: Duration,
    /// Control of the first and of the last humanoid in the world.
    first: Duration,
    last: Duration,
    contact: Duration,
    spring: Duration,
    advance: Duration,
}

impl Split {
    fn print(&self, n: usize) {
        let per = |d: Duration| d.as_secs_f64() * 1e6 / self.steps.max(1) as f64;
        let total = per(self.control) + per(self.contact) + per(self.spring) + per(self.advance);
        eprintln!(
            "crowd of {n}, per world step (µs, {} steps): controllers {:.1} ({:.0} %; first humanoid {:.1}, last {:.1}), \
             contact pass {:.1} ({:.0} %), joint springs {:.1} ({:.0} %), Rapier {:.1} ({:.0} %)",
            self.steps,
            per(self.control),
            100.0 * per(self.control) / total,
            per(self.first),
            per(self.last),
            per(self.contact),
            100.0 * per(self.contact) / total,
            per(self.spring),
            100.0 * per(self.spring) / total,
            per(self.advance),
            100.0 * per(self.advance) / total,
        );
    }
}

/// Episodes of stand, push, step; hands out the control steps taken while a foot swings.
struct Swings<'m> {
    model: &'m Model,
    crowd: Crowd,
    /// Steps since the push (0: the push is applied with the next step).
    k: usize,
    episodes: usize,
    timed_in_episode: usize,
    dry_episodes: usize,
    timed: u64,
    /// Steps taken (touchdowns) over the finished episodes.
    touchdowns: usize,
    /// Steps after the push of the first and last timed step of the first episode.
    window: Option<(usize, usize)>,
}

impl<'m> Swings<'m> {
    fn new(model: &'m Model) -> Swings<'m> {
        Swings {
            model,
            crowd: Crowd::new(model, 1),
            k: 0,
            episodes: 1,
            timed_in_episode: 0,
            dry_episodes: 0,
            timed: 0,
            touchdowns: 0,
            window: None,
        }
    }

    fn restart(&mut self) {
        if self.timed_in_episode == 0 {
            self.dry_episodes += 1;
            assert!(self.dry_episodes < 2, "a {PUSH_NS} N s push at {PUSH_DEG}° no longer makes humanoid3d step");
        }
        self.touchdowns += self.crowd.humans[0].1.steps.len();
        self.crowd = Crowd::new(self.model, 1);
        self.k = 0;
        self.episodes += 1;
        self.timed_in_episode = 0;
    }

    /// Runs untimed until a foot swings, then times one control step.
    fn next(&mut self) -> Duration {
        let impulse: Vector3<f64> = horizontal_impulse(PUSH_NS, PUSH_DEG);
        loop {
            if self.k > EPISODE_STEPS {
                self.restart();
            }
            let Crowd { world, humans, com_start } = &mut self.crowd;
            let (h, s) = &mut humans[0];
            if s.swinging().is_some() {
                let t = Instant::now();
                let r = s.step(world, h);
                let d = t.elapsed();
                if self.episodes == 1 {
                    let w = self.window.get_or_insert((self.k, self.k));
                    w.1 = self.k;
                }
                self.k += 1;
                self.timed_in_episode += 1;
                self.timed += 1;
                if r.is_err() {
                    self.restart();
                }
                return d;
            }
            let pushed = if self.k == 0 { h.apply_impulse(world, &impulse) } else { Ok(()) };
            let fallen = match pushed.and_then(|()| s.step(world, h)) {
                Ok((tel, _, _)) => tel.com.z < 0.7 * com_start[0],
                Err(_) => true,
            };
            self.k += 1;
            if fallen {
                self.k = EPISODE_STEPS + 1;
            }
        }
    }
}

/// The reference workload: an LU solve of a fixed, well-conditioned 23×23 system.
struct Reference {
    m: DMatrix<f64>,
    rhs: DVector<f64>,
}

impl Reference {
    fn new() -> Reference {
        let m = DMatrix::from_fn(23, 23, |i, j| if i == j { 30.0 } else { ((i * 7 + j * 3) % 11) as f64 / 11.0 });
        Reference { m, rhs: DVector::from_fn(23, |i, _| i as f64) }
    }

    fn run(&self) -> Option<DVector<f64>> {
        black_box(&self.m).clone().lu().solve(black_box(&self.rhs))
    }
}

/// Workloads built on first use and timed on demand, for interleaved timing.
struct Workloads<'m> {
    model: &'m Model,
    crowds: BTreeMap<usize, Crowd>,
    swings: Option<Swings<'m>>,
    reference: Reference,
}

impl<'m> Workloads<'m> {
    fn new(model: &'m Model) -> Workloads<'m> {
        Workloads { model, crowds: BTreeMap::new(), swings: None, reference: Reference::new() }
    }

    /// Time of `steps` control steps of `what` (`crowdN`, `swing`) or reference solves.
    fn run(&mut self, what: &str, steps: usize) -> Result<Duration, String> {
        if what == "swing" {
            let sw = self.swings.get_or_insert_with(|| Swings::new(self.model));
            return Ok((0..steps).map(|_| sw.next()).sum());
        }
        if what == "reference" {
            let t = Instant::now();
            for _ in 0..steps {
                black_box(self.reference.run());
            }
            return Ok(t.elapsed());
        }
        let n: usize = what.strip_prefix("crowd").and_then(|n| n.parse().ok()).ok_or_else(|| format!("unknown workload '{what}'"))?;
        let model = self.model;
        let crowd = self.crowds.entry(n).or_insert_with(|| Crowd::new(model, n));
        let t = Instant::now();
        for _ in 0..steps {
            crowd.step();
        }
        Ok(t.elapsed())
    }
}

/// Serve mode: `<workload> <steps>` per stdin line, seconds per stdout line.
fn serve(model: &Model) {
    let mut w = Workloads::new(model);
    let stdin = std::io::stdin();
    let mut out = std::io::stdout();
    for line in stdin.lock().lines() {
        let line = line.unwrap();
        let mut it = line.split_whitespace();
        let (Some(what), Some(steps)) = (it.next(), it.next().and_then(|s| s.parse::<usize>().ok())) else {
            writeln!(out, "error: expected '<workload> <steps>', got '{line}'").unwrap();
            out.flush().unwrap();
            continue;
        };
        match w.run(what, steps) {
            Ok(d) => writeln!(out, "{:.9}", d.as_secs_f64()).unwrap(),
            Err(e) => writeln!(out, "error: {e}").unwrap(),
        }
        out.flush().unwrap();
    }
}

/// Crowd ratios timed in alternating rounds, so that load changes hit every size alike.
fn interleaved(model: &Model) -> serde_json::Map<String, serde_json::Value> {
    const ROUNDS: usize = 12;
    const HUMANOID_STEPS: usize = 48;
    const REFERENCE_SOLVES: usize = 4000;
    let mut w = Workloads::new(model);
    for n in CROWDS {
        w.run(&format!("crowd{n}"), 1).unwrap();
    }
    let mut per: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
    let mut reference = Vec::new();
    for _ in 0..ROUNDS {
        for n in CROWDS {
            let steps = HUMANOID_STEPS / n;
            let t = w.run(&format!("crowd{n}"), steps).unwrap().as_secs_f64();
            per.entry(n).or_default().push(t / (steps * n) as f64);
        }
        reference.push(w.run("reference", REFERENCE_SOLVES).unwrap().as_secs_f64() / REFERENCE_SOLVES as f64);
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut json = serde_json::Map::new();
    let one = per[&1].clone();
    eprintln!("interleaved, {ROUNDS} rounds of {HUMANOID_STEPS} humanoid steps per size (median of per-round ratios):");
    for n in CROWDS {
        let ratios: Vec<f64> = per[&n].iter().zip(&one).map(|(t, t1)| t / t1).collect();
        let (lo, hi) = ratios.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(*r), b.max(*r)));
        let to_ref: Vec<f64> = per[&n].iter().zip(&reference).map(|(t, r)| t / r).collect();
        let r = median(ratios);
        let t = median(per[&n].clone());
        eprintln!(
            "  N = {n:>2}: {:.1} µs per humanoid step ({:.0} humanoid steps/s), per-humanoid time / N=1 {r:.3} (rounds {lo:.3} to {hi:.3}), {:.1} × reference",
            t * 1e6,
            1.0 / t,
            median(to_ref)
        );
        json.insert(format!("interleaved_crowd_{n}_per_humanoid_s"), serde_json::json!(t));
        json.insert(format!("interleaved_crowd_{n}_over_1"), serde_json::json!(r));
    }
    json.insert("interleaved_reference_s".into(), serde_json::json!(median(reference)));
    json
}

fn benches(c: &mut Criterion, model: &Model, splits: &RefCell<BTreeMap<usize, Split>>, swing_stats: &RefCell<Option<String>>) {
    let mut g = c.benchmark_group("stepping");
    g.throughput(Throughput::Elements(1));

    let mut stand: Option<Crowd> = None;
    g.bench_function("stand", |b| {
        let Crowd { world, humans, .. } = stand.get_or_insert_with(|| Crowd::new(model, 1));
        let (h, s) = &mut humans[0];
        b.iter(|| s.step(world, h).unwrap())
    });
    if let Some(c) = &stand {
        c.check("stand, after the benchmark");
    }
    drop(stand);

    let mut swings: Option<Swings> = None;
    g.bench_function("swing", |b| {
        let sw = swings.get_or_insert_with(|| Swings::new(model));
        b.iter_custom(|iters| (0..iters).map(|_| sw.next()).sum())
    });
    if let Some(sw) = &swings {
        let (a, b) = sw.window.unwrap_or_default();
        *swing_stats.borrow_mut() = Some(format!(
            "swing: {} timed steps from {} push episode(s), {} touchdowns in the {} finished; first episode swings at {a}..={b} ms after the push",
            sw.timed,
            sw.episodes,
            sw.touchdowns,
            sw.episodes - 1
        ));
    }
    drop(swings);

    for n in CROWDS {
        let mut crowd: Option<Crowd> = None;
        g.bench_with_input(BenchmarkId::new("crowd", n), &n, |b, &n| {
            let cr = crowd.get_or_insert_with(|| Crowd::new(model, n));
            b.iter(|| {
                cr.control();
                black_box(&mut cr.world).step().unwrap()
            })
        });
        if let Some(c) = &crowd {
            c.check(&format!("crowd of {n}, after the benchmark"));
        }
        drop(crowd);

        let mut crowd: Option<Crowd> = None;
        g.bench_with_input(BenchmarkId::new("crowd_world_step", n), &n, |b, &n| {
            let cr = crowd.get_or_insert_with(|| Crowd::new(model, n));
            let mut splits = splits.borrow_mut();
            let sp = splits.entry(n).or_default();
            b.iter_custom(|iters| {
                let mut timed = Duration::ZERO;
                for _ in 0..iters {
                    let last = cr.humans.len() - 1;
                    for (i, (h, s)) in cr.humans.iter_mut().enumerate() {
                        let t = Instant::now();
                        s.control(&mut cr.world, h).unwrap();
                        let d = t.elapsed();
                        sp.control += d;
                        if i == 0 {
                            sp.first += d;
                        }
                        if i == last {
                            sp.last += d;
                        }
                    }
                    // `World::step`, one pass at a time.
                    let w = black_box(&mut cr.world);
                    let t0 = Instant::now();
                    w.contact_pass();
                    let t1 = Instant::now();
                    w.spring_pass();
                    let t2 = Instant::now();
                    w.advance().unwrap();
                    let t3 = Instant::now();
                    sp.contact += t1 - t0;
                    sp.spring += t2 - t1;
                    sp.advance += t3 - t2;
                    sp.steps += 1;
                    timed += t3 - t0;
                }
                timed
            })
        });
        if let Some(c) = &crowd {
            c.check(&format!("crowd of {n} (world step timed), after the benchmark"));
        }
    }

    let reference = Reference::new();
    g.bench_function("reference_lu23", |b| b.iter(|| reference.run()));
    g.finish();
}

/// Criterion's output directory, chosen the way criterion chooses it by default.
fn output_directory() -> PathBuf {
    if let Some(p) = std::env::var_os("CRITERION_HOME") {
        return PathBuf::from(p);
    }
    if let Some(p) = std::env::var_os("CARGO_TARGET_DIR") {
        return PathBuf::from(p).join("criterion");
    }
    // <target>/<profile>/deps/<this bench>
    std::env::current_exe()
        .ok()
        .and_then(|e| e.ancestors().nth(3).map(|t| t.join("criterion")))
        .unwrap_or_else(|| PathBuf::from("target/criterion"))
}

/// Seconds per iteration of a benchmark measured in this run (criterion's slope estimate,
/// or its mean), `None` if it did not run.
fn estimate(dir: &std::path::Path, id: &str, since: SystemTime) -> Option<f64> {
    let path = dir.join(id).join("new/estimates.json");
    let fresh = std::fs::metadata(&path).and_then(|m| m.modified()).is_ok_and(|t| t >= since);
    if !fresh {
        return None;
    }
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    let ns = v["slope"]["point_estimate"].as_f64().or_else(|| v["mean"]["point_estimate"].as_f64())?;
    Some(ns * 1e-9)
}

fn summary(dir: &std::path::Path, since: SystemTime, mut json: serde_json::Map<String, serde_json::Value>) {
    let est = |id: &str| estimate(dir, &format!("stepping/{id}"), since);
    let mut put = |k: &str, v: f64| {
        json.insert(k.to_string(), serde_json::json!(v));
    };
    eprintln!("\n== stepping summary (this run) ==");
    let rate = |t: f64| 1.0 / t;
    let reference = est("reference_lu23");
    if let Some(r) = reference {
        put("reference_lu23_s", r);
    }
    for id in ["stand", "swing"] {
        if let Some(t) = est(id) {
            eprintln!(
                "{id:>6}: {:>10.0} steps/s ({:.1} µs/step){}",
                rate(t),
                t * 1e6,
                reference.map(|r| format!(", {:.1} × reference", t / r)).unwrap_or_default()
            );
            put(&format!("{id}_s"), t);
        }
    }
    if let (Some(a), Some(b)) = (est("stand"), est("swing")) {
        eprintln!("swing / stand time: {:.3}", b / a);
    }
    let base = est("crowd/1");
    let base_ws = est("crowd_world_step/1");
    for n in CROWDS {
        let (Some(t), ws) = (est(&format!("crowd/{n}")), est(&format!("crowd_world_step/{n}"))) else { continue };
        put(&format!("crowd_{n}_s"), t);
        let mut line = format!(
            "crowd of {n:>2}: {:>8.0} world steps/s, {:>8.0} humanoid steps/s ({:.1} µs per humanoid)",
            rate(t),
            n as f64 * rate(t),
            t * 1e6 / n as f64
        );
        if let Some(b) = base {
            line += &format!(", per-humanoid time / N=1: {:.3}", t / (n as f64 * b));
        }
        if let Some(w) = ws {
            put(&format!("crowd_world_step_{n}_s"), w);
            line += &format!("; World::step {:.1} µs ({:.0} % of the step", w * 1e6, 100.0 * w / t);
            if let Some(bw) = base_ws {
                line += &format!(", per humanoid / N=1: {:.3}", w / (n as f64 * bw));
            }
            line += ")";
        }
        eprintln!("{line}");
    }
    println!("stepping-summary-json: {}", serde_json::Value::Object(json));
}

/// Whether to run the interleaved crowd check: a real benchmark run (not `--test`,
/// `--list` or `--profile-time`) whose filter, if any, names the crowd benchmarks.
fn wants_interleaved() -> bool {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if !args.iter().any(|a| a == "--bench") || args.iter().any(|a| matches!(a.as_str(), "--test" | "--list" | "--profile-time")) {
        return false;
    }
    // Criterion's options that take a value; the first other bare argument is the filter.
    let valued = [
        "--warm-up-time",
        "--measurement-time",
        "--sample-size",
        "--nresamples",
        "--noise-threshold",
        "--confidence-level",
        "--significance-level",
        "--save-baseline",
        "--baseline",
        "--baseline-lenient",
        "--load-baseline",
        "--color",
        "--output-format",
        "--plotting-backend",
        "--format",
    ];
    let mut filter = None;
    let mut skip = false;
    for a in &args {
        if skip {
            skip = false;
        } else if valued.contains(&a.as_str()) {
            skip = true;
        } else if !a.starts_with('-') {
            filter = Some(a.clone());
            break;
        }
    }
    filter.is_none_or(|f| f.contains("crowd") || f == "stepping" || f == "stepping/")
}

fn main() {
    let since = SystemTime::now();
    let dir = output_directory();
    let model = load_humanoid(None).unwrap();
    if std::env::var_os("GAITLAB_STEPPING_SERVE").is_some() {
        serve(&model);
        return;
    }
    let splits = RefCell::new(BTreeMap::new());
    let swing_stats = RefCell::new(None);
    let mut c = Criterion::default().output_directory(&dir).configure_from_args();
    benches(&mut c, &model, &splits, &swing_stats);
    c.final_summary();
    for (n, s) in splits.borrow().iter() {
        s.print(*n);
    }
    if let Some(s) = &*swing_stats.borrow() {
        eprintln!("{s}");
    }
    let json = if wants_interleaved() { interleaved(&model) } else { serde_json::Map::new() };
    summary(&dir, since, json);
}
