//! Hunt–Crossley point contact as Adams implements it (Eq. 3.1, Table A.2):
//! `f = k yᵖ + STEP(y, 0, 0, y₁, c_max) ẏ`, the baseline the volumetric pads replace.

use super::friction::cubic_step;
use super::{ContactError, Friction, positive};

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HuntCrossley {
    /// Stiffness k (N/mᵖ).
    pub stiffness: f64,
    /// Exponent p.
    pub exponent: f64,
    /// Penetration at which damping reaches `c_max` (m).
    pub damping_depth: f64,
    /// Maximum damping c_max (N s/m).
    pub max_damping: f64,
    pub friction: Friction,
}

impl HuntCrossley {
    /// Table A.2: k_L = 8e5, p = 2.2, y₁ = 0.01 m, c_max = 1000 N s/m.
    pub const TABLE_A2: HuntCrossley =
        HuntCrossley { stiffness: 8.0e5, exponent: 2.2, damping_depth: 0.01, max_damping: 1000.0, friction: Friction::TABLE_A2 };

    pub fn validated(self) -> Result<Self, ContactError> {
        positive("hunt-crossley stiffness", self.stiffness)?;
        positive("hunt-crossley exponent", self.exponent)?;
        positive("hunt-crossley damping depth", self.damping_depth)?;
        super::non_negative("hunt-crossley max damping", self.max_damping)?;
        self.friction.validated()?;
        Ok(self)
    }

    /// Normal force magnitude for penetration `y` and penetration rate `y_dot`
    /// (positive while pressing in). Eq. 3.1, clamped so it never pulls.
    pub fn normal_force(&self, y: f64, y_dot: f64) -> f64 {
        if y <= 0.0 {
            return 0.0;
        }
        let damping = cubic_step(y, 0.0, 0.0, self.damping_depth, self.max_damping);
        (self.stiffness * y.powf(self.exponent) + damping * y_dot).max(0.0)
    }
}
