//! The runner: `sagittal11` in a planar Rapier world on a half-space at 1 kHz, driven by
//! the controllers of [`super`] (thesis Ch. 5.5).
//!
//! Each step: pad forces and joint springs at the current pose (`contact_pass`,
//! `spring_pass`), then the controller reads the state (`q`, `v` from the named joints)
//! and the pad telemetry, takes the reference of the phase it is in, solves
//! [`super::feedback::solve`] and applies the six torques (saturated at the URDF effort
//! limits), then the Rapier step (`advance`): the plugin's `Sense → Control → Contact →
//! Step`, with the contact forces of the current pose available to the controller.
//!
//! - [`options`]: what a walk is asked for ([`Scenario`], [`WalkOptions`] and its
//!   builders, gait changes, the stop).
//! - [`gaits`]: the SLIP gait of each step (one gait, a change at the start, changes
//!   planned during the walk).
//! - [`plan`]: state and pad telemetry from the world, the start poses (standing, or in
//!   motion at mid single stance), the foot geometry, the heel-strike posture, and the gait
//!   plan that puts the SLIP's foot points on the model's feet.
//! - [`modes`]: one reference provider per [`Mode`] (stand, unload, shift, walk, start,
//!   stop), each returning the whole [`Reference`] of its step.
//! - `events`: what a lift-off (the swing's plan) and a touchdown (a shift or a stop) change.
//! - `tasks`: each leg's task in the control model (stance, foot rolled flat, swing).
//! - [`walker`]: [`Walker`] (an immutable body beside the mutable mode state and run
//!   statistics), one [`Walker::control`] per step (sense → reference → events → tasks →
//!   solve → actuate), [`Walker::spawn`] into a caller's world, [`step_all`] for several
//!   walkers in one world, and [`run_with`].
//! - [`summary`]: the per-step [`WalkSample`] (and its CSV row) and the [`WalkSummary`]
//!   with its gait-lab measures ([`super::gait_metrics`]).
//!
//! Scenarios: quiet standing, standing on one leg, one step and stop, and walking on a
//! SLIP reference — the point-foot SLIP of a [`super::gait::GaitSpec`], or the roller-foot
//! SLIP chosen from a speed ([`super::gait::GaitSpec::human`]) — begun from standing or in
//! motion, with gait changes and a stop on the foot placement estimator. What works, at
//! which settings, and what was tried and measured is in
//! `docs/experiments/2026-12-24-sagittal-walker-diary.md` and the dated notes after it;
//! `tests/control_*.rs` assert the targets.

mod events;
pub mod gaits;
pub mod modes;
pub mod options;
pub mod plan;
pub mod summary;
mod tasks;
pub mod walker;

pub use gaits::*;
pub use modes::{Mode, Reference};
pub use options::*;
pub use plan::*;
pub use summary::*;
pub use walker::*;
