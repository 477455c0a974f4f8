//! State layout of `q` and `v`, per-joint kinematics and integration on the
//! configuration manifold (quaternions stay unit).

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};

use super::spatial::{SVec, sv};
use super::{DynamicsError, Result, check_finite};
use crate::model::{JointKind, Model};

/// A quaternion in `q` whose norm differs from 1 by more than this is an error
/// (smaller deviations, e.g. from `f32` round-off, are normalised away).
pub const QUATERNION_TOLERANCE: f64 = 1e-3;

/// Joint kind without parameters, for the layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum JointType {
    Fixed,
    Revolute,
    Prismatic,
    Spherical,
    Planar,
    Floating,
}

impl JointType {
    /// `(nq, nv)` of this kind.
    pub fn sizes(self) -> (usize, usize) {
        match self {
            JointType::Fixed => (0, 0),
            JointType::Revolute | JointType::Prismatic => (1, 1),
            JointType::Spherical => (4, 3),
            JointType::Planar => (3, 3),
            JointType::Floating => (7, 6),
        }
    }
}

/// Where one joint's coordinates live in `q` and `v`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointSlot {
    pub name: String,
    /// Index of the body this joint moves (its child).
    pub body: usize,
    pub kind: JointType,
    pub q_offset: usize,
    pub nq: usize,
    pub v_offset: usize,
    pub nv: usize,
}

/// Layout of `q` (`nq`) and `v` (`nv`): one [`JointSlot`] per body, in body order.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StateLayout {
    pub slots: Vec<JointSlot>,
    pub nq: usize,
    pub nv: usize,
}

impl StateLayout {
    pub fn new(model: &Model) -> Self {
        let (mut nq, mut nv) = (0, 0);
        let slots = model
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let kind = joint_type(&b.joint.kind);
                let (jq, jv) = kind.sizes();
                let s = JointSlot { name: b.joint.name.clone(), body: i, kind, q_offset: nq, nq: jq, v_offset: nv, nv: jv };
                nq += jq;
                nv += jv;
                s
            })
            .collect();
        StateLayout { slots, nq, nv }
    }

    /// The slot of the joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&JointSlot> {
        self.slots.iter().find(|s| s.name == name)
    }

    /// The slot of the joint that moves body `body`.
    pub fn slot_of_body(&self, body: usize) -> Option<&JointSlot> {
        self.slots.get(body)
    }

    /// Zero configuration: zero angles and displacements, identity quaternions.
    pub fn neutral(&self) -> DVector<f64> {
        let mut q = DVector::zeros(self.nq);
        for s in &self.slots {
            match s.kind {
                JointType::Spherical => q[s.q_offset + 3] = 1.0,
                JointType::Floating => q[s.q_offset + 6] = 1.0,
                _ => {}
            }
        }
        q
    }

    pub(super) fn check_q(&self, q: &DVector<f64>) -> Result<()> {
        check_len("q", self.nq, q.len())?;
        check_finite("q", q.as_slice())?;
        for s in &self.slots {
            let o = match s.kind {
                JointType::Spherical => s.q_offset,
                JointType::Floating => s.q_offset + 3,
                _ => continue,
            };
            read_quat(&q.as_slice()[o..o + 4], &s.name)?;
        }
        Ok(())
    }

    pub(super) fn check_v(&self, what: &str, v: &DVector<f64>) -> Result<()> {
        check_len(what, self.nv, v.len())?;
        check_finite(what, v.as_slice())
    }

    /// `q ⊕ v dt`: the configuration reached from `q` moving with constant `v` for `dt`
    /// (exact for the stated velocity conventions: quaternions are advanced by
    /// `exp(ω dt) · Q` because ω is expressed in the joint frame).
    pub fn integrate(&self, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> Result<DVector<f64>> {
        self.check_q(q)?;
        self.check_v("v", v)?;
        if !dt.is_finite() {
            return Err(DynamicsError::InvalidParameter { what: "dt".into(), value: dt });
        }
        let mut out = q.clone();
        for s in &self.slots {
            let (qo, vo) = (s.q_offset, s.v_offset);
            match s.kind {
                JointType::Fixed => {}
                JointType::Revolute | JointType::Prismatic | JointType::Planar => {
                    for k in 0..s.nv {
                        out[qo + k] += v[vo + k] * dt;
                    }
                }
                JointType::Spherical => {
                    let r = read_quat(&q.as_slice()[qo..qo + 4], &s.name)?;
                    let w = Vector3::new(v[vo], v[vo + 1], v[vo + 2]);
                    write_quat(&mut out, qo, &(UnitQuaternion::from_scaled_axis(w * dt) * r));
                }
                JointType::Floating => {
                    for k in 0..3 {
                        out[qo + k] += v[vo + k] * dt;
                    }
                    let r = read_quat(&q.as_slice()[qo + 3..qo + 7], &s.name)?;
                    let w = Vector3::new(v[vo + 3], v[vo + 4], v[vo + 5]);
                    write_quat(&mut out, qo + 3, &(UnitQuaternion::from_scaled_axis(w * dt) * r));
                }
            }
        }
        Ok(out)
    }

    /// `q1 ⊖ q0`: the velocity `v` with `integrate(q0, v, 1) = q1` (shortest rotation).
    pub fn difference(&self, q0: &DVector<f64>, q1: &DVector<f64>) -> Result<DVector<f64>> {
        self.check_q(q0)?;
        self.check_q(q1)?;
        let mut v = DVector::zeros(self.nv);
        for s in &self.slots {
            let (qo, vo) = (s.q_offset, s.v_offset);
            let rot = |o: usize| -> Result<Vector3<f64>> {
                let r0 = read_quat(&q0.as_slice()[o..o + 4], &s.name)?;
                let r1 = read_quat(&q1.as_slice()[o..o + 4], &s.name)?;
                Ok((r1 * r0.inverse()).scaled_axis())
            };
            match s.kind {
                JointType::Fixed => {}
                JointType::Revolute | JointType::Prismatic | JointType::Planar => {
                    for k in 0..s.nv {
                        v[vo + k] = q1[qo + k] - q0[qo + k];
                    }
                }
                JointType::Spherical => v.fixed_rows_mut::<3>(vo).copy_from(&rot(qo)?),
                JointType::Floating => {
                    for k in 0..3 {
                        v[vo + k] = q1[qo + k] - q0[qo + k];
                    }
                    v.fixed_rows_mut::<3>(vo + 3).copy_from(&rot(qo + 3)?);
                }
            }
        }
        Ok(v)
    }
}

fn check_len(what: &str, expected: usize, got: usize) -> Result<()> {
    if expected != got {
        return Err(DynamicsError::DimensionMismatch { what: what.to_string(), expected, got });
    }
    Ok(())
}

pub(super) fn joint_type(kind: &JointKind) -> JointType {
    match kind {
        JointKind::Fixed => JointType::Fixed,
        JointKind::Revolute { .. } => JointType::Revolute,
        JointKind::Prismatic { .. } => JointType::Prismatic,
        JointKind::Spherical => JointType::Spherical,
        JointKind::Planar { .. } => JointType::Planar,
        JointKind::Floating => JointType::Floating,
    }
}

/// In-plane axes `(t1, t2)` of a planar joint with the given normal: Gram–Schmidt of
/// the joint-frame axes x, y, z against the normal, keeping the first two that are
/// not parallel to it. Normal y gives `(x, z)` (the sagittal plane of a URDF model),
/// normal z gives `(x, y)`, normal x gives `(y, z)`.
pub fn planar_axes(normal: &Unit<Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let n = normal.into_inner();
    let mut found: Vec<Vector3<f64>> = Vec::with_capacity(2);
    for e in [Vector3::x(), Vector3::y(), Vector3::z()] {
        let mut u = e - n * n.dot(&e);
        for f in &found {
            u -= f * f.dot(&u);
        }
        if u.norm() > 1e-6 && found.len() < 2 {
            found.push(u.normalize());
        }
    }
    (found[0], found[1])
}

/// Reads a quaternion stored `(x, y, z, w)`, normalising it.
pub(super) fn read_quat(s: &[f64], joint: &str) -> Result<UnitQuaternion<f64>> {
    let qq = Quaternion::new(s[3], s[0], s[1], s[2]);
    let n = qq.norm();
    if !n.is_finite() || (n - 1.0).abs() > QUATERNION_TOLERANCE {
        return Err(DynamicsError::BadQuaternion { joint: joint.to_string(), norm: n });
    }
    Ok(UnitQuaternion::from_quaternion(qq))
}

fn write_quat(q: &mut DVector<f64>, o: usize, r: &UnitQuaternion<f64>) {
    let c = r.coords; // (x, y, z, w)
    for k in 0..4 {
        q[o + k] = c[k];
    }
}

/// Joint model with its parameters, as used by the algorithms.
#[derive(Clone, Debug)]
pub(super) enum JointModel {
    Fixed,
    Revolute(Vector3<f64>),
    Prismatic(Vector3<f64>),
    Spherical,
    Planar { n: Vector3<f64>, t1: Vector3<f64>, t2: Vector3<f64> },
    Floating,
}

impl JointModel {
    pub(super) fn from_kind(kind: &JointKind) -> Self {
        match kind {
            JointKind::Fixed => JointModel::Fixed,
            JointKind::Revolute { axis } => JointModel::Revolute(axis.into_inner()),
            JointKind::Prismatic { axis } => JointModel::Prismatic(axis.into_inner()),
            JointKind::Spherical => JointModel::Spherical,
            JointKind::Planar { normal } => {
                let (t1, t2) = planar_axes(normal);
                JointModel::Planar { n: normal.into_inner(), t1, t2 }
            }
            JointKind::Floating => JointModel::Floating,
        }
    }
}

/// Motion subspace columns of one joint (at most 6).
#[derive(Clone, Copy, Debug)]
pub(super) struct Subspace {
    pub n: usize,
    pub cols: [SVec; 6],
}

impl Subspace {
    fn new(cols: &[SVec]) -> Self {
        let mut c = [SVec::zeros(); 6];
        c[..cols.len()].copy_from_slice(cols);
        Subspace { n: cols.len(), cols: c }
    }
}

/// Per-joint kinematics at `q_j`: the pose `X_J` of the child frame in the joint frame,
/// the motion subspace `S` in child coordinates, and, given `v_j`, the velocity-product
/// term `c_J = (dS/dt) v_j` in child coordinates (Featherstone's `S̊ q̇`).
pub(super) fn joint_kinematics(jm: &JointModel, qj: &[f64], vj: Option<&[f64]>, name: &str) -> Result<(Isometry3<f64>, Subspace, SVec)> {
    let z = Vector3::zeros();
    Ok(match jm {
        JointModel::Fixed => (Isometry3::identity(), Subspace::new(&[]), SVec::zeros()),
        JointModel::Revolute(a) => (
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_scaled_axis(a * qj[0])),
            Subspace::new(&[sv(*a, z)]),
            SVec::zeros(),
        ),
        JointModel::Prismatic(a) => {
            (Isometry3::from_parts(Translation3::from(a * qj[0]), UnitQuaternion::identity()), Subspace::new(&[sv(z, *a)]), SVec::zeros())
        }
        JointModel::Spherical => {
            let r = read_quat(qj, name)?;
            let rt = r.inverse().to_rotation_matrix();
            let cols: Vec<SVec> = (0..3).map(|k| sv(rt.matrix().column(k).into_owned(), z)).collect();
            // d/dt(Rᵀ) ω = −ω_b × ω_b = 0.
            (Isometry3::from_parts(Translation3::identity(), r), Subspace::new(&cols), SVec::zeros())
        }
        JointModel::Planar { n, t1, t2 } => {
            let r = UnitQuaternion::from_scaled_axis(n * qj[2]);
            let ri = r.inverse();
            let cols = [sv(z, ri * t1), sv(z, ri * t2), sv(*n, z)];
            let c = match vj {
                Some(v) => {
                    let wb = n * v[2];
                    let vb = ri * (t1 * v[0] + t2 * v[1]);
                    sv(z, -wb.cross(&vb))
                }
                None => SVec::zeros(),
            };
            (Isometry3::from_parts(Translation3::from(t1 * qj[0] + t2 * qj[1]), r), Subspace::new(&cols), c)
        }
        JointModel::Floating => {
            let r = read_quat(&qj[3..7], name)?;
            let rt = r.inverse().to_rotation_matrix();
            let m = rt.matrix();
            let mut cols = [SVec::zeros(); 6];
            for k in 0..3 {
                cols[k] = sv(z, m.column(k).into_owned());
                cols[k + 3] = sv(m.column(k).into_owned(), z);
            }
            let c = match vj {
                Some(v) => {
                    let vb = m * Vector3::new(v[0], v[1], v[2]);
                    let wb = m * Vector3::new(v[3], v[4], v[5]);
                    sv(z, -wb.cross(&vb))
                }
                None => SVec::zeros(),
            };
            (Isometry3::from_parts(Translation3::new(qj[0], qj[1], qj[2]), r), Subspace::new(&cols), c)
        }
    })
}
