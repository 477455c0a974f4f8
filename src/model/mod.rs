//! URDF models: the immutable kinematic tree ([`tree`]), the URDF loader ([`urdf`]),
//! foot-pad declarations ([`pads`]), the planar check and start pose ([`planar`]), and
//! the anthropometric model generator ([`anthropometry`], [`generate`](mod@generate)).

pub mod anthropometry;
pub mod error;
pub mod foot;
pub mod generate;
pub mod mass;
pub mod mesh;
pub mod pads;
pub mod planar;
pub mod tree;
pub mod urdf;

pub use error::ModelError;
pub use generate::{ModelKind, generate};
pub use pads::{BoxPadRule, PadParams, PointPadRule};
pub use planar::{PlanarInfo, PlanarJoint, StartPose, check_planar, lowest_pad_z, zero_com, zero_poses};
pub use tree::*;
pub use urdf::{LoadOptions, load_file, load_str};
