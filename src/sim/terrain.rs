//! Grounds that are not flat, as pure height functions of the ground plane (z up):
//! a slope and random bumps. `dim3::World::add_terrain` samples one into a heightfield
//! collider over [`REGION`]; a walker finds the ground under a point with
//! `dim3::World::ground_height`, as a robot would by looking, not from this function.

use std::fmt;
use std::str::FromStr;

/// The region a terrain covers (m): x from `.0` to `.1`, y from `.2` to `.3`; there is no
/// ground outside it.
pub const REGION: (f64, f64, f64, f64) = (-5.0, 55.0, -5.0, 5.0);

/// Within this distance of the origin (m) every terrain is flat at z = 0, so a humanoid
/// stands up on level ground before it walks onto the terrain.
pub const FLAT_START: f64 = 0.6;

/// A ground shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Terrain {
    Flat,
    /// Rising along +x at this angle (degrees; negative falls) beyond [`FLAT_START`].
    Slope {
        degrees: f64,
    },
    /// Random heights within ±`amplitude_m` at the nodes of a 0.1 m grid, linear between
    /// them, from `seed`.
    Bumps {
        amplitude_m: f64,
        seed: u64,
    },
}

/// Grid spacing of [`Terrain::Bumps`] (m).
pub const BUMP_SPACING: f64 = 0.1;

/// A uniform number in [−1, 1] from a seed and a grid node (SplitMix64).
fn noise(seed: u64, i: i64, j: i64) -> f64 {
    let mut z = seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (j as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

impl Terrain {
    /// The ground's height at (x, y) (m).
    pub fn height(&self, x: f64, y: f64) -> f64 {
        match *self {
            Terrain::Flat => 0.0,
            Terrain::Slope { degrees } => degrees.to_radians().tan() * (x - FLAT_START).max(0.0),
            Terrain::Bumps { amplitude_m, seed } => {
                let node = |i: i64, j: i64| {
                    let (nx, ny) = (i as f64 * BUMP_SPACING, j as f64 * BUMP_SPACING);
                    if nx.hypot(ny) <= FLAT_START { 0.0 } else { amplitude_m * noise(seed, i, j) }
                };
                let (u, v) = (x / BUMP_SPACING, y / BUMP_SPACING);
                let (i, j) = (u.floor() as i64, v.floor() as i64);
                let (fu, fv) = (u - i as f64, v - j as f64);
                let a = node(i, j) * (1.0 - fu) + node(i + 1, j) * fu;
                let b = node(i, j + 1) * (1.0 - fu) + node(i + 1, j + 1) * fu;
                a * (1.0 - fv) + b * fv
            }
        }
    }

    /// Every value within its range, else the one that is not.
    pub fn validate(&self) -> Result<(), crate::range::OutOfRange> {
        match *self {
            Terrain::Flat => Ok(()),
            Terrain::Slope { degrees } => crate::range::within("slope (degrees)", degrees, -15.0, 15.0).map(|_| ()),
            Terrain::Bumps { amplitude_m, .. } => crate::range::within("bump amplitude (m)", amplitude_m, 0.0, 0.05).map(|_| ()),
        }
    }
}

impl fmt::Display for Terrain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Terrain::Flat => f.write_str("flat"),
            Terrain::Slope { degrees } => write!(f, "slope:{degrees}"),
            Terrain::Bumps { amplitude_m, .. } => write!(f, "bumps:{amplitude_m}"),
        }
    }
}

impl FromStr for Terrain {
    type Err = String;

    /// `flat`, `slope:DEG` or `bumps:M` (seed 1).
    fn from_str(s: &str) -> Result<Terrain, String> {
        let number = |v: &str| v.trim().parse::<f64>().map_err(|_| format!("ground '{s}': '{v}' is not a number"));
        let t = match s.split_once(':') {
            None if s.trim() == "flat" => Terrain::Flat,
            Some(("slope", v)) => Terrain::Slope { degrees: number(v)? },
            Some(("bumps", v)) => Terrain::Bumps { amplitude_m: number(v)?, seed: 1 },
            _ => return Err(format!("ground '{s}': expected flat, slope:DEG or bumps:M")),
        };
        t.validate().map_err(|e| format!("ground '{s}': {e}"))?;
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slope_rises_at_its_angle_beyond_the_flat_start() {
        let t = Terrain::Slope { degrees: 5.0 };
        assert_eq!(t.height(0.3, 0.0), 0.0);
        let rise = t.height(FLAT_START + 10.0, 2.0) - t.height(FLAT_START + 1.0, -2.0);
        assert!((rise / 9.0 - 5f64.to_radians().tan()).abs() < 1e-12);
    }

    #[test]
    fn bumps_stay_within_their_amplitude_and_vary() {
        let t = Terrain::Bumps { amplitude_m: 0.015, seed: 7 };
        let hs: Vec<f64> = (0..2000).map(|k| t.height(1.0 + k as f64 * 0.0137, (k % 50) as f64 * 0.03 - 0.7)).collect();
        assert!(hs.iter().all(|h| h.abs() <= 0.015 + 1e-12));
        let mean = hs.iter().sum::<f64>() / hs.len() as f64;
        let rms = (hs.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / hs.len() as f64).sqrt();
        // Uniform node heights on ±A, linear between: RMS well above a tenth of A.
        assert!(rms > 0.0015 && mean.abs() < 0.002, "rms {rms}, mean {mean}");
        assert_eq!(t.height(0.1, 0.1), 0.0);
    }

    #[test]
    fn grounds_read_back_by_name() {
        for s in ["flat", "slope:5", "slope:-5", "bumps:0.015"] {
            assert_eq!(s.parse::<Terrain>().expect(s).to_string(), s);
        }
        for (s, why) in [("slope:x", "not a number"), ("hills:3", "expected"), ("slope:40", "slope (degrees)")] {
            assert!(s.parse::<Terrain>().expect_err(s).contains(why), "{s}");
        }
    }
}
