//! What a walk is asked (`WalkCommand`, changed at any time) and how the walker is set
//! (`WalkParams`, fixed for a walk).

use super::super::Result;
use super::super::stance::StanceGains;
use super::super::swing::StepParams;

/// What the walker is asked to do; may change at any time.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct WalkCommand {
    /// Forward speed along the heading (m/s), 0–1.4.
    pub speed: f64,
    /// Turning rate (rad/s, positive to the left), up to ±45°/s.
    pub turn_rate: f64,
    /// Sideways speed (m/s, positive to the left), up to ±0.2.
    pub sideways: f64,
}

impl WalkCommand {
    /// Forward speeds a command may ask (m/s).
    pub const SPEED: (f64, f64) = (0.0, 1.4);
    /// Largest turning rate (rad/s): 45°/s.
    pub const TURN_RATE: f64 = std::f64::consts::FRAC_PI_4;
    /// Largest sideways speed (m/s).
    pub const SIDEWAYS: f64 = 0.2;

    /// This command if every value is in its range, else the value that is not.
    pub fn validate(&self) -> Result<()> {
        crate::range::within("walk speed (m/s)", self.speed, Self::SPEED.0, Self::SPEED.1)?;
        crate::range::within("turn rate (rad/s)", self.turn_rate, -Self::TURN_RATE, Self::TURN_RATE)?;
        crate::range::within("sideways speed (m/s)", self.sideways, -Self::SIDEWAYS, Self::SIDEWAYS)?;
        Ok(())
    }

    pub(crate) fn moving(&self) -> bool {
        self.speed > 0.0 || self.turn_rate != 0.0 || self.sideways != 0.0
    }
}

/// Parameters of the walker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkParams {
    /// The swing: clearance, foot gains, touchdown rules, reach and self-collision width
    /// (`swing_time` is not used: the gait sets it).
    pub swing: StepParams,
    /// The stance controller's gains.
    pub stance: StanceGains,
    /// Share of each step spent in double stance.
    pub double_fraction: f64,
    /// Lateral distance between the feet's pad centroids (m).
    pub width: f64,
    /// The COM is held this much below its standing height while walking (m), so that the
    /// legs reach the step.
    pub lower: f64,
    /// The weight shift before the first step (s).
    pub shift_time: f64,
    /// Speeds below this take this speed's step time (m/s): stepping in place keeps a cadence.
    pub slowest_timing: f64,
    /// A COM below this fraction of its standing height is a fall.
    pub fall_height: f64,
    /// Rate (1/s) at which the COP, within the stance foot, takes the capture point back to
    /// its reference (the ankle's share of balance; the placement takes the rest).
    pub cop_gain: f64,
    /// The same along the heading (1/s): the placement takes the fore–aft error well, and
    /// a COP run to the toe leaves the foot little grip against turning.
    pub cop_gain_forward: f64,
    /// The COP is kept inside each foot's pad polygon shrunk to this fraction (a COP on a
    /// pad edge rolls the foot over it).
    pub cop_margin: f64,
    /// A step that would land beyond this fraction of the swing's `max_reach` is taken
    /// sooner (step timing: a forward push or a speed-up).
    pub early_step: f64,
    /// The gait's speed (forward and sideways) follows the command at most this fast
    /// (m/s²); the turning rate follows at once (a ramp of 0.2 or 0.5 rad/s² turned no
    /// better: docs/experiments/2026-12-25-walk3d-commands.md).
    pub acceleration: f64,
    /// Each arm swings forward by this multiple of half the angle between the legs in the
    /// direction of travel (the other foot's lead over its own side's, over the leg
    /// length): against the legs, so that the trunk does not take the swing leg's yaw
    /// momentum. 1.0, 1.5 and 2.0 walked 35, 35 and 32 of the 36-walk grid, held arms 25
    /// (docs/experiments/2026-12-25-walk3d-yaw.md).
    pub arm_swing: f64,
}

impl Default for WalkParams {
    fn default() -> Self {
        WalkParams {
            // The swing foot's turn needs stiffer tracking than a recovery step's: the
            // pelvis yaws under a walking swing (docs/experiments/2026-12-24-walk3d.md).
            swing: StepParams {
                clearance: 0.05,
                max_reach: 0.75,
                min_width: 0.12,
                foot_kr: 1600.0,
                foot_dr: 80.0,
                ..StepParams::default()
            },
            // The arms swing loosely (a stiffer hold is the standing one).
            stance: StanceGains { arm_kp: 150.0, arm_kd: 12.0, ..StanceGains::default() },
            double_fraction: 0.2,
            width: 0.18,
            lower: 0.07,
            shift_time: 0.4,
            slowest_timing: 0.5,
            fall_height: 0.6,
            cop_gain: 4.0,
            cop_gain_forward: 0.5,
            cop_margin: 0.6,
            early_step: 1.1,
            // Eleven sudden changes between 0.5 and 1.2 m/s: 2 walk on when the gait takes
            // the new speed at once, 8 at 0.5 m/s², 10 at 0.8 (docs/experiments).
            acceleration: 0.8,
            arm_swing: 1.5,
        }
    }
}
