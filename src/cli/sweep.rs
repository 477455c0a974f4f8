//! `sweep`: one scenario over axes of its keys, run on every core (`gaitlab::sweep`).

use std::path::PathBuf;

use clap::Args;
use gaitlab::sweep::{self, Sweep};

use super::output::emit;

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// The sweep specification (TOML: a base scenario and [[axes]]; examples in `scenarios/`).
    #[arg(value_name = "SPEC.toml")]
    pub spec: PathBuf,
    /// Where `points.jsonl` and `results.csv` go [default: the spec's name beside it, with
    /// `.out` for `.toml`].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run only the points whose index is I modulo N (`--shard 0/4`): one machine's slice.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Worker threads [default: every core].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print the points still to run, one JSON line each (`index`, `point`, `set`: the
    /// `--set` overrides of `gaitlab run`), and write the base scenario to DIR/base.toml;
    /// run nothing. `scripts/ray_sweep.py` runs them on a Ray cluster.
    #[arg(long)]
    pub list: bool,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}`: expected I/N, e.g. 0/4"))?;
    let (i, n): (usize, usize) =
        (i.trim().parse().map_err(|_| format!("`{i}` is not a count"))?, n.trim().parse().map_err(|_| format!("`{n}` is not a count"))?);
    if n == 0 || i >= n {
        return Err(format!("shard {i}/{n}: need 0 <= I < N"));
    }
    Ok((i, n))
}

pub fn sweep(a: &SweepArgs) -> anyhow::Result<()> {
    let s = Sweep::read(&a.spec)?;
    let out = a.out.clone().unwrap_or_else(|| a.spec.with_extension("out"));
    let shard = a.shard.unwrap_or((0, 1));
    if a.list {
        std::fs::create_dir_all(&out)?;
        std::fs::write(out.join("base.toml"), &s.base_text)?;
        let done = sweep::done(&out.join("points.jsonl"))?;
        let mut text = String::new();
        for p in s.points()?.iter().filter(|p| p.index % shard.1 == shard.0 && !done.contains_key(&p.index)) {
            let point: serde_json::Map<String, serde_json::Value> =
                p.values.iter().map(|(k, v)| (k.clone(), serde_json::to_value(v).unwrap_or_default())).collect();
            let set: Vec<String> = p.overrides().into_iter().map(|o| o.text).collect();
            text += &format!("{}\n", serde_json::json!({ "index": p.index, "point": point, "set": set }));
        }
        return emit(&text);
    }
    let total = s.points()?.len();
    let bar = if a.json { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points {elapsed_precise} (eta {eta})").expect("valid template"),
    );
    let summary = sweep::run(&s, &out, shard, a.threads.unwrap_or(0), &|done, of| {
        bar.set_length(of as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    let _ = total;
    if a.json {
        emit(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
    } else {
        emit(&super::text::render(&serde_json::to_value(&summary)?, &[]))
    }
}

#[derive(Args, Debug)]
pub struct PatternArgs {
    /// The search specification (TOML: a base scenario, the `cost` key to minimise, the
    /// evaluation budget and [[parameters]] with their grid sizes).
    #[arg(value_name = "SPEC.toml")]
    pub spec: PathBuf,
    /// At most this many evaluations [default: the spec's].
    #[arg(long)]
    pub evaluations: Option<usize>,
    /// Where `evaluations.jsonl` and `best.toml` go [default: the spec's name, `.out`].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn pattern_search(a: &PatternArgs) -> anyhow::Result<()> {
    let p = gaitlab::sweep::pattern::Pattern::read(&a.spec)?;
    let out = a.out.clone().unwrap_or_else(|| a.spec.with_extension("out"));
    let bar = if a.json { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} evaluations {elapsed_precise} (eta {eta})").expect("valid template"),
    );
    let summary = gaitlab::sweep::pattern::search(&p, &out, a.evaluations, &|done, of| {
        bar.set_length(of as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    if a.json {
        emit(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
    } else {
        emit(&super::text::render(&serde_json::to_value(&summary)?, &[]))
    }
}
