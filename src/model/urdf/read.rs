//! URDF XML → raw links and joints, as written (no tree rules yet; see `assemble`).

use super::super::error::ModelError;
use super::super::pads::{GAITLAB_NS, PadParams};
use super::super::tree::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::collections::BTreeMap;

/// An element of the parsed document.
pub(super) type El<'a> = roxmltree::Node<'a, 'a>;

#[derive(Clone, Debug)]
pub(super) struct RawLink {
    pub name: String,
    pub inertial: Option<RawInertial>,
    pub collisions: Vec<RawShape>,
    /// `<visual>` geometry: drawn only, never collided with.
    pub visuals: Vec<RawShape>,
    pub pads: Vec<PadSpec>,
    pub frames: Vec<(String, Isometry3<f64>)>,
}

#[derive(Clone, Debug)]
pub(super) struct RawInertial {
    pub origin: Isometry3<f64>,
    pub mass: f64,
    pub values: [f64; 6],
}

/// A `<collision>` or `<visual>` as written.
#[derive(Clone, Debug)]
pub(super) struct RawShape {
    pub name: Option<String>,
    pub origin: Isometry3<f64>,
    pub geometry: RawGeometry,
}

#[derive(Clone, Debug)]
pub(super) enum RawGeometry {
    Box(Vector3<f64>),
    Sphere(f64),
    Cylinder(f64, f64),
    Capsule(f64, f64),
    Mesh(String, Vector3<f64>),
}

#[derive(Clone, Debug)]
pub(super) struct RawJoint {
    pub name: String,
    pub kind: String,
    pub origin: Isometry3<f64>,
    pub parent: String,
    pub child: String,
    /// Unit axis (normalised here, however large its components were written).
    pub axis: Vector3<f64>,
    pub limits: Option<(f64, f64)>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    pub damping: f64,
    pub friction: f64,
    pub stiffness: f64,
    pub mimic: Option<Mimic>,
}

pub(super) struct RawRobot {
    pub name: String,
    pub links: Vec<RawLink>,
    pub joints: Vec<RawJoint>,
}

/// The largest magnitude a number may have, by attribute: enough for any robot, small
/// enough that products of a few of them stay finite.
fn magnitude(attr: &str) -> f64 {
    match attr {
        "value" => 1e6,                                       // mass (kg)
        "ixx" | "iyy" | "izz" | "ixy" | "ixz" | "iyz" => 1e9, // kg m²
        "effort" | "velocity" | "damping" | "friction" => 1e9,
        "k" | "a" | "p" | "c_max" | "y_max" | "mu_static" | "mu_dynamic" | "v_static" | "v_dynamic" => 1e12,
        _ => 1e6, // lengths (m), angles (rad), scales, limits, mimic factors
    }
}

/// Parsing context: the file label for errors, the document (for line numbers) and the
/// robot's default namespace.
pub(super) struct Cx<'a> {
    pub file: &'a str,
    pub doc: &'a roxmltree::Document<'a>,
    pub std_ns: Option<&'a str>,
}

fn elements<'a>(e: El<'a>) -> impl Iterator<Item = El<'a>> {
    e.children().filter(|c| c.is_element())
}

fn is_gaitlab(e: El<'_>) -> bool {
    e.tag_name().namespace() == Some(GAITLAB_NS)
}

impl Cx<'_> {
    fn is_std(&self, e: El<'_>) -> bool {
        e.tag_name().namespace() == self.std_ns
    }

    fn child<'e>(&self, e: El<'e>, name: &str) -> Option<El<'e>> {
        elements(e).find(|c| c.tag_name().name() == name && self.is_std(*c))
    }

    pub fn invalid(&self, el: &str, attr: &str, value: &str, reason: impl Into<String>) -> ModelError {
        ModelError::InvalidValue {
            file: self.file.into(),
            element: el.into(),
            attribute: attr.into(),
            value: value.into(),
            reason: reason.into(),
        }
    }

    fn req_attr<'e>(&self, e: El<'e>, el: &str, name: &str) -> Result<&'e str, ModelError> {
        e.attribute(name).ok_or_else(|| ModelError::MissingAttribute {
            file: self.file.into(),
            element: format!("{el} (line {})", self.line(e)),
            attribute: name.into(),
        })
    }

    fn line(&self, e: El<'_>) -> u32 {
        self.doc.text_pos_at(e.range().start).row
    }

    /// A finite number within the attribute's [`magnitude`].
    fn parse_f64(&self, text: &str, el: &str, attr: &str) -> Result<f64, ModelError> {
        let v: f64 = text.trim().parse().map_err(|_| self.invalid(el, attr, text, "not a number"))?;
        if !v.is_finite() {
            return Err(self.invalid(el, attr, text, "not finite"));
        }
        let max = magnitude(attr);
        if v.abs() > max {
            return Err(self.invalid(el, attr, text, format!("larger than {max:e} in magnitude")));
        }
        Ok(v)
    }

    /// Optional finite number attribute.
    fn num(&self, e: El<'_>, el: &str, name: &str) -> Result<Option<f64>, ModelError> {
        e.attribute(name).map(|t| self.parse_f64(t, el, name)).transpose()
    }

    fn num_or(&self, e: El<'_>, el: &str, name: &str, default: f64) -> Result<f64, ModelError> {
        Ok(self.num(e, el, name)?.unwrap_or(default))
    }

    fn vec3(&self, e: El<'_>, el: &str, name: &str) -> Result<Option<Vector3<f64>>, ModelError> {
        let Some(text) = e.attribute(name) else { return Ok(None) };
        let parts: Vec<&str> = text.split_whitespace().collect();
        if parts.len() != 3 {
            return Err(self.invalid(el, name, text, format!("expected 3 numbers, found {}", parts.len())));
        }
        let mut v = Vector3::zeros();
        for (k, p) in parts.iter().enumerate() {
            v[k] = self.parse_f64(p, el, name)?;
        }
        Ok(Some(v))
    }

    /// `<origin xyz rpy>` (or `quat_xyzw`), identity when absent.
    fn origin(&self, parent: El<'_>, el: &str) -> Result<Isometry3<f64>, ModelError> {
        let Some(o) = self.child(parent, "origin") else { return Ok(Isometry3::identity()) };
        let el = format!("{el} > origin");
        pose_from(self, o, &el)
    }

    pub(super) fn read_robot(&self, root: El<'_>, warnings: &mut Vec<String>) -> Result<RawRobot, ModelError> {
        let name = root.attribute("name").unwrap_or("robot").to_string();
        let mut links = Vec::new();
        let mut joints = Vec::new();
        let mut frames: Vec<(String, String, Isometry3<f64>)> = Vec::new();
        let mut ignored: BTreeMap<String, usize> = BTreeMap::new();
        for e in elements(root) {
            if !self.is_std(e) {
                *ignored.entry(qualified(e)).or_default() += 1;
                continue;
            }
            match e.tag_name().name() {
                "link" => links.push(self.read_link(e, &mut ignored, warnings)?),
                "joint" => joints.push(self.read_joint(e, warnings)?),
                "frame" => {
                    let el = "frame";
                    let n = self.req_attr(e, el, "name")?.to_string();
                    let l = self.req_attr(e, &format!("frame '{n}'"), "link")?.to_string();
                    let pose = pose_from(self, e, &format!("frame '{n}'"))?;
                    frames.push((n, l, pose));
                }
                "material" => {}
                other => *ignored.entry(other.to_string()).or_default() += 1,
            }
        }
        for (n, l, pose) in frames {
            match links.iter_mut().find(|k| k.name == l) {
                Some(link) => link.frames.push((n, pose)),
                None => warnings.push(format!("frame '{n}' refers to unknown link '{l}'; ignored")),
            }
        }
        for (tag, count) in ignored {
            warnings.push(format!("ignored <{tag}> ({count}×)"));
        }
        Ok(RawRobot { name, links, joints })
    }

    fn read_link(&self, e: El<'_>, ignored: &mut BTreeMap<String, usize>, warnings: &mut Vec<String>) -> Result<RawLink, ModelError> {
        let name = self.req_attr(e, "link", "name")?.to_string();
        let el = format!("link '{name}'");
        let mut link = RawLink {
            name: name.clone(),
            inertial: None,
            collisions: Vec::new(),
            visuals: Vec::new(),
            pads: Vec::new(),
            frames: Vec::new(),
        };
        let mut pad_elems = Vec::new();
        for c in elements(e) {
            if is_gaitlab(c) && c.tag_name().name() == "pad" {
                pad_elems.push(c);
                continue;
            }
            if !self.is_std(c) {
                *ignored.entry(qualified(c)).or_default() += 1;
                continue;
            }
            match c.tag_name().name() {
                "inertial" => {
                    let iel = format!("{el} > inertial");
                    let origin = self.origin(c, &iel)?;
                    let mass = match self.child(c, "mass") {
                        Some(m) => {
                            let mel = format!("{iel} > mass");
                            let t = self.req_attr(m, &mel, "value")?;
                            self.parse_f64(t, &mel, "value")?
                        }
                        None => {
                            return Err(ModelError::MissingElement { file: self.file.into(), element: iel, child: "mass".into() });
                        }
                    };
                    let mut values = [0.0; 6];
                    if let Some(i) = self.child(c, "inertia") {
                        let inel = format!("{iel} > inertia");
                        for (k, a) in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"].iter().enumerate() {
                            values[k] = self.num_or(i, &inel, a, 0.0)?;
                        }
                    }
                    link.inertial = Some(RawInertial { origin, mass, values });
                }
                "collision" => link.collisions.push(self.read_shape(c, &el, "collision")?),
                // A broken visual changes no dynamics: the model loads without it.
                "visual" => match self.read_shape(c, &el, "visual") {
                    Ok(v) => link.visuals.push(v),
                    Err(e) => warnings.push(format!("{e}; visual skipped")),
                },
                "self_collision_checking" => {}
                other => *ignored.entry(format!("link/{other}")).or_default() += 1,
            }
        }
        self.read_pads(&mut link, &pad_elems, &el)?;
        Ok(link)
    }

    /// A `<collision>` or `<visual>`: name, origin and geometry.
    fn read_shape(&self, c: El<'_>, link_el: &str, tag: &str) -> Result<RawShape, ModelError> {
        let name = c.attribute("name").map(str::to_string);
        let el = match &name {
            Some(n) => format!("{link_el} > {tag} '{n}'"),
            None => format!("{link_el} > {tag}"),
        };
        let origin = self.origin(c, &el)?;
        let g = self.child(c, "geometry").ok_or_else(|| ModelError::MissingElement {
            file: self.file.into(),
            element: el.clone(),
            child: "geometry".into(),
        })?;
        let geometry = self.read_geometry(g, &format!("{el} > geometry"))?;
        Ok(RawShape { name, origin, geometry })
    }

    fn read_geometry(&self, g: El<'_>, el: &str) -> Result<RawGeometry, ModelError> {
        let shape = elements(g).find(|c| self.is_std(*c)).ok_or_else(|| ModelError::MissingElement {
            file: self.file.into(),
            element: el.into(),
            child: "box|sphere|cylinder|capsule|mesh".into(),
        })?;
        let sel = format!("{el} > {}", shape.tag_name().name());
        let positive = |v: f64, attr: &str| -> Result<f64, ModelError> {
            if v < 0.0 { Err(self.invalid(&sel, attr, &v.to_string(), "negative")) } else { Ok(v) }
        };
        let need = |attr: &str| -> Result<f64, ModelError> {
            let t = self.req_attr(shape, &sel, attr)?;
            positive(self.parse_f64(t, &sel, attr)?, attr)
        };
        Ok(match shape.tag_name().name() {
            "box" => {
                let s = self.vec3(shape, &sel, "size")?.ok_or_else(|| ModelError::MissingAttribute {
                    file: self.file.into(),
                    element: sel.clone(),
                    attribute: "size".into(),
                })?;
                if s.iter().any(|v| *v < 0.0) {
                    return Err(self.invalid(&sel, "size", &format!("{} {} {}", s.x, s.y, s.z), "negative"));
                }
                RawGeometry::Box(s)
            }
            "sphere" => RawGeometry::Sphere(need("radius")?),
            "cylinder" => RawGeometry::Cylinder(need("radius")?, need("length")?),
            "capsule" => RawGeometry::Capsule(need("radius")?, need("length")?),
            "mesh" => {
                let f = self.req_attr(shape, &sel, "filename")?.to_string();
                let scale = self.vec3(shape, &sel, "scale")?.unwrap_or(Vector3::new(1.0, 1.0, 1.0));
                RawGeometry::Mesh(f, scale)
            }
            other => return Err(self.invalid(el, "(shape)", other, "unknown geometry")),
        })
    }

    /// Pads: `pad_*` sphere collisions plus `<gaitlab:pad>` elements (module `pads`).
    fn read_pads(&self, link: &mut RawLink, decls: &[El<'_>], el: &str) -> Result<(), ModelError> {
        let mut used = vec![false; decls.len()];
        let mut keep = Vec::new();
        for col in std::mem::take(&mut link.collisions) {
            let name = col.name.clone().unwrap_or_default();
            let decl = decls.iter().position(|d| d.attribute("collision") == Some(name.as_str()) && !name.is_empty());
            let is_pad = name.starts_with("pad_") || decl.is_some();
            if !is_pad {
                keep.push(col);
                continue;
            }
            let RawGeometry::Sphere(r) = col.geometry else {
                if decl.is_some() {
                    return Err(self.invalid(&format!("{el} > gaitlab:pad"), "collision", &name, "names a collision that is not a sphere"));
                }
                keep.push(col);
                continue;
            };
            let params = match decl {
                Some(k) => {
                    used[k] = true;
                    self.pad_params(decls[k], &format!("{el} > gaitlab:pad '{name}'"))?
                }
                None => PadParams::HEEL,
            };
            let center = Point3::from(col.origin.translation.vector);
            let radius = if matches!(params.law, PadLaw::HuntCrossley { .. }) { 0.0 } else { r };
            if !matches!(params.law, PadLaw::HuntCrossley { .. }) && r <= 0.0 {
                return Err(self.invalid(
                    &format!("{el} > collision '{name}' > geometry > sphere"),
                    "radius",
                    &r.to_string(),
                    "a volumetric pad needs a positive radius",
                ));
            }
            link.pads.push(params.pad(name, center, radius));
        }
        link.collisions = keep;
        for (k, &d) in decls.iter().enumerate() {
            if used[k] {
                continue;
            }
            if let Some(c) = d.attribute("collision") {
                return Err(self.invalid(&format!("{el} > gaitlab:pad"), "collision", c, "no collision of that name in this link"));
            }
            let name = self.req_attr(d, &format!("{el} > gaitlab:pad"), "name")?.to_string();
            let pel = format!("{el} > gaitlab:pad '{name}'");
            let params = self.pad_params(d, &pel)?;
            let center = Point3::from(self.vec3(d, &pel, "xyz")?.unwrap_or_else(Vector3::zeros));
            let radius = self.num_or(d, &pel, "radius", 0.0)?;
            let hc = matches!(params.law, PadLaw::HuntCrossley { .. });
            if radius < 0.0 || (!hc && radius == 0.0) {
                return Err(self.invalid(&pel, "radius", &radius.to_string(), "a volumetric pad needs a positive radius"));
            }
            link.pads.push(params.pad(name, center, if hc { 0.0 } else { radius }));
        }
        Ok(())
    }

    fn pad_params(&self, d: El<'_>, el: &str) -> Result<PadParams, ModelError> {
        let law = d.attribute("law").unwrap_or("volumetric");
        let mut p = match (law, d.attribute("preset")) {
            ("hunt_crossley", _) => PadParams::HUNT_CROSSLEY,
            ("volumetric", None | Some("heel")) => PadParams::HEEL,
            ("volumetric", Some("forefoot")) => PadParams::FOREFOOT,
            ("volumetric", Some(other)) => return Err(self.invalid(el, "preset", other, "expected heel or forefoot")),
            (other, _) => return Err(self.invalid(el, "law", other, "expected volumetric or hunt_crossley")),
        };
        let nonneg = |name: &str, default: f64| -> Result<f64, ModelError> {
            let v = self.num_or(d, el, name, default)?;
            if v < 0.0 { Err(self.invalid(el, name, &v.to_string(), "negative")) } else { Ok(v) }
        };
        if let PadLaw::HuntCrossley { k, p: e, c_max, y_max } = p.law {
            p.law = PadLaw::HuntCrossley {
                k: nonneg("k", k)?,
                p: nonneg("p", e)?,
                c_max: nonneg("c_max", c_max)?,
                y_max: nonneg("y_max", y_max)?,
            };
        } else {
            p.stiffness = nonneg("k", p.stiffness)?;
            p.damping = nonneg("a", p.damping)?;
        }
        p.mu_static = nonneg("mu_static", p.mu_static)?;
        p.mu_dynamic = nonneg("mu_dynamic", p.mu_dynamic)?;
        p.v_static = nonneg("v_static", p.v_static)?;
        p.v_dynamic = nonneg("v_dynamic", p.v_dynamic)?;
        if p.v_dynamic < p.v_static {
            return Err(self.invalid(el, "v_dynamic", &p.v_dynamic.to_string(), "smaller than v_static"));
        }
        Ok(p)
    }

    fn read_joint(&self, e: El<'_>, warnings: &mut Vec<String>) -> Result<RawJoint, ModelError> {
        let name = self.req_attr(e, "joint", "name")?.to_string();
        let el = format!("joint '{name}'");
        let kind = self.req_attr(e, &el, "type")?.trim().to_string();
        if !matches!(kind.as_str(), "revolute" | "continuous" | "prismatic" | "fixed" | "floating" | "planar" | "spherical") {
            return Err(ModelError::UnsupportedJoint { file: self.file.into(), joint: name, kind });
        }
        let origin = self.origin(e, &el)?;
        let link_of = |role: &str| -> Result<String, ModelError> {
            let c = self.child(e, role).ok_or_else(|| ModelError::MissingElement {
                file: self.file.into(),
                element: el.clone(),
                child: role.into(),
            })?;
            Ok(self.req_attr(c, &format!("{el} > {role}"), "link")?.to_string())
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let axis = match self.child(e, "axis") {
            Some(a) => {
                let ael = format!("{el} > axis");
                let raw = self.vec3(a, &ael, "xyz")?.unwrap_or(Vector3::x());
                // Scaled by its largest component first, so no square overflows.
                let big = raw.amax();
                let moves_1dof = matches!(kind.as_str(), "revolute" | "continuous" | "prismatic" | "planar");
                if moves_1dof && big < 1e-12 {
                    let text = a.attribute("xyz").unwrap_or("");
                    return Err(self.invalid(&ael, "xyz", text, "zero axis"));
                }
                if big > 0.0 { (raw / big).normalize() } else { Vector3::x() }
            }
            None => Vector3::x(),
        };
        let (mut limits, mut effort, mut velocity) = (None, None, None);
        if let Some(l) = self.child(e, "limit") {
            let lel = format!("{el} > limit");
            let lo = self.num(l, &lel, "lower")?;
            let hi = self.num(l, &lel, "upper")?;
            if lo.is_some() || hi.is_some() {
                let (lo, hi) = (lo.unwrap_or(0.0), hi.unwrap_or(0.0));
                if hi < lo {
                    warnings.push(format!(
                        "{el}: limit lower = {lo} > upper = {hi}, pybullet's way of writing no limit: the joint is unlimited"
                    ));
                } else if kind != "continuous" {
                    limits = Some((lo, hi));
                }
            }
            for (n, slot) in [("effort", &mut effort), ("velocity", &mut velocity)] {
                if let Some(v) = self.num(l, &lel, n)? {
                    if v < 0.0 {
                        return Err(self.invalid(&lel, n, &v.to_string(), "negative"));
                    }
                    *slot = Some(v);
                }
            }
        }
        let (mut damping, mut friction) = (0.0, 0.0);
        if let Some(d) = self.child(e, "dynamics") {
            let del = format!("{el} > dynamics");
            damping = self.num_or(d, &del, "damping", 0.0)?;
            friction = self.num_or(d, &del, "friction", 0.0)?;
            for (n, v) in [("damping", damping), ("friction", friction)] {
                if v < 0.0 {
                    return Err(self.invalid(&del, n, &v.to_string(), "negative"));
                }
            }
        }
        let mut stiffness = 0.0;
        if let Some(s) = elements(e).find(|c| is_gaitlab(*c) && c.tag_name().name() == "spring") {
            let sel = format!("{el} > gaitlab:spring");
            stiffness = self.num_or(s, &sel, "k", 0.0)?;
            if stiffness < 0.0 {
                return Err(self.invalid(&sel, "k", &stiffness.to_string(), "negative"));
            }
        }
        let mimic = match self.child(e, "mimic") {
            Some(m) => {
                let mel = format!("{el} > mimic");
                Some(Mimic {
                    joint: self.req_attr(m, &mel, "joint")?.to_string(),
                    multiplier: self.num_or(m, &mel, "multiplier", 1.0)?,
                    offset: self.num_or(m, &mel, "offset", 0.0)?,
                })
            }
            None => None,
        };
        Ok(RawJoint { name, kind, origin, parent, child, axis, limits, effort, velocity, damping, friction, stiffness, mimic })
    }
}

fn qualified(e: El<'_>) -> String {
    match e.tag_name().namespace() {
        Some(ns) => format!("{{{ns}}}{}", e.tag_name().name()),
        None => e.tag_name().name().to_string(),
    }
}

fn pose_from(cx: &Cx<'_>, o: El<'_>, el: &str) -> Result<Isometry3<f64>, ModelError> {
    let xyz = cx.vec3(o, el, "xyz")?.unwrap_or_else(Vector3::zeros);
    let rot = match (cx.vec3(o, el, "rpy")?, o.attribute("quat_xyzw")) {
        (Some(rpy), _) => UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
        (None, Some(q)) => {
            let v: Vec<f64> = q.split_whitespace().filter_map(|t| t.parse().ok()).collect();
            if v.len() != 4 || v.iter().any(|x| !x.is_finite()) || v.iter().all(|x| *x == 0.0) {
                return Err(cx.invalid(el, "quat_xyzw", q, "expected 4 finite numbers, not all zero"));
            }
            // Scaled by the largest component first, so no square overflows.
            let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let v: Vec<f64> = v.iter().map(|x| x / big).collect();
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(v[3], v[0], v[1], v[2]))
        }
        (None, None) => UnitQuaternion::identity(),
    };
    Ok(Isometry3::from_parts(Translation3::from(xyz), rot))
}
