//! Collision meshes of URDF links as convex hulls: where their files are,
//! reading them (STL by stl_io, OBJ by tobj), and what to do when one cannot
//! be read.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::Point3;
use parry3d_f64::shape::SharedShape;

use crate::{KinematicsError, Vec3};

/// How [`crate::CollisionModel::from_urdf_with`] finds and reads mesh files.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshOptions {
    /// The directory relative mesh paths are read from (usually the URDF
    /// file's); `None`: the current directory.
    pub base_dir: Option<PathBuf>,
    /// Where `package://NAME/…` paths are: `(NAME, directory)`.
    pub packages: Vec<(String, PathBuf)>,
    /// What to do with a mesh that cannot be found or read.
    pub fallback: MeshFallback,
}

/// What to do with a mesh that cannot be found or read.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum MeshFallback {
    /// Refuse the model, naming the link and the path (the default).
    #[default]
    Refuse,
    /// Give the link the capsule of its body's segment (from the body's
    /// joint to the next one; a ball at the base for base links) of this
    /// radius instead.
    LinkCapsule {
        /// The capsule's radius (m).
        radius: f64,
    },
}

/// Where the URDF's `filename` is.
fn resolve(filename: &str, options: &MeshOptions) -> Result<PathBuf, String> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inside) = rest.split_once('/').unwrap_or((rest, ""));
        let Some((_, dir)) = options.packages.iter().find(|(name, _)| name == package) else {
            return Err(format!(
                "package `{package}` has no directory in MeshOptions::packages"
            ));
        };
        return Ok(dir.join(inside));
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    Ok(match &options.base_dir {
        Some(dir) if path.is_relative() => dir.join(path),
        _ => path.to_path_buf(),
    })
}

/// The vertices of an STL or OBJ file (by its extension).
fn read_vertices(path: &Path) -> Result<Vec<Vec3>, String> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    match extension.as_str() {
        "stl" => {
            let mut file = std::fs::File::open(path).map_err(|e| e.to_string())?;
            let mesh = stl_io::read_stl(&mut file).map_err(|e| e.to_string())?;
            Ok(mesh
                .vertices
                .iter()
                .map(|v| Vec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])))
                .collect())
        }
        "obj" => {
            if !path.is_file() {
                return Err("no such file".to_owned());
            }
            let options = tobj::LoadOptions {
                triangulate: true,
                ..tobj::LoadOptions::default()
            };
            let (models, _) = tobj::load_obj(path, &options).map_err(|e| e.to_string())?;
            Ok(models
                .iter()
                .flat_map(|m| m.mesh.positions.chunks_exact(3))
                .map(|p| Vec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])))
                .collect())
        }
        _ => Err("only STL and OBJ meshes are read".to_owned()),
    }
}

impl crate::SpatialObstacle {
    /// The convex hull of an STL or OBJ mesh file (by its extension), its
    /// vertices scaled by `scale` and placed by `world_from_mesh`: a
    /// static obstacle of any convex shape, or the hull around a concave one.
    ///
    /// # Errors
    /// [`KinematicsError::ObstacleMesh`] naming the file when it cannot be
    /// read, is not STL or OBJ, or its hull has no volume; a non-finite
    /// pose or scale.
    pub fn convex_mesh(
        path: &Path,
        scale: &Vec3,
        world_from_mesh: &crate::Pose3,
    ) -> Result<crate::SpatialObstacle, KinematicsError> {
        crate::validate::check_finite("mesh scale", scale.as_slice())?;
        let fail = |message: String| KinematicsError::ObstacleMesh {
            path: path.display().to_string(),
            message,
        };
        let vertices = read_vertices(path).map_err(fail)?;
        let placed: Vec<Vec3> = vertices
            .iter()
            .map(|v| world_from_mesh * Point3::from(v.component_mul(scale)))
            .map(|p| p.coords)
            .collect();
        crate::SpatialObstacle::convex_hull(&placed).map_err(|e| fail(e.to_string()))
    }
}

/// Meshes read so far, by path: a file several links share is read once.
#[derive(Default)]
pub(crate) struct MeshCache {
    vertices: HashMap<PathBuf, Vec<Vec3>>,
}

impl MeshCache {
    /// The convex hull of `filename` scaled by `scale`, or `None` when it
    /// cannot be read and the options fall back.
    pub(crate) fn hull(
        &mut self,
        link: &str,
        filename: &str,
        scale: &Vec3,
        options: &MeshOptions,
    ) -> Result<Option<SharedShape>, KinematicsError> {
        let refuse = |path: String, message: String| KinematicsError::MeshRead {
            link: link.to_owned(),
            path,
            message,
        };
        let read = resolve(filename, options).and_then(|path| {
            if let Some(v) = self.vertices.get(&path) {
                return Ok((path, v.clone()));
            }
            let v =
                read_vertices(&path).map_err(|e| format!("{e} (looked for {})", path.display()))?;
            self.vertices.insert(path.clone(), v.clone());
            Ok((path, v))
        });
        let (path, vertices) = match read {
            Ok(found) => found,
            Err(message) => {
                return match options.fallback {
                    MeshFallback::Refuse => Err(refuse(filename.to_owned(), message)),
                    MeshFallback::LinkCapsule { .. } => Ok(None),
                };
            }
        };
        let points: Vec<Point3<f64>> = vertices
            .iter()
            .map(|v| Point3::from(v.component_mul(scale)))
            .collect();
        match SharedShape::convex_hull(&points) {
            Some(hull) => Ok(Some(hull)),
            None => match options.fallback {
                MeshFallback::Refuse => Err(refuse(
                    path.display().to_string(),
                    format!("its {} vertices have no convex hull", points.len()),
                )),
                MeshFallback::LinkCapsule { .. } => Ok(None),
            },
        }
    }
}
