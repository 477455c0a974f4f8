//! Support polygon and balance state (Sec. 7.4 discussion of Fig. 7.2, Sec. 8.2).
//!
//! The biped is balanced when the FPE and capture point lie inside the convex hull of its
//! ground contacts (it can move its COP there); otherwise it must step. The instability
//! measure proposed in Sec. 8.2 is the distance from the support polygon to the FPE divided
//! by the leg length (zero inside).

use super::fpe3d::{Fpe3d, GroundPlane};
use super::{BalanceError, Result, V3, check_vec};

/// Convex hull of contact points projected on the ground plane.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportPolygon {
    /// Vertices in counter-clockwise order seen from above (world coordinates, on the plane).
    pub vertices: Vec<V3>,
    plane: GroundPlane,
    e1: V3,
    e2: V3,
    pts: Vec<[f64; 2]>,
}

fn cross2(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 { (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
    let q = [a[0] + t * d[0], a[1] + t * d[1]];
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
}

impl SupportPolygon {
    /// Hull (Andrew's monotone chain) of `contacts` projected onto `ground`.
    pub fn new(contacts: &[V3], ground: &GroundPlane) -> Result<SupportPolygon> {
        if contacts.is_empty() {
            return Err(BalanceError::Empty { name: "contact points".into() });
        }
        for (i, c) in contacts.iter().enumerate() {
            check_vec(&format!("contacts[{i}]"), c)?;
        }
        let plane = GroundPlane::new(ground.point, ground.normal)?;
        let k = plane.normal;
        let a = if k.x.abs() < 0.9 { V3::x() } else { V3::y() };
        let e1 = (a - k * a.dot(&k)).normalize();
        let e2 = k.cross(&e1);
        let p: Vec<[f64; 2]> = contacts
            .iter()
            .map(|c| {
                let d = c - plane.point;
                [d.dot(&e1), d.dot(&e2)]
            })
            .collect();
        let hull = convex_hull(&p);
        let vertices = hull.iter().map(|q| plane.point + e1 * q[0] + e2 * q[1]).collect();
        Ok(SupportPolygon { vertices, plane, e1, e2, pts: hull })
    }

    fn local(&self, p: &V3) -> [f64; 2] {
        let d = p - self.plane.point;
        [d.dot(&self.e1), d.dot(&self.e2)]
    }

    /// Whether the ground projection of `p` lies inside or on the polygon (a polygon of one
    /// or two vertices contains only its points / segment).
    pub fn contains(&self, p: &V3) -> bool {
        self.signed_distance(p) <= 1e-12
    }

    /// Distance from the ground projection of `p` to the polygon boundary: positive outside,
    /// negative inside (minus the distance to the nearest edge).
    pub fn signed_distance(&self, p: &V3) -> f64 {
        let q = self.local(p);
        let n = self.pts.len();
        if n == 1 {
            return seg_dist(q, self.pts[0], self.pts[0]);
        }
        let mut d = f64::INFINITY;
        let mut inside = n >= 3;
        for i in 0..n {
            let a = self.pts[i];
            let b = self.pts[(i + 1) % n];
            d = d.min(seg_dist(q, a, b));
            if n >= 3 && cross2(a, b, q) < 0.0 {
                inside = false;
            }
        }
        if inside { -d } else { d }
    }

    /// Polygon area \[m²\].
    pub fn area(&self) -> f64 {
        let n = self.pts.len();
        (0..n)
            .map(|i| {
                let a = self.pts[i];
                let b = self.pts[(i + 1) % n];
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            * 0.5
    }
}

/// Balance summary of one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceState {
    /// Support polygon of the feet in contact.
    pub polygon: SupportPolygon,
    /// FPE inside the polygon (`None` if no step exists).
    pub fpe_inside: Option<bool>,
    /// Capture point inside the polygon.
    pub capture_inside: bool,
    /// Signed distance polygon → FPE (positive outside) \[m\].
    pub fpe_distance: Option<f64>,
    /// Signed distance polygon → capture point \[m\].
    pub capture_distance: f64,
    /// Sec. 8.2 instability measure: `max(0, fpe_distance) / L`, `L` = COM–FPE distance.
    pub instability: Option<f64>,
    /// Sec. 8.2 alternative: angle between the COM→FPE line and the vertical, `|φ|` \[rad\].
    pub lean_angle: Option<f64>,
    /// Balanced without stepping: both FPE and capture point inside (Sec. 7.4 discussion).
    pub balanced: bool,
}

/// Balance state from contact points and a solved 3DFPE.
pub fn balance_state(contacts: &[V3], ground: &GroundPlane, fpe: &Fpe3d) -> Result<BalanceState> {
    let polygon = SupportPolygon::new(contacts, ground)?;
    let fpe_distance = fpe.fpe.map(|p| polygon.signed_distance(&p));
    let capture_distance = polygon.signed_distance(&fpe.capture_point);
    let step = fpe.step();
    let instability = match (fpe_distance, step) {
        (Some(d), Some(s)) => Some(d.max(0.0) / s.leg_length),
        _ => None,
    };
    let fpe_inside = fpe_distance.map(|d| d <= 1e-12);
    let capture_inside = capture_distance <= 1e-12;
    Ok(BalanceState {
        balanced: fpe_inside == Some(true) && capture_inside,
        polygon,
        fpe_inside,
        capture_inside,
        fpe_distance,
        capture_distance,
        instability,
        lean_angle: step.map(|s| s.phi.abs()),
    })
}

/// Convex hull of points in a plane, counter-clockwise (Andrew's monotone chain).
/// Nearly collinear points (round-off of a projection) are dropped.
pub fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let ext = p.iter().fold(0.0_f64, |m, q| m.max(q[0].abs()).max(q[1].abs())).max(f64::MIN_POSITIVE);
    let eps = 1e-12 * ext * ext;
    let chain = |points: &mut dyn Iterator<Item = &[f64; 2]>| {
        let mut out: Vec<[f64; 2]> = Vec::new();
        for q in points {
            while out.len() >= 2 && cross2(out[out.len() - 2], out[out.len() - 1], *q) <= eps {
                out.pop();
            }
            out.push(*q);
        }
        out.pop();
        out
    };
    let mut hull = chain(&mut p.iter());
    hull.extend(chain(&mut p.iter().rev()));
    hull
}
