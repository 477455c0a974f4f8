//! `heel-drop` and `drop`: the contact experiments of Ch. 4.

use clap::Args;
use gaitlab::experiments::drop::ContactKind;
use gaitlab::scenario::contact::{Drop, HeelDrop};
use gaitlab::sim::GroundKind;

use super::output::OutputArgs;
use super::scenario::ScenarioArgs;
use crate::shortcuts;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct HeelDropArgs {
    /// Pad damping a (s/m), 0–1e4 [default: Table B.1 heel, 0.0648].
    #[arg(long)]
    pub damping: Option<f64>,
    /// Pad stiffness k (N/m³), up to 1e12 [default: Table B.1 heel, 3.72e7].
    #[arg(long)]
    pub stiffness: Option<f64>,
    /// Pad radius R (m), up to 1 [default: Table B.1 heel, 0.0459].
    #[arg(long)]
    pub radius: Option<f64>,
    /// Peak normal compression speed of the load cycle (m/s), up to 100 [default: 0.2].
    #[arg(long)]
    pub load_rate: Option<f64>,
    /// Body mass whose weight is the peak load (kg) [default: 80].
    #[arg(long)]
    pub body_mass: Option<f64>,
    /// Also find the constant damping that loses this percentage of the loading work.
    #[arg(long, value_name = "PERCENT")]
    pub fit_damping: Option<f64>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn heel_drop(a: &HeelDropArgs) -> anyhow::Result<()> {
    let (s, _) = a.scenario.load::<HeelDrop>(shortcuts! {
        "damping" => a.damping, "stiffness" => a.stiffness, "radius" => a.radius,
        "load_rate" => a.load_rate, "body_mass" => a.body_mass, "fit_damping_percent" => a.fit_damping,
    })?;
    let rec = a.output.recorder("gaitlab heel-drop")?;
    let (summary, cycle) = s.run_cycle()?;
    #[cfg(feature = "rerun")]
    if let Some(rec) = &rec {
        for i in 0..cycle.time.len() {
            rec.set_time(cycle.time[i]);
            rec.scalar("heel/compression_mm", cycle.compression[i] * 1e3)?;
            rec.scalar("heel/rate_mps", cycle.rate[i])?;
            rec.scalar("heel/normal_force_n", cycle.force[i])?;
        }
        // Fig. 4.3's loop: force (N, up) against compression (mm, right), loading above
        // unloading; 2D views draw y downward, so the force is negated.
        let points: Vec<[f32; 2]> =
            cycle.compression.iter().zip(&cycle.force).map(|(c, f)| [(*c * 1e3) as f32, -(*f as f32) * 0.01]).collect();
        rec.stream.log_static("heel/loop", &rerun::LineStrips2D::new([points]).with_radii([0.05]))?;
    }
    let _ = cycle;
    a.output.finish(Some(&s), &summary, rec, [])
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct DropArgs {
    /// 2 (rapier2d, sagittal plane) or 3 (rapier3d) [default: 3].
    #[arg(long)]
    pub dim: Option<u8>,
    /// halfspace, box, heightfield or trimesh [default: halfspace].
    #[arg(long)]
    pub ground: Option<GroundKind>,
    /// volumetric, hunt-crossley or rigid [default: volumetric].
    #[arg(long)]
    pub contact: Option<ContactKind>,
    /// Carried mass (kg), up to 1e6 [default: 10].
    #[arg(long)]
    pub mass: Option<f64>,
    /// Pad radius (m) [default: Table B.1 heel].
    #[arg(long)]
    pub radius: Option<f64>,
    /// Volumetric stiffness (N/m³) [default: Table B.1 heel].
    #[arg(long)]
    pub stiffness: Option<f64>,
    /// Volumetric damping (s/m) [default: Table B.1 heel].
    #[arg(long)]
    pub damping: Option<f64>,
    /// Initial gap under the sphere (m), 0–10 [default: 0.02].
    #[arg(long)]
    pub height: Option<f64>,
    /// Give up after this much simulated time (s), up to 3600 [default: 60].
    #[arg(long)]
    pub max_time: Option<f64>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn drop(a: &DropArgs) -> anyhow::Result<()> {
    let (s, _) = a.scenario.load::<Drop>(shortcuts! {
        "dim" => a.dim, "ground" => a.ground, "contact" => a.contact, "mass" => a.mass, "radius" => a.radius,
        "stiffness" => a.stiffness, "damping" => a.damping, "height" => a.height, "max_time" => a.max_time,
    })?;
    let recorder = a.output.recorder("gaitlab drop")?;
    // Record at 200 Hz: every fifth 1 kHz step.
    let summary = gaitlab::experiments::drop::run_observed(&s.params(), &mut |world| -> anyhow::Result<()> {
        #[cfg(feature = "rerun")]
        if let Some(rec) = &recorder
            && world.steps() % 5 == 0
        {
            rec.log_snapshot(&world.snapshot())?;
        }
        let _ = (&recorder, world);
        Ok(())
    })?;
    a.output.finish(Some(&s), &summary, recorder, [])
}
