//! URDF text → [`Model`].
//!
//! Three stages, one file each: [`sanitize`] makes real-world text parseable, `read`
//! turns the XML (parsed by roxmltree, which reports line and column) into raw links and
//! joints, and `assemble` builds the merged tree of bodies. urdf-rs is not used here: it
//! cannot tell an absent `<inertial>` or `<limit>` from zeros, rejects an `<inertial>`
//! without `<inertia>` (Drake's compass gait), drops the pad extension and Drake
//! `<frame>`s, and names neither link nor value in its errors. The tests use it as an
//! independent reader of mass properties.
//!
//! # What is read
//! `<link>`: `<inertial>` (origin xyz + rpy; the tensor is rotated into the link frame),
//! `<collision>` (box, sphere, cylinder, capsule, mesh), pads (see [`pads`](super::pads)),
//! `<visual>` geometry (drawn only: a broken visual is a warning and is left out, missing
//! visual meshes are one summary warning). `<joint>`: revolute, continuous, prismatic,
//! fixed, floating, planar, spherical (non-standard); origin, axis, `<limit>`,
//! `<dynamics>`, `<mimic>`, `<gaitlab:spring k>` (a parallel spring, rest at 0). Drake
//! `<frame>`s become named frames. `<material>` is skipped; other elements are ignored
//! with one warning per tag name.
//!
//! # Tree rules
//! * A link named `world` (declared or not) is the world; its one child is the root. A
//!   root with no parent gets [`JointKind::Floating`] with an identity origin.
//! * Fixed joints are merged exactly (mass, COM, inertia by the parallel-axis theorem;
//!   collisions, visuals, pads and frames move into the parent body).
//! * Massless links that carry massive descendants become zero-mass bodies. A massless
//!   link on a moving joint with no massive descendant (a finger, a sensor frame) has no
//!   dynamics of its own: it is welded to its parent with a warning, or refused
//!   ([`ModelError::MasslessMovingLink`]) when `weld_massless_leaves` is off.
//!
//! # What real robot packages bring, accepted with a warning
//! * Zero mass with a non-zero inertia: a body without mass has no rotational inertia
//!   (`I = ∫ r² dm`), so the inertia is dropped.
//! * A tensor that is zero up to rounding (every entry below [`INERTIA_NOISE`]) is zero.
//! * `lower > upper` on a limit, pybullet's way of saying "no limit": no limit.
//!
//! # Bounds
//! Numbers must be finite and within physical magnitudes (mass ≤ 1e6 kg, lengths and
//! limits ≤ 1e6 m or rad, inertia ≤ 1e9 kg m², efforts and passive coefficients ≤ 1e9),
//! so nothing overflows later; files are at most [`MAX_BYTES`], nested at most
//! [`MAX_DEPTH`] deep, with at most [`MAX_LINKS`] links. Errors name the file, element,
//! attribute and value.

mod assemble;
mod read;
mod sanitize;

pub use sanitize::sanitize;

use super::error::ModelError;
use super::mass;
use super::pads::{BoxPadRule, PointPadRule};
use super::tree::*;
use nalgebra::Matrix3;
use std::path::{Path, PathBuf};

/// Largest URDF accepted (bytes): real robots' files are well under a megabyte.
pub const MAX_BYTES: usize = 64 << 20;
/// Deepest element nesting accepted: URDF itself nests about six deep.
pub const MAX_DEPTH: usize = 100;
/// Most `<link>` elements accepted.
pub const MAX_LINKS: usize = 100_000;
/// Inertia entries at most this large (kg m²) are rounding noise: a tensor made only of
/// them is zero (a 1 g point mass 30 µm from its centre has 1e-12 kg m²).
pub const INERTIA_NOISE: f64 = 1e-12;

/// How to load a URDF.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Name used in error messages when loading from a string.
    pub source_name: Option<String>,
    /// Directory relative mesh names resolve against (defaults to the file's directory).
    pub base_dir: Option<PathBuf>,
    /// Directories `package://` (and relative) mesh names are searched in.
    pub mesh_search_paths: Vec<PathBuf>,
    /// Load collision meshes (otherwise they are skipped with a warning).
    pub load_meshes: bool,
    /// Turn point spheres into pads.
    pub points_to_pads: Option<PointPadRule>,
    /// Turn foot boxes into corner pads.
    pub boxes_to_pads: Option<BoxPadRule>,
    /// Weld massless moving links with no massive descendant to their parent (with a
    /// warning; the default) instead of refusing the file.
    pub weld_massless_leaves: bool,
    /// Relative tolerance (of the trace) of the inertia validity checks.
    pub inertia_tolerance: f64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            source_name: None,
            base_dir: None,
            mesh_search_paths: Vec::new(),
            load_meshes: true,
            points_to_pads: None,
            boxes_to_pads: None,
            weld_massless_leaves: true,
            inertia_tolerance: 1e-6,
        }
    }
}

/// Load a URDF file.
pub fn load_file(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Model, ModelError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let io = |e: std::io::Error| ModelError::Io { file: file.clone(), message: e.to_string() };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_BYTES as u64 {
        return Err(ModelError::TooLarge { file, what: "file size".into(), value: size as usize, limit: MAX_BYTES });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let mut opts = options.clone();
    opts.source_name = Some(file);
    if opts.base_dir.is_none() {
        opts.base_dir = path.parent().map(Path::to_path_buf);
    }
    let text = String::from_utf8_lossy(&bytes);
    load_str(&text, &opts)
}

/// Load URDF text.
pub fn load_str(text: &str, options: &LoadOptions) -> Result<Model, ModelError> {
    let file = options.source_name.clone().unwrap_or_else(|| "<string>".into());
    if text.len() > MAX_BYTES {
        return Err(ModelError::TooLarge { file, what: "size in bytes".into(), value: text.len(), limit: MAX_BYTES });
    }
    let (clean, warnings) = sanitize(text);
    if let Some(line) = sanitize::too_deep(&clean, MAX_DEPTH) {
        return Err(ModelError::Xml { file, message: format!("elements nested deeper than {MAX_DEPTH} levels at line {line}") });
    }
    let parse = roxmltree::ParsingOptions { allow_dtd: true, ..roxmltree::ParsingOptions::default() };
    let doc = roxmltree::Document::parse_with_options(&clean, parse)
        .map_err(|e| ModelError::Xml { file: file.clone(), message: e.to_string() })?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(ModelError::NotUrdf { file, found: root.tag_name().name().to_string() });
    }
    let links = root.children().filter(|c| c.is_element() && c.tag_name().name() == "link").count();
    if links > MAX_LINKS {
        return Err(ModelError::TooLarge { file, what: "number of <link>s".into(), value: links, limit: MAX_LINKS });
    }
    let cx = read::Cx { file: &file, doc: &doc, std_ns: root.tag_name().namespace() };
    let mut warnings = warnings;
    let raw = cx.read_robot(root, &mut warnings)?;
    let mut model = assemble::assemble(&cx, raw, options, warnings)?;
    model.source = file;
    Ok(model)
}

/// Read a `Matrix3` from the six URDF components (re-exported for tests and tools).
pub fn urdf_tensor(v: [f64; 6]) -> Matrix3<f64> {
    mass::tensor(v[0], v[1], v[2], v[3], v[4], v[5])
}
