//! The lighting functions of RI spec §15.6 over the lights cached for the grid: `ambient()`
//! sums the ambient lights; `diffuse`, `specular` and `phong` sum the others inside the
//! hemisphere around `N`, as the spec's own definitions through `illuminance` do, and skip
//! lights whose `__nondiffuse` or `__nonspecular` is set. Each runs light by light over
//! planes of the grid, with the unit directions to the lights computed once per grid.

use chiaro_bytecode::Reg;

use crate::data::Plane;
use crate::exec::Exec;
use crate::lanes::Lanes;
use crate::math::{dot, normalize, pow01, V3};
use crate::services::{Emission, LightSample};
use chiaro_math::buffers;

/// The points a loop visits.
fn points(lanes: Lanes<'_>) -> impl Iterator<Item = usize> + '_ {
    let (n, on) = match lanes {
        Lanes::All(n) => (n, None),
        Lanes::Some(on) => (on.len(), Some(on)),
    };
    (0..n).filter(move |i| on.is_none_or(|on| on[*i]))
}

/// A triple argument at every point, normalized, in planes (a uniform one repeated).
fn unit_planes(ex: &mut Exec<'_>, r: Reg) -> Vec<f32> {
    let n = ex.n;
    let mut out = buffers::take(3 * n);
    crate::math::normalize_planes(&ex.src(r).triple_planes(n), n, 1.0, &mut out);
    out
}

/// `dst = Σ Cl · w` over the lights `keep` selects, where `weights(direction, w)` fills a
/// weight for every point (so its loop has no branch and vectorises); the sum is taken
/// where the mask and the light's cone let it.
fn sum(
    ex: &mut Exec<'_>,
    dst: Option<Reg>,
    args: &[Reg],
    keep: fn(&LightSample) -> bool,
    weights: impl Fn(&[f32], &mut [f32]),
) {
    let Some(d) = dst else { return };
    ex.ensure_lights();
    let dl = ex.layout(d);
    let n = ex.n;
    let mut out = ex.take(d, args);
    let mut w = buffers::take(n);
    {
        let plane = dl.plane(n);
        let lanes = ex.mask.select(dl.varying);
        match lanes {
            Lanes::All(n) => (0..3).for_each(|k| out[k * plane..k * plane + n].fill(0.0)),
            Lanes::Some(_) => {
                for i in points(lanes) {
                    for k in 0..3 {
                        out[k * plane + i] = 0.0;
                    }
                }
            }
        }
        let lights = ex.lights.as_deref().unwrap_or(&[]);
        for (l, dir) in lights.iter().zip(&ex.light_dirs).filter(|(l, _)| keep(l)) {
            weights(dir, &mut w);
            // Without a test per point to stop at, the loop goes eight flags at a time.
            let everywhere = l.lit.iter().fold(true, |all, x| all & x);
            match lanes {
                Lanes::All(_) if everywhere && plane == n => add_weighted(&mut out, &w, &l.cl, n),
                _ => {
                    for i in points(lanes).filter(|i| l.lit.is_empty() || l.lit[*i]) {
                        for k in 0..3 {
                            out[k * plane + i] += w[i] * l.cl[k * n + i];
                        }
                    }
                }
            }
        }
    }
    buffers::give(w);
    ex.put(d, out);
}

crate::simd::dispatched! {
    /// `out += w · cl` over the three planes of `n` points.
    fn add_weighted(out: &mut [f32], w: &[f32], cl: &[f32], n: usize) {
        for k in 0..3 {
            let cl = &cl[k * n..(k + 1) * n];
            for ((o, w), c) in out[k * n..(k + 1) * n].iter_mut().zip(w).zip(cl) {
                *o += w * c;
            }
        }
    }
}

pub fn ambient(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    sum(
        ex,
        dst,
        args,
        |l| l.emission == Emission::Ambient,
        |_, w| w.fill(1.0),
    );
}

fn lit(l: &LightSample) -> bool {
    l.emission != Emission::Ambient
}

/// The three planes of a triple over `n` points, zipped point by point.
fn triples(v: &[f32], n: usize) -> impl Iterator<Item = V3> + '_ {
    let (x, rest) = v.split_at(n);
    let (y, z) = rest.split_at(n);
    x.iter().zip(y).zip(&z[..n]).map(|((x, y), z)| [*x, *y, *z])
}

pub fn diffuse(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let n = ex.n;
    let normals = unit_planes(ex, args[0]);
    sum(
        ex,
        dst,
        args,
        |l| lit(l) && !l.nondiffuse,
        |dir, w| diffuse_weights(dir, &normals, n, w),
    );
    buffers::give(normals);
}

crate::simd::dispatched! {
    /// `max(0, N·L)` at each point, for unit directions to the light.
    fn diffuse_weights(dir: &[f32], normals: &[f32], n: usize, w: &mut [f32]) {
        for ((w, d), nn) in w.iter_mut().zip(triples(dir, n)).zip(triples(normals, n)) {
            *w = dot(d, nn).max(0.0);
        }
    }
}

/// `max(0, N·H)` with `H` halfway between the (unit) directions to the light and the
/// viewer, the base of the spec's `specularbrdf`.
#[inline(always)]
fn half_cosine(to_light: V3, nn: V3, v: V3) -> f32 {
    let h = [to_light[0] + v[0], to_light[1] + v[1], to_light[2] + v[2]];
    let len = dot(h, h).sqrt();
    if len > 0.0 {
        (dot(nn, h) / len).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The highlight exponent of a roughness, `8/roughness`, as Aqsis and Pixie compute
/// `specular()`: their renders of the tutorial's `test.rib` (`../shared/reference`) show
/// highlights this tight, where the RI spec's pseudo-code, `1/roughness`, gives ones
/// nearly three times as wide. A roughness of 0 is a mirror: only `N·H = 1` is lit.
#[inline(always)]
fn exponent(roughness: f32) -> f32 {
    if roughness > 0.0 {
        8.0 / roughness
    } else {
        f32::MAX
    }
}

/// One value per point of a float argument (a uniform one repeated).
fn per_point(ex: &mut Exec<'_>, r: Reg) -> Vec<f32> {
    let n = ex.n;
    let mut out = buffers::take(n);
    match ex.src(r).plane(0) {
        Plane::Uniform(v) => out.fill(v),
        Plane::Varying(p) => out.copy_from_slice(&p[..n]),
    }
    out
}

/// `w[i] = w[i]^k` by repeated squaring, a few multiplications of whole runs of points:
/// the usual highlight (`roughness` 0.1, 0.05...) has a whole-number exponent.
#[inline]
fn power_by_squaring(w: &mut [f32], k: u32) {
    for run in w.chunks_mut(64) {
        let mut base = [0.0f32; 64];
        let base = &mut base[..run.len()];
        base.copy_from_slice(run);
        run.fill(1.0);
        let mut k = k;
        while k > 0 {
            if k & 1 == 1 {
                run.iter_mut().zip(&*base).for_each(|(r, b)| *r *= b);
            }
            base.iter_mut().for_each(|b| *b *= *b);
            k >>= 1;
        }
    }
}

/// The exponent when every point has the same whole-number one (within rounding of
/// `8/roughness`), up to 256.
fn whole_exponent(rough: &[f32]) -> Option<u32> {
    let first = *rough.first()?;
    if rough
        .iter()
        .fold(false, |differs, r| differs | (*r != first))
    {
        return None;
    }
    let e = exponent(first);
    let k = e.round();
    ((e - k).abs() < 1e-4 * k && (1.0..=256.0).contains(&k)).then_some(k as u32)
}

pub fn specular(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let n = ex.n;
    let (normals, views) = (unit_planes(ex, args[0]), unit_planes(ex, args[1]));
    let rough = per_point(ex, args[2]);
    let whole = if ex.src(args[2]).varying() {
        whole_exponent(&rough)
    } else {
        whole_exponent(&rough[..1.min(rough.len())])
    };
    sum(
        ex,
        dst,
        args,
        |l| lit(l) && !l.nonspecular,
        |dir, w| specular_weights(dir, (&normals, &views), (&rough, whole), n, w),
    );
    buffers::give(normals);
    buffers::give(views);
    buffers::give(rough);
}

crate::simd::dispatched! {
    /// The highlight at each point from one light: `max(0, N·H)` raised to the exponent of
    /// the roughness, its whole-number form when it has one.
    fn specular_weights(
        dir: &[f32],
        surface: (&[f32], &[f32]),
        roughness: (&[f32], Option<u32>),
        n: usize,
        w: &mut [f32],
    ) {
        let ((normals, views), (rough, whole)) = (surface, roughness);
        let inputs = triples(dir, n)
            .zip(triples(normals, n))
            .zip(triples(views, n));
        for (w, ((d, nn), v)) in w.iter_mut().zip(inputs) {
            // A light behind the surface adds nothing.
            let c = half_cosine(d, nn, v);
            *w = if dot(d, nn) > 0.0 { c } else { 0.0 };
        }
        match whole {
            Some(k) => power_by_squaring(w, k),
            None => {
                for (w, r) in w.iter_mut().zip(rough) {
                    *w = pow01(*w, exponent(*r));
                }
            }
        }
    }
}

pub fn specularbrdf(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    let dl = ex.layout(d);
    let mut out = ex.take(d, args);
    {
        let (l, nn, v, r) = (
            ex.src(args[0]),
            ex.src(args[1]),
            ex.src(args[2]),
            ex.src(args[3]),
        );
        crate::lanes::fill::<3>(&mut out, dl.plane(ex.n), ex.mask.select(dl.varying), |i| {
            let c = half_cosine(
                normalize(l.get(i)),
                normalize(nn.get(i)),
                normalize(v.get(i)),
            );
            let b = pow01(c, exponent(r.at(0, i)));
            [b, b, b]
        });
    }
    ex.put(d, out);
}

/// `phong(N, V, size)`: `Cl · pow(max(0, R·L), size)` with `R` the mirror direction of the
/// view (RI spec §15.6).
pub fn phong(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let n = ex.n;
    let (normals, views) = (unit_planes(ex, args[0]), unit_planes(ex, args[1]));
    let size = per_point(ex, args[2]);
    sum(
        ex,
        dst,
        args,
        |l| lit(l) && !l.nonspecular,
        |dir, w| {
            let inputs = triples(dir, n)
                .zip(triples(&normals, n))
                .zip(triples(&views, n));
            for ((w, ((d, nn), v)), s) in w.iter_mut().zip(inputs).zip(&size) {
                // R = reflect(-V, N) = 2 (N·V) N - V.
                let nv = dot(nn, v);
                let r = [
                    2.0 * nv * nn[0] - v[0],
                    2.0 * nv * nn[1] - v[1],
                    2.0 * nv * nn[2] - v[2],
                ];
                let c = if dot(d, nn) > 0.0 {
                    dot(r, d).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                *w = pow01(c, s.max(0.0));
            }
        },
    );
    buffers::give(normals);
    buffers::give(views);
    buffers::give(size);
}

/// `clearlighting()` (Pixie): forgets the grid's lights, so the next lighting call runs the
/// light shaders again (after a shader moved `P` or `N`).
pub fn clearlighting(ex: &mut Exec<'_>, _: u32, _: Option<Reg>, _: &[Reg]) {
    ex.lights = None;
    ex.light_dirs.drain(..).for_each(buffers::give);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_exponents_are_found_and_raised_exactly() {
        assert_eq!(whole_exponent(&[0.1; 4]), Some(80));
        assert_eq!(whole_exponent(&[0.05, 0.05]), Some(160));
        assert_eq!(whole_exponent(&[0.3]), None);
        assert_eq!(whole_exponent(&[0.1, 0.2]), None);
        assert_eq!(whole_exponent(&[0.0]), None);
        let mut w = vec![0.0, 0.5, 0.9, 1.0];
        power_by_squaring(&mut w, 10);
        for (got, x) in w.iter().zip([0.0f32, 0.5, 0.9, 1.0]) {
            assert!((got - x.powi(10)).abs() < 1e-7, "{got}");
        }
    }
}
