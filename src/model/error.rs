//! Errors of the model layer: every message names the file (or source label), the
//! element and the offending value.

use thiserror::Error;

#[derive(Clone, Debug, Error, PartialEq)]
pub enum ModelError {
    #[error("{file}: cannot read: {message}")]
    Io { file: String, message: String },

    #[error("{file}: malformed XML: {message}")]
    Xml { file: String, message: String },

    #[error("{file}: the root element is <{found}>, expected <robot>")]
    NotUrdf { file: String, found: String },

    #[error("{file}: {element}: missing attribute `{attribute}`")]
    MissingAttribute { file: String, element: String, attribute: String },

    #[error("{file}: {element}: missing child element <{child}>")]
    MissingElement { file: String, element: String, child: String },

    #[error("{file}: {element}: {attribute}=\"{value}\": {reason}")]
    InvalidValue { file: String, element: String, attribute: String, value: String, reason: String },

    #[error("{file}: two {kind}s are named '{name}'")]
    Duplicate { file: String, kind: String, name: String },

    #[error("{file}: joint '{joint}': {role} link '{link}' does not exist")]
    MissingLink { file: String, joint: String, role: String, link: String },

    #[error("{file}: link '{link}' is the child of two joints, '{first}' and '{second}'")]
    TwoParents { file: String, link: String, first: String, second: String },

    #[error("{file}: the joints form a cycle through links {}", name_list(links))]
    Cycle { file: String, links: Vec<String> },

    #[error("{file}: several root links {}; a URDF tree has exactly one (or one link joined to `world`)", name_list(roots))]
    SeveralRoots { file: String, roots: Vec<String> },

    #[error("{file}: the robot has no links")]
    Empty { file: String },

    #[error("{file}: {what} {value} is over gaitlab's limit of {limit}")]
    TooLarge { file: String, what: String, value: usize, limit: usize },

    #[error("{file}: link '{link}': mass {mass} kg: {reason}")]
    BadMass { file: String, link: String, mass: f64, reason: String },

    #[error("{file}: link '{link}': inertia (ixx, iyy, izz, ixy, ixz, iyz) = {values:?}: {reason}")]
    BadInertia { file: String, link: String, values: [f64; 6], reason: String },

    #[error(
        "{file}: joint '{joint}': unsupported joint type \"{kind}\" (supported: revolute, continuous, prismatic, fixed, floating, planar, spherical)"
    )]
    UnsupportedJoint { file: String, joint: String, kind: String },

    #[error(
        "{file}: link '{link}' has zero mass, moves on joint '{joint}' and carries no massive link: its motion is undetermined (give it mass, make the joint fixed, or leave LoadOptions::weld_massless_leaves on)"
    )]
    MasslessMovingLink { file: String, link: String, joint: String },

    #[error("{file}: joint '{joint}' is out of the plane with normal ({:.4}, {:.4}, {:.4}): {reason}", normal[0], normal[1], normal[2])]
    OutOfPlane { file: String, joint: String, normal: [f64; 3], reason: String },

    #[error("{file}: start pose: joint '{joint}' = {value}: {reason}")]
    StartPose { file: String, joint: String, value: f64, reason: String },

    #[error("model generator: {name} = {value}: {reason}")]
    BadParameter { name: String, value: String, reason: String },
}

/// Names for a message: all of them up to ten, else the first ten and how many more.
fn name_list(names: &[String]) -> String {
    const SHOWN: usize = 10;
    let quoted: Vec<String> = names.iter().take(SHOWN).map(|n| format!("'{n}'")).collect();
    match names.len().checked_sub(SHOWN) {
        Some(more) if more > 0 => format!("{} and {more} more", quoted.join(", ")),
        _ => quoted.join(", "),
    }
}
