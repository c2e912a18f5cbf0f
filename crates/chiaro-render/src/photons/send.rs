//! A frame's photon pass: which lights send how many photons, where the photons landing on
//! each surface are kept, and what is said of what cannot be done.

use chiaro_vm::Report;

use super::emit::{Emitter, Reach};
use super::map::PhotonMap;
use super::scatter::{Model, Unknown};
use crate::rays::photons::{meets_turning, Kept, Landed, Pass};
use crate::rays::RayScene;
use crate::reyes::{Hider, Primitive};
use crate::scene::FrameServices;
use crate::state::Light;

/// What a frame's photons are for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Asked {
    /// PRMan's photon hider: this many photons shared among the lights, stored in the
    /// map files the surfaces name.
    Files(u32),
    /// AIR's one pass: the lights' own `"nphotons"`, into the frame's caustic map.
    Own,
}

/// What a pass left and what it has to say.
pub(crate) struct Sent {
    pub landed: Landed,
    pub report: Report,
    /// Warnings, with their codes.
    pub said: Vec<(&'static str, String)>,
    /// Photons sent, all lights together.
    pub sent: u64,
}

/// Whether a light reads photon maps or the scene's light rather than giving light of
/// its own: such lights send none.
fn reads_light(light: &Light) -> bool {
    ["caustic", "photonmap", "occlusion", "indirectdiffuse"]
        .iter()
        .any(|f| crate::rays::calls(&light.instance, f))
}

/// The lights of the frame's primitives, each once.
fn lights<'p>(prims: &'p [Primitive<'_>]) -> Vec<&'p Light> {
    let mut out: Vec<&Light> = Vec::new();
    for light in prims.iter().flat_map(|p| p.lights.iter()) {
        // The same light: its handle, shader, parameters and place (two lights of one
        // handle declared in turn are two).
        let same = |l: &&Light| {
            let (a, b) = (&l.instance, &light.instance);
            l.handle == light.handle
                && std::sync::Arc::ptr_eq(&a.shader, &b.shader)
                && a.params == b.params
                && a.spaces == b.spaces
        };
        if !out.iter().any(same) {
            out.push(light);
        }
    }
    out
}

/// The name a string attribute gives, where it gives one.
fn named(prim: &Primitive<'_>, name: &str) -> Option<String> {
    match prim.attributes.user.get(name) {
        Some(chiaro_vm::Answer::Strings(s)) => s.first().filter(|s| !s.is_empty()).cloned(),
        _ => None,
    }
}

/// Sends the frame's photons as `asked`.
pub(crate) fn send<'f>(
    asked: Asked,
    (scene, prims, hider): (&RayScene, &[Primitive<'_>], &Hider<'_>),
    max_depth: u32,
    services: &(dyn Fn() -> FrameServices<'f> + Sync),
) -> Sent {
    let mut said = Vec::new();
    let mut report = Report::new();
    let bounds = scene.bounds();
    let centre = std::array::from_fn(|k| 0.5 * (bounds.min[k] + bounds.max[k]));
    let half: [f32; 3] = std::array::from_fn(|k| 0.5 * (bounds.max[k] - bounds.min[k]));
    let radius = (half[0] * half[0] + half[1] * half[1] + half[2] * half[2]).sqrt();
    let reach = Reach { centre, radius };
    let models: Vec<Model> = prims
        .iter()
        .map(|p| match Model::of(&p.attributes.user) {
            Ok(m) => m,
            Err(Unknown(name)) => {
                said.push((
                    "REN0107",
                    format!("`Attribute \"photon\" \"shadingmodel\" \"{name}\"` is not a shading model (matte, translucent, chrome, glass, water, dielectric, transparent, shader): the surface is matte to photons"),
                ));
                Model::Matte
            }
        })
        .collect();
    let kept: Vec<Kept> = prims
        .iter()
        .map(|p| match asked {
            Asked::Files(_) => Kept {
                caustic: named(p, "photon:causticmap"),
                global: named(p, "photon:globalmap"),
            },
            Asked::Own => Kept {
                caustic: Some(String::new()),
                global: None,
            },
        })
        .collect();
    // Caustics alone: photons are aimed at what turns them.
    let aim = |org, dir| meets_turning(scene, &models, org, dir);
    let caustics_only = kept.iter().all(|k| k.global.is_none());
    let aim: Option<super::emit::Aim<'_>> = caustics_only.then_some(&aim);
    let mut frame = services();
    let mut emitters = Vec::new();
    for light in lights(prims) {
        let wanted = match asked {
            Asked::Files(_) => !reads_light(light),
            Asked::Own => light.photons > 0,
        };
        // An ambient light shines from nowhere: it has no photons to send, and is not
        // asked for any (AIR's "nphotons" holds for every light declared after it).
        let ambient = light.instance.shader.emission() == chiaro_vm::Emission::Ambient;
        if !wanted || ambient || !radius.is_finite() {
            continue;
        }
        match Emitter::probe(light, (reach, aim), &mut frame, &mut report) {
            Ok(e) if e.power > 0.0 => emitters.push(e),
            Ok(_) => {}
            Err(why) => said.push((
                "REN0106",
                format!(
                    "the light \"{}\" ({}) {why}, so it sends no photons",
                    light.handle,
                    light.instance.shader.name()
                ),
            )),
        }
    }
    report.merge(std::mem::take(&mut frame.report));
    let total_power: f32 = emitters.iter().map(|e| e.power).sum();
    let counted: Vec<(Emitter<'_>, u32)> = emitters
        .into_iter()
        .map(|e| {
            let count = match asked {
                Asked::Files(n) => (n as f64 * f64::from(e.power / total_power)).round() as u32,
                Asked::Own => e.light.photons,
            };
            (e, count)
        })
        .filter(|(_, count)| *count > 0)
        .collect();
    said.dedup();
    if kept
        .iter()
        .all(|k| k.caustic.is_none() && k.global.is_none())
    {
        said.push((
            "REN0112",
            "the photon hider sends photons, but no surface names a map to keep them in (`Attribute \"photon\" \"causticmap\"` or `\"globalmap\"`): none are kept".into(),
        ));
    }
    let pass = Pass {
        scene,
        prims,
        hider,
        models,
        kept,
        max_depth,
    };
    let sent = counted.iter().map(|(_, c)| u64::from(*c)).sum();
    let (mut landed, more) = pass.run(&counted, services);
    report.merge(more);
    // Every map a surface names is written, if empty, so the next pass finds it.
    for k in &pass.kept {
        if let Some(name) = &k.caustic {
            landed.caustic.entry(name.clone()).or_default();
        }
        if let Some(name) = &k.global {
            landed.global.entry(name.clone()).or_default();
        }
    }
    Sent {
        landed,
        report,
        said,
        sent,
    }
}

/// Writes each map of a photon pass to its file (beside the frame's pictures), in world
/// space; what went wrong with each.
pub(crate) fn write(
    landed: Landed,
    to_world: &chiaro_math::Matrix4,
    textures: &crate::textures::Texturing,
) -> (Vec<(String, usize)>, Vec<String>) {
    let mut written = Vec::new();
    let mut problems = Vec::new();
    for (name, photons) in landed.caustic.into_iter().chain(landed.global) {
        let map = PhotonMap::new(photons);
        let path = textures.output_file(&name);
        match map.write(&path, to_world) {
            Ok(()) => written.push((path.display().to_string(), map.len())),
            Err(e) => problems.push(format!(
                "cannot write the photon map {} ({e})",
                path.display()
            )),
        }
    }
    (written, problems)
}

/// The photon pass's picture: the caustic photons (the global ones where no caustic map
/// was made) seen from the camera, each pixel their power over the area it spans where
/// they lie (facing the camera), so a caustic shows about as bright as it will light a
/// white surface; alpha 1 where a photon is. `crop` is the frame's pixel window.
pub(crate) fn picture(
    landed: &Landed,
    camera: &crate::camera::Camera,
    [x0, y0, x1, y1]: [usize; 4],
) -> crate::buckets::Pixels {
    let (w, h) = (x1.saturating_sub(x0), y1.saturating_sub(y0));
    let mut rgba = vec![[0.0f32; 4]; w * h];
    let maps = if landed.caustic.values().any(|m| !m.is_empty()) {
        &landed.caustic
    } else {
        &landed.global
    };
    let unit = 1.0 / crate::rays::pixels_per_unit(camera);
    for photon in maps.values().flatten() {
        let [x, y, z] = photon.p;
        let r = camera.to_raster(chiaro_math::Point3::new(x, y, z));
        if !(r.x.is_finite() && r.y.is_finite()) || (camera.perspective() && z <= 0.0) {
            continue;
        }
        let (px, py) = (r.x.floor() - x0 as f32, r.y.floor() - y0 as f32);
        if px < 0.0 || py < 0.0 || px >= w as f32 || py >= h as f32 {
            continue;
        }
        let side = if camera.perspective() { z * unit } else { unit };
        let pixel = &mut rgba[py as usize * w + px as usize];
        for (c, p) in pixel.iter_mut().zip(photon.power) {
            *c += p / (side * side);
        }
        pixel[3] = 1.0;
    }
    crate::buckets::Pixels {
        rgba,
        extra: Vec::new(),
        depth: None,
        deep: None,
        channels: Vec::new(),
    }
}
