//! Mesh files of collision geometry: resolving `package://` and relative names
//! through search paths and loading STL, OBJ and COLLADA with `mesh-loader`.

use nalgebra::{Point3, Vector3};
use std::path::{Path, PathBuf};

/// Candidate paths for a URDF mesh `filename`, in the order they are tried.
///
/// * `package://pkg/rest`: `dir/pkg/rest`, then `dir/rest`, for each search dir.
/// * `file:///abs`: the absolute path.
/// * a relative path: relative to the URDF's directory, then to each search dir.
pub fn candidates(filename: &str, urdf_dir: Option<&Path>, search: &[PathBuf]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Some(rest) = filename.strip_prefix("package://") {
        let after_pkg = rest.split_once('/').map(|(_, r)| r);
        for dir in search.iter().chain(urdf_dir.map(Path::to_path_buf).iter()) {
            out.push(dir.join(rest));
            if let Some(r) = after_pkg {
                out.push(dir.join(r));
            }
        }
    } else if let Some(abs) = filename.strip_prefix("file://") {
        out.push(PathBuf::from(abs));
    } else {
        let p = PathBuf::from(filename);
        if p.is_absolute() {
            out.push(p);
        } else {
            if let Some(d) = urdf_dir {
                out.push(d.join(&p));
            }
            for dir in search {
                out.push(dir.join(&p));
            }
        }
    }
    out
}

/// A triangle mesh: vertices, and triangles as vertex indices.
pub type Triangles = (Vec<Point3<f64>>, Vec<[u32; 3]>);

/// Load a mesh file, scaled, as merged vertices and triangles.
pub fn load(path: &Path, scale: &Vector3<f64>) -> Result<Triangles, String> {
    // Told here: mesh-loader's own message for an unknown type is an unformatted template.
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if !matches!(ext.as_str(), "stl" | "obj" | "dae") {
        return Err(format!("'{}' is not a mesh format gaitlab reads (STL, OBJ, COLLADA .dae)", path.display()));
    }
    let scene = mesh_loader::Loader::default().merge_meshes(true).load(path).map_err(|e| e.to_string())?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for mesh in &scene.meshes {
        let base = vertices.len() as u32;
        vertices.extend(mesh.vertices.iter().map(|v| Point3::new(v[0] as f64 * scale.x, v[1] as f64 * scale.y, v[2] as f64 * scale.z)));
        triangles.extend(mesh.faces.iter().map(|f| [f[0] + base, f[1] + base, f[2] + base]));
    }
    if triangles.is_empty() {
        return Err("the file holds no triangles".into());
    }
    Ok((vertices, triangles))
}
