//! A small URDF writer: links with inertials, visuals and pads, joints with limits,
//! efforts, damping and springs, numbers kept short and readable.

use std::fmt::Write;

use super::super::anthropometry::strength;
use super::super::pads::PadParams;
use super::super::tree::PadLaw;

pub(super) struct Urdf {
    s: String,
}

#[derive(Clone, Copy)]
pub(super) struct Inertial {
    pub(super) mass: f64,
    pub(super) com: [f64; 3],
    /// Principal moments about the COM along the link axes.
    pub(super) i: [f64; 3],
}

pub(super) struct JointSpec<'a> {
    pub(super) name: &'a str,
    pub(super) kind: &'a str,
    pub(super) parent: &'a str,
    pub(super) child: &'a str,
    pub(super) xyz: [f64; 3],
    pub(super) axis: [f64; 3],
    pub(super) limit: Option<(f64, f64)>,
    pub(super) effort: f64,
    pub(super) damping: f64,
    pub(super) spring: f64,
}

/// A number with 10 significant digits, trailing zeros trimmed (keeps files readable).
pub(super) fn n(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { x.to_string() };
    }
    let decimals = (9 - x.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{x:.decimals$}");
    let t = if t.contains('.') { t.trim_end_matches('0').trim_end_matches('.').to_string() } else { t };
    if t == "-0" { "0".into() } else { t }
}

pub(super) fn v3(v: [f64; 3]) -> String {
    format!("{} {} {}", n(v[0]), n(v[1]), n(v[2]))
}

pub(super) const NEG_Y: [f64; 3] = [0.0, -1.0, 0.0];
pub(super) const POS_X: [f64; 3] = [1.0, 0.0, 0.0];
pub(super) const POS_Z: [f64; 3] = [0.0, 0.0, 1.0];

impl Urdf {
    pub(super) fn new(name: &str, comment: &str) -> Urdf {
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

    pub(super) fn link(&mut self, name: &str, inertial: Option<Inertial>, extra: &str) {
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

    pub(super) fn joint(&mut self, j: &JointSpec<'_>) {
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

    pub(super) fn finish(mut self) -> String {
        self.s.push_str("</robot>\n");
        self.s
    }
}

/// A sphere collision named `name` plus its `<gaitlab:pad>` with every parameter spelled out.
pub(super) fn pad_xml(name: &str, center: [f64; 3], radius: f64, p: &PadParams) -> String {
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
pub(super) fn rod_visual(a: [f64; 3], b: [f64; 3], radius: f64) -> String {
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

/// Two inertials in one link frame, combined exactly (principal axes stay x, y, z
/// because both COMs lie on the z axis).
pub(super) fn merge(a: Inertial, b: Inertial) -> Inertial {
    let mass = a.mass + b.mass;
    let com = [0.0, 0.0, (a.mass * a.com[2] + b.mass * b.com[2]) / mass];
    let pa = |x: &Inertial| {
        let d = x.com[2] - com[2];
        [x.i[0] + x.mass * d * d, x.i[1] + x.mass * d * d, x.i[2]]
    };
    let (ia, ib) = (pa(&a), pa(&b));
    Inertial { mass, com, i: [ia[0] + ib[0], ia[1] + ib[1], ia[2] + ib[2]] }
}
