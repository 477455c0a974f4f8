//! gaitlab: human gait and balance on the Rapier physics engine.
//!
//! The specification is Millard 2011, *Mechanics and Control of Human Balance*;
//! doc comments cite its equations (`Eq. 4.1`). See `docs/architecture.md`.
//!
//! Pure models over plain data sit at the core (`contact`, `reduced`, `balance`,
//! `dynamics`, `model`); Rapier glue (`sim`), Bevy (`plugin`) and Rerun (`record`)
//! sit at the edges.

pub mod balance;
pub mod contact;
pub mod control;
pub mod dynamics;
pub mod experiments;
pub mod model;
#[cfg(feature = "bevy")]
pub mod plugin;
pub mod range;
#[cfg(feature = "rerun")]
pub mod record;
pub mod reduced;
pub mod scenario;
pub mod sim;
pub mod stepping;
pub mod sweep;
