//! URDF writer for the shipped gait models (`gaitlab model --kind … --height H --mass M`).
//!
//! * `peasgood7`: the 7-segment, 9-dof planar model of Fig. 3.1 with the LifeMod
//!   parameters of Table A.1 (exact at 1.696 m, 64.74 kg; lengths scale with height,
//!   masses with mass, inertias with mass × length²), Hunt–Crossley heel and metatarsal
//!   points (Table A.2).
//! * `sagittal11`: the 11-dof planar model of Fig. 5.7 with Winter's segment values
//!   (Table A.1 formulas), two-segment feet with a flexible midfoot and the heel and
//!   forefoot pads of Table B.1.
//! * `humanoid3d`: 23 dof: floating pelvis, 3-dof lumbar, 3-dof hips, knees, 2-dof
//!   ankles, midfoot; de Leva's male tables; arms and head welded to the torso
//!   (`humanoid3d-arms`: 25 dof, each arm on a shoulder pitch joint); Table B.1
//!   feet with one heel and two forefoot pads each.
//!
//! Planar models are 3D URDFs whose moving joints all rotate about y: the floating base
//! is `world →(prismatic x) base_x →(prismatic z) base_z →(revolute −y) hat`, as in
//! compass_gait.urdf, so one file serves rapier2d and rapier3d. Every rotation axis is
//! (0, −1, 0): angles are counter-clockwise in the sagittal view with x forward and z up
//! (hip flexion, knee extension and ankle dorsiflexion are positive). At zero
//! coordinates the model stands upright and its heel pads touch z = 0.

use super::anthropometry::{de_leva, foot_b1, lifemod, segment_inertia, strength, winter};
use super::error::ModelError;
use super::pads::{FOREFOOT_RADIUS, HEEL_RADIUS, PadParams};
use super::tree::PadLaw;
use std::fmt::Write;
use std::str::FromStr;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    Peasgood7,
    /// peasgood7's body on the two-segment feet of Table B.1 (volumetric heel and forefoot
    /// pads, the flexible midfoot): what the Ch. 4 foot changes in the Ch. 3 walker.
    Peasgood7TwoSegmentFoot,
    Sagittal11,
    Humanoid3d,
    /// humanoid3d with each upper arm on a shoulder pitch joint (forearm and hand welded to
    /// it): arms a walker swings against the legs.
    Humanoid3dArms,
}

impl ModelKind {
    /// Default person: Table A.1 LifeMod body for `peasgood7`, else 1.80 m, 80 kg (Ch. 5.3).
    pub fn default_size(self) -> (f64, f64) {
        match self {
            ModelKind::Peasgood7 | ModelKind::Peasgood7TwoSegmentFoot => (lifemod::BODY_HEIGHT, lifemod::BODY_MASS),
            _ => (1.80, 80.0),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Peasgood7 => "peasgood7",
            ModelKind::Peasgood7TwoSegmentFoot => "peasgood7-two-segment-foot",
            ModelKind::Sagittal11 => "sagittal11",
            ModelKind::Humanoid3d => "humanoid3d",
            ModelKind::Humanoid3dArms => "humanoid3d-arms",
        }
    }
}

impl FromStr for ModelKind {
    type Err = ModelError;
    fn from_str(s: &str) -> Result<Self, ModelError> {
        match s {
            "peasgood7" => Ok(ModelKind::Peasgood7),
            "peasgood7-two-segment-foot" => Ok(ModelKind::Peasgood7TwoSegmentFoot),
            "sagittal11" => Ok(ModelKind::Sagittal11),
            "humanoid3d" => Ok(ModelKind::Humanoid3d),
            "humanoid3d-arms" => Ok(ModelKind::Humanoid3dArms),
            _ => Err(ModelError::BadParameter {
                name: "kind".into(),
                value: s.into(),
                reason: "expected peasgood7, peasgood7-two-segment-foot, sagittal11, humanoid3d or humanoid3d-arms".into(),
            }),
        }
    }
}

/// URDF text of a model for a person of `height_m` and `mass_kg`.
pub fn generate(kind: ModelKind, height_m: f64, mass_kg: f64) -> Result<String, ModelError> {
    check("height_m", height_m, 0.5, 2.5)?;
    check("mass_kg", mass_kg, 10.0, 300.0)?;
    Ok(match kind {
        ModelKind::Peasgood7 => peasgood7(height_m, mass_kg, false),
        ModelKind::Peasgood7TwoSegmentFoot => peasgood7(height_m, mass_kg, true),
        ModelKind::Sagittal11 => sagittal11(height_m, mass_kg),
        ModelKind::Humanoid3d => humanoid3d(height_m, mass_kg, false),
        ModelKind::Humanoid3dArms => humanoid3d(height_m, mass_kg, true),
    })
}

fn check(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), ModelError> {
    if !v.is_finite() || v < lo || v > hi {
        return Err(ModelError::BadParameter { name: name.into(), value: v.to_string(), reason: format!("must lie in [{lo}, {hi}]") });
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// A small URDF writer.

struct Urdf {
    s: String,
}

#[derive(Clone, Copy)]
struct Inertial {
    mass: f64,
    com: [f64; 3],
    /// Principal moments about the COM along the link axes.
    i: [f64; 3],
}

struct JointSpec<'a> {
    name: &'a str,
    kind: &'a str,
    parent: &'a str,
    child: &'a str,
    xyz: [f64; 3],
    axis: [f64; 3],
    limit: Option<(f64, f64)>,
    effort: f64,
    damping: f64,
    spring: f64,
}

/// A number with 10 significant digits, trailing zeros trimmed (keeps files readable).
fn n(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { x.to_string() };
    }
    let decimals = (9 - x.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{x:.decimals$}");
    let t = if t.contains('.') { t.trim_end_matches('0').trim_end_matches('.').to_string() } else { t };
    if t == "-0" { "0".into() } else { t }
}

fn v3(v: [f64; 3]) -> String {
    format!("{} {} {}", n(v[0]), n(v[1]), n(v[2]))
}

const NEG_Y: [f64; 3] = [0.0, -1.0, 0.0];
const POS_X: [f64; 3] = [1.0, 0.0, 0.0];
const POS_Z: [f64; 3] = [0.0, 0.0, 1.0];

impl Urdf {
    fn new(name: &str, comment: &str) -> Urdf {
        let mut s = String::new();
        let _ = writeln!(s, "<?xml version=\"1.0\"?>");
        let _ = writeln!(s, "<!-- {comment} -->");
        let _ = writeln!(
            s,
            "<!-- Written by `gaitlab model`; see urdf/README.md. Pads: sphere collisions named pad_* with <gaitlab:pad> parameters. -->"
        );
        let _ = writeln!(s, "<robot name=\"{name}\" xmlns:gaitlab=\"urn:gaitlab:urdf\">");
        Urdf { s }
    }

    fn link(&mut self, name: &str, inertial: Option<Inertial>, extra: &str) {
        let _ = writeln!(self.s, "  <link name=\"{name}\">");
        if let Some(m) = inertial {
            let _ = writeln!(self.s, "    <inertial>");
            let _ = writeln!(self.s, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", v3(m.com));
            let _ = writeln!(self.s, "      <mass value=\"{}\"/>", n(m.mass));
            let _ = writeln!(
                self.s,
                "      <inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
                n(m.i[0]),
                n(m.i[1]),
                n(m.i[2])
            );
            let _ = writeln!(self.s, "    </inertial>");
        }
        self.s.push_str(extra);
        let _ = writeln!(self.s, "  </link>");
    }

    fn joint(&mut self, j: &JointSpec<'_>) {
        let _ = writeln!(self.s, "  <joint name=\"{}\" type=\"{}\">", j.name, j.kind);
        let _ = writeln!(self.s, "    <parent link=\"{}\"/>", j.parent);
        let _ = writeln!(self.s, "    <child link=\"{}\"/>", j.child);
        let _ = writeln!(self.s, "    <origin xyz=\"{}\" rpy=\"0 0 0\"/>", v3(j.xyz));
        if j.kind != "fixed" {
            let _ = writeln!(self.s, "    <axis xyz=\"{}\"/>", v3(j.axis));
            match j.limit {
                Some((lo, hi)) => {
                    let _ = writeln!(
                        self.s,
                        "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                        n(lo),
                        n(hi),
                        n(j.effort),
                        strength::VELOCITY
                    );
                }
                None => {
                    let _ = writeln!(self.s, "    <limit effort=\"{}\" velocity=\"{}\"/>", n(j.effort), strength::VELOCITY);
                }
            }
            if j.damping > 0.0 {
                let _ = writeln!(self.s, "    <dynamics damping=\"{}\" friction=\"0\"/>", j.damping);
            }
            if j.spring > 0.0 {
                let _ = writeln!(self.s, "    <gaitlab:spring k=\"{}\"/>", j.spring);
            }
        }
        let _ = writeln!(self.s, "  </joint>");
    }

    fn finish(mut self) -> String {
        self.s.push_str("</robot>\n");
        self.s
    }
}

/// A sphere collision named `name` plus its `<gaitlab:pad>` with every parameter spelled out.
fn pad_xml(name: &str, center: [f64; 3], radius: f64, p: &PadParams) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "    <collision name=\"{name}\">");
    let _ = writeln!(s, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", v3(center));
    let _ = writeln!(s, "      <geometry><sphere radius=\"{}\"/></geometry>", n(radius));
    let _ = writeln!(s, "    </collision>");
    let friction =
        format!("mu_static=\"{}\" mu_dynamic=\"{}\" v_static=\"{}\" v_dynamic=\"{}\"", p.mu_static, p.mu_dynamic, p.v_static, p.v_dynamic);
    match p.law {
        PadLaw::Volumetric => {
            let _ = writeln!(s, "    <gaitlab:pad collision=\"{name}\" k=\"{}\" a=\"{}\" {friction}/>", p.stiffness, p.damping);
        }
        PadLaw::HuntCrossley { k, p: e, c_max, y_max } => {
            let _ = writeln!(
                s,
                "    <gaitlab:pad collision=\"{name}\" law=\"hunt_crossley\" k=\"{k}\" p=\"{e}\" c_max=\"{c_max}\" y_max=\"{y_max}\" {friction}/>"
            );
        }
    }
    s
}

/// A cylinder visual from `a` to `b` (both on a line parallel to z or x).
fn rod_visual(a: [f64; 3], b: [f64; 3], radius: f64) -> String {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, (a[2] + b[2]) / 2.0];
    // Cylinders lie along z; tilt them about y to point along d (d has no y component here).
    let pitch = d[0].atan2(d[2]);
    format!(
        "    <visual>\n      <origin xyz=\"{}\" rpy=\"0 {} 0\"/>\n      <geometry><cylinder radius=\"{}\" length=\"{}\"/></geometry>\n    </visual>\n",
        v3(mid),
        n(pitch),
        n(radius),
        n(len)
    )
}

/// Out-of-plane moments for a planar segment with sagittal moment `j`: Ixx = j,
/// Izz = j/4 (placeholders satisfying the triangle inequality; they do not affect
/// planar motion).
fn planar_moments(j: f64) -> [f64; 3] {
    [j, j, 0.25 * j]
}

/// How far the planar base may travel from the origin (m): 100 km, a long walk's worth.
const BASE_TRAVEL_M: f64 = 1e5;

/// The planar floating base and the HAT: world → base_x → base_z → hat.
fn planar_base(u: &mut Urdf, hip_height: f64, hat: Inertial, hat_top: f64) {
    u.link("world", None, "");
    u.link("base_x", None, "");
    u.link("base_z", None, "");
    u.link("hat", Some(hat), &rod_visual([0.0, 0.0, 0.0], [0.0, 0.0, hat_top], 0.12));
    let free = |name: &'static str, kind: &'static str, parent: &'static str, child: &'static str, xyz: [f64; 3], axis: [f64; 3], limit| {
        JointSpec { name, kind, parent, child, xyz, axis, limit, effort: 0.0, damping: 0.0, spring: 0.0 }
    };
    u.joint(&free("base_x", "prismatic", "world", "base_x", [0.0, 0.0, hip_height], POS_X, Some((-BASE_TRAVEL_M, BASE_TRAVEL_M))));
    u.joint(&free("base_z", "prismatic", "base_x", "base_z", [0.0; 3], POS_Z, Some((-BASE_TRAVEL_M, BASE_TRAVEL_M))));
    u.joint(&free("base_pitch", "continuous", "base_z", "hat", [0.0; 3], NEG_Y, None));
}

/// Limits (rad) shared by the planar and 3D models, for axis (0, −1, 0).
const HIP_LIMIT: (f64, f64) = (-0.52, 2.09);
const KNEE_LIMIT: (f64, f64) = (-2.3, 0.0);
const ANKLE_LIMIT: (f64, f64) = (-0.87, 0.52);
const MIDFOOT_LIMIT: (f64, f64) = (-0.35, 0.35);

fn sides() -> [(&'static str, f64); 2] {
    [("l", 1.0), ("r", -1.0)]
}

/// peasgood7, on its two-point feet or (`two_segment_feet`) on Table B.1's feet.
fn peasgood7(h: f64, m: f64, two_segment_feet: bool) -> String {
    let ls = h / lifemod::BODY_HEIGHT;
    let ms = m / lifemod::BODY_MASS;
    let js = ms * ls * ls;
    let (tl, sl) = (lifemod::THIGH_LENGTH * ls, lifemod::SHANK_LENGTH * ls);
    let fs = h / 1.80; // LASLIP foot estimate is for 1.80 m
    let (ankle_y, heel_x, toe_x) = (lifemod::ANKLE_Y_180 * fs, lifemod::HEEL_X_180 * fs, lifemod::TOE_X_180 * fs);
    let b1 = foot_geometry(h / foot_b1::REFERENCE_HEIGHT);
    let b1_ankle = -(b1.heel[2] - b1.heel_radius);
    let mut u = if two_segment_feet {
        Urdf::new(
            "peasgood7-two-segment-foot",
            &format!(
                "Peasgood et al.'s planar gait model (thesis Fig. 3.1, Table A.1 LifeMod parameters) on the two-segment feet of Table B.1 (volumetric pads, flexible midfoot), height {h} m, mass {m} kg"
            ),
        )
    } else {
        Urdf::new(
            "peasgood7",
            &format!(
                "Peasgood et al.'s 7-segment, 9-dof planar gait model (thesis Fig. 3.1, Table A.1 LifeMod parameters, Table A.2 contact), height {h} m, mass {m} kg"
            ),
        )
    };
    let hat = Inertial { mass: lifemod::HAT_MASS * ms, com: [0.0, 0.0, lifemod::HAT_COM * ls], i: planar_moments(lifemod::HAT_J * js) };
    planar_base(&mut u, tl + sl + if two_segment_feet { b1_ankle } else { ankle_y }, hat, lifemod::HAT_LENGTH * ls);
    for (side, sy) in sides() {
        let thigh = format!("thigh_{side}");
        let shank = format!("shank_{side}");
        let foot = format!("foot_{side}");
        u.link(
            &thigh,
            Some(Inertial {
                mass: lifemod::THIGH_MASS * ms,
                com: [0.0, 0.0, -lifemod::THIGH_COM * ls],
                i: planar_moments(lifemod::THIGH_J * js),
            }),
            &rod_visual([0.0; 3], [0.0, 0.0, -tl], 0.06),
        );
        u.link(
            &shank,
            Some(Inertial {
                mass: lifemod::SHANK_MASS * ms,
                com: [0.0, 0.0, -lifemod::SHANK_COM * ls],
                i: planar_moments(lifemod::SHANK_J * js),
            }),
            &rod_visual([0.0; 3], [0.0, 0.0, -sl], 0.045),
        );
        // The foot's child body, the ankle's; with Table B.1's feet, the forefoot hangs
        // from it on the midfoot joint.
        let ankle_child = if two_segment_feet { format!("hindfoot_{side}") } else { foot.clone() };
        if two_segment_feet {
            // LifeMod's foot mass and inertia split equally between hind- and forefoot, as
            // Table B.1 splits sagittal11's.
            let half = Inertial { mass: lifemod::FOOT_MASS * ms / 2.0, com: b1.hind_com, i: planar_moments(lifemod::FOOT_J * js / 2.0) };
            let fore = format!("forefoot_{side}");
            let mut hx = pad_xml(&format!("pad_{side}_heel"), b1.heel, b1.heel_radius, &PadParams::HEEL);
            hx.push_str(&rod_visual(b1.heel, b1.tarsal, 0.02));
            u.link(&ankle_child, Some(half), &hx);
            let mut fxml = pad_xml(&format!("pad_{side}_forefoot"), b1.fore, b1.fore_radius, &PadParams::FOREFOOT);
            fxml.push_str(&rod_visual([0.0; 3], b1.fore, 0.015));
            u.link(&fore, Some(Inertial { com: b1.fore_com, ..half }), &fxml);
            u.joint(&JointSpec {
                name: &format!("midfoot_{side}"),
                kind: "revolute",
                parent: &ankle_child,
                child: &fore,
                xyz: b1.tarsal,
                axis: NEG_Y,
                limit: Some(MIDFOOT_LIMIT),
                effort: 0.0,
                damping: foot_b1::MIDFOOT_DAMPING,
                spring: foot_b1::MIDFOOT_STIFFNESS,
            });
        } else {
            let hc = PadParams::HUNT_CROSSLEY;
            let mut pads = pad_xml(&format!("pad_{side}_heel"), [-heel_x, 0.0, -ankle_y], 0.0, &hc);
            pads.push_str(&pad_xml(&format!("pad_{side}_metatarsal"), [toe_x, 0.0, -ankle_y], 0.0, &hc));
            pads.push_str(&rod_visual([-heel_x, 0.0, -ankle_y], [toe_x, 0.0, -ankle_y], 0.02));
            // Foot COM midway between heel and metatarsal points, at half ankle height (our choice).
            u.link(
                &foot,
                Some(Inertial {
                    mass: lifemod::FOOT_MASS * ms,
                    com: [(toe_x - heel_x) / 2.0, 0.0, -ankle_y / 2.0],
                    i: planar_moments(lifemod::FOOT_J * js),
                }),
                &pads,
            );
        }
        let hip_y = sy * winter::HIP_HALF_WIDTH * h;
        let j =
            |name: String, parent: &str, child: &str, xyz, limit, effort| (name, parent.to_string(), child.to_string(), xyz, limit, effort);
        for (name, parent, child, xyz, limit, effort) in [
            j(format!("hip_{side}"), "hat", &thigh, [0.0, hip_y, 0.0], HIP_LIMIT, strength::HIP_PITCH * m),
            j(format!("knee_{side}"), &thigh, &shank, [0.0, 0.0, -tl], KNEE_LIMIT, strength::KNEE * m),
            j(format!("ankle_{side}"), &shank, &ankle_child, [0.0, 0.0, -sl], ANKLE_LIMIT, strength::ANKLE_PITCH * m),
        ] {
            u.joint(&JointSpec {
                name: &name,
                kind: "revolute",
                parent: &parent,
                child: &child,
                xyz,
                axis: NEG_Y,
                limit: Some(limit),
                effort,
                damping: 0.0,
                spring: 0.0,
            });
        }
    }
    u.finish()
}

/// Table B.1 foot geometry in the hindfoot (ankle) frame, scaled by `s`.
struct FootGeometry {
    /// Tarsal joint, heel pad centre, hindfoot COM: ankle frame.
    tarsal: [f64; 3],
    heel: [f64; 3],
    hind_com: [f64; 3],
    /// Forefoot pad centre and forefoot COM: tarsal frame.
    fore: [f64; 3],
    fore_com: [f64; 3],
    heel_radius: f64,
    fore_radius: f64,
}

fn foot_geometry(s: f64) -> FootGeometry {
    let [ax, az] = foot_b1::ANKLE;
    let [hx, hz] = foot_b1::HEEL;
    let [fx, fz] = foot_b1::FOREFOOT;
    let tarsal = [-ax * s, 0.0, -az * s];
    let heel = [(hx - ax) * s, 0.0, (hz - az) * s];
    // Hindfoot COM at the centroid of ankle, tarsal joint and heel (our choice; Table B.1
    // gives none); forefoot COM at the centre of r_F (Table B.1).
    let hind_com = [(tarsal[0] + heel[0]) / 3.0, 0.0, (tarsal[2] + heel[2]) / 3.0];
    FootGeometry {
        tarsal,
        heel,
        hind_com,
        fore: [fx * s, 0.0, fz * s],
        fore_com: [fx * s / 2.0, 0.0, fz * s / 2.0],
        heel_radius: HEEL_RADIUS * s,
        fore_radius: FOREFOOT_RADIUS * s,
    }
}

fn sagittal11(h: f64, m: f64) -> String {
    let (tl, sl, hl) = (winter::THIGH_LENGTH * h, winter::SHANK_LENGTH * h, winter::HAT_LENGTH * h);
    let s = h / foot_b1::REFERENCE_HEIGHT;
    let f = foot_geometry(s);
    let ankle_height = -(f.heel[2] - f.heel_radius);
    let mut u = Urdf::new(
        "sagittal11",
        &format!(
            "11-dof sagittal gait model (thesis Fig. 5.7): Winter segment values (Table A.1), two-segment feet and pads (Table B.1), height {h} m, mass {m} kg"
        ),
    );
    let (hat_m, [hat_j, _, _]) = segment_inertia(&winter::HAT, m, hl);
    planar_base(
        &mut u,
        tl + sl + ankle_height,
        Inertial { mass: hat_m, com: [0.0, 0.0, winter::HAT.com_fraction * hl], i: planar_moments(hat_j) },
        hl,
    );
    let (th_m, [th_j, _, _]) = segment_inertia(&winter::THIGH, m, tl);
    let (sh_m, [sh_j, _, _]) = segment_inertia(&winter::SHANK, m, sl);
    let (ft_m, [ft_j, _, _]) = segment_inertia(&winter::FOOT, m, foot_b1::FOOT_LENGTH * s);
    for (side, sy) in sides() {
        let thigh = format!("thigh_{side}");
        let shank = format!("shank_{side}");
        let hind = format!("hindfoot_{side}");
        let fore = format!("forefoot_{side}");
        u.link(
            &thigh,
            Some(Inertial { mass: th_m, com: [0.0, 0.0, -winter::THIGH.com_fraction * tl], i: planar_moments(th_j) }),
            &rod_visual([0.0; 3], [0.0, 0.0, -tl], 0.06),
        );
        u.link(
            &shank,
            Some(Inertial { mass: sh_m, com: [0.0, 0.0, -winter::SHANK.com_fraction * sl], i: planar_moments(sh_j) }),
            &rod_visual([0.0; 3], [0.0, 0.0, -sl], 0.045),
        );
        // Table B.1: mass and inertia of the foot split equally between hind- and forefoot.
        let half = Inertial { mass: ft_m / 2.0, com: f.hind_com, i: planar_moments(ft_j / 2.0) };
        let mut hx = pad_xml(&format!("pad_{side}_heel"), f.heel, f.heel_radius, &PadParams::HEEL);
        hx.push_str(&rod_visual(f.heel, f.tarsal, 0.02));
        u.link(&hind, Some(half), &hx);
        let mut fxml = pad_xml(&format!("pad_{side}_forefoot"), f.fore, f.fore_radius, &PadParams::FOREFOOT);
        fxml.push_str(&rod_visual([0.0; 3], f.fore, 0.015));
        u.link(&fore, Some(Inertial { com: f.fore_com, ..half }), &fxml);
        let hip_y = sy * winter::HIP_HALF_WIDTH * h;
        let rev = |name: String, parent: String, child: String, xyz, limit, effort, damping, spring| {
            (name, parent, child, xyz, limit, effort, damping, spring)
        };
        for (name, parent, child, xyz, limit, effort, damping, spring) in [
            rev(format!("hip_{side}"), "hat".into(), thigh.clone(), [0.0, hip_y, 0.0], HIP_LIMIT, strength::HIP_PITCH * m, 0.0, 0.0),
            rev(format!("knee_{side}"), thigh.clone(), shank.clone(), [0.0, 0.0, -tl], KNEE_LIMIT, strength::KNEE * m, 0.0, 0.0),
            rev(format!("ankle_{side}"), shank.clone(), hind.clone(), [0.0, 0.0, -sl], ANKLE_LIMIT, strength::ANKLE_PITCH * m, 0.0, 0.0),
            rev(
                format!("midfoot_{side}"),
                hind.clone(),
                fore.clone(),
                f.tarsal,
                MIDFOOT_LIMIT,
                0.0,
                foot_b1::MIDFOOT_DAMPING,
                foot_b1::MIDFOOT_STIFFNESS,
            ),
        ] {
            u.joint(&JointSpec {
                name: &name,
                kind: "revolute",
                parent: &parent,
                child: &child,
                xyz,
                axis: NEG_Y,
                limit: Some(limit),
                effort,
                damping,
                spring,
            });
        }
    }
    u.finish()
}

fn humanoid3d(h: f64, m: f64, swinging_arms: bool) -> String {
    use de_leva as dl;
    let ls = h / dl::REFERENCE_STATURE;
    let (lpt, mpt, upt, head) =
        (dl::LOWER_TRUNK_LENGTH * ls, dl::MIDDLE_TRUNK_LENGTH * ls, dl::UPPER_TRUNK_LENGTH * ls, dl::HEAD_LENGTH * ls);
    let (ua, fa, ha) = (dl::UPPER_ARM_LENGTH * ls, dl::FOREARM_LENGTH * ls, dl::HAND_LENGTH * ls);
    let (tl, sl, fl) = (dl::THIGH_LENGTH * ls, dl::SHANK_LENGTH * ls, dl::FOOT_LENGTH * ls);
    let s = h / foot_b1::REFERENCE_HEIGHT;
    let f = foot_geometry(s);
    let mut u = Urdf::new(
        "humanoid3d",
        &format!("3D humanoid gait model: de Leva (1996) male segment tables, Table B.1 feet and pads, height {h} m, mass {m} kg"),
    );
    // A segment hanging down (-z) or standing up (+z) from its frame origin.
    let seg = |row: &super::anthropometry::SegmentRow, len: f64, up: bool| {
        let (mass, i) = segment_inertia(row, m, len);
        let z = row.com_fraction * len;
        Inertial { mass, com: [0.0, 0.0, if up { len - z } else { -z }], i }
    };
    // Pelvis (LPT) frame at the mid-hip point; its CM is 61.15 % of OMPH→MIDH below OMPH.
    u.link("pelvis", Some(seg(&dl::LOWER_TRUNK, lpt, true)), &rod_visual([0.0; 3], [0.0, 0.0, lpt], 0.13));
    // Torso (MPT + UPT) frame at the lumbar joint (OMPH); head and arms welded to it.
    let mut torso = seg(&dl::MIDDLE_TRUNK, mpt, true);
    let upper = seg(&dl::UPPER_TRUNK, upt, true);
    // Merge UPT (XYPH at mpt above OMPH) into the torso link exactly (parallel axes).
    torso = merge(torso, Inertial { com: [0.0, 0.0, upper.com[2] + mpt], ..upper });
    u.link("torso", Some(torso), &rod_visual([0.0; 3], [0.0, 0.0, mpt + upt], 0.14));
    u.link("lumbar_yaw_link", None, "");
    u.link("lumbar_roll_link", None, "");
    u.link("head", Some(seg(&dl::HEAD, head, true)), "    <visual>\n      <origin xyz=\"0 0 0.12\" rpy=\"0 0 0\"/>\n      <geometry><sphere radius=\"0.1\"/></geometry>\n    </visual>\n");
    let joint = |u: &mut Urdf,
                 name: &str,
                 kind: &str,
                 parent: &str,
                 child: &str,
                 xyz: [f64; 3],
                 axis: [f64; 3],
                 limit: Option<(f64, f64)>,
                 effort: f64| {
        u.joint(&JointSpec { name, kind, parent, child, xyz, axis, limit, effort, damping: 0.0, spring: 0.0 });
    };
    joint(
        &mut u,
        "lumbar_yaw",
        "revolute",
        "pelvis",
        "lumbar_yaw_link",
        [0.0, 0.0, lpt],
        POS_Z,
        Some((-0.6, 0.6)),
        strength::LUMBAR_YAW * m,
    );
    joint(
        &mut u,
        "lumbar_roll",
        "revolute",
        "lumbar_yaw_link",
        "lumbar_roll_link",
        [0.0; 3],
        POS_X,
        Some((-0.5, 0.5)),
        strength::LUMBAR_ROLL * m,
    );
    joint(&mut u, "lumbar_pitch", "revolute", "lumbar_roll_link", "torso", [0.0; 3], NEG_Y, Some((-1.2, 0.5)), strength::LUMBAR_PITCH * m);
    joint(&mut u, "neck", "fixed", "torso", "head", [0.0, 0.0, mpt + upt], POS_Z, None, 0.0);
    for (side, sy) in sides() {
        // Arms hang along -z, welded, or swinging at the shoulder (pitch, forward positive
        // like the hips'); forearm and hand welded to the upper arm.
        let sh = [0.0, sy * dl::SHOULDER_HALF_WIDTH * h, mpt + 0.8 * upt];
        let (uarm, farm, hand) = (format!("upper_arm_{side}"), format!("forearm_{side}"), format!("hand_{side}"));
        u.link(&uarm, Some(seg(&dl::UPPER_ARM, ua, false)), &rod_visual([0.0; 3], [0.0, 0.0, -ua], 0.04));
        u.link(&farm, Some(seg(&dl::FOREARM, fa, false)), &rod_visual([0.0; 3], [0.0, 0.0, -fa], 0.035));
        u.link(&hand, Some(seg(&dl::HAND, ha, false)), &rod_visual([0.0; 3], [0.0, 0.0, -ha], 0.03));
        if swinging_arms {
            joint(
                &mut u,
                &format!("shoulder_{side}"),
                "revolute",
                "torso",
                &uarm,
                sh,
                NEG_Y,
                Some((-1.0, 1.5)),
                strength::SHOULDER_PITCH * m,
            );
        } else {
            joint(&mut u, &format!("shoulder_{side}"), "fixed", "torso", &uarm, sh, POS_Z, None, 0.0);
        }
        joint(&mut u, &format!("elbow_{side}"), "fixed", &uarm, &farm, [0.0, 0.0, -ua], POS_Z, None, 0.0);
        joint(&mut u, &format!("wrist_{side}"), "fixed", &farm, &hand, [0.0, 0.0, -fa], POS_Z, None, 0.0);
        // Legs.
        let n = |p: &str| format!("{p}_{side}");
        u.link(&n("hip_yaw_link"), None, "");
        u.link(&n("hip_roll_link"), None, "");
        u.link(&n("thigh"), Some(seg(&dl::THIGH, tl, false)), &rod_visual([0.0; 3], [0.0, 0.0, -tl], 0.06));
        u.link(&n("shank"), Some(seg(&dl::SHANK, sl, false)), &rod_visual([0.0; 3], [0.0, 0.0, -sl], 0.045));
        u.link(&n("talus"), None, "");
        // Foot: de Leva mass and radii (long axis x), split equally between the halves.
        let (fm, _) = segment_inertia(&dl::FOOT, m, fl);
        let i = |r: f64| fm / 2.0 * (r * fl) * (r * fl);
        let half =
            Inertial { mass: fm / 2.0, com: f.hind_com, i: [i(dl::FOOT.r_longitudinal), i(dl::FOOT.r_transverse), i(dl::FOOT.r_sagittal)] };
        let mut hx = pad_xml(&format!("pad_{side}_heel"), f.heel, f.heel_radius, &PadParams::HEEL);
        hx.push_str(&rod_visual(f.heel, f.tarsal, 0.02));
        u.link(&n("hindfoot"), Some(half), &hx);
        // Two forefoot pads, 1st and 5th metatarsal heads, ±3.5 cm (scaled) about the midline.
        let spread = 0.035 * s;
        let mut fx = String::new();
        for (tag, dy) in [("medial", -sy * spread), ("lateral", sy * spread)] {
            fx.push_str(&pad_xml(&format!("pad_{side}_forefoot_{tag}"), [f.fore[0], dy, f.fore[2]], f.fore_radius, &PadParams::FOREFOOT));
        }
        fx.push_str(&rod_visual([0.0; 3], f.fore, 0.015));
        u.link(&n("forefoot"), Some(Inertial { com: f.fore_com, ..half }), &fx);
        let hip = [0.0, sy * dl::HIP_HALF_WIDTH * h, 0.0];
        joint(&mut u, &n("hip_yaw"), "revolute", "pelvis", &n("hip_yaw_link"), hip, POS_Z, Some((-0.6, 0.6)), strength::HIP_YAW * m);
        joint(
            &mut u,
            &n("hip_roll"),
            "revolute",
            &n("hip_yaw_link"),
            &n("hip_roll_link"),
            [0.0; 3],
            POS_X,
            Some((-0.6, 0.6)),
            strength::HIP_ROLL * m,
        );
        joint(
            &mut u,
            &n("hip_pitch"),
            "revolute",
            &n("hip_roll_link"),
            &n("thigh"),
            [0.0; 3],
            NEG_Y,
            Some(HIP_LIMIT),
            strength::HIP_PITCH * m,
        );
        joint(&mut u, &n("knee"), "revolute", &n("thigh"), &n("shank"), [0.0, 0.0, -tl], NEG_Y, Some(KNEE_LIMIT), strength::KNEE * m);
        joint(
            &mut u,
            &n("ankle_pitch"),
            "revolute",
            &n("shank"),
            &n("talus"),
            [0.0, 0.0, -sl],
            NEG_Y,
            Some(ANKLE_LIMIT),
            strength::ANKLE_PITCH * m,
        );
        joint(
            &mut u,
            &n("ankle_roll"),
            "revolute",
            &n("talus"),
            &n("hindfoot"),
            [0.0; 3],
            POS_X,
            Some((-0.4, 0.4)),
            strength::ANKLE_ROLL * m,
        );
        u.joint(&JointSpec {
            name: &n("midfoot"),
            kind: "revolute",
            parent: &n("hindfoot"),
            child: &n("forefoot"),
            xyz: f.tarsal,
            axis: NEG_Y,
            limit: Some(MIDFOOT_LIMIT),
            effort: 0.0,
            damping: foot_b1::MIDFOOT_DAMPING,
            spring: foot_b1::MIDFOOT_STIFFNESS,
        });
    }
    u.finish()
}

/// Two inertials in one link frame, combined exactly (principal axes stay x, y, z
/// because both COMs lie on the z axis).
fn merge(a: Inertial, b: Inertial) -> Inertial {
    let mass = a.mass + b.mass;
    let com = [0.0, 0.0, (a.mass * a.com[2] + b.mass * b.com[2]) / mass];
    let pa = |x: &Inertial| {
        let d = x.com[2] - com[2];
        [x.i[0] + x.mass * d * d, x.i[1] + x.mass * d * d, x.i[2]]
    };
    let (ia, ib) = (pa(&a), pa(&b));
    Inertial { mass, com, i: [ia[0] + ib[0], ia[1] + ib[1], ia[2] + ib[2]] }
}
