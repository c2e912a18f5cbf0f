//! Rendering the primitives a world queued: planned into jobs in parallel (a mesh's faces
//! in runs, so both threads share a big mesh), then bucket by bucket, each job shaded when
//! a bucket first needs it. `printf` output and shader problems are kept per job and
//! given in the scene's order when the frame is done, as are the warnings of planning.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use chiaro_diag::Diagnostic;
use chiaro_geom::Piece;
use chiaro_ri::{Ctx, ValueRef};
use chiaro_vm::Report;
use rayon::prelude::*;

use crate::aov::{global_comps, layout, mode, width, Channel, Mode};
use crate::area::AreaShape;
use crate::buckets::{Frame, Pixels};
use crate::display::is_deep;
use crate::jobs::Jobs;
use crate::options::FrameOptions;
use crate::plan::{Culled, Dice, Job, Planner, MOST_EYE_SPLITS};
use crate::rays::{RayScene, Tracer};
use crate::reyes::{Hider, Primitive, ShadedGrid};
use crate::samples::Samples;
use crate::scene::{flush, FrameServices, Renderer};
use crate::state::Light;
use crate::stats::FrameStats;
use crate::unseen::Hides;

/// Faces of one request planned by one task: enough to fill many grids with the faces that
/// dice to one micropolygon, few enough for both threads to share a mesh.
const RUN: usize = 4096;

/// The most pieces of several primitives planned by one task.
const GROUP: usize = 256;

/// The variables the displays ask for, each with the floats per value its type words,
/// the globals or the first surface shader declaring it say (3 when none does).
fn channels(options: &FrameOptions, prims: &[Primitive<'_>]) -> Vec<Channel> {
    let wanted: Vec<(String, Option<usize>)> = options
        .outputs()
        .iter()
        .filter(|d| !is_deep(&d.driver))
        .filter_map(|d| match mode(&d.mode) {
            Mode::Variable(name, comps) => Some((name, comps)),
            Mode::Color(..) => None,
        })
        .collect();
    layout(&wanted, |name| {
        global_comps(name)
            .or_else(|| {
                prims
                    .iter()
                    .find_map(|p| p.surface.shader.param(name).map(|(_, l)| l.comps))
            })
            .unwrap_or(3)
    })
}

/// Points a job dices to.
fn points(dice: &Dice) -> usize {
    match dice {
        Dice::Grid(_, (su, sv), _) => (su + 1) * (sv + 1),
        Dice::Batch(pieces) => 4 * pieces.len(),
    }
}

/// Adds one planner's count of pieces culled at the eye-split limit, per primitive, to
/// those of the planners before it (whose primitives come no later).
fn add_culled(all: &mut Culled, more: Culled) {
    for (prim, pieces) in more {
        match all.last_mut() {
            Some((last, total)) if *last == prim => *total += pieces,
            _ => all.push((prim, pieces)),
        }
    }
}

/// Whether some light's shadows are traced: AIR's `Attribute "light" "shadows" "on"`, or a
/// light shader that calls `shadow()` given `"raytrace"` for a parameter.
fn traced_shadows(prims: &[Primitive<'_>]) -> bool {
    let raytrace = |l: &Light| {
        l.instance.params.iter().any(|(_, v)| {
            matches!(v, chiaro_vm::Answer::Strings(s) if s.iter().any(|s| s == "raytrace"))
        })
    };
    prims.iter().any(|p| {
        p.lights
            .iter()
            .any(|l| l.shadows || (raytrace(l) && crate::rays::calls(&l.instance, "shadow")))
    })
}

/// Says of each area light of the frame without a shape that it lights from its origin.
fn unshaped(ctx: &mut Ctx<'_>, lights: &[Light], shapes: &[AreaShape]) {
    for light in lights {
        let Some(area) = light.area else { continue };
        if shapes.get(area.id).is_none_or(AreaShape::is_empty) {
            ctx.warning(
                "REN0064",
                format!(
                    "`AreaLightSource \"{}\"` (handle {}) has no shape with an area (nothing drawn after it in its attribute block that rays could see): it lights as a point light from its origin",
                    light.instance.shader.name(),
                    light.handle
                ),
            );
        }
    }
}

impl Renderer {
    /// `Option "limits" "eyesplits" [n]`, taken from 0 to `MOST_EYE_SPLITS` and reported
    /// beyond: a scene asking for 40 would otherwise plan a primitive through the eye
    /// into a trillion pieces.
    pub(crate) fn eye_splits(&mut self, ctx: &mut Ctx<'_>, value: ValueRef<'_>) {
        let asked = match value {
            ValueRef::Ints(v) if !v.is_empty() => i64::from(v[0]),
            ValueRef::Int(v) => i64::from(v),
            ValueRef::Floats(v) if !v.is_empty() => v[0] as i64,
            _ => return,
        };
        let taken = asked.clamp(0, i64::from(MOST_EYE_SPLITS));
        if taken != asked {
            ctx.warning(
                "REN0051",
                format!(
                    "`Option \"limits\" \"eyesplits\" [{asked}]` is outside 0 to {MOST_EYE_SPLITS} (each eye split can double the pieces to plan): {taken} are taken"
                ),
            );
        }
        self.options.eye_splits = taken as u32;
    }

    /// The filtered pixels of the world's primitives (`None` without a camera or
    /// primitives), with the displays' variables and depth where asked, and what it took
    /// in `stats`; primitives with pieces culled at the eye-split limit are reported once
    /// each, where they were drawn.
    pub(crate) fn render_world(
        &mut self,
        ctx: &mut Ctx<'_>,
        options: &FrameOptions,
        stats: &mut FrameStats,
    ) -> Option<Pixels> {
        let camera = self.camera.clone()?;
        let mut queued = std::mem::take(&mut self.queued);
        if queued.is_empty() {
            return None;
        }
        // The pieces leave the queue, to be let go once planned into jobs (but for those an
        // object keeps).
        let pieces: Vec<Arc<Vec<Piece>>> = queued
            .iter_mut()
            .map(|q| std::mem::take(&mut q.pieces))
            .collect();
        let start = Instant::now();
        let prims: Vec<Primitive<'_>> = queued
            .iter()
            .zip(&pieces)
            .map(|(q, pieces)| {
                let prim = Primitive {
                    attributes: &q.attributes,
                    object_to_camera: q.object_to_camera,
                    surface: &q.surface,
                    displacement: q.attributes.displacement.as_ref(),
                    deformation: q.attributes.deformation.as_ref(),
                    lights: &q.lights,
                    shell: None,
                };
                // A solid's far side shows where another solid cuts it open.
                let shell = match q.attributes.solid {
                    Some(_) => None,
                    None => crate::unseen::shell(&prim, pieces, &camera),
                };
                Primitive { shell, ..prim }
            })
            .collect();
        let channels = channels(options, &prims);
        let solids = Arc::new(self.solids.clone());
        // Primitives of few pieces are planned together, so the runs of jobs stay few.
        let mut work: Vec<Vec<(usize, &[Piece])>> = Vec::new();
        let mut count = 0;
        for (i, s) in pieces.iter().enumerate() {
            for run in s.chunks(RUN) {
                match work.last_mut() {
                    Some(w) if count + run.len() <= GROUP => w.push((i, run)),
                    _ => {
                        work.push(vec![(i, run)]);
                        count = 0;
                    }
                }
                count += run.len();
            }
        }
        let (state, textures) = (&self.state, &self.textures);
        let services = || FrameServices::new(options, Some(&camera), state, textures);
        let unlit = Hider {
            camera: &camera,
            channels: &channels,
            shapes: &[],
        };
        let emitting = prims.iter().any(|p| p.attributes.emits.is_some());
        let shapes = if emitting {
            let (shapes, report, printed) = crate::area::shapes(
                &prims,
                &pieces,
                state.lights.len(),
                &unlit,
                options.grid_size,
                &services,
            );
            self.report.merge(report);
            flush(&printed);
            shapes
        } else {
            Vec::new()
        };
        unshaped(ctx, &state.lights, &shapes);
        let hider = Hider {
            shapes: &shapes,
            ..unlit
        };
        let traces = crate::rays::called(&prims, "trace") || crate::rays::called(&prims, "gather");
        // `environment()` traces when its name is "raytrace": worth a tree only when
        // something is visible to rays.
        let mirrors = crate::rays::called(&prims, "environment")
            && prims.iter().any(|p| p.attributes.rays.trace);
        let diffuse = crate::rays::called(&prims, "occlusion")
            || crate::rays::called(&prims, "indirectdiffuse");
        let photons = match options.photons {
            Some(n) => Some(crate::photons::send::Asked::Files(n)),
            None => (crate::rays::called(&prims, "caustic")
                && state.lights.iter().any(|l| l.photons > 0))
            .then_some(crate::photons::send::Asked::Own),
        };
        let maps =
            crate::rays::called(&prims, "caustic") || crate::rays::called(&prims, "photonmap");
        let named_maps = prims
            .iter()
            .any(|p| p.attributes.user.contains_key("photon:causticmap"));
        if crate::rays::called(&prims, "caustic") && photons.is_none() && !named_maps {
            ctx.warning(
                "REN0113",
                "caustic() reads the frame's own photons (AIR's one pass), but no light sends any: declare a light under `Attribute \"light\" \"nphotons\" [n]`, or name a photon map file with `Attribute \"photon\" \"causticmap\"`",
            );
        }
        let shadows = crate::rays::called(&prims, "transmission")
            || crate::rays::called(&prims, "visibility")
            || traced_shadows(&prims);
        let plan = || -> Vec<(Vec<Job>, Culled)> {
            work.par_iter()
                .map(|runs| {
                    let margin = (options.filter.xwidth * 0.5, options.filter.ywidth * 0.5);
                    let mut planner =
                        Planner::new(&camera, options.grid_size, margin, options.eye_splits);
                    for (i, run) in runs {
                        // The ray-tracing hider plans nothing: its camera rays find what
                        // they see.
                        if !prims[*i].attributes.rays.camera || options.raytraced {
                            continue;
                        }
                        for piece in run.iter() {
                            planner.plan(*i, &prims[*i], piece.clone());
                        }
                    }
                    planner.finish()
                })
                .collect()
        };
        // The tree for rays is built while the camera's pieces are planned: the two share
        // nothing, and each alone keeps both cores busy only part of the time.
        let build = || {
            let wanted = options.raytraced || traces || mirrors || shadows || diffuse;
            (wanted || maps || photons.is_some()).then(|| {
                RayScene::build(
                    &prims,
                    &pieces,
                    &hider,
                    (options.grid_size, options.raytraced, photons.is_some()),
                    &services,
                    &solids,
                )
            })
        };
        let (planned, built) = rayon::join(plan, build);
        drop(work);
        let mut runs = Vec::with_capacity(planned.len());
        let mut culled = Culled::new();
        for (more, dropped) in planned {
            runs.push(more);
            add_culled(&mut culled, dropped);
        }
        let jobs = Jobs::new(runs);
        for (prim, pieces) in culled {
            let q = &queued[prim];
            let (pieces, are) = match pieces {
                1 => ("1 piece".to_owned(), "is"),
                n => (format!("{n} pieces"), "are"),
            };
            ctx.diag.emit(
                Diagnostic::warning(
                    "REN0050",
                    format!(
                        "{} crosses the eye plane where it can be seen: {pieces} of it still crossing after {} splits {are} not drawn (`Option \"limits\" \"eyesplits\"`)",
                        q.what, options.eye_splits
                    ),
                )
                .at(q.span, ""),
            );
        }
        // A photon pass casts none of its shaders' rays: nothing to say of what they meet.
        let shading = options.photons.is_none();
        let rays = built.map(|(scene, report, printed)| {
            self.report.merge(report);
            flush(&printed);
            if shading && traces && scene.meets_nothing(&prims, crate::rays::TRACE) {
                ctx.warning(
                    "REN0062",
                    "a shader calls trace() or gather(), but no primitive is visible to rays, so every ray meets nothing: `Attribute \"visibility\" \"trace\" 1` (AIR: \"reflection\") makes a primitive visible to them",
                );
            }
            if shading && shadows && scene.meets_nothing(&prims, crate::rays::SHADOW) {
                ctx.warning(
                    "REN0063",
                    "shadows are traced (by transmission(), shadow(\"raytrace\") or `Attribute \"light\" \"shadows\" \"on\"`), but no primitive casts them, so nothing is in shadow: `Attribute \"visibility\" \"transmission\" \"opaque\"` (AIR: \"shadow\" 1) makes a primitive cast them",
                );
            }
            if shading
                && crate::rays::hemispheres_traced(&prims)
                && scene.meets_nothing(&prims, crate::rays::DIFFUSE)
            {
                ctx.warning(
                    "REN0104",
                    "a shader calls occlusion() or indirectdiffuse(), but no primitive is visible to diffuse rays, so nothing occludes: `Attribute \"visibility\" \"diffuse\" 1` (AIR: \"indirect\" 1; or, where neither is said, \"transmission\" \"opaque\") makes a primitive visible to them",
                );
            }
            if !scene.sets.dropped.is_empty() {
                ctx.warning(
                    "REN0065",
                    format!(
                        "the frame's primitives are members of more than {} groups (`Attribute \"grouping\" \"membership\"`): rays cast into the subsets {} meet nothing",
                        crate::rays::sets::MOST,
                        scene.sets.dropped.join(", ")
                    ),
                );
            }
            scene
        });
        let mut rays = rays;
        if let (Some(asked), Some(scene)) = (photons, rays.as_mut()) {
            let begun = Instant::now();
            let sent = crate::photons::send::send(
                asked,
                (scene, &prims, &hider),
                options.max_ray_depth,
                &services,
            );
            self.report.merge(sent.report);
            for (code, message) in sent.said {
                ctx.warning(code, message);
            }
            let landed = sent.landed;
            let stored = landed
                .caustic
                .values()
                .chain(landed.global.values())
                .map(Vec::len)
                .sum();
            stats.photons = Some((sent.sent, stored, begun.elapsed()));
            match asked {
                crate::photons::send::Asked::Own => {
                    let caustic = landed.caustic.into_values().flatten().collect();
                    let map = crate::photons::map::PhotonMap::new(caustic);
                    scene.photons.own = Some(Arc::new(map));
                }
                crate::photons::send::Asked::Files(_) => {
                    let to_world = camera
                        .camera_from_world
                        .inverse()
                        .unwrap_or(chiaro_math::Matrix4::IDENTITY);
                    let crop = options.camera.crop_pixels();
                    let picture = crate::photons::send::picture(&landed, &camera, crop);
                    let (written, problems) =
                        crate::photons::send::write(landed, &to_world, textures);
                    for problem in problems {
                        ctx.error("REN0109", problem);
                    }
                    for (path, count) in written {
                        self.written.push(path.clone().into());
                        stats.photon_maps.push((path, count));
                    }
                    stats.planning = start.elapsed();
                    return Some(picture);
                }
            }
        }
        let asked: Vec<(usize, Vec<crate::bake::Asked>)> = queued
            .iter()
            .enumerate()
            .filter(|(_, q)| !q.bakes.is_empty())
            .map(|(i, q)| (i, q.bakes.clone()))
            .collect();
        if !asked.is_empty() {
            let of = |from: usize| FrameServices {
                tracer: rays.as_ref().map(|scene| {
                    Tracer::of_camera(scene, (&prims, &hider), from, options.max_ray_depth)
                }),
                ..services()
            };
            let (baked, report, said) =
                crate::bake::bake(&asked, (&prims, &pieces), &hider, options, &of);
            self.report.merge(report);
            for s in said {
                ctx.warning("REN0110", s);
            }
            self.baked = baked;
            // A frame that only bakes films nothing from its camera.
            if options
                .outputs()
                .iter()
                .all(|d| self.baked.iter().any(|(b, _)| b.name == d.name))
            {
                stats.planning = start.elapsed();
                return None;
            }
        }
        drop(pieces);
        stats.planning = start.elapsed();
        stats.jobs = jobs.len();

        let start = Instant::now();
        // What each shaded job's shaders reported and printed, by job: a place is kept only
        // for jobs with something to say (most of a crowded frame's are hidden, and most
        // shaders say nothing).
        let outcomes: Mutex<Vec<(usize, Report, String)>> = Mutex::new(Vec::new());
        let (grids, micropolygons, shaded) = (
            AtomicUsize::new(0),
            AtomicUsize::new(0),
            AtomicUsize::new(0),
        );
        let nanos = AtomicU64::new(0);
        let shade = |j: usize, hides: Hides<'_>| -> Option<ShadedGrid> {
            let begun = Instant::now();
            let job = &jobs[j];
            let mut report = Report::new();
            let mut services = FrameServices {
                options,
                camera: Some(&camera),
                state,
                printed: String::new(),
                tracer: rays.as_ref().map(|scene| {
                    Tracer::of_camera(scene, (&prims, &hider), job.prim, options.max_ray_depth)
                }),
                report: Report::new(),
                textures,
            };
            // Without rays, nothing is left undone where the bucket hides the grid.
            let hides = rays.is_some().then_some(hides);
            let grid = hider.render(
                &prims[job.prim],
                &job.dice,
                hides,
                &mut services,
                &mut report,
            );
            report.merge(std::mem::take(&mut services.report));
            if !report.is_empty() || !services.printed.is_empty() {
                outcomes
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .push((j, report, services.printed));
            }
            shaded.fetch_add(points(&job.dice), Ordering::Relaxed);
            if let Some(g) = &grid {
                grids.fetch_add(1, Ordering::Relaxed);
                let seen = g.seen.iter().filter(|s| **s).count();
                micropolygons.fetch_add(seen, Ordering::Relaxed);
            }
            nanos.fetch_add(begun.elapsed().as_nanos() as u64, Ordering::Relaxed);
            grid
        };
        let frame = Frame {
            samples: options.pixel_samples,
            filter: options.filter,
            bucket: options.bucket_size,
            channels: width(&channels),
            crop: options.camera.crop_pixels(),
            solids: Arc::clone(&solids),
            depth: options
                .outputs()
                .iter()
                .any(|d| !is_deep(&d.driver) && matches!(mode(&d.mode), Mode::Color(_, true))),
            deep: options
                .outputs()
                .iter()
                .any(|d| is_deep(&d.driver))
                .then_some(options.deep_shadow_error),
        };
        let progress = self
            .progress
            .as_deref()
            .map(|p| p as &(dyn Fn(usize, usize) + Sync));
        let eye = crate::rays::Eye::new(&camera);
        // `Hider "raytrace"`: each bucket's samples filled by camera rays.
        let fill = |b: usize, samples: &mut Samples, _: [f32; 4]| {
            let Some(scene) = &rays else { return };
            let begun = Instant::now();
            let mut services = services();
            let tracer = Tracer::of_camera(scene, (&prims, &hider), 0, options.max_ray_depth);
            let points = tracer.camera_rays(&eye, samples, &channels, &mut services);
            shaded.fetch_add(points, Ordering::Relaxed);
            let report = std::mem::take(&mut services.report);
            if !report.is_empty() || !services.printed.is_empty() {
                outcomes
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .push((b, report, services.printed));
            }
            nanos.fetch_add(begun.elapsed().as_nanos() as u64, Ordering::Relaxed);
        };
        let mut pixels = if options.raytraced {
            crate::buckets::each_bucket(&frame, &|_| true, &fill, progress)
        } else {
            crate::buckets::render(&jobs, &frame, &shade, progress)
        };
        pixels.channels = channels;
        stats.buckets = start.elapsed();
        stats.shading = Duration::from_nanos(nanos.into_inner());
        stats.grids = grids.into_inner();
        stats.micropolygons = micropolygons.into_inner();
        stats.points = shaded.into_inner();
        if let Some(scene) = &rays {
            stats.rays = scene.counts.traced.load(Ordering::Relaxed);
            stats.ray_hits = scene.counts.hits.load(Ordering::Relaxed);
            stats.shadow_rays = scene.counts.shadow.load(Ordering::Relaxed);
            for problem in scene.caches.write_files() {
                ctx.warning("REN0105", problem);
            }
            let caches = scene.caches.all();
            stats.irradiance_caches = caches.len();
            stats.irradiance_records = caches
                .iter()
                .map(|(_, c)| c.read().unwrap_or_else(PoisonError::into_inner).len())
                .sum();
        }
        let mut outcomes = outcomes
            .into_inner()
            .unwrap_or_else(PoisonError::into_inner);
        outcomes.sort_by_key(|(j, _, _)| *j);
        for (_, report, printed) in outcomes {
            self.report.merge(report);
            flush(&printed);
        }
        Some(pixels)
    }
}
