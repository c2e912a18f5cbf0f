//! Photons through the frame's geometry, and the shadeops that read what they left:
//! `caustic(P, N)` (the caustic light of the surface shaded: its `Attribute "photon"
//! "causticmap"` file, or the frame's own map of AIR's one pass) and `photonmap(name, P,
//! N, ...)`.
//!
//! A photon meets what photon rays meet (`PHOTON`); what it hits is diced and displaced
//! as a reflection's hit is, but not shaded: its colour is the primitive's, its normal the
//! displaced surface's, and its attributes' model (`photons::scatter`) says what becomes of
//! it. Photons stored are by the map names of the surface they land on: a caustic map
//! keeps those that came by a mirror or through glass and met no diffuse surface before,
//! a global map every one landing on a diffuse surface.

use std::collections::BTreeMap;

use chiaro_bvh::Ray;
use chiaro_math::buffers;
use chiaro_vm::{RendererCall, Report};
use rayon::prelude::*;

use super::captured::{at_point, Capture};
use super::trace::{batches, Met, BATCH, PAST};
use super::{RayScene, Tracer, PHOTON};
use crate::calls::{blacken, optional, visited};
use crate::photons::emit::Emitter;
use crate::photons::map::{Gather, Photon, PhotonMap};
use crate::photons::scatter::{Fate, Model};
use crate::reyes::{Hider, Primitive};
use crate::scene::FrameServices;
use crate::visibility::HitMode;

/// Photons emitted in one run: traced together, their hits shaded in batches.
const RUN: u32 = 4096;

/// Where the photons landing on each primitive are kept.
#[derive(Clone, Debug, Default)]
pub(crate) struct Kept {
    pub caustic: Option<String>,
    pub global: Option<String>,
}

/// The photons a pass left, by map name.
#[derive(Default)]
pub(crate) struct Landed {
    pub caustic: BTreeMap<String, Vec<Photon>>,
    pub global: BTreeMap<String, Vec<Photon>>,
}

/// A photon stored: on which primitive, whether it is a caustic one, the photon.
type Stored = (usize, bool, Photon);

/// A photon on its way.
struct Live {
    org: [f32; 3],
    dir: [f32; 3],
    power: [f32; 3],
    tnear: f32,
    /// Whether it came by a specular bounce, and by a diffuse one.
    specular: bool,
    diffuse: bool,
    /// Its number among its light's, for its random numbers.
    id: u32,
}

/// What the photon pass needs of the frame.
pub(crate) struct Pass<'a> {
    pub scene: &'a RayScene,
    pub prims: &'a [Primitive<'a>],
    pub hider: &'a Hider<'a>,
    /// By primitive: its model, and where its photons are kept.
    pub models: Vec<Model>,
    pub kept: Vec<Kept>,
    /// The most bounces a photon makes.
    pub max_depth: u32,
}

/// Whether a photon from `org` along `dir` first meets (past any surface transparent to
/// photons) one that turns photons specularly, by the surfaces' `models`.
pub(crate) fn meets_turning(
    scene: &RayScene,
    models: &[Model],
    org: [f32; 3],
    dir: [f32; 3],
) -> bool {
    let mut ray = Ray {
        org,
        dir,
        tnear: 0.0,
        tfar: f32::INFINITY,
        mask: PHOTON,
    };
    for _ in 0..super::trace::MOST_LAYERS {
        let Some(hit) = scene.intersect(&ray) else {
            return false;
        };
        match models[scene.prim_of(&hit)] {
            Model::Transparent => ray.tnear = hit.t + hit.t.abs() * PAST,
            m => return m.turns(),
        }
    }
    false
}

/// The numbers a photon's fate at a surface is drawn with: the choice, and a diffuse
/// direction's two.
type Drawn = (f32, (f32, f32));

/// Numbers in [0, 1) for photon `id`'s bounce `bounce` of light `salt`.
fn numbers(salt: u32, id: u32, bounce: u32) -> Drawn {
    let key = crate::hammersley::key([id as f32, salt as f32, 0.0], 0x7068_6f74);
    let (pick, a) = crate::hammersley::jittered(key, 2 * bounce + 1);
    let (b, _) = crate::hammersley::jittered(key, 2 * bounce + 2);
    (pick, (a, b))
}

impl Pass<'_> {
    /// Sends `count` photons from each light of `emitters` (salted by its place) and
    /// gives what they left, with what the shaders run on the way reported.
    pub fn run<'f>(
        &self,
        emitters: &[(Emitter<'_>, u32)],
        services: &(dyn Fn() -> FrameServices<'f> + Sync),
    ) -> (Landed, Report) {
        let runs: Vec<(usize, std::ops::Range<u32>)> = emitters
            .iter()
            .enumerate()
            .flat_map(|(e, (_, count))| {
                (0..count.div_ceil(RUN)).map(move |r| (e, r * RUN..((r + 1) * RUN).min(*count)))
            })
            .collect();
        let done: Vec<(Vec<Stored>, Report)> = runs
            .par_iter()
            .map(|(e, range)| {
                let (emitter, count) = &emitters[*e];
                let mut frame = services();
                let mut report = Report::new();
                let salt = *e as u32;
                let starts = emitter.emit(range.clone(), *count, salt, &mut frame, &mut report);
                let live = starts
                    .into_iter()
                    .map(|s| Live {
                        org: s.org,
                        dir: s.dir,
                        power: s.power,
                        tnear: 0.0,
                        specular: false,
                        diffuse: false,
                        id: s.id,
                    })
                    .collect();
                let landed = self.follow(live, salt, &mut frame, &mut report);
                report.merge(std::mem::take(&mut frame.report));
                (landed, report)
            })
            .collect();
        let mut landed = Landed::default();
        let mut report = Report::new();
        for (photons, more) in done {
            report.merge(more);
            for (prim, caustic, photon) in photons {
                let kept = &self.kept[prim];
                let (name, maps) = match caustic {
                    true => (&kept.caustic, &mut landed.caustic),
                    false => (&kept.global, &mut landed.global),
                };
                if let Some(name) = name {
                    maps.entry(name.clone()).or_default().push(photon);
                }
            }
        }
        (landed, report)
    }

    /// Follows photons bounce by bounce until each is stored for good or lost, giving
    /// each photon stored with its primitive and whether it is a caustic one.
    fn follow(
        &self,
        mut live: Vec<Live>,
        salt: u32,
        frame: &mut FrameServices<'_>,
        report: &mut Report,
    ) -> Vec<Stored> {
        let mut landed = Vec::new();
        for bounce in 0..self.max_depth.max(1) {
            if live.is_empty() {
                break;
            }
            let mut met: Vec<(Met<'_>, usize, f32)> = Vec::with_capacity(live.len());
            for (i, p) in live.iter().enumerate() {
                let ray = Ray {
                    org: p.org,
                    dir: p.dir,
                    tnear: p.tnear,
                    tfar: f32::INFINITY,
                    mask: PHOTON,
                };
                if let Some((m, t)) = self.scene.meet(&ray, i, p.org) {
                    met.push((m, i, t));
                }
            }
            met.sort_unstable_by_key(|(m, i, _)| (m.prim, *i));
            let hits: Vec<Met<'_>> = met.iter().map(|(m, _, _)| *m).collect();
            let mut next = Vec::new();
            for batch in batches(&hits, BATCH) {
                let prim = hits[batch.start].prim;
                let fates = self.fates(&met[batch.clone()], &live, (salt, bounce), frame, report);
                let bias = self.prims[prim].attributes.rays.bias;
                for (&(_, i, t), fate) in met[batch].iter().zip(fates) {
                    let Some(fate) = fate else {
                        continue;
                    };
                    let photon = &live[i];
                    let hit = std::array::from_fn(|c| photon.org[c] + t * photon.dir[c]);
                    if let Some(power) = fate.stored {
                        let stored = Photon {
                            p: hit,
                            dir: photon.dir,
                            power,
                        };
                        if photon.specular && !photon.diffuse {
                            landed.push((prim, true, stored));
                        }
                        landed.push((prim, false, stored));
                    }
                    if let Some((dir, power, specular)) = fate.onward {
                        let reach = hit.iter().fold(0.0f32, |a, x| a.max(x.abs()));
                        next.push(Live {
                            org: hit,
                            dir,
                            power,
                            tnear: bias.max(reach * PAST),
                            specular: photon.specular || specular,
                            diffuse: photon.diffuse || !specular,
                            id: photon.id,
                        });
                    }
                }
            }
            live = next;
        }
        landed
    }

    /// What becomes of the photons of one batch of hits on one primitive (`met`, each
    /// with its photon's place in `live` and its distance): the surface diced and
    /// displaced where each landed gives its normal and colour, and its model the fate;
    /// `None` where the surface has no normal there.
    fn fates(
        &self,
        met: &[(Met<'_>, usize, f32)],
        live: &[Live],
        (salt, bounce): (u32, u32),
        frame: &mut FrameServices<'_>,
        report: &mut Report,
    ) -> Vec<Option<Fate>> {
        let prim = met[0].0.prim;
        let (side, per) = (self.scene.side(prim), self.scene.points_per_hit(prim));
        let regions: Vec<_> = met.iter().map(|(m, _, _)| m.region).collect();
        let n = per * met.len();
        let mut origins = buffers::take(3 * n);
        for (b, (m, _, _)) in met.iter().enumerate() {
            for k in 0..3 {
                origins[k * n + per * b..k * n + per * (b + 1)].fill(m.origin[k]);
            }
        }
        let model = self.models[prim];
        let s = self.hider.shade_blocks(
            &self.prims[prim],
            (&regions, side),
            (&origins, HitMode::Primitive),
            Some(&[]),
            frame,
            report,
        );
        let numbers: Vec<_> = met
            .iter()
            .map(|(_, i, _)| numbers(salt, live[*i].id, bounce))
            .collect();
        let corners: Vec<usize> = met
            .iter()
            .enumerate()
            .map(|(b, (m, _, _))| per * b + m.corner)
            .collect();
        let turned = (model == Model::Shader).then(|| {
            self.shader_rays(
                prim,
                (&regions, side),
                &origins,
                (&corners, &numbers),
                frame,
                report,
            )
        });
        buffers::give(origins);
        let at = |v: &[f32], k: usize| [v[k], v[n + k], v[2 * n + k]];
        let fates = met
            .iter()
            .enumerate()
            .map(|(b, (_, i, _))| {
                let k = corners[b];
                let (ng, cs) = (at(&s.ng, k), at(&s.ci, k));
                let length = (ng[0] * ng[0] + ng[1] * ng[1] + ng[2] * ng[2]).sqrt();
                if length.is_nan() || length <= 0.0 {
                    return None;
                }
                let photon = &live[*i];
                if let Some(Some(fate)) =
                    turned.as_ref().map(|t| t[b].fate(photon.power, numbers[b]))
                {
                    return Some(fate);
                }
                let ng = ng.map(|x| x / length);
                Some(model.scatter((photon.dir, photon.power), (ng, cs), numbers[b]))
            })
            .collect();
        s.recycle();
        fates
    }

    /// The rays the surface shader of `prim` casts at the hits (`corners` of the blocks
    /// of `regions`), and their weights (`captured`), for each hit its numbers drawing
    /// among them.
    fn shader_rays(
        &self,
        prim: usize,
        (regions, side): (&[chiaro_geom::Region<'_>], usize),
        origins: &[f32],
        (corners, numbers): (&[usize], &[Drawn]),
        frame: &mut FrameServices<'_>,
        report: &mut Report,
    ) -> Vec<Turned> {
        let unlit = Primitive {
            lights: &[],
            ..self.prims[prim]
        };
        let mut run = |only: Option<Vec<usize>>, report: &mut Report| {
            let mut capture = Capture {
                frame: &mut *frame,
                calls: Vec::new(),
                only,
            };
            let s = self.hider.shade_blocks(
                &unlit,
                (regions, side),
                (origins, HitMode::Shader),
                Some(&[]),
                &mut capture,
                report,
            );
            let n = s.ci.len() / 3;
            let ci: Vec<[f32; 3]> = corners
                .iter()
                .map(|&k| [s.ci[k], s.ci[n + k], s.ci[2 * n + k]])
                .collect();
            s.recycle();
            (ci, capture.calls)
        };
        let (total, calls) = run(None, report);
        let rays: Vec<Vec<(usize, [f32; 3])>> =
            corners.iter().map(|&k| at_point(&calls, k)).collect();
        // Each hit's ray drawn among those its shader cast there.
        let chosen: Vec<usize> = rays
            .iter()
            .zip(numbers)
            .map(|(r, (_, (a, _)))| ((a * r.len() as f32) as usize).min(r.len().saturating_sub(1)))
            .collect();
        let several = rays.iter().any(|r| r.len() > 1);
        let weights = if several {
            let points = calls.first().map_or(0, Vec::len);
            let mut only = vec![usize::MAX; points];
            for (b, &k) in corners.iter().enumerate() {
                if let Some(&(call, _)) = rays[b].get(chosen[b]) {
                    only[k] = call;
                }
            }
            run(Some(only), report).0
        } else {
            total.clone()
        };
        rays.into_iter()
            .zip(chosen)
            .zip(total.into_iter().zip(weights))
            .map(|((rays, chosen), (total, weight))| Turned {
                count: rays.len(),
                along: rays.get(chosen).map(|(_, d)| *d),
                total,
                weight,
            })
            .collect()
    }
}

/// What a surface's shader does to a photon at one hit: how many rays it casts there,
/// the one drawn, the weight of them all together and of the one drawn.
struct Turned {
    count: usize,
    along: Option<[f32; 3]>,
    total: [f32; 3],
    weight: [f32; 3],
}

impl Turned {
    /// The photon's fate: on along the ray drawn, with the chance of the rays' mean
    /// weight, its power the ray's weight over the chance of taking it; else stored, over
    /// the chance of that. `None` where the shader casts no ray there (it is then matte).
    fn fate(&self, power: [f32; 3], (pick, _): Drawn) -> Option<Fate> {
        let along = self.along.filter(|_| self.count > 0)?;
        let length = (along[0] * along[0] + along[1] * along[1] + along[2] * along[2]).sqrt();
        let mean = |c: [f32; 3]| (c[0] + c[1] + c[2]) / 3.0;
        let chance = mean(self.total).clamp(0.0, 1.0);
        if pick < chance && length > 0.0 {
            let k = self.count as f32 / chance;
            let power = std::array::from_fn(|c| power[c] * self.weight[c].max(0.0) * k);
            return Some(Fate {
                stored: None,
                onward: Some((along.map(|x| x / length), power, true)),
            });
        }
        let absorbed = 1.0 - chance;
        Some(Fate {
            stored: (absorbed > 1e-6).then(|| power.map(|x| x / absorbed)),
            onward: None,
        })
    }
}

/// How many photons a look-up gathers and how far in pixels, from the attributes of the
/// surface shaded: AIR's `"caustic" "ngather"` and `"maxpixeldist"`, else PRMan's
/// `"photon" "estimator"`, else `count` (as it is where the call gave it) and `pixels`.
fn gathered(
    tracer: &Tracer<'_>,
    (count, given): (usize, bool),
    pixels: Option<f32>,
) -> (usize, Option<f32>) {
    let user = &tracer.prims[tracer.from].attributes.user;
    let number = |name: &str| match user.get(name) {
        Some(chiaro_vm::Answer::Floats(f)) => f.first().copied().filter(|x| *x > 0.0),
        _ => None,
    };
    let count = match given {
        true => count,
        false => number("caustic:ngather")
            .or_else(|| number("photon:estimator"))
            .map_or(count, |x| x as usize),
    };
    (count, number("caustic:maxpixeldist").or(pixels))
}

/// AIR's caustic light gathers this many photons unless `"caustic" "ngather"` says.
const AIR_GATHER: usize = 75;

/// And reaches at most this many pixels unless `"caustic" "maxpixeldist"` says.
const AIR_PIXELS: f32 = 20.0;

/// PRMan's `"photon" "estimator"` where unsaid.
const ESTIMATOR: usize = 50;

impl Tracer<'_> {
    /// `caustic(P, N)`: the irradiance the caustic photons say at each point.
    pub(crate) fn caustic(&self, call: &mut RendererCall<'_>, frame: &mut FrameServices<'_>) {
        let user = &self.prims[self.from].attributes.user;
        let file = match user.get("photon:causticmap") {
            Some(chiaro_vm::Answer::Strings(s)) => s.first().filter(|s| !s.is_empty()).cloned(),
            _ => None,
        };
        let (map, gather) = match &file {
            Some(name) => (
                self.scene.photons.file(name, frame, &mut call.said),
                (ESTIMATOR, false, None),
            ),
            None => (
                self.scene.photons.own.clone(),
                (AIR_GATHER, false, Some(AIR_PIXELS)),
            ),
        };
        self.estimate(call, (0, 1), map.as_deref(), gather);
    }

    /// `photonmap(name, P, N, ...)`: the irradiance the photons of the map `name` say,
    /// gathering `"estimator"` of them.
    pub(crate) fn photonmap(&self, call: &mut RendererCall<'_>, frame: &mut FrameServices<'_>) {
        let Some(name) = call.strings.first().cloned().flatten() else {
            return;
        };
        let (mut count, mut given) = (ESTIMATOR, false);
        for p in optional(&call.args, &call.strings, 3) {
            match (p.name.as_str(), p.text.as_deref()) {
                ("estimator", None) => {
                    (count, given) = (p.value.get::<1>(0)[0].max(1.0) as usize, true)
                }
                ("lookuptype", Some("irradiance")) => {}
                _ => call.said.push(super::trace::unheeded("photonmap", &p)),
            }
        }
        let map = self.scene.photons.file(&name, frame, &mut call.said);
        self.estimate(call, (1, 2), map.as_deref(), (count, given, None));
    }

    /// Fills the call's colour with the irradiance `map` says at the points and normals
    /// of arguments `at`, gathering `count` photons (or what the surface's attributes
    /// say) within `pixels` pixels (or any distance): black without a map.
    fn estimate(
        &self,
        call: &mut RendererCall<'_>,
        (p_at, n_at): (usize, usize),
        map: Option<&PhotonMap>,
        (count, given, pixels): (usize, bool, Option<f32>),
    ) {
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        let (ps, ns) = (
            call.args.get(p_at).map(|a| a.1),
            call.args.get(n_at).map(|a| a.1),
        );
        let Some((layout, out)) = call.result.as_mut() else {
            return;
        };
        let (plane, comps) = (layout.plane(n), layout.comps.min(3));
        blacken(out, (plane, comps), &lanes);
        let (Some(ps), Some(ns)) = (ps, ns) else {
            return;
        };
        let (count, pixels) = gathered(self, (count, given), pixels);
        let (a, b) = self.pixel_size();
        for &lane in &lanes {
            let (p, normal) = (ps.get::<3>(lane), ns.get::<3>(lane));
            let length =
                (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
            let e = match map {
                Some(map) if length > 0.0 => {
                    let radius = pixels.map_or(f32::INFINITY, |px| px * (p[2].abs() * a + b));
                    let gather = Gather { count, radius };
                    map.irradiance(p, normal.map(|x| x / length), gather)
                }
                _ => [0.0; 3],
            };
            for k in 0..comps {
                out[k * plane + lane] = e[k];
            }
        }
    }
}
