//! Where a light's photons leave from and with what power, found by running its shader as
//! a black box, as PRMan analyses lights for its photon hider: a light that shines from one
//! point (`illuminate`) is run at points all round it, on a sphere through the middle of
//! the scene, and what it gives there times the sphere's radius squared is its intensity
//! along each direction; photons are drawn in proportion to it (over a lat-long layout of
//! cells, each widened to its neighbours so a spotlight's soft edge is not missed) and
//! each photon's power is the light run again along its own direction over the density it
//! was drawn with, so the photons' power sums to the light's whatever the layout. A light
//! shining from one direction (`solar`) sends its photons in parallel across a disc that
//! covers the scene. Area lights and lights shining from no one point send none, and say
//! so; ambient lights shine from nowhere and send none, and lights that read the scene's
//! light rather than give their own (caustic lights, `envlight`) are not asked
//! (`send::reads_light`).
//!
//! Where only caustics are asked for, a point light's photons are aimed (Jensen's
//! projection map): each cell's directions are tried by four rays, and only cells where
//! one meets a mirror or glass first (and their neighbours) are drawn from. The photons
//! that would only have lit diffuse surfaces directly are not sent, so the caustic maps
//! hold more photons for as many sent: 4.6 times as many (14 922 of 100 000, were 3 249)
//! for the mirror box of the tutorial, whose spotlight lights the floor around the box too.

use std::f32::consts::{PI, TAU};

use chiaro_math::buffers;
use chiaro_vm::{Emission, Grid, LightQuery, RendererServices, Report};

use crate::hammersley;
use crate::rays::sky::{direction, luminance, Sampler};
use crate::state::Light;

/// Cells across and down the directions a point light is probed in.
const ACROSS: usize = 256;
const DOWN: usize = 128;

/// The most points a light's shader is run over at once.
const RUN: usize = 4096;

/// A photon leaving its light, and its number among the light's.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Start {
    pub id: u32,
    pub org: [f32; 3],
    pub dir: [f32; 3],
    pub power: [f32; 3],
}

/// The scene's extent photons must cover: its middle and the radius of a sphere round it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reach {
    pub centre: [f32; 3],
    pub radius: f32,
}

enum Shape {
    /// Shining from `at`, probed on the sphere of `radius` around it.
    Point {
        at: [f32; 3],
        radius: f32,
        sampler: Sampler,
    },
    /// Shining along `dir` across the scene's reach.
    Distant { dir: [f32; 3], reach: Reach },
}

/// A light as photons leave it.
pub(crate) struct Emitter<'l> {
    pub light: &'l Light,
    shape: Shape,
    /// Its power (luminance), to share a photon count among lights by.
    pub power: f32,
}

fn add(a: [f32; 3], b: [f32; 3], k: f32) -> [f32; 3] {
    [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]]
}

fn length(a: [f32; 3]) -> f32 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Runs `light` at `points` (each lit from its facing direction `normals`), giving `L` and
/// `Cl` at each (3 planes each).
fn run(
    light: &Light,
    points: &[[f32; 3]],
    normals: &[[f32; 3]],
    services: &mut dyn RendererServices,
    report: &mut Report,
) -> (Vec<f32>, Vec<f32>) {
    let n = points.len();
    let (mut l, mut cl) = (Vec::with_capacity(3 * n), Vec::with_capacity(3 * n));
    let mut lk: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut ck: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
    for (ps, ns) in points.chunks(RUN).zip(normals.chunks(RUN)) {
        let m = ps.len();
        let planes = |v: &[[f32; 3]]| -> Vec<f32> {
            (0..3).flat_map(|k| v.iter().map(move |x| x[k])).collect()
        };
        let (p, nn) = (planes(ps), planes(ns));
        let grid = Grid::regular(m, 1, 1.0, 1.0);
        let query = LightQuery {
            grid: &grid,
            p: &p,
            n: &nn,
            params: false,
        };
        let sample = light.instance.illuminate(&query, None, services, report);
        for k in 0..3 {
            let lit = |i: usize| sample.lit.is_empty() || sample.lit[i];
            lk[k].extend((0..m).map(|i| sample.l.get(k * m + i).copied().unwrap_or(0.0)));
            ck[k].extend((0..m).map(|i| {
                let c = sample.cl.get(k * m + i).copied().unwrap_or(0.0);
                if lit(i) && c.is_finite() {
                    c.max(0.0)
                } else {
                    0.0
                }
            }));
        }
        [sample.l, sample.cl, sample.ol]
            .into_iter()
            .for_each(buffers::give);
    }
    for k in 0..3 {
        l.extend_from_slice(&lk[k]);
        cl.extend_from_slice(&ck[k]);
    }
    (l, cl)
}

/// Whether a ray from a point along a direction first meets a surface that turns photons
/// specularly.
pub(crate) type Aim<'a> = &'a (dyn Fn([f32; 3], [f32; 3]) -> bool + Sync);

/// Each cell of `values` (rows of `ACROSS`) the most of itself and its neighbours
/// (wrapping round in longitude): directions just past a probe that saw nothing (a
/// spotlight's edge between two probes, a mirror's rim) are drawn too.
fn widened(values: &[f32]) -> Vec<f32> {
    let mut out = vec![0.0f32; values.len()];
    for j in 0..DOWN {
        for i in 0..ACROSS {
            let mut most = 0.0f32;
            for jj in j.saturating_sub(1)..(j + 2).min(DOWN) {
                for di in [ACROSS - 1, 0, 1] {
                    most = most.max(values[jj * ACROSS + (i + di) % ACROSS]);
                }
            }
            out[j * ACROSS + i] = most;
        }
    }
    out
}

/// By cell, 1 where one of four rays from `at` through the cell meets what `aim` looks
/// for, else 0.
fn aimed(at: [f32; 3], aim: Aim<'_>) -> Vec<f32> {
    use rayon::prelude::*;
    (0..DOWN * ACROSS)
        .into_par_iter()
        .map(|c| {
            let (i, j) = ((c % ACROSS) as f32, (c / ACROSS) as f32);
            let meets = [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)]
                .iter()
                .any(|(a, b)| {
                    aim(
                        at,
                        direction((i + a) / ACROSS as f32, (j + b) / DOWN as f32),
                    )
                });
            if meets {
                1.0
            } else {
                0.0
            }
        })
        .collect()
}

/// The 27 points of a 3 × 3 × 3 lattice over the reach's box: where a light is first run
/// to find where it shines from.
fn lattice(reach: Reach) -> Vec<[f32; 3]> {
    let r = reach.radius * 0.5;
    let mut points = Vec::with_capacity(27);
    for a in [-1.0, 0.0, 1.0] {
        for b in [-1.0, 0.0, 1.0] {
            for c in [-1.0, 0.0, 1.0] {
                points.push(add(reach.centre, [a * r, b * r, c * r], 1.0));
            }
        }
    }
    points
}

impl<'l> Emitter<'l> {
    /// How `light` sends photons over `reach` (only towards what `aim` looks for, where
    /// given), or why it sends none.
    pub fn probe(
        light: &'l Light,
        (reach, aim): (Reach, Option<Aim<'_>>),
        services: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Result<Emitter<'l>, String> {
        let emission = light.instance.shader.emission();
        if light.area.is_some() {
            return Err("is an area light: area lights send no photons yet".into());
        }
        let points = lattice(reach);
        let normals: Vec<[f32; 3]> = points.iter().map(|_| [0.0, 1.0, 0.0]).collect();
        let (l, cl) = run(light, &points, &normals, services, report);
        let n = points.len();
        let l_at = |i: usize| [l[i], l[n + i], l[2 * n + i]];
        let shining: Vec<usize> = (0..n).filter(|&i| length(l_at(i)) > 0.0).collect();
        match emission {
            Emission::Ambient => Err("is an ambient light, shining from nowhere".into()),
            Emission::Distant => {
                let Some(&i) = shining.first() else {
                    return Err("shines nowhere over the scene".into());
                };
                let d = l_at(i);
                let dir = d.map(|x| x / length(d));
                let c = [cl[i], cl[n + i], cl[2 * n + i]];
                let power = luminance(c) * PI * reach.radius * reach.radius;
                Ok(Emitter {
                    light,
                    shape: Shape::Distant { dir, reach },
                    power,
                })
            }
            Emission::Local => {
                let from: Vec<[f32; 3]> = shining
                    .iter()
                    .map(|&i| add(points[i], l_at(i), -1.0))
                    .collect();
                let Some(&at) = from.first() else {
                    return Err("shines nowhere over the scene".into());
                };
                let apart = from
                    .iter()
                    .map(|f| length(add(*f, at, -1.0)))
                    .fold(0.0, f32::max);
                if apart > 1e-3 * reach.radius.max(1e-6) {
                    return Err(
                        "shines from no one point (its `L` leads to different places)".into(),
                    );
                }
                let radius = length(add(reach.centre, at, -1.0)).max(1e-3 * reach.radius);
                let (probes, facing): (Vec<[f32; 3]>, Vec<[f32; 3]>) = (0..DOWN)
                    .flat_map(|j| (0..ACROSS).map(move |i| (i, j)))
                    .map(|(i, j)| {
                        let d = direction(
                            (i as f32 + 0.5) / ACROSS as f32,
                            (j as f32 + 0.5) / DOWN as f32,
                        );
                        (add(at, d, radius), d.map(|x| -x))
                    })
                    .unzip();
                let (_, cl) = run(light, &probes, &facing, services, report);
                let m = probes.len();
                let r2 = radius * radius;
                let light_of = |k: usize| luminance([cl[k], cl[m + k], cl[2 * m + k]]) * r2;
                let mut intensity: Vec<f32> = (0..m).map(light_of).collect();
                let mut drawn = widened(&intensity);
                if let Some(aim) = aim {
                    let towards = widened(&aimed(at, aim));
                    for ((d, x), t) in drawn.iter_mut().zip(&mut intensity).zip(&towards) {
                        *d *= t;
                        *x *= t;
                    }
                }
                let exact = Sampler::of_cells(ACROSS, DOWN, |i, j| intensity[j * ACROSS + i]);
                let sampler = Sampler::of_cells(ACROSS, DOWN, |i, j| drawn[j * ACROSS + i]);
                let (Some(exact), Some(sampler)) = (exact, sampler) else {
                    return Err(match aim {
                        Some(_) => "shines on no mirror or glass (no caustics from it)".into(),
                        None => "gives no light all round".into(),
                    });
                };
                Ok(Emitter {
                    light,
                    shape: Shape::Point {
                        at,
                        radius,
                        sampler,
                    },
                    power: exact.integral(),
                })
            }
        }
    }

    /// Photons `range` of the `count` this light sends, each drawn from its place in a
    /// stratified set of `count` (so the same photons come out however they are split
    /// into runs); those the light gives nothing along are left out.
    pub fn emit(
        &self,
        range: std::ops::Range<u32>,
        count: u32,
        salt: u32,
        services: &mut dyn RendererServices,
        report: &mut Report,
    ) -> Vec<Start> {
        let square =
            |k: u32| hammersley::rotated(hammersley::base(k, count), hammersley::jittered(salt, 0));
        match &self.shape {
            Shape::Point {
                at,
                radius,
                sampler,
            } => {
                let ids: Vec<u32> = range.clone().collect();
                let dirs: Vec<[f32; 3]> = ids.iter().map(|&k| sampler.draw(square(k))).collect();
                let probes: Vec<[f32; 3]> = dirs.iter().map(|d| add(*at, *d, *radius)).collect();
                let facing: Vec<[f32; 3]> = dirs.iter().map(|d| d.map(|x| -x)).collect();
                let (_, cl) = run(self.light, &probes, &facing, services, report);
                let m = dirs.len();
                let r2 = radius * radius;
                (0..m)
                    .filter_map(|i| {
                        let density = sampler.density(dirs[i]);
                        let c = [cl[i], cl[m + i], cl[2 * m + i]];
                        (density > 0.0 && c.iter().any(|x| *x > 0.0)).then(|| Start {
                            id: ids[i],
                            org: *at,
                            dir: dirs[i],
                            power: c.map(|x| x * r2 / (count as f32 * density)),
                        })
                    })
                    .collect()
            }
            Shape::Distant { dir, reach } => {
                let Some([u, v, _]) = crate::rays::frame_around(*dir) else {
                    return Vec::new();
                };
                let r = reach.radius;
                let ids: Vec<u32> = range.clone().collect();
                let starts: Vec<[f32; 3]> = ids
                    .iter()
                    .map(|&k| {
                        let (a, b) = square(k);
                        let (rho, phi) = (r * a.sqrt(), TAU * b);
                        let across = add(u.map(|x| x * rho * phi.cos()), v, rho * phi.sin());
                        add(add(reach.centre, across, 1.0), *dir, -2.0 * r)
                    })
                    .collect();
                let facing: Vec<[f32; 3]> = starts.iter().map(|_| dir.map(|x| -x)).collect();
                let (_, cl) = run(self.light, &starts, &facing, services, report);
                let m = starts.len();
                let area = PI * r * r;
                (0..m)
                    .filter_map(|i| {
                        let c = [cl[i], cl[m + i], cl[2 * m + i]];
                        c.iter().any(|x| *x > 0.0).then(|| Start {
                            id: ids[i],
                            org: starts[i],
                            dir: *dir,
                            power: c.map(|x| x * area / count as f32),
                        })
                    })
                    .collect()
            }
        }
    }
}
