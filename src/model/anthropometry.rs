//! Anthropometric tables: Winter's conventional segment values (thesis Table A.1),
//! the LifeMod parameters of Peasgood et al.'s model (Table A.1), the two-segment foot
//! of Table B.1, and de Leva's (1996) adjusted Zatsiorsky–Seluyanov tables (male).
//!
//! Everything here is plain data plus the scaling rules; the URDF writer is in
//! [`generate`](mod@super::generate).

/// One segment row: mass fraction of body mass, COM position as a fraction of the
/// segment length from the proximal joint, radii of gyration about the COM as
/// fractions of the segment length (sagittal = about x (antero-posterior), transverse
/// = about y (medio-lateral), longitudinal = about the segment's long axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentRow {
    pub mass_fraction: f64,
    pub com_fraction: f64,
    pub r_sagittal: f64,
    pub r_transverse: f64,
    pub r_longitudinal: f64,
}

/// Winter's conventional values as Table A.1 uses them (the thesis's reference \[110\]).
pub mod winter {
    use super::SegmentRow;
    /// HAT: m = 0.678 BM; J = m (0.496 HL)²; COM 0.66 HL above the hip (Table A.1, "dHr").
    pub const HAT: SegmentRow =
        SegmentRow { mass_fraction: 0.678, com_fraction: 0.66, r_sagittal: 0.496, r_transverse: 0.496, r_longitudinal: 0.0 };
    /// Thigh: m = 0.100 BM, COM 0.433 TL from the hip, J = m (0.323 TL)².
    pub const THIGH: SegmentRow =
        SegmentRow { mass_fraction: 0.100, com_fraction: 0.433, r_sagittal: 0.323, r_transverse: 0.323, r_longitudinal: 0.0 };
    /// Shank: m = 0.0465 BM, COM 0.433 SL from the knee, J = m (0.302 SL)².
    pub const SHANK: SegmentRow =
        SegmentRow { mass_fraction: 0.0465, com_fraction: 0.433, r_sagittal: 0.302, r_transverse: 0.302, r_longitudinal: 0.0 };
    /// Foot: m = 0.0145 BM, J = m (0.475 FL)². Table A.1 prints 0.690, which is Winter's
    /// radius of gyration about the proximal end; its value Jzz_F = 0.01 kg m² (for
    /// FM = 0.939 kg, FL = 0.220 m) is the one about the COM, 0.475.
    pub const FOOT: SegmentRow =
        SegmentRow { mass_fraction: 0.0145, com_fraction: 0.5, r_sagittal: 0.475, r_transverse: 0.475, r_longitudinal: 0.0 };
    /// Segment lengths as fractions of stature (Winter's body-segment length figure, after
    /// Drillis & Contini): hip (greater trochanter) at 0.530 H, knee 0.285 H, ankle
    /// 0.039 H, glenohumeral joint 0.818 H.
    pub const THIGH_LENGTH: f64 = 0.530 - 0.285;
    pub const SHANK_LENGTH: f64 = 0.285 - 0.039;
    pub const HAT_LENGTH: f64 = 0.818 - 0.530;
    /// Hip joint centres are placed ±0.05 H from the midline (our choice; planar models
    /// are insensitive to it).
    pub const HIP_HALF_WIDTH: f64 = 0.05;
}

/// Peasgood et al.'s LifeMod model, Table A.1 (left column). Body 64.74 kg, 1.696 m.
pub mod lifemod {
    pub const BODY_MASS: f64 = 64.740;
    pub const BODY_HEIGHT: f64 = 1.696;
    pub const HAT_MASS: f64 = 37.810;
    pub const HAT_J: f64 = 2.190;
    /// HAT COM above the hip (dHr) and HAT length HL (trochanter to glenohumeral).
    pub const HAT_COM: f64 = 0.279;
    pub const HAT_LENGTH: f64 = 0.347;
    pub const THIGH_MASS: f64 = 7.876;
    pub const THIGH_J: f64 = 0.149;
    pub const THIGH_COM: f64 = 0.205;
    pub const THIGH_LENGTH: f64 = 0.440;
    pub const SHANK_MASS: f64 = 3.537;
    pub const SHANK_J: f64 = 0.040;
    pub const SHANK_COM: f64 = 0.166;
    pub const SHANK_LENGTH: f64 = 0.376;
    pub const FOOT_MASS: f64 = 2.052;
    pub const FOOT_J: f64 = 0.010;
    pub const FOOT_LENGTH: f64 = 0.220;
    /// The thesis gives no foot geometry for this model (Table A.1 caption). We use the
    /// foot the thesis estimates for the LASLIP (Ch. 5.4: AnkleY = 6.8 cm, HeelX = 6.8 cm,
    /// ToeX = 13.7 cm, for a 1.80 m man) scaled to 1.696 m.
    pub const ANKLE_Y_180: f64 = 0.068;
    pub const HEEL_X_180: f64 = 0.068;
    pub const TOE_X_180: f64 = 0.137;
}

/// The two-segment foot of Table B.1 (cm in the thesis, metres here), coordinates
/// (x forward, z up) relative to the tarsal (midfoot) joint, foot relaxed. It is used
/// unchanged for a 1.80 m person and scaled by H / 1.80 otherwise.
pub mod foot_b1 {
    pub const REFERENCE_HEIGHT: f64 = 1.80;
    /// Ankle location w.r.t. the tarsal joint, r_A = (−5.08, 3.59) cm.
    pub const ANKLE: [f64; 2] = [-0.0508, 0.0359];
    /// Heel location, r_H = (−5.74, 0) cm.
    pub const HEEL: [f64; 2] = [-0.0574, 0.0];
    /// Distal metatarsal head, r_F = (9.28, −1.18) cm.
    pub const FOREFOOT: [f64; 2] = [0.0928, -0.0118];
    /// k_T = 343 N m/rad and d_T = 1.03 N m s/rad of the tarsal joint.
    pub const MIDFOOT_STIFFNESS: f64 = 343.0;
    pub const MIDFOOT_DAMPING: f64 = 1.03;
    /// Foot length used for the half-foot inertias, J = ½ FM (0.475 FL)² (Winter; with
    /// FM = 1.0 kg this gives Table B.1's 5.5e-3 kg m² within 1 %).
    pub const FOOT_LENGTH: f64 = 0.220;
}

/// de Leva (1996), adjusted Zatsiorsky–Seluyanov parameters, male. Lengths in metres for
/// the reference stature 1.741 m; CM from the proximal (for trunk parts: superior) end.
pub mod de_leva {
    use super::SegmentRow;
    pub const REFERENCE_STATURE: f64 = 1.741;
    pub const HEAD: SegmentRow =
        SegmentRow { mass_fraction: 0.0694, com_fraction: 0.5002, r_sagittal: 0.303, r_transverse: 0.315, r_longitudinal: 0.261 };
    pub const TRUNK: SegmentRow =
        SegmentRow { mass_fraction: 0.4346, com_fraction: 0.5138, r_sagittal: 0.328, r_transverse: 0.306, r_longitudinal: 0.169 };
    pub const UPPER_TRUNK: SegmentRow =
        SegmentRow { mass_fraction: 0.1596, com_fraction: 0.5066, r_sagittal: 0.505, r_transverse: 0.320, r_longitudinal: 0.465 };
    pub const MIDDLE_TRUNK: SegmentRow =
        SegmentRow { mass_fraction: 0.1633, com_fraction: 0.4502, r_sagittal: 0.482, r_transverse: 0.383, r_longitudinal: 0.468 };
    pub const LOWER_TRUNK: SegmentRow =
        SegmentRow { mass_fraction: 0.1117, com_fraction: 0.6115, r_sagittal: 0.615, r_transverse: 0.551, r_longitudinal: 0.587 };
    pub const UPPER_ARM: SegmentRow =
        SegmentRow { mass_fraction: 0.0271, com_fraction: 0.5772, r_sagittal: 0.285, r_transverse: 0.269, r_longitudinal: 0.158 };
    pub const FOREARM: SegmentRow =
        SegmentRow { mass_fraction: 0.0162, com_fraction: 0.4574, r_sagittal: 0.276, r_transverse: 0.265, r_longitudinal: 0.121 };
    pub const HAND: SegmentRow =
        SegmentRow { mass_fraction: 0.0061, com_fraction: 0.7900, r_sagittal: 0.628, r_transverse: 0.513, r_longitudinal: 0.401 };
    pub const THIGH: SegmentRow =
        SegmentRow { mass_fraction: 0.1416, com_fraction: 0.4095, r_sagittal: 0.329, r_transverse: 0.329, r_longitudinal: 0.149 };
    pub const SHANK: SegmentRow =
        SegmentRow { mass_fraction: 0.0433, com_fraction: 0.4395, r_sagittal: 0.251, r_transverse: 0.246, r_longitudinal: 0.102 };
    pub const FOOT: SegmentRow =
        SegmentRow { mass_fraction: 0.0137, com_fraction: 0.4415, r_sagittal: 0.257, r_transverse: 0.245, r_longitudinal: 0.124 };
    /// Segment lengths (m) at the reference stature: head VERT–CERV, trunk CERV–MIDH and
    /// its parts (UPT CERV–XYPH, MPT XYPH–OMPH, LPT OMPH–MIDH), arm SJC–EJC–WJC–MET3,
    /// thigh HJC–KJC, shank KJC–LMAL, foot HEEL–TTIP.
    pub const HEAD_LENGTH: f64 = 0.2429;
    pub const UPPER_TRUNK_LENGTH: f64 = 0.2421;
    pub const MIDDLE_TRUNK_LENGTH: f64 = 0.2155;
    pub const LOWER_TRUNK_LENGTH: f64 = 0.1457;
    pub const UPPER_ARM_LENGTH: f64 = 0.2817;
    pub const FOREARM_LENGTH: f64 = 0.2689;
    pub const HAND_LENGTH: f64 = 0.0862;
    pub const THIGH_LENGTH: f64 = 0.4222;
    pub const SHANK_LENGTH: f64 = 0.4340;
    pub const FOOT_LENGTH: f64 = 0.2581;
    /// Our placement choices (not from de Leva): hip joint centres ±0.05 H, shoulder joint
    /// centres ±0.10 H from the midline, 0.2 UPT below CERV.
    pub const HIP_HALF_WIDTH: f64 = 0.05;
    pub const SHOULDER_HALF_WIDTH: f64 = 0.10;
}

/// Peak joint torques used as URDF `effort` limits, N m per kg of body mass. Rounded
/// from maximum voluntary isometric torques of young adult men (e.g. Anderson, Madigan &
/// Nussbaum 2007, J. Biomech. 40:3105: hip extension ≈ 3, knee extension ≈ 3,
/// plantarflexion ≈ 2.5 N m/kg); about twice the peak moments of walking (Winter: ≈ 1–1.6
/// N m/kg), so controllers are not starved. The midfoot is passive (effort 0).
pub mod strength {
    pub const HIP_PITCH: f64 = 3.0;
    pub const HIP_ROLL: f64 = 2.0;
    pub const HIP_YAW: f64 = 1.0;
    pub const KNEE: f64 = 3.0;
    pub const ANKLE_PITCH: f64 = 2.5;
    pub const ANKLE_ROLL: f64 = 1.0;
    pub const LUMBAR_PITCH: f64 = 3.0;
    pub const LUMBAR_ROLL: f64 = 2.0;
    pub const LUMBAR_YAW: f64 = 1.0;
    /// Shoulder flexion–extension: about 1 N m/kg (e.g. 60–90 N m in young men); walking's
    /// arm swing asks a tenth of it.
    pub const SHOULDER_PITCH: f64 = 1.0;
    /// Joint speed limit (rad/s), informational.
    pub const VELOCITY: f64 = 20.0;
}

/// Mass and principal moments (about the COM; x, y, z) of a segment of length `len`
/// for a body of mass `body_mass`, from a table row.
pub fn segment_inertia(row: &SegmentRow, body_mass: f64, len: f64) -> (f64, [f64; 3]) {
    let m = row.mass_fraction * body_mass;
    let i = |r: f64| m * (r * len) * (r * len);
    (m, [i(row.r_sagittal), i(row.r_transverse), i(row.r_longitudinal)])
}
