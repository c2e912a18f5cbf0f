//! `occlusion(P, N, samples, ...)` and `indirectdiffuse(P, N, samples, ...)` (PRMan 13,
//! Pixie): the share of the hemisphere around `N` that something visible to diffuse rays
//! hides within `"maxdist"`, cosine-weighted as the light a matte surface takes is, and
//! the light the hemisphere brings (the shaded colours of what its rays meet, and the
//! `"environmentmap"` where they meet nothing), as a mean: a white sky all round gives 1.
//! Each point's rays are laid out in strata (`hemisphere.rs`).
//!
//! Where the calling primitive's `Attribute "irradiance" "maxerror"` (or the call's) is
//! above nought, the answers are cached (`irradiance.rs`): a point within reach of records
//! already worked out reads them, the others become records (`records.rs`), so a floor
//! needs a few hundred hemispheres where it has tens of thousands of points.
//! `"maxpixeldist"` bounds a record's reach in pixels where it is. A `maxerror` of 0
//! works out every point (the brute-force answer). `"handle"` and `"filemode"` keep a
//! cache in a file between frames (`irradiance.rs`).
//!
//! Of the optional parameters (read in `diffuse.rs`), `"bias"`, `"maxdist"`,
//! `"coneangle"`, `"distribution"`, `"samplebase"` (PRMan's jitter of the rays' origins,
//! heeded as nought), `"label"`, `"subset"`, `"hitmode"`, `"hitsides"`,
//! `"environmentmap"`, `"environmentspace"`, `"falloff"`, `"falloffmode"`, `"maxerror"` and
//! `"maxpixeldist"` are heeded; the others are said once.

use chiaro_bvh::Ray;
use chiaro_math::Matrix4;
use chiaro_vm::RendererCall;
use std::sync::atomic::Ordering::Relaxed;

use super::cone::frame_around;
use super::diffuse::{Settings, Sides};
use super::hemisphere::{Brought, Strata};
use super::records::{clamp_neighbours, inside_out, Fresh, Open, Point};
use super::sky::{Sampler, Sky};
use super::trace::{batches, Met, BATCH};
use super::Tracer;
use crate::calls::visited;
use crate::hammersley;
use crate::irradiance::{Blend, Estimate, Key, Record};
use crate::scene::FrameServices;

/// Which of the two a call is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Asked {
    Occlusion,
    Indirect,
}

impl Asked {
    pub(super) fn name(self) -> &'static str {
        match self {
            Asked::Occlusion => "occlusion",
            Asked::Indirect => "indirectdiffuse",
        }
    }
}

/// The most rays a point's hemisphere takes.
const MOST_SAMPLES: usize = 4096;

/// What sets the jitter of a point's strata apart from other calls'.
const SALT: u32 = 0x6869_7273;

/// The irradiance attributes' defaults: PRMan's `"maxpixeldist"`, and a `"maxerror"`
/// above PRMan's 0.5, as each point here reads several records (`irradiance.rs`): on
/// `occlusion_hd` it is within 1.7 % RMS of the 1024-ray brute-force answer with a
/// twentieth of the rays.
const MAXERROR: f32 = 0.7;
const MAXPIXELDIST: f32 = 20.0;

/// The least validity radius of a record, in pixels where it is: in a crease, where what
/// the rays meet is near, records stop growing more numerous than the points.
const LEAST_PIXELS: f32 = 1.5;

/// How many times at most a grid's points not yet reached are given records, after
/// neighbour clamping shrinks some.
const ROUNDS: usize = 2;

/// How a call's rays are cast.
struct Aim<'s> {
    strata: &'s Strata,
    sky: Option<&'s Sky<'s>>,
    settings: &'s Settings<'s>,
    maxdist: f32,
    bias: f32,
    mask: u32,
    asked: Asked,
}

impl Aim<'_> {
    /// The call's ray from `org` along `dir`.
    fn ray(&self, org: [f32; 3], dir: [f32; 3]) -> Ray {
        Ray {
            org,
            dir,
            tnear: self.bias,
            tfar: self.maxdist,
            mask: self.mask,
        }
    }
}

/// The rays a call has cast: by slot, what each brought (black where a hit is still to
/// be shaded) and how far it went, the hits to shade (`Met::lane` their slots) and how
/// many met something.
struct Cast<'a> {
    light: Vec<[f32; 3]>,
    distance: Vec<f32>,
    met: Vec<Met<'a>>,
    hits: usize,
}

impl Cast<'_> {
    /// What the rays of the point whose slots begin at `start` brought.
    fn brought<'b>(&'b self, strata: &Strata, frame: [[f32; 3]; 3], start: usize) -> Brought<'b> {
        let end = start + strata.count();
        Brought {
            strata: *strata,
            frame,
            light: &self.light[start..end],
            distance: &self.distance[start..end],
        }
    }
}

impl Tracer<'_> {
    /// Whether diffuse rays may be cast from here: not past `Option "trace" "maxdepth"`
    /// nor the calling surface's `"maxdiffusedepth"`.
    fn may_diffuse(&self) -> bool {
        let rays = self.prims[self.from].attributes.rays;
        self.depth < self.max_depth && self.diffuse_depth < rays.max_diffuse_depth
    }

    /// Answers `occlusion()` or `indirectdiffuse()` into the call's result.
    pub(crate) fn hemisphere(
        &self,
        call: &mut RendererCall<'_>,
        frame: &mut FrameServices<'_>,
        asked: Asked,
    ) {
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        if let Some((layout, out)) = call.result.as_mut() {
            crate::calls::blacken(out, (layout.plane(n), layout.comps), &lanes);
        }
        let settings = Settings::of(call, asked);
        let arg = |i: usize| call.args.get(i).map(|(_, s)| *s);
        let (Some(at), Some(normal), Some(samples)) = (arg(0), arg(1), arg(2)) else {
            return;
        };
        let Some(&first) = lanes.first() else {
            return;
        };
        let samples = samples.get::<1>(first)[0].round().max(0.0) as usize;
        if samples == 0 || !self.may_diffuse() {
            return;
        }
        let strata = Strata::new(samples.min(MOST_SAMPLES), settings.cone, settings.spread);
        let points: Vec<Point> = lanes
            .iter()
            .filter(|&&lane| !call.grid.hidden.get(lane).copied().unwrap_or(false))
            .filter_map(|&lane| {
                let (p, n) = (at.get::<3>(lane), normal.get::<3>(lane));
                let frame = frame_around(n)?;
                p.iter().all(|x| x.is_finite()).then_some(Point {
                    lane,
                    p,
                    n: frame[2],
                })
            })
            .collect();
        // Without its map, occlusion()'s sky is the white one it gives where none is named.
        let instead = match asked {
            Asked::Occlusion => "the sky is taken to be white",
            Asked::Indirect => "rays that meet nothing bring no light",
        };
        let environment = settings.environment.as_deref().and_then(|name| {
            let path = &frame.options.texture_path;
            frame.textures.environment_map(call, (name, path), instead)
        });
        let map = environment
            .as_deref()
            .and_then(|loaded| loaded.as_ref().ok());
        let sampler = map.map(|map| {
            let name = settings.environment.as_deref().unwrap_or_default();
            self.scene.sampler(name, || Sampler::of(map))
        });
        let sky = map.map(|map| {
            let from_map = chiaro_vm::RendererServices::space(frame, &settings.space)
                .unwrap_or(Matrix4::IDENTITY);
            Sky {
                map,
                sampler: sampler.as_ref().and_then(|s| s.as_ref().as_ref()),
                to_map: from_map.inverse().unwrap_or(Matrix4::IDENTITY),
                from_map,
                width: (std::f32::consts::TAU / strata.count() as f32).sqrt(),
            }
        });
        let grid = call.grid;
        let answers = self.answer(
            frame,
            asked,
            &settings,
            (&strata, sky.as_ref()),
            (&points, grid),
            &mut call.said,
        );
        for (at, first, comps) in [
            (settings.sky_out, 0, 3),
            (settings.dir_out, 3, 3),
            (settings.hidden_out, 0, 1),
        ] {
            let Some(at) = at else { continue };
            let mut values = vec![0.0; comps * n];
            for (point, answer) in points.iter().zip(&answers) {
                for k in 0..comps {
                    values[k * n + point.lane] = answer.extra[first + k];
                }
            }
            call.outputs.push((at, values));
        }
        let Some((layout, out)) = call.result.as_mut() else {
            return;
        };
        let (plane, comps) = (layout.plane(n), layout.comps.min(3));
        for (point, answer) in points.iter().zip(answers) {
            for (k, v) in answer.value.iter().take(comps).enumerate() {
                out[k * plane + point.lane] = *v;
            }
        }
    }

    /// The answer at each point: read from the cache where records reach it, else worked
    /// out (and cached where the cache is on).
    fn answer(
        &self,
        frame: &mut FrameServices<'_>,
        asked: Asked,
        settings: &Settings<'_>,
        (strata, sky): (&Strata, Option<&Sky<'_>>),
        (points, grid): (&[Point], &chiaro_vm::Grid),
        said: &mut Vec<String>,
    ) -> Vec<Estimate> {
        let attributes = self.prims[self.from].attributes;
        let number = |name: &str| match attributes.user.get(name) {
            Some(chiaro_vm::Answer::Floats(f)) => f.first().copied(),
            _ => None,
        };
        let text = |name: &str| match attributes.user.get(name) {
            Some(chiaro_vm::Answer::Strings(s)) => s.first().cloned(),
            _ => None,
        };
        let maxerror = settings
            .maxerror
            .or_else(|| number("irradiance:maxerror"))
            .unwrap_or(MAXERROR);
        let maxpixeldist = settings
            .maxpixeldist
            .or_else(|| number("irradiance:maxpixeldist"))
            .unwrap_or(MAXPIXELDIST);
        let first = points.first().map_or(0, |p| p.lane);
        let maxdist = settings.reach.far(first);
        let cache = (maxerror > 0.0).then(|| {
            let handle = text("irradiance:handle").unwrap_or_default();
            let mode = text("irradiance:filemode").unwrap_or_default();
            let key = settings.key(asked, strata, maxdist, handle.clone());
            if handle.is_empty() || mode.is_empty() {
                return self.scene.caches.get(&key, Default::default);
            }
            self.cache_file(frame, (&key, &handle, &mode), maxerror, said)
        });
        // What the frame's records say at each point.
        let (lo, hi) = points.iter().fold(
            ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
            |(lo, hi), q| {
                (
                    std::array::from_fn(|k| lo[k].min(q.p[k])),
                    std::array::from_fn(|k| hi[k].max(q.p[k])),
                )
            },
        );
        let near: Vec<Record> = cache.as_ref().map_or(Vec::new(), |c| {
            c.read().unwrap_or_else(|e| e.into_inner()).within(lo, hi)
        });
        let cached: Vec<Blend> = points
            .iter()
            .map(|q| {
                let mut blend = Blend::default();
                blend.add_all(&near, q.p, q.n, maxerror);
                blend
            })
            .collect();
        // The points the records do not reach enough, deepest inside the grid first
        // (`inside_out`): each becomes a record unless those made before it here reach
        // it. A record's radius is then kept within its neighbours' plus their distance
        // (Křivánek's neighbour clamping): a point on a surface's edge where another
        // stands on it (a wall's foot on the floor) casts its lower rays along the
        // floor's plane, meets nothing there, and would spread that light over the wall.
        // Points it then no longer reaches get records of their own, in a few more rounds.
        let pixel = self.pixel_size();
        let mut fresh: Vec<Fresh> = Vec::new();
        let mut local: Vec<Record> = Vec::new();
        let mut rays = Cast {
            light: Vec::new(),
            distance: Vec::new(),
            met: Vec::new(),
            hits: 0,
        };
        let aim = Aim {
            strata,
            sky,
            settings,
            maxdist,
            bias: settings.reach.bias(first, attributes.rays.bias),
            mask: settings.reach.mask(self.scene, super::DIFFUSE),
            asked,
        };
        let blend = |local: &[Record], i: usize| {
            let mut blend = cached[i];
            blend.add_all(local, points[i].p, points[i].n, maxerror);
            blend
        };
        let order = inside_out(points, grid);
        for _ in 0..ROUNDS {
            let before = fresh.len();
            for &i in &order {
                let point = &points[i];
                if cache.is_some() && blend(&local, i).enough() {
                    continue;
                }
                let Some(axes) = frame_around(point.n) else {
                    continue;
                };
                let start = rays.light.len();
                let open = self.cast_hemisphere(&aim, point, axes, &mut rays);
                let size = point.p[2].abs() * pixel.0 + pixel.1;
                let bounds = (LEAST_PIXELS * size, maxpixeldist * size);
                let strata_record = rays.brought(strata, axes, start).record(point.p, bounds);
                let record = open.with(strata_record, asked);
                local.push(record);
                fresh.push(Fresh {
                    point: i,
                    start,
                    bounds,
                    open,
                    record,
                });
            }
            if cache.is_none() || fresh.len() == before {
                break;
            }
            if !clamp_neighbours(&mut fresh, before, &near, maxerror) {
                break;
            }
            local = fresh.iter().map(|f| f.record).collect();
        }
        self.scene
            .counts
            .traced
            .fetch_add(rays.light.len(), Relaxed);
        self.scene.counts.hits.fetch_add(rays.hits, Relaxed);
        if !rays.met.is_empty() {
            let mut met = std::mem::take(&mut rays.met);
            self.shade_diffuse(&mut met, &mut rays.light, settings, frame);
            // The records' answers and gradients again, with what the hits gave.
            for f in &mut fresh {
                let axes = frame_around(points[f.point].n).unwrap_or([[0.0; 3]; 3]);
                let radius = f.record.radius;
                let record = rays
                    .brought(strata, axes, f.start)
                    .record(f.record.p, f.bounds);
                f.record = Record {
                    radius,
                    ..f.open.with(record, asked)
                };
            }
            local = fresh.iter().map(|f| f.record).collect();
        }
        let mut answers: Vec<Estimate> = if cache.is_some() {
            (0..points.len())
                .map(|i| blend(&local, i).mean().unwrap_or_default())
                .collect()
        } else {
            let mut answers = vec![Estimate::default(); points.len()];
            for f in &fresh {
                answers[f.point] = Estimate {
                    value: f.record.value,
                    extra: f.record.extra,
                };
            }
            answers
        };
        if settings.dir_out.is_some() {
            for (answer, point) in answers.iter_mut().zip(points) {
                let d = &mut answer.extra[3..6];
                let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if length > 0.0 {
                    d.iter_mut().for_each(|x| *x /= length);
                } else {
                    d.copy_from_slice(&point.n);
                }
            }
        }
        if let Some(cache) = &cache {
            let mut cache = cache.write().unwrap_or_else(|e| e.into_inner());
            for f in &fresh {
                cache.insert(f.record, maxerror);
            }
        }
        answers
    }

    /// The cache of `key`, kept in the file `handle` as `mode` says (`"r"`, `"w"`,
    /// `"rw"`): read when first asked for, written when the frame is done. What cannot be
    /// read is said and the cache starts empty.
    fn cache_file(
        &self,
        frame: &mut FrameServices<'_>,
        (key, handle, mode): (&Key, &str, &str),
        maxerror: f32,
        said: &mut Vec<String>,
    ) -> std::sync::Arc<std::sync::RwLock<crate::irradiance::Cache>> {
        let from_world =
            chiaro_vm::RendererServices::space(frame, "world").unwrap_or(Matrix4::IDENTITY);
        let to_world = from_world.inverse().unwrap_or(Matrix4::IDENTITY);
        let textures = frame.textures;
        let path = &frame.options.texture_path;
        let mut problem = None;
        let cache = self.scene.caches.get(key, || {
            if !mode.contains('r') {
                return Default::default();
            }
            let found = textures.made_file(handle, path);
            crate::irradiance::Cache::read(&found, &from_world, maxerror).unwrap_or_else(|why| {
                problem = Some(format!(
                    "cannot read the irradiance cache {} ({why}): it starts empty",
                    found.display()
                ));
                Default::default()
            })
        });
        said.extend(problem);
        if mode.contains('w') {
            let written = crate::irradiance::Written {
                path: textures.output_file(handle),
                to_world,
            };
            self.scene.caches.write_when_done(key, written);
        }
        cache
    }

    /// Casts a point's rays, adding what each brought and how far it went to `rays`.
    fn cast_hemisphere<'s>(
        &'s self,
        aim: &Aim<'_>,
        point: &Point,
        axes: [[f32; 3]; 3],
        rays: &mut Cast<'s>,
    ) -> Open {
        let key = hammersley::key(point.p, SALT);
        let count = aim.strata.count();
        let share = 1.0 / count as f32;
        let mut open = Open::default();
        let sums = aim.settings.sums_sky(aim.asked);
        for s in 0..count {
            let dir = aim
                .strata
                .direction(axes, s, hammersley::jittered(key, s as u32));
            let ray = aim.ray(point.p, dir);
            // What the sky gives a ray of the strata that meets nothing: a white one's
            // light where the call gives no map.
            let seen = |d: [f32; 3]| aim.sky.map_or([1.0; 3], |s| s.seen(d, point.n));
            let (l, d) = match aim.asked {
                Asked::Occlusion => match self.sided(&ray, aim.settings.sides) {
                    Some(hit) => ([aim.settings.hides(hit.t, aim.maxdist); 3], hit.t),
                    None => {
                        if sums {
                            let sky = seen(dir);
                            (0..3).for_each(|c| open.missed[c] += share * sky[c]);
                        }
                        ([0.0; 3], f32::INFINITY)
                    }
                },
                Asked::Indirect => {
                    match self.meet_sided(&ray, aim.settings.sides, rays.light.len(), point.p) {
                        Some((m, t)) => {
                            rays.met.push(m);
                            ([0.0; 3], t)
                        }
                        None => (aim.sky.map_or([0.0; 3], |_| seen(dir)), f32::INFINITY),
                    }
                }
            };
            if d.is_finite() {
                rays.hits += 1;
                open.hidden += share;
            } else {
                (0..3).for_each(|c| open.dir[c] += dir[c]);
            }
            rays.light.push(l);
            rays.distance.push(d);
        }
        if let Some(sky) = aim.sky.filter(|s| sums && s.sampler.is_some()) {
            open.drawn = self.draw_sky(aim, sky, point, count);
        }
        open
    }

    /// The sky that `count` rays drawn from the map's light see from `point` (each a
    /// share of the mean, weighed as `Sky::seen` weighs them): those below its horizon or
    /// meeting something within `"maxdist"` see none.
    fn draw_sky(&self, aim: &Aim<'_>, sky: &Sky<'_>, point: &Point, count: usize) -> [f32; 3] {
        let by = hammersley::rotation(point.p, SALT ^ 0x736b_7921);
        let share = 1.0 / count as f32;
        let mut seen = [0.0f32; 3];
        let mut cast = 0;
        for k in 0..count {
            let square = hammersley::rotated(hammersley::base(k as u32, count as u32), by);
            let Some(dir) = sky.draw(square) else {
                continue;
            };
            let n = point.n;
            if dir[0] * n[0] + dir[1] * n[1] + dir[2] * n[2] <= 0.0 {
                continue;
            }
            cast += 1;
            let ray = aim.ray(point.p, dir);
            if self.sided(&ray, aim.settings.sides).is_none() {
                let light = sky.seen(dir, n);
                (0..3).for_each(|c| seen[c] += share * light[c]);
            }
        }
        self.scene.counts.traced.fetch_add(cast, Relaxed);
        seen
    }

    /// The nearest hit along `ray` on a side of a surface that `sides` stops at: the
    /// others are passed through, as PRMan's `"hitsides"` asks. A surface's front is the
    /// side its normal (after `Orientation`) points to.
    fn sided(&self, ray: &Ray, sides: Sides) -> Option<chiaro_bvh::Hit> {
        if sides == Sides::Both {
            return self.scene.intersect(ray);
        }
        let mut on = *ray;
        for _ in 0..super::trace::MOST_LAYERS {
            let hit = self.scene.intersect(&on)?;
            let (ng, prim) = self.scene.normal_at(&hit);
            let p = &self.prims[prim];
            let normals = p
                .object_to_camera
                .inverse()
                .unwrap_or(Matrix4::IDENTITY)
                .transpose();
            let n = normals.transform_vector(chiaro_math::Vector3::new(ng[0], ng[1], ng[2]));
            let facing = n.x * ray.dir[0] + n.y * ray.dir[1] + n.z * ray.dir[2];
            let front = (facing < 0.0) != p.attributes.inside;
            if front == (sides == Sides::Front) {
                return Some(hit);
            }
            on.tnear = hit.t + hit.t.abs() * super::trace::PAST;
        }
        None
    }

    /// `sided`, the hit made ready to shade (`RayScene::meet`).
    fn meet_sided<'s>(
        &'s self,
        ray: &Ray,
        sides: Sides,
        lane: usize,
        origin: [f32; 3],
    ) -> Option<(Met<'s>, f32)> {
        if sides == Sides::Both {
            return self.scene.meet(ray, lane, origin);
        }
        let hit = self.sided(ray, sides)?;
        let exact = Ray {
            tnear: hit.t * (1.0 - super::trace::PAST),
            tfar: hit.t * (1.0 + super::trace::PAST),
            ..*ray
        };
        self.scene.meet(&exact, lane, origin)
    }

    /// Shades what diffuse rays met (`met`, each by its slot in `light`) and puts the
    /// colour each hit gives in its slot.
    fn shade_diffuse(
        &self,
        met: &mut [Met<'_>],
        light: &mut [[f32; 3]],
        settings: &Settings<'_>,
        frame: &mut FrameServices<'_>,
    ) {
        met.sort_by_key(|m| (m.prim, m.lane));
        let casting = Tracer {
            diffuse_rays: true,
            ..settings.reach.casting(self)
        };
        for range in batches(met, BATCH) {
            let batch = &met[range];
            let mut s = casting.shade_traced(batch, frame);
            casting.through_volumes(batch, &mut s, frame);
            let per = self.scene.points_per_hit(batch[0].prim);
            let points = per * batch.len();
            for (b, m) in batch.iter().enumerate() {
                let k = per * b + m.corner;
                light[m.lane] = std::array::from_fn(|c| s.ci[c * points + k]);
            }
            s.recycle();
        }
    }

    /// The size of a pixel in camera space at depth `z`, as `z × a + b`: `a` a
    /// perspective camera's size at depth 1, `b` an orthographic one's.
    pub(super) fn pixel_size(&self) -> (f32, f32) {
        let unit = 1.0 / super::pixels_per_unit(self.hider.camera);
        if self.hider.camera.perspective() {
            (unit, 0.0)
        } else {
            (0.0, unit)
        }
    }
}
