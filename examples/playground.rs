//! A window with humanoids that stand on their foot pads and catch pushes by stepping
//! (thesis Sec. 7.4), drawn from their URDF geometry, with gizmos for pads (green to red
//! by compression), ground reaction forces, COM, 3DFPE, capture point and support polygon.
//!
//! ```text
//! cargo run --release --features render --example playground
//! cargo run --release --features render --example playground -- --humanoids 8
//! cargo run --release --features render --example playground -- --frames 120 --screenshot shot.png --poses shot.json
//! cargo run --release --features render --example playground -- --humanoids 8 --seconds 20
//! ```
//!
//! Keys: `1`–`9` select a humanoid (the camera follows it); arrows push it (20 N s:
//! `↑` toward the camera, `↓` away, `←`/`→` sideways); a left click on a humanoid selects it
//! and pushes it away from the camera; `G` toggles the gizmos; `Esc` quits. Pushes and each
//! humanoid's phase changes ("swing left", "standing", …) are logged.
//!
//! `--frames N` runs N frames at 1/60 s of game time each and quits, printing a JSON
//! report (frames, wall and simulated seconds, real-time factor, engine time dropped);
//! `--screenshot F.png` saves frame N, and `--poses F.json` writes where each humanoid's
//! shapes are at that frame, in the world and on the screen (tests/playground.rs checks the
//! picture against it). Without `--frames`, the game's clock is the wall clock; `--seconds S`
//! then measures for S seconds (after 60 warm-up frames) and prints the frame rate and the
//! real-time factor (engine time over wall-clock time; the plugin drops what it cannot
//! catch up on, reported as `engine_time_dropped_s`).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::time::TimeUpdateStrategy;
use bevy::window::{PresentMode, PrimaryWindow, WindowResolution};
use gaitlab::plugin::render::{CharacterLook, GaitRenderPlugin, ShowTelemetry};
use gaitlab::plugin::{Character, CharacterError, CharacterLink, CharacterTelemetry, Controller, GaitClock, GaitPlugin, Push, vec_to_bevy};

const PUSH_NS: f32 = 20.0;
const SPACING_M: f32 = 1.2;
const WIDTH: u32 = 960;
const HEIGHT: u32 = 540;
/// Frames allowed for a screenshot to reach the disk after it is taken.
const SAVE_FRAMES: u32 = 600;

const COLOURS: [[f32; 3]; 4] = [[0.85, 0.15, 0.15], [0.15, 0.65, 0.2], [0.2, 0.35, 0.9], [0.95, 0.65, 0.05]];

#[derive(Resource, Clone, Debug, Default)]
struct Args {
    humanoids: usize,
    frames: Option<u32>,
    seconds: Option<f64>,
    screenshot: Option<PathBuf>,
    poses: Option<PathBuf>,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args { humanoids: 4, ..Args::default() };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--humanoids" => {
                let v = value()?;
                args.humanoids = v.parse().map_err(|_| format!("--humanoids: '{v}' is not a count"))?;
                if !(1..=64).contains(&args.humanoids) {
                    return Err(format!("--humanoids: {} is not within 1–64", args.humanoids));
                }
            }
            "--frames" => {
                let v = value()?;
                args.frames = Some(v.parse().map_err(|_| format!("--frames: '{v}' is not a count"))?);
            }
            "--seconds" => {
                let v = value()?;
                let s: f64 = v.parse().map_err(|_| format!("--seconds: '{v}' is not a number"))?;
                if !(s > 0.0 && s <= 3600.0) {
                    return Err(format!("--seconds: {s} is not within (0, 3600]"));
                }
                args.seconds = Some(s);
            }
            "--screenshot" => args.screenshot = Some(value()?.into()),
            "--poses" => args.poses = Some(value()?.into()),
            other => return Err(format!("unknown argument '{other}' (see the example's docs)")),
        }
    }
    if args.frames.is_some() && args.seconds.is_some() {
        return Err("--frames (game time per frame) and --seconds (wall-clock time) exclude each other".into());
    }
    if args.frames.is_none() && (args.screenshot.is_some() || args.poses.is_some()) {
        return Err("--screenshot and --poses need --frames N (the frame they are taken at)".into());
    }
    Ok(args)
}

#[derive(Resource)]
struct Humanoids(Vec<Entity>);

#[derive(Resource, Default)]
struct Selected(usize);

#[derive(Resource)]
struct Run {
    started: Instant,
    frames: u32,
    /// Wall-clock and engine time after the warm-up frames (`--seconds`).
    warm: Option<(Instant, f64)>,
    /// The frame the screenshot was asked for.
    shot_at: Option<u32>,
}

fn main() -> AppExit {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("playground: {e}");
            return AppExit::from_code(2);
        }
    };
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: "gaitlab playground".into(),
            resolution: WindowResolution::new(WIDTH, HEIGHT),
            // A scripted run renders as fast as it can.
            present_mode: if args.frames.is_some() { PresentMode::AutoNoVsync } else { PresentMode::AutoVsync },
            ..default()
        }),
        ..default()
    }))
    .add_plugins((GaitPlugin::default(), GaitRenderPlugin))
    .insert_resource(ClearColor(Color::srgb(0.80, 0.83, 0.86)))
    .insert_resource(GlobalAmbientLight { brightness: 350.0, ..default() })
    .insert_resource(Selected(args.humanoids.min(2).saturating_sub(1)))
    .insert_resource(Run { started: Instant::now(), frames: 0, warm: None, shot_at: None })
    .add_systems(Startup, setup)
    .add_systems(Update, (select_and_push, click_to_push, toggle_gizmos, quit_on_escape, report_phases, report_failures))
    .add_systems(PostUpdate, (follow_camera, scripted_run).chain().after(bevy::transform::TransformSystems::Propagate));
    if args.frames.is_some() {
        // Every frame is 1/60 s of game time, however long it takes to render.
        app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / 60.0)));
    }
    app.insert_resource(args);
    app.run()
}

/// Where humanoid `i` of `n` stands: in a row across the engine's y axis.
fn engine_position(i: usize, n: usize) -> Vec3 {
    let y = (i as f32 - (n as f32 - 1.0) / 2.0) * SPACING_M;
    Vec3::new(0.0, -y, 0.0)
}

fn setup(mut commands: Commands, args: Res<Args>, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<StandardMaterial>>) {
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(40.0, 40.0))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.42, 0.44, 0.42),
            perceptual_roughness: 0.95,
            ..default()
        })),
    ));
    commands.spawn((
        DirectionalLight { illuminance: 9000.0, shadow_maps_enabled: true, ..default() },
        Transform::from_xyz(6.0, 10.0, 4.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    // Tonemapping off: colours on screen are the materials' colours under the light.
    commands.spawn((
        Camera3d::default(),
        Tonemapping::None,
        Transform::from_xyz(6.0, 1.3, 0.0).looking_at(Vec3::new(0.0, 0.9, 0.0), Vec3::Y),
    ));
    let mut humanoids = Vec::new();
    for i in 0..args.humanoids {
        let character = match Character::humanoid3d(Controller::PushRecovery { steps_per_push: 3 }) {
            Ok(c) => c,
            Err(e) => {
                error!("humanoid3d does not load: {e}");
                return;
            }
        };
        let [r, g, b] = COLOURS[i % COLOURS.len()];
        let p = engine_position(i, args.humanoids);
        let at = Transform::from_translation(vec_to_bevy(&nalgebra::Vector3::new(p.x as f64, p.y as f64, p.z as f64)));
        humanoids.push(commands.spawn((character, at, CharacterLook { colour: Color::srgb(r, g, b) })).id());
    }
    commands.insert_resource(Humanoids(humanoids));
}

fn push(pushes: &mut MessageWriter<Push>, character: Entity, engine_direction: Vec3) {
    let d = nalgebra::Vector3::new(engine_direction.x as f64, engine_direction.y as f64, 0.0);
    info!("{PUSH_NS} N s on {character} toward engine ({:+.2}, {:+.2})", d.x, d.y);
    pushes.write(Push { character, impulse: vec_to_bevy(&d) * PUSH_NS });
}

fn select_and_push(
    keys: Res<ButtonInput<KeyCode>>,
    humanoids: Option<Res<Humanoids>>,
    mut selected: ResMut<Selected>,
    mut pushes: MessageWriter<Push>,
) {
    let Some(humanoids) = humanoids else { return };
    let digits = [
        KeyCode::Digit1,
        KeyCode::Digit2,
        KeyCode::Digit3,
        KeyCode::Digit4,
        KeyCode::Digit5,
        KeyCode::Digit6,
        KeyCode::Digit7,
        KeyCode::Digit8,
        KeyCode::Digit9,
    ];
    for (i, k) in digits.iter().enumerate() {
        if keys.just_pressed(*k) && i < humanoids.0.len() {
            selected.0 = i;
        }
    }
    let Some(&who) = humanoids.0.get(selected.0) else { return };
    for (key, direction) in
        [(KeyCode::ArrowUp, Vec3::X), (KeyCode::ArrowDown, -Vec3::X), (KeyCode::ArrowLeft, -Vec3::Y), (KeyCode::ArrowRight, Vec3::Y)]
    {
        if keys.just_pressed(key) {
            push(&mut pushes, who, direction);
        }
    }
}

/// A left click on a humanoid selects it and pushes it away from the camera.
fn click_to_push(
    mouse: Res<ButtonInput<MouseButton>>,
    humanoids: Option<Res<Humanoids>>,
    mut selected: ResMut<Selected>,
    telemetry: Query<&CharacterTelemetry>,
    window: Query<&Window, With<PrimaryWindow>>,
    camera: Query<(&Camera, &GlobalTransform)>,
    mut pushes: MessageWriter<Push>,
) {
    let Some(humanoids) = humanoids else { return };
    if !mouse.just_pressed(MouseButton::Left) {
        return;
    }
    let (Ok(window), Ok((camera, eye))) = (window.single(), camera.single()) else { return };
    let Some(ray) = window.cursor_position().and_then(|c| camera.viewport_to_world(eye, c).ok()) else { return };
    // The humanoid whose COM is nearest the click's ray, within half a metre.
    let nearest = humanoids
        .0
        .iter()
        .enumerate()
        .filter_map(|(i, e)| {
            let com = telemetry.get(*e).ok()?.com;
            let along = (com - ray.origin).dot(*ray.direction);
            Some((i, (com - (ray.origin + *ray.direction * along)).length()))
        })
        .filter(|(_, d)| *d < 0.5)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((i, _)) = nearest {
        selected.0 = i;
        // Away from the camera, horizontally (Bevy x, z are engine x, −y).
        let away = Vec3::new(ray.direction.x, 0.0, ray.direction.z).normalize_or_zero();
        push(&mut pushes, humanoids.0[i], Vec3::new(away.x, -away.z, 0.0));
    }
}

fn toggle_gizmos(keys: Res<ButtonInput<KeyCode>>, mut show: ResMut<ShowTelemetry>) {
    if keys.just_pressed(KeyCode::KeyG) {
        show.0 = !show.0;
    }
}

fn quit_on_escape(keys: Res<ButtonInput<KeyCode>>, mut exit: MessageWriter<AppExit>) {
    if keys.just_pressed(KeyCode::Escape) {
        exit.write(AppExit::Success);
    }
}

/// What each humanoid's controller is doing, when it changes ("standing", "swing left", …).
fn report_phases(
    humanoids: Query<(Entity, &CharacterTelemetry), Changed<CharacterTelemetry>>,
    mut last: Local<std::collections::HashMap<Entity, String>>,
) {
    for (e, t) in &humanoids {
        if !t.phase.is_empty() && last.get(&e) != Some(&t.phase) {
            info!("{e} {} at t = {:.2} s", t.phase, t.time);
            last.insert(e, t.phase.clone());
        }
    }
}

fn report_failures(failed: Query<(Entity, &CharacterError), Added<CharacterError>>) {
    for (e, why) in &failed {
        warn!("humanoid {e} stopped: {}", why.message);
    }
}

/// The camera stays in front of the selected humanoid, looking at its COM.
fn follow_camera(
    humanoids: Option<Res<Humanoids>>,
    selected: Res<Selected>,
    telemetry: Query<(&CharacterTelemetry, &GlobalTransform)>,
    mut camera: Query<&mut Transform, With<Camera3d>>,
) {
    let Some(humanoids) = humanoids else { return };
    let Some(Ok((t, at))) = humanoids.0.get(selected.0).map(|e| telemetry.get(*e)) else { return };
    // Before the first engine step the telemetry is empty: the spawn place, at hip height.
    let target = if t.time > 0.0 { t.com } else { at.translation() + Vec3::Y * 0.9 };
    let Ok(mut eye) = camera.single_mut() else { return };
    *eye = Transform::from_translation(Vec3::new(target.x + 6.0, 1.3, target.z)).looking_at(Vec3::new(target.x, 0.9, target.z), Vec3::Y);
}

#[derive(serde::Serialize)]
struct ShapeOnScreen {
    link: String,
    /// The shape's centre, Bevy axes (m).
    world: [f32; 3],
    /// Where the camera projects it (pixels from the top left).
    pixel: [f32; 2],
}

#[derive(serde::Serialize)]
struct HumanoidOnScreen {
    colour: [f32; 3],
    shapes: Vec<ShapeOnScreen>,
}

#[derive(serde::Serialize)]
struct Poses {
    width: u32,
    height: u32,
    frame: u32,
    sim_time_s: f64,
    humanoids: Vec<HumanoidOnScreen>,
}

/// Frames before `--seconds` starts measuring (window, shaders, the first pipelines).
const WARM_UP_FRAMES: u32 = 60;

/// `--seconds`: real-time factor and frame rate over `seconds` of wall-clock time after the
/// warm-up, then quit.
fn measure(run: &mut Run, seconds: f64, sim_time: f64, args: &Args, clock: &GaitClock, exit: &mut MessageWriter<AppExit>) {
    if run.frames == WARM_UP_FRAMES {
        run.warm = Some((Instant::now(), sim_time));
    }
    let Some((since, sim_then)) = run.warm else { return };
    let wall = since.elapsed().as_secs_f64();
    if wall < seconds {
        return;
    }
    let report = serde_json::json!({
        "humanoids": args.humanoids,
        "wall_s": wall,
        "sim_time_s": sim_time - sim_then,
        "frames_per_second": (run.frames - WARM_UP_FRAMES) as f64 / wall,
        "realtime_factor": (sim_time - sim_then) / wall,
        "engine_time_dropped_s": clock.dropped.as_secs_f64(),
    });
    println!("{report}");
    exit.write(AppExit::Success);
}

/// `--frames`: the screenshot and poses at the last frame, a report, then quit.
#[allow(clippy::too_many_arguments)]
fn scripted_run(
    mut commands: Commands,
    args: Res<Args>,
    mut run: ResMut<Run>,
    clock: Res<GaitClock>,
    humanoids: Option<Res<Humanoids>>,
    telemetry: Query<&CharacterTelemetry>,
    links: Query<(&CharacterLink, &Children)>,
    shapes: Query<&GlobalTransform, With<Mesh3d>>,
    camera: Query<(&Camera, &GlobalTransform), With<Camera3d>>,
    mut exit: MessageWriter<AppExit>,
) {
    run.frames += 1;
    let sim_time = humanoids.as_ref().and_then(|h| h.0.first()).and_then(|e| telemetry.get(*e).ok()).map_or(0.0, |t| t.time);
    if let Some(seconds) = args.seconds {
        measure(&mut run, seconds, sim_time, &args, &clock, &mut exit);
        return;
    }
    let Some(frames) = args.frames else { return };
    if run.frames == frames {
        run.shot_at = Some(run.frames);
        if let Some(path) = &args.screenshot {
            commands.spawn(Screenshot::primary_window()).observe(save_to_disk(path.clone()));
        }
        if let (Some(path), Some(humanoids), Ok((cam, eye))) = (&args.poses, &humanoids, camera.single()) {
            let on_screen = |p: Vec3| cam.world_to_viewport(eye, p).map(|v| [v.x, v.y]).unwrap_or([f32::NAN, f32::NAN]);
            let mut out = Poses { width: WIDTH, height: HEIGHT, frame: run.frames, sim_time_s: sim_time, humanoids: Vec::new() };
            for (i, &h) in humanoids.0.iter().enumerate() {
                let mut shapes_here = Vec::new();
                for (link, children) in links.iter().filter(|(l, _)| l.character == h) {
                    for g in children.iter().filter_map(|c| shapes.get(c).ok()) {
                        let p = g.translation();
                        shapes_here.push(ShapeOnScreen { link: link.name.clone(), world: p.to_array(), pixel: on_screen(p) });
                    }
                }
                out.humanoids.push(HumanoidOnScreen { colour: COLOURS[i % COLOURS.len()], shapes: shapes_here });
            }
            let written = serde_json::to_string_pretty(&out)
                .map_err(|e| e.to_string())
                .and_then(|j| std::fs::write(path, j).map_err(|e| e.to_string()));
            if let Err(e) = written {
                error!("cannot write {}: {e}", path.display());
                exit.write(AppExit::error());
            }
        }
    }
    let Some(shot_at) = run.shot_at else { return };
    let saved = args.screenshot.as_ref().is_none_or(|p| p.exists());
    if saved || run.frames > shot_at + SAVE_FRAMES {
        let wall = run.started.elapsed().as_secs_f64();
        let report = serde_json::json!({
            "frames": run.frames,
            "humanoids": args.humanoids,
            "wall_s": wall,
            "sim_time_s": sim_time,
            "frames_per_second": run.frames as f64 / wall,
            "realtime_factor": sim_time / wall,
            "engine_time_dropped_s": clock.dropped.as_secs_f64(),
            "screenshot_saved": saved,
        });
        println!("{report}");
        exit.write(if saved { AppExit::Success } else { AppExit::error() });
    }
}
