//! The planar models: peasgood7 (Fig. 3.1, Table A.1 LifeMod, Table A.2 contact points,
//! or Table B.1 feet) and sagittal11 (Fig. 5.7, Winter's segments, Table B.1 feet), each on
//! the planar floating base `world → base_x → base_z → hat`.

use super::super::anthropometry::{foot_b1, lifemod, segment_inertia, strength, winter};
use super::super::pads::PadParams;
use super::writer::{Inertial, JointSpec, NEG_Y, POS_X, POS_Z, Urdf, pad_xml, rod_visual};
use super::{ANKLE_LIMIT, HIP_LIMIT, KNEE_LIMIT, foot_geometry, midfoot_joint, pitch_joint, sides};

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

/// peasgood7, on its two-point feet or (`two_segment_feet`) on Table B.1's feet.
pub(super) fn peasgood7(h: f64, m: f64, two_segment_feet: bool) -> String {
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
            midfoot_joint(&mut u, &format!("midfoot_{side}"), &ankle_child, &fore, b1.tarsal);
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
        pitch_joint(&mut u, &format!("hip_{side}"), "hat", &thigh, [0.0, hip_y, 0.0], HIP_LIMIT, strength::HIP_PITCH * m, 0.0, 0.0);
        pitch_joint(&mut u, &format!("knee_{side}"), &thigh, &shank, [0.0, 0.0, -tl], KNEE_LIMIT, strength::KNEE * m, 0.0, 0.0);
        pitch_joint(
            &mut u,
            &format!("ankle_{side}"),
            &shank,
            &ankle_child,
            [0.0, 0.0, -sl],
            ANKLE_LIMIT,
            strength::ANKLE_PITCH * m,
            0.0,
            0.0,
        );
    }
    u.finish()
}

pub(super) fn sagittal11(h: f64, m: f64) -> String {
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
        pitch_joint(&mut u, &format!("hip_{side}"), "hat", &thigh, [0.0, hip_y, 0.0], HIP_LIMIT, strength::HIP_PITCH * m, 0.0, 0.0);
        pitch_joint(&mut u, &format!("knee_{side}"), &thigh, &shank, [0.0, 0.0, -tl], KNEE_LIMIT, strength::KNEE * m, 0.0, 0.0);
        pitch_joint(&mut u, &format!("ankle_{side}"), &shank, &hind, [0.0, 0.0, -sl], ANKLE_LIMIT, strength::ANKLE_PITCH * m, 0.0, 0.0);
        midfoot_joint(&mut u, &format!("midfoot_{side}"), &hind, &fore, f.tarsal);
    }
    u.finish()
}
