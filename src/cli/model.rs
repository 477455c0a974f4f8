//! `model` and `inspect`: generate anthropometric URDFs, and look inside any URDF.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use gaitlab::model::{LoadOptions, ModelKind, PointPadRule, StartPose, generate, load_file, zero_com};

use super::output::{OutputArgs, Staged};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct ModelArgs {
    /// sagittal11, peasgood7, humanoid3d or humanoid3d-arms (its arms swing at the shoulders).
    #[arg(long, default_value = "sagittal11")]
    pub kind: ModelKind,
    /// Standing height (m) [default: the model's reference person].
    #[arg(long)]
    pub height: Option<f64>,
    /// Body mass (kg) [default: the model's reference person].
    #[arg(long)]
    pub mass: Option<f64>,
    /// Write here instead of stdout.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
}

pub fn model(a: &ModelArgs) -> anyhow::Result<()> {
    let (h, m) = a.kind.default_size();
    let urdf = generate(a.kind, a.height.unwrap_or(h), a.mass.unwrap_or(m))?;
    match &a.out {
        Some(path) => {
            let file = Staged::create(path)?;
            std::fs::write(file.path(), urdf).with_context(|| format!("writing {}", path.display()))?;
            file.commit()
        }
        None => super::output::emit(&urdf),
    }
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct InspectArgs {
    /// The URDF file.
    pub file: PathBuf,
    /// Also build it as a Rapier multibody: 2 (sagittal plane) or 3.
    #[arg(long)]
    pub dim: Option<u8>,
    /// Directories that `package://` mesh names are searched in.
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_paths: Vec<PathBuf>,
    /// Turn point (zero-radius) collision spheres into volumetric pads of this radius (m).
    #[arg(long, value_name = "RADIUS")]
    pub points_to_pads: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(serde::Serialize)]
struct PadSummary {
    name: String,
    body: String,
    center_m: [f64; 3],
    radius_m: f64,
    stiffness: f64,
    damping: f64,
}

#[derive(serde::Serialize)]
struct BodySummary {
    name: String,
    parent: Option<String>,
    joint: String,
    joint_type: String,
    dofs: usize,
    mass_kg: f64,
}

#[derive(serde::Serialize)]
struct InspectSummary {
    /// URDF `<link>` elements in the file.
    links: usize,
    /// Rigid bodies after merging fixed joints.
    bodies: Vec<BodySummary>,
    dofs: usize,
    total_mass_kg: f64,
    com_m: [f64; 3],
    pads: Vec<PadSummary>,
    warnings: Vec<String>,
}

/// `<link>` elements outside comments: the file's own link count.
fn count_links(text: &str) -> usize {
    let mut rest = text;
    let mut count = 0;
    while let Some(i) = rest.find("<") {
        rest = &rest[i..];
        if rest.starts_with("<!--") {
            rest = rest.find("-->").map_or("", |j| &rest[j + 3..]);
        } else {
            if rest.starts_with("<link") && rest[5..].starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/') {
                count += 1;
            }
            rest = &rest[1..];
        }
    }
    count
}

pub fn inspect(a: &InspectArgs) -> anyhow::Result<()> {
    let options = LoadOptions {
        mesh_search_paths: a.package_paths.clone(),
        points_to_pads: a.points_to_pads.map(|radius| PointPadRule { radius, ..PointPadRule::default() }),
        ..LoadOptions::default()
    };
    let model = load_file(&a.file, &options)?;
    let text = String::from_utf8_lossy(&std::fs::read(&a.file).with_context(|| format!("reading {}", a.file.display()))?).into_owned();
    let mut warnings = model.warnings.clone();
    let recorder = a.output.recorder("gaitlab inspect")?;
    if a.dim.is_some() || recorder.is_some() {
        let start = StartPose::default();
        let snapshot = match a.dim.unwrap_or(3) {
            2 => {
                let mut world = gaitlab::sim::dim2::World::new(gaitlab::sim::DEFAULT_DT)?;
                let robot = gaitlab::sim::dim2::spawn_model(&mut world, &model, &start)?;
                warnings.extend(world.robots[robot].warnings.iter().skip(model.warnings.len()).cloned());
                world.snapshot()
            }
            3 => {
                let mut world = gaitlab::sim::dim3::World::new(gaitlab::sim::DEFAULT_DT)?;
                let robot = gaitlab::sim::dim3::spawn_model(&mut world, &model, &start)?;
                warnings.extend(world.robots[robot].warnings.iter().skip(model.warnings.len()).cloned());
                world.snapshot()
            }
            d => anyhow::bail!("--dim must be 2 or 3, got {d}"),
        };
        #[cfg(feature = "rerun")]
        if let Some(rec) = &recorder {
            rec.log_snapshot(&snapshot)?;
        }
        let _ = snapshot;
    }
    let com = zero_com(&model);
    let summary = InspectSummary {
        links: count_links(&text),
        bodies: model
            .bodies
            .iter()
            .map(|b| BodySummary {
                name: b.name.clone(),
                parent: b.parent.map(|p| model.bodies[p].name.clone()),
                joint: b.joint.name.clone(),
                joint_type: format!("{:?}", b.joint.kind).split([' ', '{']).next().unwrap_or("").to_lowercase(),
                dofs: b.joint.kind.dofs(),
                mass_kg: b.inertia.mass,
            })
            .collect(),
        dofs: model.dofs(),
        total_mass_kg: model.total_mass(),
        com_m: [com.x, com.y, com.z],
        pads: model
            .bodies
            .iter()
            .flat_map(|b| {
                b.pads.iter().map(|p| PadSummary {
                    name: p.name.clone(),
                    body: b.name.clone(),
                    center_m: [p.center.x, p.center.y, p.center.z],
                    radius_m: p.radius,
                    stiffness: p.stiffness,
                    damping: p.damping,
                })
            })
            .collect(),
        warnings,
    };
    if a.output.json {
        a.output.finish(None::<&gaitlab::scenario::stepping::Stand>, &summary, recorder, [])
    } else {
        super::output::check_finite(&summary)?;
        if let Some(r) = recorder {
            r.finish()?;
        }
        use std::fmt::Write;
        let mut text = String::new();
        writeln!(
            text,
            "{}: {} links, {} bodies, {} dofs, {:.3} kg",
            a.file.display(),
            summary.links,
            summary.bodies.len(),
            summary.dofs,
            summary.total_mass_kg
        )?;
        writeln!(text, "COM at zero pose (world frame): [{:.4}, {:.4}, {:.4}] m", com.x, com.y, com.z)?;
        for b in &summary.bodies {
            writeln!(text, "  {:<28} <- {:<28} {:<10} {:>2} dof {:8.3} kg", b.name, b.joint, b.joint_type, b.dofs, b.mass_kg)?;
        }
        writeln!(text, "pads: {}", summary.pads.len())?;
        for p in &summary.pads {
            writeln!(text, "  {:<20} on {:<20} R = {:.4} m, k = {:.3e}", p.name, p.body, p.radius_m, p.stiffness)?;
        }
        for w in &summary.warnings {
            writeln!(text, "warning: {w}")?;
        }
        super::output::emit(&text)?;
        Ok(())
    }
}
