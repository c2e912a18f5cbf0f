//! Photon maps for caustics, in PRMan's two passes and AIR's one.
//!
//! PRMan: a frame with `Hider "photon" "emit" N` renders no picture; it sends `N` photons
//! shared among its lights by their power, and stores those landing on each surface in
//! the files its `Attribute "photon" "causticmap"` and `"globalmap"` name. A later frame
//! reads them through `caustic()` (the `causticlight` of the standard library) or
//! `photonmap()`. AIR: lights declared under `Attribute "light" "nphotons" n` send `n`
//! photons each before the frame renders, and its `caustic` light reads them where they
//! are, in memory. Either way what a surface does to a photon is its attributes' model
//! (`scatter`), where photons leave a light is found by running the light's shader
//! (`emit`), and the maps are kd-trees (`map`). The photons are traced by `rays::photons`.

pub(crate) mod emit;
pub mod map;
pub(crate) mod scatter;
pub(crate) mod send;

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use chiaro_math::Matrix4;

use crate::scene::FrameServices;
use map::PhotonMap;

/// The photon maps a frame reads.
#[derive(Default)]
pub(crate) struct Maps {
    /// The frame's own caustic map (AIR's one pass), in camera space.
    pub own: Option<Arc<PhotonMap>>,
    /// The map files read, by name, in camera space; `None` for one that could not be.
    files: Mutex<HashMap<String, Option<Arc<PhotonMap>>>>,
}

impl Maps {
    /// The map of the file `name`, read the first time it is asked for (where it is not,
    /// `said` is told why, once).
    pub fn file(
        &self,
        name: &str,
        frame: &mut FrameServices<'_>,
        said: &mut Vec<String>,
    ) -> Option<Arc<PhotonMap>> {
        let mut files = self.files.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(map) = files.get(name) {
            return map.clone();
        }
        let from_world =
            chiaro_vm::RendererServices::space(frame, "world").unwrap_or(Matrix4::IDENTITY);
        let path = frame.textures.made_file(name, &frame.options.texture_path);
        let map = match PhotonMap::read(&path) {
            Ok(map) => Some(Arc::new(map.moved(&from_world))),
            Err(why) => {
                said.push(format!(
                    "cannot read the photon map {} ({why}): its photons give no light",
                    path.display()
                ));
                None
            }
        };
        files.insert(name.to_owned(), map.clone());
        map
    }
}
