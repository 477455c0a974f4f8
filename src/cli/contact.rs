//! `heel-drop` and `drop`: the contact experiments of Ch. 4.

use clap::Args;
use gaitlab::contact::VolumetricPad;
use gaitlab::experiments::drop::{ContactKind, DropParams};
use gaitlab::experiments::heel_drop::HeelDropParams;
use gaitlab::sim::GroundKind;

use super::output::OutputArgs;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct HeelDropArgs {
    /// Pad damping a (s/m) [default: Table B.1 heel, 0.0648].
    #[arg(long)]
    pub damping: Option<f64>,
    /// Pad stiffness k (N/m³) [default: Table B.1 heel, 3.72e7].
    #[arg(long)]
    pub stiffness: Option<f64>,
    /// Pad radius R (m) [default: Table B.1 heel, 0.0459].
    #[arg(long)]
    pub radius: Option<f64>,
    /// Peak normal compression speed of the load cycle (m/s).
    #[arg(long, default_value_t = 0.2)]
    pub load_rate: f64,
    /// Body mass whose weight is the peak load (kg).
    #[arg(long, default_value_t = 80.0)]
    pub body_mass: f64,
    /// Also find the constant damping that loses this percentage of the loading work.
    #[arg(long, value_name = "PERCENT")]
    pub fit_damping: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn heel_drop(a: &HeelDropArgs) -> anyhow::Result<()> {
    let heel = VolumetricPad::HEEL;
    let params = HeelDropParams {
        pad: VolumetricPad {
            radius: a.radius.unwrap_or(heel.radius),
            stiffness: a.stiffness.unwrap_or(heel.stiffness),
            damping: a.damping.unwrap_or(heel.damping),
            friction: heel.friction,
        },
        body_weight: a.body_mass * gaitlab::sim::GRAVITY,
        load_rate: a.load_rate,
    };
    let rec = a.output.recorder("gaitlab heel-drop")?;
    let (summary, cycle) = params.run(a.fit_damping)?;
    if let Some(rec) = &rec {
        log_cycle(rec, &cycle)?;
    }
    a.output.finish(&summary, rec, [])
}

#[cfg(feature = "rerun")]
fn log_cycle(rec: &gaitlab::record::Recorder, c: &gaitlab::experiments::heel_drop::LoadCycle) -> anyhow::Result<()> {
    for i in 0..c.time.len() {
        rec.set_time(c.time[i]);
        rec.scalar("heel/compression_mm", c.compression[i] * 1e3)?;
        rec.scalar("heel/rate_mps", c.rate[i])?;
        rec.scalar("heel/normal_force_n", c.force[i])?;
    }
    Ok(())
}
#[cfg(not(feature = "rerun"))]
fn log_cycle(_: &(), _: &gaitlab::experiments::heel_drop::LoadCycle) -> anyhow::Result<()> {
    Ok(())
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct DropArgs {
    /// 2 (rapier2d, sagittal plane) or 3 (rapier3d).
    #[arg(long, default_value_t = 3)]
    pub dim: u8,
    /// halfspace, box, heightfield or trimesh.
    #[arg(long, default_value = "halfspace")]
    pub ground: GroundKind,
    /// volumetric, hunt-crossley or rigid.
    #[arg(long, default_value = "volumetric")]
    pub contact: ContactKind,
    /// Carried mass (kg).
    #[arg(long, default_value_t = 10.0)]
    pub mass: f64,
    #[arg(long)]
    pub radius: Option<f64>,
    #[arg(long)]
    pub stiffness: Option<f64>,
    #[arg(long)]
    pub damping: Option<f64>,
    /// Initial gap under the sphere (m).
    #[arg(long, default_value_t = 0.02)]
    pub height: f64,
    /// Give up after this much simulated time (s).
    #[arg(long, default_value_t = 60.0)]
    pub max_time: f64,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub fn drop(a: &DropArgs) -> anyhow::Result<()> {
    let d = DropParams::default();
    let params = DropParams {
        dim: a.dim,
        ground: a.ground,
        contact: a.contact,
        mass: a.mass,
        radius: a.radius.unwrap_or(d.radius),
        stiffness: a.stiffness.unwrap_or(d.stiffness),
        damping: a.damping.unwrap_or(d.damping),
        height: a.height,
        max_time: a.max_time,
    };
    let recorder = a.output.recorder("gaitlab drop")?;
    // Record at 200 Hz: every fifth 1 kHz step.
    let summary = gaitlab::experiments::drop::run_observed(&params, &mut |world| -> anyhow::Result<()> {
        #[cfg(feature = "rerun")]
        if let Some(rec) = &recorder
            && world.steps() % 5 == 0
        {
            rec.log_snapshot(&world.snapshot())?;
        }
        let _ = (&recorder, world);
        Ok(())
    })?;
    a.output.finish(&summary, recorder, [])
}
