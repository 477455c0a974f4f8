//! The default blueprint of each command's recording: a large view of the body (or of
//! the plot the run is about) beside the grouped series that matter for that command,
//! so a recording opens readable. Series not named here stay in the recording, reachable
//! from the viewer's entity tree, but off the default screen (constant flags, per-pad
//! internals).

use rerun::blueprint::{Blueprint, ContainerLike, Horizontal, Spatial2DView, Spatial3DView, TextLogView, TimeSeriesView, Vertical};
use rerun::external::re_log_types::LogMsg;
use rerun::log::{Chunk, RowId};
use rerun::{RecordingStream, RecordingStreamBuilder, TimePoint, Timeline};

/// The main view of a layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Main {
    /// A 3D view of this subtree (the body in `/world`).
    Space(&'static str, &'static str),
    /// A 2D view of this subtree (a loop or a portrait).
    Plane(&'static str, &'static str),
}

/// What a command's recording opens on: the main view, then plots (a name and the entity
/// subtrees it shows, each `path` meaning `path/**` or the entity itself), and text logs.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub main: Main,
    /// Where a 3D main view's eye starts (engine axes) and the body it follows.
    pub eye: Option<Eye>,
    pub plots: Vec<(&'static str, Vec<&'static str>)>,
    pub logs: Vec<(&'static str, &'static str)>,
}

/// A 3D view's eye: its position and target (m, engine axes, z up), so that the whole body
/// opens in view (Rerun's own default frames the scene's bounding box, here the legs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    pub position: [f32; 3],
    pub look_target: [f32; 3],
}

/// Beside the sagittal walker's plane, looking across it at its first metres (x forward).
const WALK_EYE: Eye = Eye { position: [1.0, -4.8, 1.2], look_target: [1.0, 0.0, 0.8] };
/// In front of the standing humanoid and to its right, a little above its hips.
const STAND_EYE: Eye = Eye { position: [3.0, -2.6, 1.5], look_target: [0.0, 0.0, 0.85] };
/// Behind the 3D walker and to its right, looking along its first metres (x forward).
const WALK3D_EYE: Eye = Eye { position: [-2.5, -3.5, 2.0], look_target: [2.5, 0.0, 0.6] };

/// The layout of `app`'s recording (`"gaitlab walk"`, …); `None` for one that has none.
pub fn layout(app: &str) -> Option<Layout> {
    let body = Main::Space("body", "/world");
    let l = |main, plots, logs| Some(Layout { main, eye: None, plots, logs });
    let with_eye = |layout: Option<Layout>, eye| layout.map(|l| Layout { eye: Some(eye), ..l });
    match app.strip_prefix("gaitlab ").unwrap_or(app) {
        "walk" => with_eye(
            l(
                body,
                vec![
                    ("ground force per foot (N)", vec!["/walk/grf"]),
                    ("joint torques (N m)", vec!["/walk/torque"]),
                    ("HAT COM and its reference (m)", vec!["/walk/com", "/walk/com_ref"]),
                    ("tracking error (m, rad)", vec!["/walk/error"]),
                ],
                vec![],
            ),
            WALK_EYE,
        ),
        "walk3d" => with_eye(
            l(
                body,
                vec![
                    (
                        "speed along the heading: walked, commanded, the gait's (m/s)",
                        vec!["/walk/speed_mps", "/walk/commanded_speed_mps", "/walk/gait_speed_mps"],
                    ),
                    ("heading: walked and commanded (°)", vec!["/walk/heading_deg", "/walk/commanded_heading_deg"]),
                    ("vertical ground force per foot (N)", vec!["/walk/grf"]),
                    ("hip, knee and ankle torques, and swinging shoulders' (N m)", vec!["/walk/torque"]),
                ],
                vec![],
            ),
            WALK3D_EYE,
        ),
        command @ ("push" | "stand") => with_eye(
            l(
                body,
                vec![
                    ("capture point and 3DFPE outside the support (m)", vec!["/balance/capture_distance_m", "/balance/fpe_distance_m"]),
                    ("instability (Sec. 8.2) and COM speed (m/s)", vec!["/balance/instability", "/balance/com_speed_mps"]),
                    ("pad normal forces (N)", vec!["/pads/normal_force_n"]),
                ],
                // Standing takes no steps.
                if command == "push" { vec![("step decisions", "/balance/decisions")] } else { vec![] },
            ),
            STAND_EYE,
        ),
        "slip" => l(
            Main::Space("reduced model", "/slip"),
            vec![
                ("leg forces (N)", vec!["/slip/grf"]),
                ("COM tracking error (m)", vec!["/slip/com_error_m"]),
                ("joint torques (N m)", vec!["/slip/torque"]),
            ],
            vec![],
        ),
        "heel-drop" => l(
            Main::Plane("force (N / 100, up) against compression (mm, right), Fig. 4.3", "/heel/loop"),
            vec![("normal force (N)", vec!["/heel/normal_force_n"]), ("compression (mm)", vec!["/heel/compression_mm"])],
            vec![],
        ),
        "drop" => l(body, vec![("pad normal forces (N)", vec!["/pads/normal_force_n"]), ("pad depth (m)", vec!["/pads/depth_m"])], vec![]),
        "euler-pendulum" => l(Main::Plane("Euler pendulum phase portraits (Fig. 7.5)", "/euler"), vec![], vec![]),
        "inspect" => l(body, vec![], vec![]),
        _ => None,
    }
}

/// The blueprint of [`layout`]: the main view on the left, the plots stacked on the right.
pub fn blueprint(app: &str) -> Option<Blueprint> {
    let l = layout(app)?;
    let main: ContainerLike = match l.main {
        Main::Space(name, origin) => Spatial3DView::new(name).with_origin(origin).into(),
        Main::Plane(name, origin) => Spatial2DView::new(name).with_origin(origin).into(),
    };
    let subtree = |p: &str| [format!("+ {p}"), format!("+ {p}/**")];
    let mut side: Vec<ContainerLike> = l
        .plots
        .iter()
        .map(|(name, paths)| TimeSeriesView::new(*name).with_contents(paths.iter().flat_map(|p| subtree(p))).into())
        .collect();
    side.extend(l.logs.iter().map(|(name, path)| TextLogView::new(*name).with_contents(subtree(path)).into()));
    let root: ContainerLike =
        if side.is_empty() { main } else { Horizontal::new([main, Vertical::new(side).into()]).with_column_shares([0.55, 0.45]).into() };
    Some(Blueprint::new(root).with_auto_views(false).with_auto_layout(false))
}

/// Sends `app`'s blueprint to `stream` as the application's default, its 3D view's eye set
/// to the layout's [`Eye`]. Rerun's Rust blueprint API sets no eye (`EyeControls3D` is a
/// view property only its Python API writes), so the blueprint's messages are taken from
/// an in-memory stream and get one more chunk, at the view's property path.
pub fn send_blueprint(stream: &RecordingStream, app: &'static str) -> Result<(), super::RecordError> {
    send_blueprint_with(stream, app, None)
}

/// Half the angle (rad) a framed box spans from the eye: small enough that a walk's whole
/// path, and the body at its end, showed in the layouts' body view (narrower than tall)
/// when looked at in Rerun 0.36.3.
const HALF_VIEW: f32 = 0.35;

/// The eye that frames bodies which covered the box `low`–`high` (m, engine axes), for a
/// layout with an eye whose first view they left: from the side of the box's long
/// horizontal axis (the right of a walk along x), far enough that the whole box is within
/// the view, a little above it. `None` while the box still fits the layout's own eye, or
/// for a layout without one.
pub fn framing_eye(app: &str, low: [f64; 3], high: [f64; 3]) -> Option<Eye> {
    let eye = layout(app)?.eye?;
    let [dx, dy] = [(high[0] - low[0]) as f32, (high[1] - low[1]) as f32];
    if dx.hypot(dy) < 2.0 {
        return None;
    }
    let centre = [(low[0] + high[0]) as f32 / 2.0, (low[1] + high[1]) as f32 / 2.0, eye.look_target[2]];
    // Far enough that the box's long side fits the view, with a body's height about it.
    let distance = (dx.max(dy) / 2.0 + 1.5) / HALF_VIEW.tan();
    let side = if dx >= dy { [0.0, -1.0] } else { [1.0, 0.0] };
    Some(Eye {
        position: [centre[0] + side[0] * distance, centre[1] + side[1] * distance, centre[2] + 0.25 * distance],
        look_target: centre,
    })
}

/// [`send_blueprint`] with the eye given in place of the layout's.
pub fn send_blueprint_with(stream: &RecordingStream, app: &'static str, eye: Option<Eye>) -> Result<(), super::RecordError> {
    let (Some(mut layout), Some(blueprint)) = (layout(app), blueprint(app)) else { return Ok(()) };
    if eye.is_some() {
        layout.eye = eye;
    }
    let (memory, storage) = RecordingStreamBuilder::new(app).memory()?;
    blueprint.send(&memory, rerun::blueprint::BlueprintActivation { make_active: false, make_default: true })?;
    let failed = |e: &dyn std::fmt::Display| super::RecordError::Blueprint(e.to_string());
    memory.flush_blocking().map_err(|e| failed(&e))?;
    let mut messages = Vec::new();
    let mut activation = None;
    for m in storage.take() {
        match m {
            LogMsg::BlueprintActivationCommand(c) => activation = Some(c),
            m if m.store_id().kind() == rerun::StoreKind::Blueprint => messages.push(m),
            _ => {} // the memory stream's own recording
        }
    }
    let Some(activation) = activation else { return Ok(()) };
    if let (Some(eye), Some(view)) = (layout.eye, view_of_class(&messages, "3D")) {
        let controls = rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D::new()
            .with_position(eye.position)
            .with_look_target(eye.look_target)
            .with_eye_up([0.0, 0.0, 1.0]);
        let at = TimePoint::default().with(Timeline::new_sequence("blueprint"), 0);
        let chunk =
            Chunk::builder(format!("{view}/EyeControls3D")).with_archetype(RowId::new(), at, &controls).build().map_err(|e| failed(&e))?;
        messages.push(LogMsg::ArrowMsg(activation.blueprint_id.clone(), chunk.to_arrow_msg().map_err(|e| failed(&e))?));
    }
    stream.send_blueprint(messages, activation);
    Ok(())
}

/// The blueprint path of the (first) view of `class` ("3D", "2D", …) among a blueprint's messages.
fn view_of_class(messages: &[LogMsg], class: &str) -> Option<String> {
    let component = rerun::external::re_sdk_types::blueprint::archetypes::ViewBlueprint::descriptor_class_identifier().component;
    messages.iter().find_map(|m| {
        let LogMsg::ArrowMsg(_, arrow) = m else { return None };
        let chunk = Chunk::from_arrow_msg(arrow).ok()?;
        let found =
            chunk.iter_component::<rerun::blueprint::components::ViewClass>(component).any(|v| v.iter().any(|c| c.0.as_str() == class));
        found.then(|| chunk.entity_path().to_string())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_recording_command_has_a_layout() {
        for c in ["walk", "walk3d", "push", "stand", "slip", "heel-drop", "drop", "euler-pendulum", "inspect"] {
            assert!(super::blueprint(&format!("gaitlab {c}")).is_some(), "{c}");
        }
        assert!(super::blueprint("gaitlab nothing").is_none());
    }

    /// A walk 10 m along x (and 0.3 m across) is framed from its right, every corner of
    /// its box (and a body's height above it) within the eye's view cone.
    #[test]
    fn a_long_walk_is_framed_whole() {
        let (low, high) = ([0.0, -0.15, 0.9], [10.0, 0.15, 0.9]);
        let eye = super::framing_eye("gaitlab walk3d", low, high).expect("a walk out of the first view is framed");
        assert!(eye.position[1] < -3.0, "from the walk's right: {:?}", eye.position);
        let look: [f32; 3] = std::array::from_fn(|i| eye.look_target[i] - eye.position[i]);
        let norm = |v: [f32; 3]| v.iter().map(|x| x * x).sum::<f32>().sqrt();
        for corner in [[0.0, -0.15, 0.0], [10.0, 0.15, 0.0], [0.0, 0.15, 1.8], [10.0, -0.15, 1.8]] {
            let to: [f32; 3] = std::array::from_fn(|i| corner[i] - eye.position[i]);
            let cos = (0..3).map(|i| look[i] * to[i]).sum::<f32>() / (norm(look) * norm(to));
            assert!(cos.acos() < super::HALF_VIEW, "corner {corner:?} at {:.2} rad from the view's axis", cos.acos());
        }
        // Standing in place, or a layout without an eye: the layout's own view.
        assert!(super::framing_eye("gaitlab walk3d", [0.0, 0.0, 0.9], [0.3, 0.2, 0.9]).is_none());
        assert!(super::framing_eye("gaitlab slip", low, high).is_none());
    }
}
