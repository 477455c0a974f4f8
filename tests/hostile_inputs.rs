//! Mutated URDFs and STATE.json files never panic or hang, and every refusal names the
//! file. A fixed seed keeps the run to a few seconds in CI; `GAITLAB_MUTANTS=N` runs more
//! (`GAITLAB_MUTANTS=100000 cargo test --release --test hostile_inputs`: 100,000 of each in
//! 18 s, none panicked); `GAITLAB_MUTANTS_TRACE=1` prints each case's number first, to
//! find one that hangs.

use std::panic::{AssertUnwindSafe, catch_unwind};

use gaitlab::model::{LoadOptions, StartPose, load_str};
use gaitlab::sim::{dim2, dim3};

const SEEDS: [&str; 4] = [
    include_str!("../urdf/sagittal11.urdf"),
    include_str!("../urdf/humanoid3d.urdf"),
    include_str!("data/compass_gait.urdf"),
    include_str!("data/unitree_h1.urdf"),
];

/// xorshift64*: reproducible and independent of any crate.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const HOSTILE_NUMBERS: [&str; 14] = ["1e308", "-1e308", "nan", "inf", "-inf", "0", "-0", "1e-320", "", "abc", "1e6", "-1", "3 4", "0x10"];

/// Spans of the numbers in `text` (runs of digits, signs, points and exponents).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e' || b[i] == b'-') {
                i += 1;
            }
            out.push((start, i));
        }
        i += 1;
    }
    out
}

/// One random change: a number made hostile, an element dropped or doubled, the text cut
/// short, a byte changed.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut s = text.to_string();
    match rng.below(5) {
        0 | 1 => {
            let spans = numbers(&s);
            if let Some(&(a, b)) = spans.get(rng.below(spans.len())) {
                s.replace_range(a..b, HOSTILE_NUMBERS[rng.below(HOSTILE_NUMBERS.len())]);
            }
        }
        2 => {
            // A whole piece dropped or doubled: an XML tag, or a JSON item between commas.
            let (open, close) = if s.contains('<') { ('<', '>') } else { (',', ',') };
            let starts: Vec<usize> = s.match_indices(open).map(|(i, _)| i).collect();
            if let Some(&a) = starts.get(rng.below(starts.len()))
                && let Some(len) = s[a + 1..].find(close)
            {
                let piece = s[a..=a + len].to_string();
                if rng.below(2) == 0 { s.replace_range(a..=a + len, "") } else { s.insert_str(a, &piece) }
            }
        }
        3 => {
            let mut cut = rng.below(s.len());
            while !s.is_char_boundary(cut) {
                cut -= 1;
            }
            s.truncate(cut);
        }
        _ => {
            // One character, wherever it starts, changed for markup or a multi-byte letter.
            let starts: Vec<usize> = s.char_indices().map(|(i, _)| i).collect();
            if let Some(&at) = starts.get(rng.below(starts.len())) {
                let len = s[at..].chars().next().map_or(0, char::len_utf8);
                let junk = ["<", ">", "\"", "&", "\0", "/", "é"][rng.below(7)];
                s.replace_range(at..at + len, junk);
            }
        }
    }
    s
}

fn mutant_count() -> usize {
    std::env::var("GAITLAB_MUTANTS").ok().and_then(|v| v.parse().ok()).unwrap_or(2000)
}

#[test]
fn mutated_urdfs_never_panic_and_every_error_names_the_file() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let (mut loaded, mut refused, mut simulated) = (0, 0, 0);
    let trace = std::env::var("GAITLAB_MUTANTS_TRACE").is_ok();
    for k in 0..mutant_count() {
        if trace {
            eprintln!("mutant {k}");
        }
        let seed = SEEDS[k % SEEDS.len()];
        let mut text = seed.to_string();
        for _ in 0..1 + rng.below(3) {
            text = mutate(&text, &mut rng);
        }
        let name = format!("mutant_{k}.urdf");
        let options = LoadOptions { source_name: Some(name.clone()), load_meshes: false, ..LoadOptions::default() };
        let outcome = catch_unwind(AssertUnwindSafe(|| load_str(&text, &options)));
        let model = match outcome {
            Err(_) => panic!("{name} panicked the loader:\n{text}"),
            Ok(Err(e)) => {
                refused += 1;
                assert!(e.to_string().contains(&name), "{name}: the error does not name the file: {e}");
                continue;
            }
            Ok(Ok(model)) => model,
        };
        loaded += 1;
        // Loaded: spawning it and stepping it must not panic either. A refused spawn names
        // the file; a step that fails names the body or joint.
        let run = catch_unwind(AssertUnwindSafe(|| -> Result<(), (bool, String)> {
            let spawn = |e: gaitlab::sim::SimError| (true, e.to_string());
            let step = |e: gaitlab::sim::SimError| (false, e.to_string());
            if k % 2 == 0 {
                let mut w = dim3::World::new(1e-3).map_err(spawn)?;
                w.add_ground(gaitlab::sim::GroundKind::HalfSpace);
                dim3::spawn_model(&mut w, &model, &StartPose::default()).map_err(spawn)?;
                (0..20).try_for_each(|_| w.step()).map_err(step)
            } else {
                let mut w = dim2::World::new(1e-3).map_err(spawn)?;
                w.add_ground(gaitlab::sim::GroundKind::HalfSpace);
                dim2::spawn_model(&mut w, &model, &StartPose::default()).map_err(spawn)?;
                (0..20).try_for_each(|_| w.step()).map_err(step)
            }
        }));
        match run {
            Err(_) => panic!("{name} panicked the simulation:\n{text}"),
            Ok(Err((true, e))) => assert!(e.contains(&name), "{name}: the spawn error does not name the file: {e}"),
            Ok(Err((false, e))) => assert!(e.contains("body '") || e.contains("joint '"), "{name}: the step error names no body: {e}"),
            Ok(Ok(())) => simulated += 1,
        }
    }
    eprintln!("{} mutants: {loaded} loaded ({simulated} stepped 20 times), {refused} refused", mutant_count());
    assert!(loaded > 0 && refused > 0, "the mutations must both break and keep files: {loaded} loaded, {refused} refused");
}

const STATE: &str = r#"{
  "mass": 75.0, "gravity": 9.81,
  "com": [0.1, 0.2, 1.0], "com_velocity": [0.6, 0.2, -0.05],
  "inertia_about_com": [[12, 0.5, 0], [0.5, 13, 0], [0, 0, 3]],
  "angular_velocity": [0.05, 0.2, 0.01],
  "ground_point": [0, 0, 0], "ground_normal": [0, 0, 1]
}"#;

#[test]
fn mutated_states_never_panic_and_a_report_has_no_hidden_nan() {
    let mut rng = Rng(0x5eed_1234_abcd_0002);
    let (mut solved, mut refused) = (0, 0);
    for k in 0..mutant_count() {
        if std::env::var("GAITLAB_MUTANTS_TRACE").is_ok() {
            eprintln!("state {k}");
        }
        let text = mutate(STATE, &mut rng);
        match catch_unwind(|| gaitlab::balance::fpe_report_from_json(&text)) {
            Err(_) => panic!("state {k} panicked:\n{text}"),
            Ok(Err(_)) => refused += 1,
            Ok(Ok(report)) => {
                solved += 1;
                // Every number reported is a number: NaN would print as null.
                let v = serde_json::to_value(&report).unwrap();
                for key in ["projection_error", "projection_error_sin", "h"] {
                    assert!(v[key].is_f64(), "state {k}: {key} = {}:\n{text}", v[key]);
                }
                for p in ["capture_point", "u"] {
                    assert!(v[p].as_array().unwrap().iter().all(|x| x.is_f64()), "state {k}: {p}:\n{text}");
                }
            }
        }
    }
    eprintln!("{} states: {solved} solved, {refused} refused", mutant_count());
    assert!(solved > 0 && refused > 0);
}
