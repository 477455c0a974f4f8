//! humanoid3d (and humanoid3d-arms): de Leva's male segments on a floating pelvis, a
//! 3-dof lumbar, 3-dof hips, knees, 2-dof ankles and Table B.1 feet with a midfoot.

use super::super::anthropometry::{de_leva, foot_b1, segment_inertia, strength};
use super::super::pads::PadParams;
use super::writer::{Inertial, JointSpec, NEG_Y, POS_X, POS_Z, Urdf, merge, pad_xml, rod_visual};
use super::{ANKLE_LIMIT, HIP_LIMIT, KNEE_LIMIT, foot_geometry, midfoot_joint, sides};

pub(super) fn humanoid3d(h: f64, m: f64, swinging_arms: bool) -> String {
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
    let seg = |row: &super::super::anthropometry::SegmentRow, len: f64, up: bool| {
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
        midfoot_joint(&mut u, &n("midfoot"), &n("hindfoot"), &n("forefoot"), f.tarsal);
    }
    u.finish()
}
