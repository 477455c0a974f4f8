//! The feet as a walker plans on them: each foot's pads where it was planted (centroid,
//! COP polygon, the ground's height under it) and the pads' centroids and polygons in one
//! kinematic state.

use nalgebra::Vector2;

use super::super::Humanoid;
use super::super::legs::centroid;
use super::super::stance::hull;
use super::xy;
use crate::dynamics::Kinematics;
use crate::sim::dim3::World;

/// A foot's pads where it was planted: centroid and COP polygon (ground x, y).
#[derive(Clone, Debug, Default)]
pub(super) struct Planted {
    pub centroid: Vector2<f64>,
    pub polygon: Vec<[f64; 2]>,
    /// The ground's height under the centroid (m).
    pub height: f64,
    /// The yaw it was planted at, as commanded (rad): the heading of its landing.
    pub yaw: f64,
}

/// The feet in one kinematic state: pad centroids and COP polygons.
pub(super) struct Feet<'a> {
    pub h: &'a Humanoid,
    pub k: &'a Kinematics<'a>,
    pub world: &'a World,
    /// Each foot's pad polygon is shrunk to this fraction for the COP.
    pub margin: f64,
}

impl Feet<'_> {
    pub fn centroid(&self, foot: usize) -> Vector2<f64> {
        xy(&centroid(&self.h.pad_centers(self.k, foot)))
    }

    /// `foot` where it stands, planted at the commanded `yaw`.
    pub fn planted(&self, foot: usize, yaw: f64) -> Planted {
        let centroid = self.centroid(foot);
        let height = self.world.ground_height(centroid.x, centroid.y).unwrap_or(0.0);
        Planted { centroid, polygon: self.h.foot_polygon(self.k, foot, self.margin), height, yaw }
    }

    /// The hull of the COP polygons of `feet`.
    pub fn support(&self, feet: &[usize]) -> Vec<[f64; 2]> {
        let pts: Vec<[f64; 2]> = feet.iter().flat_map(|&f| self.h.foot_polygon(self.k, f, self.margin)).collect();
        hull(&pts)
    }
}
