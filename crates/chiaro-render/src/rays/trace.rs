//! `trace(P, R)`: the colour a ray from `P` along `R` meets. A grid's rays are cast
//! together, their hits gathered by primitive, and each hit shaded as a grid of one
//! micropolygon (the hit and its neighbours in `u` and `v`, a ray grid's micropolygon
//! apart), all of a primitive's hits in one run of its shaders with its own lights, so
//! `Du`, `Dv`, `calculatenormal` and `area` mean there what they mean on a camera's grid.
//! Where none of the primitive's shaders reads neighbours, each hit is a grid of one point
//! (`RayScene::side`): the same answer for a quarter of the shading.
//! Hits shade further rays one level deeper, up to `Option "trace" "maxdepth"` and the
//! calling surface's `Attribute "trace" "maxspeculardepth"`; beyond, and where a ray meets
//! nothing, the colour is black, as in PRMan. What a hit brings back crosses the volume of
//! the side of the surface it meets (`volumes`). A ray goes on past a surface whose `Oi` is
//! under 1, as PRMan's do, what it meets beyond weighed by what that surface lets through.
//!
//! `transmission(Psrc, Pdst)` and `visibility(Psrc, Pdst)`: 1 where nothing that casts
//! shadows lies between the two points, 0 where something does (an any-hit ray, the first
//! hit ends it). `environment("raytrace", R)` is `trace(P, R)`. Of the optional parameters
//! (PRMan 11-13), `"bias"`, `"maxdist"`, `"samples"` and `"samplecone"` (`Blur`) are
//! heeded, `"label"`, which `rayinfo("label")` gives where the rays' hits are shaded, and
//! `"hitmode"` (`"primitive"`: a hit gives its `Cs` and `Os`, no shader run; `"shader"`;
//! `"default"`, what the surface met says, `Attribute "shade" "specularhitmode"`) and
//! `"subset"` (the rays meet only the members of the groups it names, `sets`); the others
//! are said once.

use std::sync::atomic::Ordering::Relaxed;

use chiaro_bvh::{Hit, Ray};
use chiaro_geom::Region;
use chiaro_math::buffers;
use chiaro_vm::{Grid, Layout, RendererCall, Report, Src};

use super::cone::{frame_around, in_cone, Spread};
use super::{RayObject, RayScene};
use crate::aov::Channel;
use crate::calls::{blacken, optional, visited, Param};
use crate::hammersley;
use crate::reyes::{Hider, Primitive, Surfaced};
use crate::scene::FrameServices;
use crate::visibility::HitMode;

/// What a shader's rays need of the frame.
#[derive(Clone, Copy)]
pub(crate) struct Tracer<'a> {
    pub scene: &'a RayScene,
    pub prims: &'a [Primitive<'a>],
    pub hider: &'a Hider<'a>,
    /// The primitive whose shaders cast the rays (their bias and depth limit), by its
    /// place in the frame's list.
    pub from: usize,
    /// Rays in a row before these: 0 on the camera's grids.
    pub depth: u32,
    /// `Option "trace" "maxdepth"`.
    pub max_depth: u32,
    /// On a grid of ray hits, the hit each point stands beside (the point itself for a
    /// hit): only the hits cast rays, their neighbours take the hit's colour, so a level
    /// of rays costs one ray a hit rather than four. `None` on the camera's grids.
    pub leads: Option<&'a [usize]>,
    /// The `"label"` of the call that cast the ray whose hit is shaded, what
    /// `rayinfo("label")` gives there: empty for camera rays and calls without one.
    pub label: &'a str,
    /// The `"hitmode"` of that call, where it gives one other than `"default"`: what its
    /// rays' hits give, whatever the surfaces met say (`HitMode`).
    pub hits: Option<HitMode>,
    /// Diffuse rays (`occlusion`, `indirectdiffuse`) in a row before the point shaded.
    pub diffuse_depth: u32,
    /// Whether the rays this tracer casts are diffuse: their hits are shaded as the
    /// surfaces met say for diffuse rays (`"diffusehitmode"`), one diffuse level deeper.
    pub diffuse_rays: bool,
}

/// The most filtering surfaces a shadow ray passes through; behind more it is dark.
const MOST_FILTERS: usize = 64;

/// The most cut-away parts of trimmed patches a ray passes through before it is taken to
/// meet nothing.
const MOST_TRIMMED: usize = 64;

/// The most surfaces a ray that meets a solid gathers on from there (`RayScene::settle`);
/// crossings beyond are not counted.
const MOST_CROSSED: usize = 256;

/// What sets the rotation of each point's `"samples"` apart for `trace()` and for
/// `transmission()` (so a point's reflection and its shadow do not share a pattern).
const TRACE_SALT: u32 = 0x7472_6163;
const TRANSMISSION_SALT: u32 = 0x7472_6e73;

/// A ray's hit made ready to shade: the lane that cast it (or for `gather`, its slot
/// among the loop's rays), the primitive met, the region of one micropolygon around the
/// hit, which of its four corners the hit is, and the ray's origin.
#[derive(Clone, Copy)]
pub(super) struct Met<'a> {
    pub lane: usize,
    pub prim: usize,
    pub region: Region<'a>,
    pub corner: usize,
    pub origin: [f32; 3],
}

impl RayScene {
    /// The object a hit is on.
    fn object(&self, hit: &Hit) -> &RayObject {
        &self.objects[hit.instance.unwrap_or(0) as usize][hit.geometry as usize]
    }

    /// The place of the primitive a hit is on.
    pub(super) fn prim_of(&self, hit: &Hit) -> usize {
        self.object(hit).prim
    }

    /// How many points along each side of the grid a hit on `prim` is shaded on: 2 (the
    /// hit and its neighbours), or 1 where its shaders need no neighbours (`alone`).
    pub(super) fn side(&self, prim: usize) -> usize {
        if self.alone[prim] {
            1
        } else {
            2
        }
    }

    /// How many points a hit on `prim` has on the grid its batch is shaded on.
    pub(super) fn points_per_hit(&self, prim: usize) -> usize {
        self.side(prim) * self.side(prim)
    }

    /// What `ray` meets, made ready to shade for `lane` (`origin` where the ray's segment
    /// began), and how far along the ray.
    pub(super) fn meet(&self, ray: &Ray, lane: usize, origin: [f32; 3]) -> Option<(Met<'_>, f32)> {
        let hit = self.intersect(ray)?;
        let (region, corner, prim) = self.around(&hit);
        let met = Met {
            lane,
            prim,
            region,
            corner,
            origin,
        };
        Some((met, hit.t))
    }

    /// The nearest hit along `ray` that is not where a trim cuts its primitive away (those
    /// are passed through, as the camera sees through them), nor a solid's surface where
    /// the solid does not show.
    pub(super) fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut on = *ray;
        for _ in 0..MOST_TRIMMED {
            let hit = self.accel.intersect(&on)?;
            if !self.trimmed || self.kept(&hit) {
                if self.solids.is_empty() {
                    return Some(hit);
                }
                return match self.leaf(&hit) {
                    Some(_) => self.settle(ray, hit),
                    None => Some(hit),
                };
            }
            on.tnear = hit.t.next_up();
        }
        None
    }

    /// The primitive solid a hit's surface bounds, if any.
    fn leaf(&self, hit: &Hit) -> Option<u32> {
        self.leaves[self.prim_of(hit)]
    }

    /// What `ray` meets, its first hit (`first`) on a solid's surface: the hits from there
    /// on are gathered to infinity. A solid's surfaces are closed, so the ray starts
    /// inside a primitive solid where it crosses its surface an odd number of times; from
    /// there the hits are walked near to far, and the first that is no solid's, or where
    /// crossing changes its solid's expression, is met (within the ray's `tfar`).
    fn settle(&self, ray: &Ray, first: Hit) -> Option<Hit> {
        // On past each hit by a part of its distance (`PAST`): a ray on from just
        // past it met the same triangle again, a crossing counted twice.
        let past = |t: f32| (t + t.abs() * PAST).max(t.next_up());
        let mut hits = vec![first];
        let mut on = Ray {
            tnear: past(first.t),
            tfar: f32::INFINITY,
            ..*ray
        };
        while hits.len() < MOST_CROSSED {
            let Some(hit) = self.accel.intersect(&on) else {
                break;
            };
            on.tnear = past(hit.t);
            if !self.trimmed || self.kept(&hit) {
                hits.push(hit);
            }
        }
        let mut inside = vec![false; self.solids.len()];
        for leaf in hits.iter().filter_map(|h| self.leaf(h)) {
            inside[leaf as usize] = !inside[leaf as usize];
        }
        hits.into_iter()
            .take_while(|h| h.t <= ray.tfar)
            .find(|h| match self.leaf(h) {
                None => true,
                Some(leaf) => {
                    let into = !inside[leaf as usize];
                    self.solids.crosses(leaf, into, &mut inside)
                }
            })
    }

    /// The geometric normal of the surface where `hit` is, in its primitive's object
    /// space (as diced, before any displacement), and the primitive's place.
    pub(super) fn normal_at(&self, hit: &Hit) -> ([f32; 3], usize) {
        let object = self.object(hit);
        let p = &object.grids[hit.primitive as usize].piece;
        let u = p.u[0] + hit.u * (p.u[1] - p.u[0]);
        let v = p.v[0] + hit.v * (p.v[1] - p.v[0]);
        let region = Region {
            of: p,
            u: [u, u],
            v: [v, v],
        };
        let (d, _) = chiaro_geom::Piece::dice_blocks(&[region], 1);
        let ng = [d.ng[0], d.ng[1], d.ng[2]];
        d.recycle();
        (ng, object.prim)
    }

    /// Whether a hit is on a part of its primitive that its trim (if any) keeps.
    fn kept(&self, hit: &Hit) -> bool {
        let p = &self.object(hit).grids[hit.primitive as usize].piece;
        let Some(trim) = &p.trim else {
            return true;
        };
        let [u0, u1, v0, v1] = p.window;
        let u = p.u[0] + hit.u * (p.u[1] - p.u[0]);
        let v = p.v[0] + hit.v * (p.v[1] - p.v[0]);
        trim.kept(u0 + u * (u1 - u0), v0 + v * (v1 - v0))
    }

    /// Whether a shadow ray's walk must look at each surface it meets: some let part of
    /// the light through, some are trimmed, or some are solids' surfaces.
    pub(super) fn walks(&self) -> bool {
        self.filtered || self.trimmed || !self.solids.is_empty()
    }

    /// The region of one micropolygon at the camera's rate with the hit at a corner, in
    /// the hit primitive's parameters; which corner; the primitive. A hit shaded alone is
    /// the first corner of a region reaching on from it (past the surface's edge, maybe:
    /// only that corner is diced, the region's size is its steps `du` and `dv`).
    fn around(&self, hit: &Hit) -> (Region<'_>, usize, usize) {
        let object = self.object(hit);
        let grid = &object.grids[hit.primitive as usize];
        let p = &grid.piece;
        let (u, v) = (
            p.u[0] + hit.u * (p.u[1] - p.u[0]),
            p.v[0] + hit.v * (p.v[1] - p.v[0]),
        );
        // The micropolygon reaches on from the hit, or back where the surface ends.
        let span = |x: f32, step: f32| {
            if x + step <= 1.0 {
                ([x, x + step], 0)
            } else {
                ([x - step, x], 1)
            }
        };
        let ((u, cu), (v, cv)) = if self.alone[object.prim] {
            (([u, u + grid.step.0], 0), ([v, v + grid.step.1], 0))
        } else {
            (span(u, grid.step.0), span(v, grid.step.1))
        };
        (Region { of: p, u, v }, 2 * cv + cu, object.prim)
    }
}

/// A ray of `trace()` on its way: the point it answers for, where its segment starts
/// (the origin, or the surface it went on past), its share of the point's answer and what
/// the surfaces it went through let through of what it meets next.
pub(super) struct Onward {
    lane: usize,
    ray: Ray,
    from: [f32; 3],
    share: f32,
    through: [f32; 3],
}

/// The most surfaces a ray goes on through (PRMan's ray continuation); what lies behind
/// more is black.
pub(super) const MOST_LAYERS: usize = 64;

/// How far past a hit, for its distance, a ray goes on.
pub(super) const PAST: f32 = 1e-5;

/// Below this much light let through from beyond, a ray stops.
pub(super) const DARK: f32 = 1e-4;

/// Hits shaded in one run of a primitive's shaders at most: a point can cast hundreds of
/// rays (`"samples"`), and a run's registers grow with its points.
pub(super) const BATCH: usize = 1024;

/// The runs of `hits` (sorted by primitive) shaded together: one primitive's, `most` at
/// most.
pub(super) fn batches(hits: &[Met<'_>], most: usize) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < hits.len() {
        let prim = hits[start].prim;
        let end = (start..hits.len().min(start + most))
            .find(|&i| hits[i].prim != prim)
            .unwrap_or(hits.len().min(start + most));
        out.push(start..end);
        start = end;
    }
    out
}

/// What is said of an optional parameter `Reach` does not take.
pub(super) fn unheeded(function: &str, param: &Param<'_>) -> String {
    match (param.name.as_str(), &param.text) {
        ("hitmode", Some(text)) => format!(
            "{function}() knows the hit modes \"default\", \"shader\" and \"primitive\", not \"{text}\": its hits give what the surfaces met say"
        ),
        (name @ ("hitmode" | "label" | "subset"), None) => format!(
            "{function}() takes a string for \"{name}\": the parameter is passed over"
        ),
        (name, _) => format!(
            "{function}() does not heed \"{name}\" yet (its rays meet everything visible to them)"
        ),
    }
}

/// What a ray may meet, from a call's optional parameters: `"bias"` and `"maxdist"` (per
/// point), its `"label"`, `"hitmode"` and `"subset"`; the others are said not to be heeded
/// yet.
pub(super) struct Reach<'a> {
    bias: Option<Src<'a>>,
    maxdist: Option<Src<'a>>,
    label: String,
    hits: Option<HitMode>,
    subset: Option<String>,
}

impl<'a> Reach<'a> {
    /// The parameters of `call` from argument `first` on, and how its rays spread.
    fn of(call: &mut RendererCall<'a>, first: usize) -> (Reach<'a>, Blur<'a>) {
        let mut reach = Reach::new();
        let mut blur = Blur::default();
        for param in optional(&call.args, &call.strings, first) {
            match param.name.as_str() {
                "samples" => blur.samples = Some(param.value),
                "samplecone" => blur.cone = Some(param.value),
                _ => {
                    if !reach.heeds(&param) {
                        call.said.push(unheeded(call.function, &param));
                    }
                }
            }
        }
        (reach, blur)
    }

    pub(super) fn new() -> Reach<'a> {
        Reach {
            bias: None,
            maxdist: None,
            label: String::new(),
            hits: None,
            subset: None,
        }
    }

    /// Takes an optional parameter if it is one of these; whether it was.
    pub(super) fn heeds(&mut self, param: &Param<'a>) -> bool {
        match param.name.as_str() {
            "bias" => self.bias = Some(param.value),
            "maxdist" => self.maxdist = Some(param.value),
            "label" if param.text.is_some() => self.label = param.text.clone().unwrap_or_default(),
            "subset" if param.text.is_some() => self.subset = param.text.clone(),
            "hitmode" => match param.text.as_deref().and_then(HitMode::named) {
                Some(mode) => self.hits = mode,
                None => return false,
            },
            _ => return false,
        }
        true
    }

    /// The mask of the call's rays of `kind` (`TRACE` or `SHADOW`): into its `"subset"`
    /// of the scene's groups, where it names one (an empty one names none).
    pub(super) fn mask(&self, scene: &super::RayScene, kind: u32) -> u32 {
        match self.subset.as_deref().map(str::trim) {
            Some(subset) if !subset.is_empty() => scene.sets.subset(subset, kind),
            _ => kind,
        }
    }

    /// The tracer whose rays carry the call's label and hit mode (none where it gives
    /// none: neither is handed down to the rays of the hits' own calls).
    pub(super) fn casting<'b>(&'b self, tracer: &Tracer<'b>) -> Tracer<'b> {
        Tracer {
            label: &self.label,
            hits: self.hits,
            ..*tracer
        }
    }

    /// The `"subset"` the call names, if any.
    pub(super) fn subset(&self) -> Option<&str> {
        self.subset.as_deref()
    }

    /// The `"hitmode"` the call gives, if any.
    pub(super) fn hit_mode(&self) -> Option<HitMode> {
        self.hits
    }

    /// The bias at `lane`, the attribute's where the call gives none.
    pub(super) fn bias(&self, lane: usize, otherwise: f32) -> f32 {
        self.bias.map_or(otherwise, |b| b.get::<1>(lane)[0])
    }

    /// How far a ray from `lane` may go.
    pub(super) fn far(&self, lane: usize) -> f32 {
        self.maxdist
            .map_or(f32::INFINITY, |d| d.get::<1>(lane)[0].max(0.0))
    }
}

/// The most rays a point that `"samples"` may ask for.
const MOST_SAMPLES: f32 = 1024.0;

/// `"samples"` and `"samplecone"` of `trace()` and `transmission()` (PRMan 11-13): rays a
/// point, spread evenly over the solid angle of the cone of that half-angle (radians)
/// around the call's direction, stratified and rotated per point (`hammersley.rs`), and
/// their answers averaged: blurred reflections, soft shadows from a point. Without a cone,
/// one ray along the direction, whatever `"samples"` says.
#[derive(Default)]
struct Blur<'a> {
    samples: Option<Src<'a>>,
    cone: Option<Src<'a>>,
}

impl Blur<'_> {
    /// How `lane`'s rays from `org` spread around `d`, told apart from another call's by
    /// `salt`.
    fn at(&self, lane: usize, org: [f32; 3], d: [f32; 3], salt: u32) -> Spreading {
        let rays = self.samples.map_or(1, |s| {
            s.get::<1>(lane)[0].round().clamp(1.0, MOST_SAMPLES) as usize
        });
        let angle = self.cone.map_or(0.0, |c| {
            c.get::<1>(lane)[0].clamp(0.0, std::f32::consts::PI)
        });
        let axes = if angle > 0.0 { frame_around(d) } else { None };
        let cone = axes.map(|axes| Cone {
            axes,
            cos_max: angle.cos(),
            by: hammersley::rotation(org, salt),
            length: (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
        });
        // Without a cone every ray would be the first: one is cast (the standard shadow
        // lights ask for 16 of them).
        let rays = if cone.is_some() { rays } else { 1 };
        Spreading { rays, d, cone }
    }
}

/// One point's rays (`Blur::at`): how many, and their directions, as long as the call's.
struct Spreading {
    rays: usize,
    d: [f32; 3],
    cone: Option<Cone>,
}

/// A point's cone: its axes, the cosine of its half-angle, the rotation of the point's
/// samples, and the length of the call's direction.
struct Cone {
    axes: [[f32; 3]; 3],
    cos_max: f32,
    by: (f32, f32),
    length: f32,
}

impl Spreading {
    /// Ray `r`'s direction: the call's own without a cone.
    fn direction(&self, r: usize) -> [f32; 3] {
        match &self.cone {
            None => self.d,
            Some(c) => {
                let base = hammersley::base(r as u32, self.rays as u32);
                let square = hammersley::rotated(base, c.by);
                in_cone(c.axes, c.cos_max, Spread::Uniform, square).map(|x| x * c.length)
            }
        }
    }
}

/// Whether no sample will see the results at `lane` (`Grid::hidden`): its rays are not
/// cast.
fn hidden(grid: &Grid, lane: usize) -> bool {
    grid.hidden.get(lane).copied().unwrap_or(false)
}

impl<'a> Tracer<'a> {
    /// The rays of the shaders of a camera's grid (or camera ray) of primitive `from`:
    /// at level 0, `max_depth` the most in a row.
    pub(crate) fn of_camera(
        scene: &'a RayScene,
        (prims, hider): (&'a [Primitive<'a>], &'a Hider<'a>),
        from: usize,
        max_depth: u32,
    ) -> Tracer<'a> {
        Tracer {
            scene,
            prims,
            hider,
            from,
            depth: 0,
            max_depth,
            leads: None,
            label: "",
            hits: None,
            diffuse_depth: 0,
            diffuse_rays: false,
        }
    }

    /// Answers `trace(P, R)` into the call's colour result: black at the points no sample
    /// sees.
    pub(crate) fn trace(&self, call: &mut RendererCall<'_>, frame: &mut FrameServices<'_>) {
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        let (reach, blur) = Reach::of(call, 2);
        let (Some((_, from)), Some((_, along))) = (call.args.first(), call.args.get(1)) else {
            return;
        };
        let (from, along) = (*from, *along);
        let Some((layout, out)) = call.result.as_mut() else {
            return;
        };
        let (plane, comps) = (layout.plane(n), layout.comps.min(3));
        blacken(out, (plane, comps), &lanes);
        let rays = self.prims[self.from].attributes.rays;
        if !self.may_cast() {
            return;
        }
        let lanes: Vec<usize> = lanes
            .into_iter()
            .filter(|&i| !hidden(call.grid, i))
            .collect();
        // A neighbour casts its own ray only when its hit does not run here.
        let active = |i: usize| lanes.binary_search(&i).is_ok();
        let (casting, following): (Vec<usize>, Vec<usize>) = match self.leads {
            Some(leads) => lanes
                .iter()
                .partition(|&&i| leads[i] == i || !active(leads[i])),
            None => (lanes, Vec::new()),
        };
        let mut onward = Vec::with_capacity(casting.len());
        let mask = reach.mask(self.scene, super::TRACE);
        for &lane in &casting {
            let (org, d) = (from.get::<3>(lane), along.get::<3>(lane));
            let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if !(length > 0.0 && length.is_finite() && org.iter().all(|x| x.is_finite())) {
                continue;
            }
            let spreading = blur.at(lane, org, d.map(|x| x / length), TRACE_SALT);
            let share = 1.0 / spreading.rays as f32;
            for r in 0..spreading.rays {
                let dir = spreading.direction(r);
                onward.push(Onward {
                    lane,
                    ray: Ray {
                        org,
                        dir,
                        tnear: reach.bias(lane, rays.bias),
                        tfar: reach.far(lane),
                        mask,
                    },
                    from: org,
                    share,
                    through: [1.0; 3],
                });
            }
        }
        let casting = reach.casting(self);
        for _ in 0..MOST_LAYERS {
            if onward.is_empty() {
                break;
            }
            onward = casting.trace_layer(onward, (&mut out[..], plane, comps), frame);
        }
        if let Some(leads) = self.leads {
            for i in following {
                for k in 0..comps {
                    out[k * plane + i] = out[k * plane + leads[i]];
                }
            }
        }
    }

    /// Casts `trace()`'s rays, adds what they meet to the result (`out`, `comps` planes of
    /// `plane` floats), and gives back those that go on past a surface letting light
    /// through, as PRMan continues them: from the hit, on along the ray, with what lies
    /// behind weighed by one less the surface's `Oi`.
    fn trace_layer(
        &self,
        rays: Vec<Onward>,
        (out, plane, comps): (&mut [f32], usize, usize),
        frame: &mut FrameServices<'_>,
    ) -> Vec<Onward> {
        let mut met: Vec<(Met<'_>, usize, f32)> = Vec::with_capacity(rays.len());
        for (i, o) in rays.iter().enumerate() {
            if let Some((m, t)) = self.scene.meet(&o.ray, o.lane, o.from) {
                met.push((m, i, t));
            }
        }
        let counts = &self.scene.counts;
        counts.traced.fetch_add(rays.len(), Relaxed);
        counts.hits.fetch_add(met.len(), Relaxed);
        // By primitive, point and ray: each hit's place among `met` (which follows the
        // rays' order) makes the keys unique, so the order is a stable sort's. The keys are
        // sorted alone and the hits moved once: sorting the hits themselves, 80 bytes each,
        // was a hundredth of `rays_hd`.
        let mut keys: Vec<(usize, usize, usize)> = met
            .iter()
            .enumerate()
            .map(|(j, (m, _, _))| (m.prim, m.lane, j))
            .collect();
        keys.sort_unstable();
        let (hits, cast): (Vec<Met<'_>>, Vec<(usize, f32)>) = keys
            .iter()
            .map(|&(_, _, j)| {
                let (m, i, t) = met[j];
                (m, (i, t))
            })
            .unzip();
        let mut next = Vec::new();
        for batch in batches(&hits, BATCH) {
            let group = &hits[batch.clone()];
            let mut s = self.shade_traced(group, frame);
            self.through_volumes(group, &mut s, frame);
            let per = self.scene.points_per_hit(group[0].prim);
            let points = per * group.len();
            for (b, (m, &(i, t))) in group.iter().zip(&cast[batch]).enumerate() {
                let o = &rays[i];
                let k = per * b + m.corner;
                let mut through = [0.0f32; 3];
                for c in 0..3 {
                    let (ci, oi) = (s.ci[c * points + k], s.oi[c * points + k]);
                    if c < comps {
                        out[c * plane + m.lane] += o.share * o.through[c] * ci;
                    }
                    through[c] = o.through[c] * (1.0 - oi.clamp(0.0, 1.0));
                }
                if through.iter().any(|x| *x > DARK) {
                    let r = &o.ray;
                    next.push(Onward {
                        ray: Ray {
                            // On past the hit by a hundred-thousandth of its distance (the
                            // triangle test took a hit a rounding past `tnear` again).
                            tnear: t + t.abs() * PAST,
                            ..*r
                        },
                        from: std::array::from_fn(|c| r.org[c] + t * r.dir[c]),
                        through,
                        ..*o
                    });
                }
            }
            s.recycle();
        }
        next
    }

    /// Answers `transmission(Psrc, Pdst)` into the call's colour result: unshadowed at the
    /// points no sample sees.
    pub(crate) fn transmission(&self, call: &mut RendererCall<'_>) {
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        let (reach, blur) = Reach::of(call, 2);
        if reach.hits == Some(HitMode::Shader) {
            call.said.push(format!(
                "{}() does not run the shaders of what it meets yet (\"hitmode\" \"shader\"): their `Opacity` is taken, as \"primitive\" asks",
                call.function
            ));
        }
        let (Some((_, from)), Some((_, to))) = (call.args.first(), call.args.get(1)) else {
            return;
        };
        let (from, to) = (*from, *to);
        let Some((layout, out)) = call.result.as_mut() else {
            return;
        };
        let (plane, comps) = (layout.plane(n), layout.comps.min(3));
        let attribute = self.prims[self.from].attributes.rays.bias;
        let mut cast = 0;
        let mask = reach.mask(self.scene, super::SHADOW);
        for &lane in &lanes {
            let (org, end) = (from.get::<3>(lane), to.get::<3>(lane));
            let dir = [end[0] - org[0], end[1] - org[1], end[2] - org[2]];
            let length = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
            let bias = reach.bias(lane, attribute);
            // Neither end's own surface shadows the segment: it is shortened by the bias
            // at both. Past `"maxdist"` nothing shadows it.
            let light = if length <= 2.0 * bias || !length.is_finite() || hidden(call.grid, lane) {
                [1.0; 3]
            } else {
                // Each ray as long as the segment, so its parameter runs from 0 to 1.
                let spreading = blur.at(lane, org, dir, TRANSMISSION_SALT);
                let share = 1.0 / spreading.rays as f32;
                let mut light = [0.0; 3];
                for r in 0..spreading.rays {
                    cast += 1;
                    let through = self.through(Ray {
                        org,
                        dir: spreading.direction(r),
                        tnear: bias / length,
                        tfar: (1.0 - bias / length).min(reach.far(lane) / length),
                        mask,
                    });
                    for k in 0..3 {
                        light[k] += share * through[k];
                    }
                }
                light
            };
            for k in 0..comps {
                out[k * plane + lane] = light[k];
            }
        }
        self.scene.counts.shadow.fetch_add(cast, Relaxed);
    }

    /// The light a shadow ray lets through to its `tfar`: none past a primitive that stops
    /// shadows, one less the `Opacity` of each that filters them (`"transmission" "Os"`).
    fn through(&self, mut ray: Ray) -> [f32; 3] {
        if !self.scene.walks() {
            return if self.scene.accel.occluded(&ray) {
                [0.0; 3]
            } else {
                [1.0; 3]
            };
        }
        let mut light = [1.0f32; 3];
        for _ in 0..MOST_FILTERS {
            let Some(h) = self.scene.intersect(&ray) else {
                return light;
            };
            let Some(through) = super::passes_light(&self.prims[self.scene.prim_of(&h)]) else {
                return [0.0; 3];
            };
            light = std::array::from_fn(|k| light[k] * through[k]);
            if light.iter().all(|x| *x <= 0.0) {
                break;
            }
            // On past the hit: the surface met again at the same distance (through an edge
            // its two triangles share) is not counted twice.
            ray.tnear = h.t.next_up();
        }
        [0.0; 3]
    }

    /// `environment("raytrace", R)`: what a ray from the shader's `P` along `R` meets, as
    /// `trace` answers (whether it answered: not without `P`).
    pub(crate) fn environment(
        &self,
        call: &mut RendererCall<'_>,
        frame: &mut FrameServices<'_>,
    ) -> bool {
        let (Some(p), Some(&(layout, r))) = (call.global("P"), call.args.get(1)) else {
            return false;
        };
        let point = Layout {
            base: chiaro_bytecode::Base::Point,
            ..layout
        };
        let strings: Vec<Option<String>> = std::iter::repeat_n(None, 2)
            .chain(call.strings.iter().skip(2).cloned())
            .collect();
        let mut traced = RendererCall {
            function: "environment",
            signature: call.signature,
            args: [(point, p), (layout, r)]
                .into_iter()
                .chain(call.args.iter().skip(2).copied())
                .collect(),
            channels: vec![0; strings.len()],
            strings,
            result: call.result.take(),
            lanes: call.lanes,
            grid: call.grid,
            globals: Vec::new(),
            said: Vec::new(),
            outputs: Vec::new(),
        };
        self.trace(&mut traced, frame);
        call.result = traced.result.take();
        call.said.append(&mut traced.said);
        true
    }

    /// Whether rays from here may be cast: not at `Option "trace" "maxdepth"` or the
    /// calling surface's `"maxspeculardepth"`.
    pub(super) fn may_cast(&self) -> bool {
        let rays = self.prims[self.from].attributes.rays;
        self.depth < self.max_depth.min(rays.max_specular_depth)
    }

    /// The frame's services for shaders run where this tracer's rays end: their own rays
    /// one level deeper, cast from the primitive `from`, the hits' `leads` casting for
    /// their neighbours (see `leads`).
    pub(super) fn deeper<'b>(
        &self,
        frame: &FrameServices<'b>,
        leads: Option<&'b [usize]>,
    ) -> FrameServices<'b>
    where
        'a: 'b,
    {
        self.at_level(frame, leads, self.depth + 1)
    }

    /// `deeper`, with the rays at `depth`.
    fn at_level<'b>(
        &self,
        frame: &FrameServices<'b>,
        leads: Option<&'b [usize]>,
        depth: u32,
    ) -> FrameServices<'b>
    where
        'a: 'b,
    {
        FrameServices {
            options: frame.options,
            camera: frame.camera,
            state: frame.state,
            printed: String::new(),
            tracer: Some(Tracer {
                depth,
                leads,
                diffuse_depth: self.diffuse_depth + u32::from(self.diffuse_rays),
                diffuse_rays: false,
                ..*self
            }),
            report: Report::new(),
            textures: frame.textures,
        }
    }

    /// Shades the hits of one primitive (`group`), hit `b` at point `per × b + corner`
    /// (`per` its points a hit, `RayScene::points_per_hit`):
    /// its shaders run keeping `channels`, or with `None` it is only displaced; their rays
    /// are one level deeper than these.
    pub(super) fn shade(
        &self,
        group: &[Met<'_>],
        channels: Option<&[Channel]>,
        frame: &mut FrameServices<'_>,
    ) -> Surfaced {
        self.shade_at(group, channels, frame, self.depth + 1)
    }

    /// What hits on `prim` of rays at `depth` give: camera rays' are shaded (PRMan's
    /// `"camerahitmode"`, whose `"primitive"` is not heeded yet); reflections' and diffuse
    /// rays' as their call or the surface met says.
    pub(super) fn hit_mode(&self, prim: usize, depth: u32) -> HitMode {
        let rays = self.prims[prim].attributes.rays;
        match depth {
            0 => HitMode::Shader,
            _ => self.hits.unwrap_or(if self.diffuse_rays {
                rays.diffuse_hits
            } else {
                rays.specular_hits
            }),
        }
    }

    /// `shade`, with the shaders' rays at `depth` (0 for what camera rays meet, as on the
    /// camera's grids).
    pub(super) fn shade_at(
        &self,
        group: &[Met<'_>],
        channels: Option<&[Channel]>,
        frame: &mut FrameServices<'_>,
        depth: u32,
    ) -> Surfaced {
        let prim = group[0].prim;
        let regions: Vec<Region<'_>> = group.iter().map(|m| m.region).collect();
        let (side, per) = (self.scene.side(prim), self.scene.points_per_hit(prim));
        let n = per * group.len();
        let mut origins = buffers::take(3 * n);
        for (b, m) in group.iter().enumerate() {
            for k in 0..3 {
                origins[k * n + per * b..k * n + per * (b + 1)].fill(m.origin[k]);
            }
        }
        let leads: Vec<usize> = group
            .iter()
            .enumerate()
            .flat_map(|(b, m)| std::iter::repeat_n(per * b + m.corner, per))
            .collect();
        let mode = self.hit_mode(prim, depth);
        let mut deeper = Tracer {
            from: prim,
            ..*self
        }
        .at_level(frame, Some(&leads), depth);
        let mut report = Report::new();
        let s = self.hider.shade_blocks(
            &self.prims[prim],
            (&regions, side),
            (&origins, mode),
            channels,
            &mut deeper,
            &mut report,
        );
        frame.printed.push_str(&deeper.printed);
        frame.report.merge(report);
        frame.report.merge(deeper.report);
        buffers::give(origins);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parameter_not_taken_is_said_with_what_is_wrong_with_it() {
        let layout = Layout {
            base: chiaro_bytecode::Base::Float,
            comps: 1,
            len: 1,
            array: false,
            varying: false,
        };
        let one = [1.0f32];
        let param = |name: &str, text: Option<&str>| Param {
            name: name.to_owned(),
            value: Src::new(&one, &layout, 1),
            text: text.map(str::to_owned),
        };
        let mut reach = Reach::new();
        for (name, text) in [
            ("label", "mirror"),
            ("subset", "walls"),
            ("hitmode", "primitive"),
        ] {
            assert!(reach.heeds(&param(name, Some(text))), "{name}");
        }
        assert_eq!(
            (reach.label.as_str(), reach.subset.as_deref(), reach.hits),
            ("mirror", Some("walls"), Some(HitMode::Primitive))
        );
        for (name, text, said) in [
            ("hitmode", Some("mirror"), "knows the hit modes"),
            ("subset", None, "takes a string for \"subset\""),
            ("hitsides", Some("front"), "does not heed \"hitsides\" yet"),
        ] {
            let p = param(name, text);
            assert!(!reach.heeds(&p), "{name}");
            assert!(unheeded("trace", &p).contains(said), "{name}");
        }
    }
}
