//! The two-segment foot with a flexible midfoot (Fig. 4.2d, Table B.1).

use nalgebra::Point3;

use crate::contact::{ContactError, VolumetricPad, positive};

/// Geometry, mass and pad parameters of the two-segment foot. Points are in
/// the sagittal frame of the tarsal joint (x forward, z up, metres), with the
/// joint relaxed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TwoSegmentFoot {
    pub hind_mass: f64,
    pub hind_inertia: f64,
    pub fore_mass: f64,
    pub fore_inertia: f64,
    /// Ankle location w.r.t. the tarsal joint (r_A).
    pub ankle: Point3<f64>,
    /// Heel sphere centre (r_H).
    pub heel: Point3<f64>,
    /// Distal metatarsal head: the forefoot sphere centre (r_F).
    pub metatarsal: Point3<f64>,
    /// Hind-foot centre of mass (not given by Table B.1: the centroid of the
    /// tarsal joint, ankle and heel).
    pub hind_com: Point3<f64>,
    /// Forefoot centre of mass: "located at the center of r_F".
    pub fore_com: Point3<f64>,
    pub heel_pad: VolumetricPad,
    pub forefoot_pad: VolumetricPad,
    /// Tarsal joint spring k_T (N m/rad) and damper d_T (N m s/rad).
    pub tarsal_stiffness: f64,
    pub tarsal_damping: f64,
}

impl TwoSegmentFoot {
    /// Every parameter of Table B.1.
    pub fn table_b1() -> TwoSegmentFoot {
        let ankle = Point3::new(-0.0508, 0.0, 0.0359);
        let heel = Point3::new(-0.0574, 0.0, 0.0);
        let metatarsal = Point3::new(0.0928, 0.0, -0.0118);
        TwoSegmentFoot {
            hind_mass: 0.5,
            hind_inertia: 5.50e-3,
            fore_mass: 0.5,
            fore_inertia: 5.50e-3,
            ankle,
            heel,
            metatarsal,
            hind_com: Point3::from((ankle.coords + heel.coords) / 3.0),
            fore_com: Point3::from(metatarsal.coords / 2.0),
            heel_pad: VolumetricPad::HEEL,
            forefoot_pad: VolumetricPad::FOREFOOT,
            tarsal_stiffness: 343.0,
            tarsal_damping: 1.03,
        }
    }

    pub fn validated(&self) -> Result<&Self, ContactError> {
        positive("hind foot mass", self.hind_mass)?;
        positive("hind foot inertia", self.hind_inertia)?;
        positive("forefoot mass", self.fore_mass)?;
        positive("forefoot inertia", self.fore_inertia)?;
        self.heel_pad.validated()?;
        self.forefoot_pad.validated()?;
        crate::contact::non_negative("tarsal stiffness", self.tarsal_stiffness)?;
        crate::contact::non_negative("tarsal damping", self.tarsal_damping)?;
        Ok(self)
    }
}
