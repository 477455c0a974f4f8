//! Rerun recording: the one place that turns simulation data into Rerun
//! archetypes. Everything is logged on the `sim_time` timeline (seconds of
//! simulated time); wall-clock log time is off so files are deterministic.
//!
//! Entity layout:
//! - `world/bodies/<body>`: a `Transform3D` per body, its collision shapes below it and
//!   its URDF visual geometry under `visual/` ([`visuals`]);
//! - `world/pads/<pad>`: the pad sphere, coloured from green (unloaded) to red
//!   (compressed to half its radius); `world/grf/<pad>`: the pad's ground
//!   reaction force as an arrow at its centre of pressure (1 mm per N);
//! - `pads/<quantity>/<pad>`: time series of every telemetry quantity, grouped by
//!   quantity so that a plot of one quantity takes a subtree;
//! - `slip/...`: reduced-model gaits ([`reduced`]); `euler/...`: phase portraits ([`portrait`]).
//!
//! `world` carries the engine's axes (`ViewCoordinates`, z up); each command's recording
//! opens on its own default layout ([`layout`]). Scalars are buffered and sent in
//! columns; bodies are logged at a display rate by the callers.

pub mod layout;
pub mod portrait;
pub mod reduced;
pub mod stepping;
pub mod visuals;
pub mod walk;

use std::path::Path;

use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::sim::{DrawShape, Snapshot};

pub const TIMELINE: &str = "sim_time";
/// A viewer's address when `--connect` names none (the Rerun viewer's default).
pub const DEFAULT_VIEWER: &str = "rerun+http://127.0.0.1:9876/proxy";
/// Metres of arrow per newton of ground reaction force.
pub const GRF_SCALE: f32 = 1.0e-3;

/// Where a recording goes.
#[derive(Clone, Debug, PartialEq)]
pub enum Sink {
    File(std::path::PathBuf),
    /// A running viewer's gRPC proxy, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    Viewer(Option<String>),
}

#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("rerun: {0}")]
    Rerun(#[from] rerun::RecordingStreamError),
    #[error("rerun: {0}")]
    Serialize(#[from] rerun::SerializationError),
    #[error("no Rerun viewer at {url}: {reason} (start one with `rerun`, or record to a file with --rrd)")]
    NoViewer { url: String, reason: String },
    #[error("rerun: the recording's blueprint could not be built: {0}")]
    Blueprint(String),
    #[error("rerun: the recording was not delivered within {seconds} s: {reason}")]
    Flush { seconds: u64, reason: String },
}

/// How long connecting to a viewer, and delivering the rest of a recording at the end, may take.
const VIEWER_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(5);

/// Whether anything listens at a viewer's `rerun+http://HOST:PORT/...` address. Rerun's own
/// client retries an absent viewer for ever; this answers within [`VIEWER_TIMEOUT`].
fn probe_viewer(url: &str) -> Result<(), RecordError> {
    use std::net::ToSocketAddrs;
    let no = |reason: String| RecordError::NoViewer { url: url.to_string(), reason };
    let rest = url.split_once("://").map_or(url, |(_, r)| r);
    let authority = rest.split('/').next().unwrap_or(rest);
    let addrs: Vec<_> = authority.to_socket_addrs().map_err(|e| no(format!("cannot resolve '{authority}': {e}")))?.collect();
    let mut last = String::from("no address");
    for addr in addrs {
        match std::net::TcpStream::connect_timeout(&addr, VIEWER_TIMEOUT) {
            Ok(_) => return Ok(()),
            Err(e) => last = format!("{addr}: {e}"),
        }
    }
    Err(no(last))
}

/// A recording stream with gaitlab's conventions.
#[derive(Clone)]
pub struct Recorder {
    pub stream: RecordingStream,
    /// Scalars are sent in columns (one chunk per series per [`SERIES_BATCH`] samples):
    /// a chunk per sample costs the run several times its simulation.
    series: std::sync::Arc<std::sync::Mutex<Series>>,
}

/// Samples a series holds before it is sent as one chunk.
const SERIES_BATCH: usize = 2000;

/// The current time, and each scalar series' samples not yet sent.
struct Series {
    stream: RecordingStream,
    time: f64,
    pending: std::collections::BTreeMap<String, (Vec<f64>, Vec<f64>)>,
    /// Bodies whose shapes are logged (once, static: they move with the body's transform).
    shaped: std::collections::BTreeSet<String>,
}

impl Series {
    fn send(&mut self, path: &str) -> Result<(), RecordError> {
        let Some((times, values)) = self.pending.get_mut(path) else { return Ok(()) };
        if times.is_empty() {
            return Ok(());
        }
        let time = rerun::TimeColumn::new_duration_secs(TIMELINE, std::mem::take(times));
        let columns = rerun::Scalars::new(std::mem::take(values)).columns_of_unit_batches()?;
        Ok(self.stream.send_columns(path, [time], columns)?)
    }

    fn send_all(&mut self) -> Result<(), RecordError> {
        let paths: Vec<String> = self.pending.keys().cloned().collect();
        paths.iter().try_for_each(|p| self.send(p))
    }
}

impl Drop for Series {
    fn drop(&mut self) {
        // A recorder dropped without `finish` still writes what it buffered.
        let _ = self.send_all();
    }
}

/// A sagittal-plane point `[x, y]` (y up) in the 3D z-up frame.
pub(crate) fn sagittal(p: [f64; 2]) -> [f32; 3] {
    [p[0] as f32, 0.0, p[1] as f32]
}

pub(crate) fn v3(p: &nalgebra::Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

/// A rotation as Rerun's quaternion.
pub(crate) fn quaternion(r: &nalgebra::UnitQuaternion<f64>) -> rerun::Quaternion {
    let q = r.quaternion();
    rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
}

/// A stick figure of `model` at `time` as `world/skeleton`: a line from each body's frame
/// origin to its parent's, and from a childless body's origin to its centre of mass.
/// `pose(i)` is body `i`'s world pose; bodies without one are left out.
pub(crate) fn log_skeleton_lines(
    rec: &Recorder,
    time: f64,
    model: &crate::model::Model,
    pose: impl Fn(usize) -> Option<nalgebra::Isometry3<f64>>,
) -> Result<(), RecordError> {
    visuals::log_visuals(rec, model)?;
    let origin = |x: &nalgebra::Isometry3<f64>| v3(&x.translation.vector.into());
    let (mut segments, mut colours) = (Vec::new(), Vec::new());
    for (i, b) in model.bodies.iter().enumerate() {
        let Some(me) = pose(i) else { continue };
        let colour = side_colour(&b.name);
        if let Some(parent) = b.parent.and_then(&pose) {
            segments.push(vec![origin(&parent), origin(&me)]);
            colours.push(colour);
        }
        if !model.bodies.iter().any(|c| c.parent == Some(i)) {
            segments.push(vec![origin(&me), v3(&(me * b.inertia.com))]);
            colours.push(colour);
        }
    }
    rec.set_time(time);
    Ok(rec.stream.log("world/skeleton", &rerun::LineStrips3D::new(segments).with_radii([0.012]).with_colors(colours))?)
}

/// Left limbs blue, right limbs orange, the rest grey: by the URDF's `_l`/`_r` naming.
pub(crate) fn side_colour(body: &str) -> rerun::Color {
    match crate::model::body_side(body) {
        crate::model::BodySide::Left => rerun::Color::from_rgb(50, 110, 230),
        crate::model::BodySide::Right => rerun::Color::from_rgb(240, 130, 30),
        crate::model::BodySide::Centre => rerun::Color::from_rgb(150, 150, 150),
    }
}

impl Recorder {
    pub fn new(app: &'static str, sink: &Sink) -> Result<Recorder, RecordError> {
        Recorder::framing(app, sink, None)
    }

    /// [`Recorder::new`] for a run whose bodies will cover the box `(low, high)` (m,
    /// engine axes; a walk's expected path): the layout's eye is moved to frame it when
    /// it would leave the first view ([`layout::framing_eye`]).
    pub fn framing(app: &'static str, sink: &Sink, path: Option<([f64; 3], [f64; 3])>) -> Result<Recorder, RecordError> {
        let builder = RecordingStreamBuilder::new(app);
        let stream = match sink {
            Sink::File(path) => builder.save(path)?,
            Sink::Viewer(url) => {
                let url = url.clone().unwrap_or_else(|| DEFAULT_VIEWER.to_string());
                probe_viewer(&url)?;
                builder.connect_grpc_opts(url)?
            }
        };
        layout::send_blueprint_with(&stream, app, path.and_then(|(low, high)| layout::framing_eye(app, low, high)))?;
        stream.set_log_time_enabled(false);
        // The engine's axes: z up, x forward, y left.
        stream.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        let series = Series { stream: stream.clone(), time: 0.0, pending: Default::default(), shaped: Default::default() };
        Ok(Recorder { stream, series: std::sync::Arc::new(std::sync::Mutex::new(series)) })
    }

    fn series(&self) -> std::sync::MutexGuard<'_, Series> {
        self.series.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Delivers what is still buffered, within `VIEWER_TIMEOUT` for a viewer that stopped
    /// answering, and closes the recording (a file gets its footer once the last clone drops).
    pub fn finish(self) -> Result<(), RecordError> {
        self.series().send_all()?;
        let result = self.stream.flush_with_timeout(VIEWER_TIMEOUT);
        if let Err(e) = result {
            // Whatever is left goes nowhere: dropping must not wait for the viewer.
            self.stream.set_sink(Box::new(rerun::sink::BufferedSink::new()));
            return Err(RecordError::Flush { seconds: VIEWER_TIMEOUT.as_secs(), reason: e.to_string() });
        }
        Ok(())
    }

    /// Closes the recording from any thread while other clones live (an interrupt): the
    /// buffered series sent, everything flushed, and the sink swapped for a buffer, which
    /// drops the file sink and so writes the file's footer. Later logs go nowhere.
    pub fn close_now(&self) -> Result<(), RecordError> {
        self.series().send_all()?;
        let flushed = self.stream.flush_with_timeout(VIEWER_TIMEOUT);
        self.stream.set_sink(Box::new(rerun::sink::BufferedSink::new()));
        flushed.map_err(|e| RecordError::Flush { seconds: VIEWER_TIMEOUT.as_secs(), reason: e.to_string() })
    }

    pub fn to_file(app: &'static str, path: &Path) -> Result<Recorder, RecordError> {
        Recorder::new(app, &Sink::File(path.to_path_buf()))
    }

    pub fn set_time(&self, seconds: f64) {
        self.stream.set_duration_secs(TIMELINE, seconds);
        self.series().time = seconds;
    }

    /// One scalar sample on the `sim_time` timeline at the time last set, buffered and
    /// sent with its series' next column.
    pub fn scalar(&self, path: &str, value: f64) -> Result<(), RecordError> {
        let mut series = self.series();
        let time = series.time;
        let full = {
            let (times, values) = series.pending.entry(path.to_string()).or_default();
            times.push(time);
            values.push(value);
            times.len() >= SERIES_BATCH
        };
        if full { series.send(path) } else { Ok(()) }
    }

    /// Bodies, pads, GRF arrows and pad telemetry of one snapshot.
    pub fn log_snapshot(&self, s: &Snapshot) -> Result<(), RecordError> {
        self.set_time(s.time);
        for body in &s.bodies {
            let path = format!("world/bodies/{}", body.name);
            self.stream.log(
                path.as_str(),
                &rerun::Transform3D::from_translation_rotation(v3(&body.pose.translation.vector.into()), quaternion(&body.pose.rotation)),
            )?;
            if !self.series().shaped.insert(path.clone()) {
                continue;
            }
            for (i, shape) in body.shapes.iter().enumerate() {
                let shape_path = format!("{path}/shape_{i}");
                match shape {
                    DrawShape::Sphere { center, radius } => self
                        .stream
                        .log_static(shape_path.as_str(), &rerun::Ellipsoids3D::from_centers_and_radii([v3(center)], [*radius as f32]))?,
                    DrawShape::Box { center, half_extents } => self.stream.log_static(
                        shape_path.as_str(),
                        &rerun::Boxes3D::from_centers_and_half_sizes(
                            [v3(center)],
                            [[half_extents[0] as f32, half_extents[1] as f32, half_extents[2] as f32]],
                        ),
                    )?,
                }
            }
        }
        for (i, f) in s.pad_forces.iter().enumerate() {
            let name = &s.pad_names[i];
            let radius = s.pad_radii[i];
            let compression = (f.depth / (0.5 * radius)).clamp(0.0, 1.0);
            let colour = rerun::Color::from_rgb((255.0 * compression) as u8, (255.0 * (1.0 - compression)) as u8, 40);
            self.stream.log(
                format!("world/pads/{name}"),
                &rerun::Ellipsoids3D::from_centers_and_radii([v3(&s.pad_centers[i])], [radius as f32]).with_colors([colour]),
            )?;
            let force = f.force();
            self.stream.log(
                format!("world/grf/{name}"),
                &rerun::Arrows3D::from_vectors([[force.x as f32 * GRF_SCALE, force.y as f32 * GRF_SCALE, force.z as f32 * GRF_SCALE]])
                    .with_origins([v3(&f.cop)]),
            )?;
            for (quantity, value) in pad_series(f) {
                self.scalar(&format!("pads/{quantity}/{name}"), value)?;
            }
        }
        Ok(())
    }
}

/// The telemetry series logged per pad, by name.
pub fn pad_series(f: &crate::contact::PadForce) -> [(&'static str, f64); 10] {
    [
        ("depth_m", f.depth),
        ("volume_m3", f.volume),
        ("normal_force_n", f.normal_force.norm()),
        ("friction_force_n", f.friction_force.norm()),
        ("rolling_torque_nm", f.rolling_torque.norm()),
        ("spin_torque_nm", f.spin_torque.norm()),
        ("cop_x_m", f.cop.x),
        ("cop_y_m", f.cop.y),
        ("cop_z_m", f.cop.z),
        ("slip_speed_mps", f.slip_velocity.norm()),
    ]
}
