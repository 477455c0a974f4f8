//! The default blueprint of each command's recording: a large view of the body (or of
//! the plot the run is about) beside the grouped series that matter for that command,
//! so a recording opens readable. Series not named here stay in the recording, reachable
//! from the viewer's entity tree, but off the default screen (constant flags, per-pad
//! internals).

use rerun::blueprint::{Blueprint, ContainerLike, Horizontal, Spatial2DView, Spatial3DView, TextLogView, TimeSeriesView, Vertical};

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
    pub plots: Vec<(&'static str, Vec<&'static str>)>,
    pub logs: Vec<(&'static str, &'static str)>,
}

/// The layout of `app`'s recording (`"gaitlab walk"`, …); `None` for one that has none.
pub fn layout(app: &str) -> Option<Layout> {
    let body = Main::Space("body", "/world");
    let l = |main, plots, logs| Some(Layout { main, plots, logs });
    match app.strip_prefix("gaitlab ").unwrap_or(app) {
        "walk" => l(
            body,
            vec![
                ("ground force per foot (N)", vec!["/walk/grf"]),
                ("joint torques (N m)", vec!["/walk/torque"]),
                ("HAT COM and its reference (m)", vec!["/walk/com", "/walk/com_ref"]),
                ("tracking error (m, rad)", vec!["/walk/error"]),
            ],
            vec![],
        ),
        command @ ("push" | "stand") => l(
            body,
            vec![
                ("capture point and 3DFPE outside the support (m)", vec!["/balance/capture_distance_m", "/balance/fpe_distance_m"]),
                ("instability (Sec. 8.2) and COM speed (m/s)", vec!["/balance/instability", "/balance/com_speed_mps"]),
                ("pad normal forces (N)", vec!["/pads/normal_force_n"]),
            ],
            // Standing takes no steps.
            if command == "push" { vec![("step decisions", "/balance/decisions")] } else { vec![] },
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

#[cfg(test)]
mod tests {
    #[test]
    fn every_recording_command_has_a_layout() {
        for c in ["walk", "push", "stand", "slip", "heel-drop", "drop", "euler-pendulum", "inspect"] {
            assert!(super::blueprint(&format!("gaitlab {c}")).is_some(), "{c}");
        }
        assert!(super::blueprint("gaitlab nothing").is_none());
    }
}
