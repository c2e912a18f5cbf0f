//! Point clouds (PRMan 13's): `bake3d()` writes the shaded points of a frame to a file
//! (`file`, `bake3d`), `texture3d()` reads their values back (`lookup`), and
//! `occlusion()`/`indirectdiffuse()` with `"pointbased" 1` take the cloud's discs for the
//! scene's surfaces (`octree`, `microbuffer`, `pointbased`): occlusion and colour bleeding
//! without a ray, as Christensen's point-based approximate colour bleeding does.

pub(crate) mod bake3d;
pub mod file;
mod lookup;
pub(crate) mod microbuffer;
pub(crate) mod octree;
pub mod picture;
mod pointbased;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use chiaro_math::Matrix4;
use chiaro_vm::RendererCall;

use crate::kdtree::{KdTree, Located};
use file::Cloud;

/// A cloud's point in its kd-tree: where it is, and which it is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Indexed {
    p: [f32; 3],
    index: u32,
}

impl Located for Indexed {
    fn at(&self) -> [f32; 3] {
        self.p
    }
}

/// A cloud read from its file, with what its look-ups need.
pub(crate) struct Loaded {
    pub cloud: Cloud,
    pub tree: KdTree<Indexed>,
    /// The largest radius of its points: how far a look-up needs to reach.
    pub max_radius: f32,
    /// Its points as discs in a hierarchy, made the first time point-based occlusion or
    /// colour bleeding reads it.
    discs: OnceLock<octree::Octree>,
}

impl Loaded {
    fn new(cloud: Cloud) -> Loaded {
        let points: Vec<Indexed> = cloud
            .points()
            .enumerate()
            .map(|(i, f)| Indexed {
                p: [f[0], f[1], f[2]],
                index: i as u32,
            })
            .collect();
        let max_radius = cloud
            .points()
            .map(|f| f[6])
            .filter(|r| r.is_finite())
            .fold(0.0, f32::max);
        Loaded {
            tree: KdTree::new(points),
            cloud,
            max_radius,
            discs: OnceLock::new(),
        }
    }
}

/// A world's point clouds: those it bakes, and those it reads.
#[derive(Default)]
pub struct Clouds {
    pub(crate) baking: bake3d::Baking,
    read: Mutex<HashMap<PathBuf, Result<Arc<Loaded>, String>>>,
}

impl Clouds {
    /// The cloud of the file at `path`, read the first time it is asked for.
    fn open(&self, path: &Path) -> Result<Arc<Loaded>, String> {
        let mut read = self.read.lock().unwrap_or_else(|e| e.into_inner());
        read.entry(path.to_owned())
            .or_insert_with(|| Cloud::read(path).map(|c| Arc::new(Loaded::new(c))))
            .clone()
    }

    /// `texture3d()`: the call's first argument names the cloud, read from where `find`
    /// says, and `space` gives the matrices of named spaces.
    pub(crate) fn texture3d(
        &self,
        call: &mut RendererCall<'_>,
        find: impl Fn(&str) -> PathBuf,
        space: impl Fn(&str) -> Option<Matrix4>,
    ) {
        clear(call);
        let Some(loaded) = self.opened(call, &find, "its values are 0") else {
            return;
        };
        let Some(to_cloud) = cloud_space(call, 3, &space) else {
            return;
        };
        lookup::texture3d(call, &loaded, &to_cloud);
    }

    /// The cloud the call's `"filename"` (or first string argument) names, opened; where
    /// it cannot be, that is said with what the call gives `instead`.
    fn opened(
        &self,
        call: &mut RendererCall<'_>,
        find: &impl Fn(&str) -> PathBuf,
        instead: &str,
    ) -> Option<Arc<Loaded>> {
        let function = call.function;
        let path = find(&named_file(call)?);
        match self.open(&path) {
            Ok(loaded) => Some(loaded),
            Err(why) => {
                call.said.push(format!(
                    "{function}() cannot read the point cloud {} ({why}): {instead}",
                    path.display()
                ));
                None
            }
        }
    }
}

/// The file a cloud call names: `texture3d`'s first argument, or the `"filename"` of
/// `occlusion()` and `indirectdiffuse()`.
fn named_file(call: &RendererCall<'_>) -> Option<String> {
    if call.function == "texture3d" {
        return call.strings.first().cloned().flatten();
    }
    (3..call.strings.len())
        .step_by(2)
        .find(|i| call.strings[*i].as_deref() == Some("filename"))
        .and_then(|i| call.strings.get(i + 1).cloned().flatten())
}

/// The matrix from the call's space to the cloud's: the `"coordsystem"` among its optional
/// parameters from `first` on, else world space; said and `None` (the call does nothing)
/// for a space not known.
fn cloud_space(
    call: &mut RendererCall<'_>,
    first: usize,
    space: &impl Fn(&str) -> Option<Matrix4>,
) -> Option<Matrix4> {
    let named = (first..call.strings.len())
        .step_by(2)
        .find(|i| call.strings[*i].as_deref() == Some("coordsystem"))
        .and_then(|i| call.strings.get(i + 1).cloned().flatten())
        .unwrap_or_else(|| "world".into());
    let to_camera = space(&named);
    let m = to_camera.and_then(|m| m.inverse());
    if m.is_none() {
        call.said.push(format!(
            "{}() knows no space \"{named}\" for its point cloud: it does nothing",
            call.function
        ));
    }
    m
}

/// Whether an `occlusion()` or `indirectdiffuse()` call reads a point cloud: `"pointbased"
/// 1` (PRMan), or a `"filename"` given (Aqsis's calls name only that).
pub(crate) fn is_pointbased(call: &RendererCall<'_>) -> bool {
    let mut named = false;
    for i in (3..call.strings.len()).step_by(2) {
        match call.strings[i].as_deref() {
            Some("pointbased") => {
                if let Some((_, v)) = call.args.get(i + 1) {
                    return v.at(0, 0) != 0.0;
                }
            }
            Some("filename") => named = true,
            _ => {}
        }
    }
    named
}

/// Zeroes the call's result where it runs.
fn clear(call: &mut RendererCall<'_>) {
    if let Some((layout, out)) = call.result.as_mut() {
        let plane = layout.plane(call.grid.len());
        let lanes = crate::calls::visited(call.lanes);
        crate::calls::blacken(out, (plane, layout.comps), &lanes);
    }
}
