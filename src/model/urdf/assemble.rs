//! Raw links and joints → a merged tree of bodies (the tree rules of the module docs).

use super::super::error::ModelError;
use super::super::mass;
use super::super::mesh;
use super::super::tree::*;
use super::read::{Cx, RawGeometry, RawLink, RawRobot};
use super::{INERTIA_NOISE, LoadOptions};
use nalgebra::{Isometry3, Point3, Unit, Vector3};
use std::collections::HashMap;

pub(super) fn assemble(cx: &Cx<'_>, raw: RawRobot, opts: &LoadOptions, mut warnings: Vec<String>) -> Result<Model, ModelError> {
    let file = cx.file.to_string();
    let RawRobot { name, mut links, joints } = raw;
    // Names must be unique.
    let mut link_index: HashMap<String, usize> = HashMap::new();
    for (i, l) in links.iter().enumerate() {
        if link_index.insert(l.name.clone(), i).is_some() {
            return Err(ModelError::Duplicate { file, kind: "link".into(), name: l.name.clone() });
        }
    }
    let mut seen = HashMap::new();
    for j in &joints {
        if seen.insert(j.name.clone(), ()).is_some() {
            return Err(ModelError::Duplicate { file, kind: "joint".into(), name: j.name.clone() });
        }
    }
    let world = link_index.get("world").copied();
    if let Some(w) = world
        && links[w].inertial.as_ref().is_some_and(|i| i.mass > 0.0)
    {
        warnings.push("link 'world' has an <inertial>; the world is fixed and its mass is ignored".into());
    }
    // Parent joint of every link; children lists.
    let n = links.len();
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut world_joints: Vec<usize> = Vec::new();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (ji, j) in joints.iter().enumerate() {
        let Some(&c) = link_index.get(&j.child) else {
            return Err(ModelError::MissingLink { file, joint: j.name.clone(), role: "child".into(), link: j.child.clone() });
        };
        if Some(c) == world || j.child == "world" {
            return Err(cx.invalid(&format!("joint '{}' > child", j.name), "link", "world", "the world cannot be a child"));
        }
        if let Some(prev) = parent_joint[c] {
            return Err(ModelError::TwoParents { file, link: j.child.clone(), first: joints[prev].name.clone(), second: j.name.clone() });
        }
        parent_joint[c] = Some(ji);
        if j.parent == "world" {
            world_joints.push(ji);
        } else {
            let Some(&p) = link_index.get(&j.parent) else {
                return Err(ModelError::MissingLink { file, joint: j.name.clone(), role: "parent".into(), link: j.parent.clone() });
            };
            children[p].push(ji);
        }
    }
    // The root.
    let free_roots: Vec<usize> = (0..n).filter(|&i| Some(i) != world && parent_joint[i].is_none()).collect();
    let mut root_names: Vec<String> = world_joints.iter().map(|&j| joints[j].child.clone()).collect();
    root_names.extend(free_roots.iter().map(|&i| links[i].name.clone()));
    if root_names.len() > 1 {
        return Err(ModelError::SeveralRoots { file, roots: root_names });
    }
    if root_names.is_empty() {
        let real: Vec<String> = links.iter().filter(|l| l.name != "world").map(|l| l.name.clone()).collect();
        if real.is_empty() {
            return Err(ModelError::Empty { file });
        }
        return Err(ModelError::Cycle { file, links: real });
    }
    let root = link_index[&root_names[0]];

    // Link-level mass properties (validated), in each link frame.
    let mut link_inertia = vec![SpatialInertia::ZERO; n];
    for (i, l) in links.iter().enumerate() {
        if Some(i) == world {
            continue;
        }
        if let Some(inr) = &l.inertial {
            let v = inr.values;
            if inr.mass < 0.0 {
                return Err(ModelError::BadMass { file, link: l.name.clone(), mass: inr.mass, reason: "negative".into() });
            }
            let mut t = mass::tensor(v[0], v[1], v[2], v[3], v[4], v[5]);
            let largest = t.amax();
            if largest > 0.0 && largest <= INERTIA_NOISE {
                warnings.push(format!(
                    "link '{}': inertia {v:?} is zero up to rounding (largest entry {largest:e} kg m²); taken as zero",
                    l.name
                ));
                t.fill(0.0);
            }
            if inr.mass == 0.0 && largest > 0.0 {
                if largest > INERTIA_NOISE {
                    warnings.push(format!("link '{}': zero mass with a non-zero inertia {v:?}; a massless body has no rotational inertia, so the inertia is ignored", l.name));
                }
                t.fill(0.0);
            }
            if let Some(reason) = mass::inertia_problem(&t, opts.inertia_tolerance) {
                return Err(ModelError::BadInertia { file, link: l.name.clone(), values: v, reason });
            }
            link_inertia[i] =
                mass::transform_inertia(&inr.origin, &SpatialInertia { mass: inr.mass, com: Point3::origin(), inertia_com: t });
        }
    }

    // Depth-first order from the root; links not reached are on a cycle.
    let mut order = Vec::with_capacity(n);
    let mut stack = vec![root];
    let mut visited = vec![false; n];
    while let Some(l) = stack.pop() {
        if visited[l] {
            continue;
        }
        visited[l] = true;
        order.push(l);
        for &j in children[l].iter().rev() {
            stack.push(link_index[&joints[j].child]);
        }
    }
    let lost: Vec<String> = (0..n).filter(|&i| !visited[i] && Some(i) != world).map(|i| links[i].name.clone()).collect();
    if !lost.is_empty() {
        return Err(ModelError::Cycle { file, links: lost });
    }

    // Subtree masses, to find massless moving leaves.
    let mut subtree = link_inertia.iter().map(|s| s.mass).collect::<Vec<_>>();
    for &l in order.iter().rev() {
        for &j in &children[l] {
            let c = link_index[&joints[j].child];
            subtree[l] += subtree[c];
        }
    }
    if subtree[root] <= 0.0 {
        return Err(ModelError::BadMass { file, link: links[root].name.clone(), mass: 0.0, reason: "the whole robot is massless".into() });
    }
    let is_root_joint = |ji: usize| parent_joint[root] == Some(ji);
    let mut welded = vec![false; joints.len()];
    for (ji, j) in joints.iter().enumerate() {
        if j.kind == "fixed" || is_root_joint(ji) {
            continue;
        }
        let c = link_index[&j.child];
        if subtree[c] <= 0.0 {
            if opts.weld_massless_leaves {
                welded[ji] = true;
                warnings.push(format!("joint '{}' moves massless link '{}' with no massive descendant; welded", j.name, j.child));
            } else {
                return Err(ModelError::MasslessMovingLink { file, link: j.child.clone(), joint: j.name.clone() });
            }
        }
    }

    // World poses at zero coordinates (for pad conversion "up" direction).
    let root_origin = match parent_joint[root] {
        Some(j) => joints[j].origin,
        None => Isometry3::identity(),
    };
    let mut world_pose = vec![Isometry3::identity(); n];
    world_pose[root] = root_origin;
    for &l in &order {
        for &j in &children[l] {
            let c = link_index[&joints[j].child];
            world_pose[c] = world_pose[l] * joints[j].origin;
        }
    }
    for &l in &order {
        convert_pads(&mut links[l], &world_pose[l], opts);
    }

    // Bodies.
    let mut bodies: Vec<Body> = Vec::new();
    let mut skipped_visuals: Vec<String> = Vec::new();
    let mut parts: Vec<Vec<SpatialInertia>> = Vec::new();
    let mut body_of = vec![usize::MAX; n];
    let mut in_body = vec![Isometry3::identity(); n]; // link frame in its body frame
    for &l in &order {
        let pj = parent_joint[l];
        let merged = pj.is_some_and(|j| !is_root_joint(j) && (joints[j].kind == "fixed" || welded[j]));
        if merged {
            let j = &joints[pj.unwrap()];
            let p = link_index[&j.parent];
            let b = body_of[p];
            body_of[l] = b;
            in_body[l] = in_body[p] * j.origin;
            bodies[b].merged_frames.push((links[l].name.clone(), in_body[l]));
        } else {
            let joint = match pj {
                None => Joint::new(format!("{}_floating_base", links[l].name), JointKind::Floating, Isometry3::identity()),
                Some(ji) => {
                    let j = &joints[ji];
                    let origin = if is_root_joint(ji) { j.origin } else { in_body[link_index[&j.parent]] * j.origin };
                    let axis = Unit::new_normalize(if j.axis.norm() > 0.0 { j.axis } else { Vector3::x() });
                    let kind = match j.kind.as_str() {
                        "fixed" => JointKind::Fixed,
                        "revolute" | "continuous" => JointKind::Revolute { axis },
                        "prismatic" => JointKind::Prismatic { axis },
                        "floating" => JointKind::Floating,
                        "planar" => JointKind::Planar { normal: axis },
                        _ => JointKind::Spherical,
                    };
                    Joint {
                        name: j.name.clone(),
                        kind,
                        origin,
                        limits: j.limits,
                        effort: j.effort,
                        velocity: j.velocity,
                        damping: j.damping,
                        friction: j.friction,
                        stiffness: j.stiffness,
                        mimic: j.mimic.clone(),
                    }
                }
            };
            let parent = pj.filter(|&j| !is_root_joint(j)).map(|j| body_of[link_index[&joints[j].parent]]);
            body_of[l] = bodies.len();
            in_body[l] = Isometry3::identity();
            bodies.push(Body {
                name: links[l].name.clone(),
                parent,
                joint,
                inertia: SpatialInertia::ZERO,
                shapes: Vec::new(),
                visuals: Vec::new(),
                pads: Vec::new(),
                merged_frames: Vec::new(),
            });
            parts.push(Vec::new());
        }
        let b = body_of[l];
        let t = in_body[l];
        parts[b].push(mass::transform_inertia(&t, &link_inertia[l]));
        let link = &links[l];
        for (fname, pose) in &link.frames {
            bodies[b].merged_frames.push((fname.clone(), t * pose));
        }
        for pad in &link.pads {
            let mut p = pad.clone();
            p.center = t * pad.center;
            bodies[b].pads.push(p);
        }
        for (col, visual) in link.collisions.iter().map(|c| (c, false)).chain(link.visuals.iter().map(|v| (v, true))) {
            let geometry = match &col.geometry {
                RawGeometry::Box(s) => Geometry::Box { half_extents: s / 2.0 },
                RawGeometry::Sphere(r) => Geometry::Sphere { radius: *r },
                RawGeometry::Cylinder(r, len) => Geometry::Cylinder { radius: *r, length: *len },
                RawGeometry::Capsule(r, len) => Geometry::Capsule { radius: *r, length: *len },
                RawGeometry::Mesh(fname, scale) => match load_mesh(fname, scale, opts) {
                    Ok(g) => g,
                    // Missing visual meshes are common (packages shipped without them) and
                    // change no dynamics: one summary warning, below.
                    Err(why) if visual => {
                        skipped_visuals.push(format!("'{fname}' ({why})"));
                        continue;
                    }
                    Err(why) => {
                        warnings.push(format!("link '{}': collision mesh '{fname}' skipped: {why}", link.name));
                        continue;
                    }
                },
            };
            let shape = Shape { name: col.name.clone(), pose: t * col.origin, geometry };
            if visual { bodies[b].visuals.push(shape) } else { bodies[b].shapes.push(shape) }
        }
    }
    if let Some(first) = skipped_visuals.first() {
        warnings.push(format!("{} visual mesh(es) not drawn; the first: {first}", skipped_visuals.len()));
    }
    for (b, p) in parts.iter().enumerate() {
        bodies[b].inertia = mass::combine(p);
    }
    // Pad names must be unique across the model (they key telemetry).
    let mut pad_names: HashMap<String, ()> = HashMap::new();
    for b in &bodies {
        for p in &b.pads {
            if pad_names.insert(p.name.clone(), ()).is_some() {
                return Err(ModelError::Duplicate { file, kind: "pad".into(), name: p.name.clone() });
            }
        }
    }
    // Mimic joints must follow an existing moving 1-dof joint.
    for b in &bodies {
        if let Some(m) = &b.joint.mimic {
            let leader = bodies.iter().find(|o| o.joint.name == m.joint);
            match leader {
                Some(o) if o.joint.kind.dofs() == 1 => {}
                Some(_) => {
                    return Err(cx.invalid(
                        &format!("joint '{}' > mimic", b.joint.name),
                        "joint",
                        &m.joint,
                        "the leader is not a 1-dof moving joint",
                    ));
                }
                None => {
                    return Err(cx.invalid(
                        &format!("joint '{}' > mimic", b.joint.name),
                        "joint",
                        &m.joint,
                        "no moving joint of that name",
                    ));
                }
            }
        }
    }
    Ok(Model { name, bodies, warnings, source: file })
}

fn load_mesh(fname: &str, scale: &Vector3<f64>, opts: &LoadOptions) -> Result<Geometry, String> {
    if !opts.load_meshes {
        return Err("mesh loading is off".into());
    }
    let cands = mesh::candidates(fname, opts.base_dir.as_deref(), &opts.mesh_search_paths);
    let Some(path) = cands.iter().find(|p| p.is_file()) else {
        return Err(format!("not found (tried {})", cands.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")));
    };
    let (vertices, triangles) = mesh::load(path, scale).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Geometry::Mesh { vertices, triangles })
}

/// Apply the point-sphere and box pad rules to one link (in its own frame).
fn convert_pads(link: &mut RawLink, world_from_link: &Isometry3<f64>, opts: &LoadOptions) {
    let up: Vector3<f64> = world_from_link.rotation.inverse() * Vector3::z();
    let mut keep = Vec::new();
    let mut count = 0usize;
    for col in std::mem::take(&mut link.collisions) {
        match (&col.geometry, &opts.points_to_pads, &opts.boxes_to_pads) {
            (RawGeometry::Sphere(r), Some(rule), _) if *r <= rule.max_radius && rule.applies_to(&link.name) => {
                let p = Point3::from(col.origin.translation.vector);
                let name = col.name.clone().unwrap_or_else(|| format!("pad_{}_{count}", link.name));
                let name = if link.pads.iter().any(|q| q.name == name) { format!("{name}_{count}") } else { name };
                count += 1;
                link.pads.push(rule.params.pad(name, p + up * rule.radius, rule.radius));
            }
            (RawGeometry::Box(size), _, Some(rule)) if rule.applies_to(&link.name) => {
                let h = size / 2.0;
                let rot = col.origin.rotation;
                let up_s = rot.inverse() * up; // vertical in the box frame
                // Bottom face: the axis most aligned with the vertical.
                let k = (0..3).max_by(|&a, &b| up_s[a].abs().total_cmp(&up_s[b].abs())).unwrap();
                let down_sign = -up_s[k].signum();
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                for (sa, sb) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    let mut c = Vector3::zeros();
                    c[k] = down_sign * (h[k] - rule.radius).max(0.0);
                    c[a] = sa * (h[a] - rule.radius).max(0.0);
                    c[b] = sb * (h[b] - rule.radius).max(0.0);
                    let center = col.origin * Point3::from(c);
                    link.pads.push(rule.params.pad(format!("pad_{}_{count}", link.name), center, rule.radius));
                    count += 1;
                }
            }
            _ => keep.push(col),
        }
    }
    link.collisions = keep;
}
