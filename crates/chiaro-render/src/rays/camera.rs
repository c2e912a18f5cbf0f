//! `Hider "raytrace"`: what each pixel sample sees is found by a ray from the eye through
//! it, not by dicing and sampling grids. The samples are the REYES hider's own (the same
//! jittered positions, filter and resolve), the surfaces those rays meet are the ones
//! `trace()` meets (diced and displaced for rays, `Attribute "visibility" "camera"` taken
//! as a ray mask), and each hit is shaded as `trace()` shades its hits: in batches by
//! primitive, a hit with its neighbours as a tiny grid, the surface's own lights and
//! atmosphere, its own rays cast at level 0 as a camera grid's are.
//!
//! A ray goes on past a surface that lets light through (its fragments composited front to
//! back by the sample buffer), past the back of a one-sided surface, and stops at
//! `ClippingPlane`s and the clipping range.

use std::sync::atomic::Ordering::Relaxed;

use chiaro_bvh::Ray;
use chiaro_math::{Matrix4, Point3};
use chiaro_ri::{Ctx, ParamList};

use super::trace::{batches, Met, BATCH, DARK, MOST_LAYERS, PAST};
use super::{Tracer, CAMERA};
use crate::camera::Camera;
use crate::samples::{Fragment, Samples};
use crate::scene::{FrameServices, Renderer};

/// How the camera's rays leave the eye.
pub(crate) struct Eye<'a> {
    camera: &'a Camera,
    camera_from_raster: Matrix4,
}

/// A camera ray on its way: the cell of its sample, the ray, and the light that still
/// comes through from beyond what it met so far.
struct Pending {
    cell: usize,
    ray: Ray,
    through: f32,
}

impl<'a> Eye<'a> {
    pub(crate) fn new(camera: &'a Camera) -> Eye<'a> {
        Eye {
            camera,
            camera_from_raster: camera
                .raster_from_camera
                .inverse()
                .unwrap_or(Matrix4::IDENTITY),
        }
    }

    /// The ray through raster position `(x, y)` between the clipping planes, if any of it
    /// is kept: from the eye (perspective) or from the film plane straight ahead
    /// (orthographic). Raster depth 0 is camera depth 1 in perspective, 0 orthographic.
    fn ray(&self, x: f32, y: f32) -> Option<Ray> {
        let q = self
            .camera_from_raster
            .transform_point(Point3::new(x, y, 0.0));
        let (org, dir) = if self.camera.perspective() {
            let length = (q.x * q.x + q.y * q.y + q.z * q.z).sqrt();
            ([0.0; 3], [q.x / length, q.y / length, q.z / length])
        } else {
            ([q.x, q.y, 0.0], [0.0, 0.0, 1.0])
        };
        // `t` where the ray reaches camera depth `z`.
        let at_depth = |z: f32| (z - org[2]) / dir[2];
        let (mut tnear, mut tfar) = (
            at_depth(self.camera.near.max(0.0)),
            at_depth(self.camera.far),
        );
        for (at, n) in &self.camera.clipping_planes {
            // Clipped where (p - at)·n > 0, p = org + t dir.
            let side = (org[0] - at.x) * n.x + (org[1] - at.y) * n.y + (org[2] - at.z) * n.z;
            let along = dir[0] * n.x + dir[1] * n.y + dir[2] * n.z;
            if along > 0.0 {
                tfar = tfar.min(-side / along);
            } else if along < 0.0 {
                tnear = tnear.max(-side / along);
            } else if side > 0.0 {
                return None;
            }
        }
        (tnear < tfar && tnear.is_finite()).then_some(Ray {
            org,
            dir,
            tnear,
            tfar,
            mask: CAMERA,
        })
    }
}

impl Tracer<'_> {
    /// Fills the samples a bucket's pixels need with what the camera's rays meet there, and
    /// the displays' variables (`channels` floats a sample); returns the points shaded.
    pub(crate) fn camera_rays(
        &self,
        eye: &Eye<'_>,
        samples: &mut Samples,
        channels: &[crate::aov::Channel],
        frame: &mut FrameServices<'_>,
    ) -> usize {
        let (columns, rows) = samples.needed_cells();
        let row = samples.row();
        let mut pending: Vec<Pending> = Vec::with_capacity(columns.len() * rows.len());
        for cy in rows {
            for cx in columns.clone() {
                let cell = cy * row + cx;
                let (x, y) = samples.at(cell);
                if let Some(ray) = eye.ray(x, y) {
                    pending.push(Pending {
                        cell,
                        ray,
                        through: 1.0,
                    });
                }
            }
        }
        let mut shaded = 0;
        for _ in 0..MOST_LAYERS {
            if pending.is_empty() {
                break;
            }
            let points;
            (pending, points) = self.camera_layer(pending, samples, channels, frame);
            shaded += points;
        }
        shaded
    }

    /// Casts the rays, puts what they meet in the samples, and gives back the rays that go
    /// on past it and how many points shading their hits took.
    fn camera_layer(
        &self,
        pending: Vec<Pending>,
        samples: &mut Samples,
        channels: &[crate::aov::Channel],
        frame: &mut FrameServices<'_>,
    ) -> (Vec<Pending>, usize) {
        let mut met: Vec<(Met<'_>, f32)> = pending
            .iter()
            .enumerate()
            .filter_map(|(lane, p)| self.scene.meet(&p.ray, lane, p.ray.org))
            .collect();
        let counts = &self.scene.counts;
        counts.traced.fetch_add(pending.len(), Relaxed);
        counts.hits.fetch_add(met.len(), Relaxed);
        met.sort_by_key(|(m, _)| (m.prim, m.lane));
        let (hits, distances): (Vec<Met<'_>>, Vec<f32>) = met.into_iter().unzip();
        let width = crate::aov::width(channels);
        let mut onward = Vec::new();
        let mut shaded = 0;
        for range in batches(&hits, BATCH) {
            let prim = hits[range.start].prim;
            let (batch, ts) = (&hits[range.clone()], &distances[range]);
            let s = self.shade_at(batch, Some(channels), frame, 0);
            let per = self.scene.points_per_hit(prim);
            let n = per * batch.len();
            let a = self.prims[prim].attributes;
            shaded += n;
            for (b, (m, t)) in batch.iter().zip(ts).enumerate() {
                let k = per * b + m.corner;
                let plane = |v: &[f32]| [v[k], v[n + k], v[2 * n + k]];
                let (p, ng) = (plane(&s.p), plane(&s.ng));
                let ray = &pending[m.lane];
                let from = ray.ray.org;
                let facing =
                    (p[0] - from[0]) * ng[0] + (p[1] - from[1]) * ng[1] + (p[2] - from[2]) * ng[2]
                        <= 0.0;
                let opacity = plane(&s.oi);
                let seen = a.two_sided() || facing;
                if seen {
                    let color = plane(&s.ci);
                    let fragment = Fragment {
                        z: p[2],
                        color: if a.matte { [0.0; 3] } else { color },
                        opacity,
                        extra: 0,
                        matte: a.matte,
                        crossing: None,
                    };
                    if let Some(extra) = samples.add(ray.cell, fragment) {
                        // A matte object's place holds no variables (an opaque one's may
                        // hold what was nearest there before).
                        for (c, x) in extra.iter_mut().enumerate().take(width) {
                            *x = if a.matte { 0.0 } else { s.aov[c * n + k] };
                        }
                    }
                }
                let passed = if seen {
                    1.0 - opacity.iter().fold(0.0f32, |m, o| m.max(*o)).min(1.0)
                } else {
                    1.0
                };
                let through = ray.through * passed;
                if through > DARK {
                    onward.push(Pending {
                        cell: ray.cell,
                        // On past the hit by a hundred-thousandth of its distance: a ray
                        // on from just past it met the same triangle again, a rounding on
                        // (the triangle test weighs `tnear` scaled by its determinant, not
                        // the distance it gives).
                        ray: Ray {
                            tnear: t + t.abs() * PAST,
                            ..ray.ray
                        },
                        through,
                    });
                }
            }
            s.recycle();
        }
        onward.sort_by_key(|p| p.cell);
        (onward, shaded)
    }
}

impl Renderer {
    /// `Hider name ...`: `"hidden"` (REYES, the default), `"raytrace"` or `"photon"`
    /// (PRMan's photon pass, `"emit"` photons); the parameters of the second that change
    /// nothing yet are said once each, and another hider is reported and rendered as
    /// `"hidden"`.
    pub(crate) fn hider(&mut self, ctx: &mut Ctx<'_>, name: &str, params: &ParamList) {
        self.options.photons = None;
        match name {
            "hidden" | "" => self.options.raytraced = false,
            "photon" => {
                self.options.raytraced = false;
                let emit = params
                    .floats("emit")
                    .and_then(|f| f.first().copied())
                    .unwrap_or(0.0);
                if emit < 1.0 {
                    ctx.warning(
                        "REN0108",
                        "`Hider \"photon\"` without `\"emit\"` photons sends none: its maps are written empty",
                    );
                }
                self.options.photons = Some(emit.clamp(0.0, 1e9) as u32);
            }
            "raytrace" => {
                self.options.raytraced = true;
                for p in params.iter() {
                    if self.unheeded.insert(format!("hider raytrace:{}", p.name)) {
                        ctx.warning(
                            "REN0016",
                            format!(
                                "`Hider \"raytrace\" \"{}\"` is not heeded yet: each pixel's `PixelSamples` are traced, one ray each",
                                p.name
                            ),
                        );
                    }
                }
            }
            _ => {
                self.options.raytraced = false;
                ctx.warning(
                    "REN0015",
                    format!("the hider \"{name}\" is not supported: the \"hidden\" hider is used"),
                );
            }
        }
    }
}
