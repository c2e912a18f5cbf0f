//! `Interior` and `Exterior` volume shaders along traced rays. The colour `trace()` (and
//! `gather()`'s `"surface:Ci"`) brings back has crossed the space between the ray's origin
//! and its hit, which is the outside of the surface it hits where it meets that surface's
//! front (against its oriented normal) and its inside where it meets its back: the hit
//! surface's `Exterior` or `Interior` shader runs on the segment with `P` the hit, `I` the
//! segment from the ray's origin, `E` the origin, and `Ci`, `Oi` what the ray met, and the
//! `Ci` and `Oi` it leaves are what the ray brings back. Chosen by the surface met, not the
//! one casting: a ray inside a glass sphere crosses the sphere's interior whichever surface
//! sent it there. A ray that meets nothing crosses no volume.

use chiaro_math::buffers;
use chiaro_vm::{Grid, Input, Instance, Report};

use super::trace::Met;
use super::Tracer;
use crate::reyes::{started, Lit, Surfaced};
use crate::scene::FrameServices;

/// What a primitive's hits bring back, in 3 planes of their count each: where each is, its
/// oriented geometric normal, its colour and opacity; and each ray's origin.
struct Brought {
    p: Vec<f32>,
    ng: Vec<f32>,
    ci: Vec<f32>,
    oi: Vec<f32>,
    origins: Vec<[f32; 3]>,
}

impl Brought {
    /// The hits of `group` from the grid they were shaded on (`per` points a hit).
    fn of(s: &Surfaced, group: &[Met<'_>], per: usize) -> Brought {
        let (n, points) = (group.len(), per * group.len());
        let pick = |v: &[f32]| {
            let mut out = buffers::take(3 * n);
            for (b, m) in group.iter().enumerate() {
                for k in 0..3 {
                    out[k * n + b] = v[k * points + per * b + m.corner];
                }
            }
            out
        };
        Brought {
            p: pick(&s.p),
            ng: pick(&s.ng),
            ci: pick(&s.ci),
            oi: pick(&s.oi),
            origins: group.iter().map(|m| m.origin).collect(),
        }
    }

    /// Writes the hits' colours and opacities back where the grid has them.
    fn into_grid(self, s: &mut Surfaced, group: &[Met<'_>], per: usize) {
        let (n, points) = (group.len(), per * group.len());
        for (b, m) in group.iter().enumerate() {
            for k in 0..3 {
                s.ci[k * points + per * b + m.corner] = self.ci[k * n + b];
                s.oi[k * points + per * b + m.corner] = self.oi[k * n + b];
            }
        }
        [self.p, self.ng, self.ci, self.oi]
            .into_iter()
            .for_each(buffers::give);
    }
}

impl Tracer<'_> {
    /// Runs the volume shaders of the primitive the hits of `group` met over the rays'
    /// segments, changing the colours and opacities of the grid they were shaded on.
    pub(super) fn through_volumes(
        &self,
        group: &[Met<'_>],
        s: &mut Surfaced,
        frame: &mut FrameServices<'_>,
    ) {
        let Some(first) = group.first() else { return };
        let a = self.prims[first.prim].attributes;
        if a.interior.is_none() && a.exterior.is_none() {
            return;
        }
        let per = self.scene.points_per_hit(first.prim);
        let mut brought = Brought::of(s, group, per);
        let n = group.len();
        let at = |v: &[f32], k: usize| [v[k], v[n + k], v[2 * n + k]];
        for (volume, side) in [(&a.exterior, true), (&a.interior, false)] {
            let Some(volume) = volume else { continue };
            let segment = |k: usize| {
                let (p, o) = (at(&brought.p, k), brought.origins[k]);
                [p[0] - o[0], p[1] - o[1], p[2] - o[2]]
            };
            let front = |k: usize| {
                let (i, ng) = (segment(k), at(&brought.ng, k));
                i[0] * ng[0] + i[1] * ng[1] + i[2] * ng[2] < 0.0
            };
            let hits: Vec<usize> = (0..n).filter(|k| front(*k) == side).collect();
            if hits.is_empty() {
                continue;
            }
            let planes = |f: &dyn Fn(usize) -> [f32; 3]| {
                let mut out = buffers::take(3 * hits.len());
                for (j, &k) in hits.iter().enumerate() {
                    let v = f(k);
                    for c in 0..3 {
                        out[c * hits.len() + j] = v[c];
                    }
                }
                out
            };
            let p = planes(&|k| at(&brought.p, k));
            let i = planes(&segment);
            let e = planes(&|k| brought.origins[k]);
            let ci = planes(&|k| at(&brought.ci, k));
            let oi = planes(&|k| at(&brought.oi, k));
            let (c, o) = self.run_volume(first.prim, volume, [&p, &i, &e, &ci, &oi], frame);
            let m = hits.len();
            for (j, &k) in hits.iter().enumerate() {
                for comp in 0..3 {
                    brought.ci[comp * n + k] = c[comp * m + j];
                    brought.oi[comp * n + k] = o[comp * m + j];
                }
            }
            [p, i, e, ci, oi, c, o].into_iter().for_each(buffers::give);
        }
        brought.into_grid(s, group, per);
    }

    /// One volume shader of the primitive `at` (by its place) over segments given by `P`,
    /// `I`, `E`, `Ci`, `Oi` (3 planes each), with the primitive's lights, its rays one level
    /// deeper and cast from it; the `Ci` and `Oi` it leaves.
    fn run_volume(
        &self,
        at: usize,
        volume: &Instance,
        [p, i, e, ci, oi]: [&[f32]; 5],
        frame: &mut FrameServices<'_>,
    ) -> (Vec<f32>, Vec<f32>) {
        let n = p.len() / 3;
        let grid = Grid::regular(n, 1, 1.0, 1.0);
        let mut report = Report::new();
        let mut run = started(volume, n, &mut report);
        for (name, values) in [("P", p), ("I", i), ("E", e), ("Ci", ci), ("Oi", oi)] {
            let _ = run.set_global(name, Input::Varying(values));
        }
        let prim = &self.prims[at];
        run.set_space("object", prim.object_to_camera);
        let mut deeper = Tracer { from: at, ..*self }.deeper(frame, None);
        let mut lit = Lit::new(prim.lights, self.hider.shapes, &mut deeper);
        run.execute(&grid, &mut lit, &mut report, None);
        report.merge(lit.done());
        let out = |name: &str, given: &[f32]| {
            run.get(name)
                .map_or_else(|| buffers::copy(given), |(_, v)| buffers::copy(v))
        };
        let (c, o) = (out("Ci", ci), out("Oi", oi));
        frame.printed.push_str(&deeper.printed);
        frame.report.merge(report);
        frame.report.merge(deeper.report);
        (c, o)
    }
}
