//! The geometric functions of RI spec §15.2: components, lengths and distances, reflection
//! and refraction, Fresnel, rotation, and transforms between named spaces.

use chiaro_bytecode::{Base, Reg};

use super::{map1, map2, map3, write_arg};
use crate::data::Read;
use crate::exec::Exec;
use crate::lanes::{fill, Lanes};
use crate::math::{
    add, cross, dot, length as norm, mat_inverse, mat_mul, normalize as unit, scale, sub,
    transform_normal, transform_point, transform_vector, M16, V3,
};
use crate::services::Answer;

pub fn xcomp(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map1::<3, 1>(ex, dst, args, |p| [p[0]]);
}

pub fn ycomp(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map1::<3, 1>(ex, dst, args, |p| [p[1]]);
}

pub fn zcomp(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map1::<3, 1>(ex, dst, args, |p| [p[2]]);
}

fn set_component(ex: &mut Exec<'_>, args: &[Reg], k: usize) {
    let value = args[1];
    let v: Vec<f32> = {
        let s = ex.src(value);
        (0..ex.n).map(|i| s.at(0, i)).collect()
    };
    write_arg::<3>(ex, args[0], |i, mut p| {
        p[k] = v[i.min(v.len() - 1)];
        p
    });
}

pub fn setxcomp(ex: &mut Exec<'_>, _: u32, _: Option<Reg>, args: &[Reg]) {
    set_component(ex, args, 0);
}

pub fn setycomp(ex: &mut Exec<'_>, _: u32, _: Option<Reg>, args: &[Reg]) {
    set_component(ex, args, 1);
}

pub fn setzcomp(ex: &mut Exec<'_>, _: u32, _: Option<Reg>, args: &[Reg]) {
    set_component(ex, args, 2);
}

pub fn length(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map1::<3, 1>(ex, dst, args, |v| [norm(v)]);
}

pub fn normalize(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map1::<3, 3>(ex, dst, args, unit);
}

pub fn distance(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map2::<3, 3, 1>(ex, dst, args, |a, b| [norm(sub(a, b))]);
}

/// The distance from `q` to the segment from `p0` to `p1`.
pub(crate) fn segment_distance(p0: V3, p1: V3, q: V3) -> f32 {
    let d = sub(p1, p0);
    let dd = dot(d, d);
    let t = if dd > 0.0 {
        (dot(sub(q, p0), d) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(q, add(p0, scale(d, t))))
}

pub fn ptlined(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map3::<3, 3, 3, 1>(ex, dst, args, |a, b, q| [segment_distance(a, b, q)]);
}

/// `q` rotated by `angle` radians about the axis through `p0` and `p1` (Rodrigues'
/// formula), in the sense of RenderMan's `Rotate` about the axis `p1 - p0`.
pub(crate) fn rotate_about(q: V3, angle: f32, p0: V3, p1: V3) -> V3 {
    let k = unit(sub(p1, p0));
    let v = sub(q, p0);
    let (s, c) = angle.sin_cos();
    let r = add(
        add(scale(v, c), scale(cross(k, v), s)),
        scale(k, dot(k, v) * (1.0 - c)),
    );
    add(p0, r)
}

/// `rotate(point, angle, p0, p1)`, or the matrix form `rotate(m, angle, axis)`.
pub fn rotate(ex: &mut Exec<'_>, import: u32, dst: Option<Reg>, args: &[Reg]) {
    if ex.layout(args[0]).base == Base::Matrix {
        return super::matrix::rotate(ex, import, dst, args);
    }
    let Some(d) = dst else { return };
    let dl = ex.layout(d);
    let mut out = ex.take(d, args);
    {
        let (q, a, p0, p1) = (
            ex.src(args[0]),
            ex.src(args[1]),
            ex.src(args[2]),
            ex.src(args[3]),
        );
        fill::<3>(&mut out, dl.plane(ex.n), ex.mask.select(dl.varying), |i| {
            rotate_about(q.get(i), a.at(0, i), p0.get(i), p1.get(i))
        });
    }
    ex.put(d, out);
}

/// `faceforward(N, I [, Nref])`: `N` turned to face against `I`, judged by `Nref`, or by the
/// surface's `Ng` when there is none (RI spec §15.2).
pub fn faceforward(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let Some(d) = dst else { return };
    let dl = ex.layout(d);
    let mut out = ex.take(d, args);
    {
        let n = ex.n;
        let (nn, ii) = (ex.src(args[0]), ex.src(args[1]));
        // The reference: the argument, else the surface's `Ng`, else `N` itself.
        let r = match args.get(2) {
            Some(r) => ex.src(*r),
            None => ex.global_src("Ng").unwrap_or(nn),
        };
        let (plane, lanes) = (dl.plane(n), ex.mask.select(dl.varying));
        reading!(nn, 3, n, |a| reading!(ii, 3, n, |b| reading!(
            r,
            3,
            n,
            |c| face_forward(&mut out, plane, lanes, (a, b, c))
        )));
    }
    ex.put(d, out);
}

/// `faceforward`'s loop for one combination of uniform and varying arguments, compiled
/// on its own: eight of them inside `faceforward` made it big enough that the optimiser
/// left the per-point closure a call in each.
#[inline(never)]
fn face_forward(
    out: &mut [f32],
    plane: usize,
    lanes: Lanes<'_>,
    (a, b, c): (impl Read<3>, impl Read<3>, impl Read<3>),
) {
    if let (Lanes::All(n), Some(a), Some(b), Some(c)) = (lanes, a.planes(), b.planes(), c.planes())
    {
        if plane == n {
            return face_forward_planes(out, n, a, b, c);
        }
    }
    fill::<3>(out, plane, lanes, |i| {
        let (v, view, re): (V3, V3, V3) = (a.read(i), b.read(i), c.read(i));
        let s = if dot(view, re) > 0.0 { -1.0 } else { 1.0 };
        [v[0] * s, v[1] * s, v[2] * s]
    })
}

crate::simd::dispatched! {
    /// `face_forward` over every point of varying arguments, each plane cut to `n` here
    /// so that no index needs a check.
    fn face_forward_planes(out: &mut [f32], n: usize, a: [&[f32]; 3], b: [&[f32]; 3], c: [&[f32]; 3]) {
        let [ax, ay, az] = a.map(|p| &p[..n]);
        let [bx, by, bz] = b.map(|p| &p[..n]);
        let [cx, cy, cz] = c.map(|p| &p[..n]);
        let (ox, rest) = out.split_at_mut(n);
        let (oy, oz) = rest.split_at_mut(n);
        let (oy, oz) = (&mut oy[..n], &mut oz[..n]);
        for i in 0..n {
            let view = [bx[i], by[i], bz[i]];
            let s = if dot(view, [cx[i], cy[i], cz[i]]) > 0.0 { -1.0 } else { 1.0 };
            (ox[i], oy[i], oz[i]) = (ax[i] * s, ay[i] * s, az[i] * s);
        }
    }
}

pub(crate) fn reflect_value(i: V3, n: V3) -> V3 {
    sub(i, scale(n, 2.0 * dot(i, n)))
}

/// The refracted direction for relative index `eta` (RI spec §15.2), zero on total
/// internal reflection.
pub(crate) fn refract_value(i: V3, n: V3, eta: f32) -> V3 {
    let c = dot(i, n);
    let k = 1.0 - eta * eta * (1.0 - c * c);
    if k < 0.0 {
        [0.0; 3]
    } else {
        sub(scale(i, eta), scale(n, eta * c + k.sqrt()))
    }
}

pub fn reflect(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map2::<3, 3, 3>(ex, dst, args, reflect_value);
}

pub fn refract(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    map3::<3, 3, 1, 3>(ex, dst, args, |i, n, [eta]| refract_value(i, n, eta));
}

/// The reflected fraction of unpolarised light for the dielectric Fresnel equations, with
/// `eta` the ratio of the indices outside to inside; 1 on total internal reflection.
pub(crate) fn fresnel_kr(i: V3, n: V3, eta: f32) -> f32 {
    let cos_i = (-dot(unit(i), unit(n))).abs().min(1.0);
    let sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
    if sin_t2 >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin_t2).sqrt();
    let rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// `fresnel(I, N, eta, Kr, Kt [, R, T])`.
pub fn fresnel(ex: &mut Exec<'_>, _: u32, _: Option<Reg>, args: &[Reg]) {
    let n = ex.n;
    let (kr, dirs): (Vec<f32>, Vec<(V3, V3)>) = {
        let (ii, nn, eta) = (ex.src(args[0]), ex.src(args[1]), ex.src(args[2]));
        (0..n)
            .map(|p| {
                let (i, nv, e): (V3, V3, f32) = (ii.get(p), nn.get(p), eta.at(0, p));
                (
                    fresnel_kr(i, nv, e),
                    (reflect_value(i, nv), refract_value(unit(i), unit(nv), e)),
                )
            })
            .unzip()
    };
    write_arg::<1>(ex, args[3], |i, _| [kr[i]]);
    write_arg::<1>(ex, args[4], |i, _| [1.0 - kr[i]]);
    if args.len() == 7 {
        write_arg::<3>(ex, args[5], |i, _| dirs[i].0);
        write_arg::<3>(ex, args[6], |i, _| dirs[i].1);
    }
}

/// How a transform applies its matrix.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Point,
    Vector,
    Normal,
}

/// The matrix a `transform` call applies: `(to, p)`, `(from, to, p)`, `(m, p)` or
/// `(from, m, p)`.
fn call_matrix(ex: &mut Exec<'_>, args: &[Reg]) -> M16 {
    let first_matrix = ex.layout(args[0]).base == Base::Matrix;
    let matrix_at = |ex: &Exec<'_>, r: Reg| -> M16 { ex.src(r).get::<16>(0) };
    match args.len() {
        2 if first_matrix => matrix_at(ex, args[0]),
        2 => {
            let to = ex.text(args[0]);
            mat_inverse(&ex.space(&to))
        }
        _ if ex.layout(args[1]).base == Base::Matrix => {
            let from = ex.text(args[0]);
            let m = matrix_at(ex, args[1]);
            mat_mul(&ex.space(&from), &m)
        }
        _ => {
            let (from, to) = (ex.text(args[0]), ex.text(args[1]));
            let f = ex.space(&from);
            // Into "current", as every light's `point "shader" (0, 0, 0)` default goes:
            // inverting the identity was a tenth of a point light's run on a small grid.
            if to == "current" {
                return f;
            }
            mat_mul(&f, &mat_inverse(&ex.space(&to)))
        }
    }
}

fn transform_call(ex: &mut Exec<'_>, dst: Option<Reg>, args: &[Reg], kind: Kind) {
    let Some(d) = dst else { return };
    let m = call_matrix(ex, args);
    let inverse = if kind == Kind::Normal {
        mat_inverse(&m)
    } else {
        m
    };
    let value = *args.last().unwrap_or(&d);
    let dl = ex.layout(d);
    let mut out = ex.take(d, &[value]);
    {
        let (v, n) = (ex.src(value), ex.n);
        let (plane, lanes) = (dl.plane(n), ex.mask.select(dl.varying));
        let o = &mut out;
        // One loop per kind: testing the kind at every point kept the loop from vectorising.
        reading!(v, 3, n, |x| match kind {
            Kind::Point => fill::<3>(o, plane, lanes, |i| transform_point(&m, x.read(i))),
            Kind::Vector => fill::<3>(o, plane, lanes, |i| transform_vector(&m, x.read(i))),
            Kind::Normal => fill::<3>(o, plane, lanes, |i| transform_normal(&inverse, x.read(i))),
        });
    }
    ex.put(d, out);
}

pub fn transform(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    transform_call(ex, dst, args, Kind::Point);
}

pub fn vtransform(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    transform_call(ex, dst, args, Kind::Vector);
}

pub fn ntransform(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    transform_call(ex, dst, args, Kind::Normal);
}

/// `depth(P)`: camera-space depth mapped from the near and far clipping planes to [0, 1].
pub fn depth(ex: &mut Exec<'_>, _: u32, dst: Option<Reg>, args: &[Reg]) {
    let (near, far) = match ex.services.option("Clipping") {
        Some(Answer::Floats(v)) if v.len() >= 2 && v[1] > v[0] => (v[0], v[1]),
        _ => (f32::EPSILON, f32::MAX),
    };
    let camera = ex.space("camera");
    let to_camera = mat_inverse(&camera);
    map1::<3, 1>(ex, dst, args, |p| {
        let z = transform_point(&to_camera, p)[2];
        [(z - near) / (far - near)]
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refraction_obeys_snell() {
        let i = unit([1.0, -1.0, 0.0]);
        let t = refract_value(i, [0.0, 1.0, 0.0], 1.0 / 1.5);
        let (sin_i, sin_t) = (i[0], t[0] / norm(t));
        assert!((sin_i - 1.5 * sin_t).abs() < 1e-5);
        assert_eq!(
            refract_value(unit([1.0, -0.1, 0.0]), [0.0, 1.0, 0.0], 1.5),
            [0.0; 3]
        );
    }

    #[test]
    fn fresnel_at_normal_incidence_is_the_textbook_value() {
        // ((n1 - n2) / (n1 + n2))² = 0.04 for glass.
        let kr = fresnel_kr([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], 1.0 / 1.5);
        assert!((kr - 0.04).abs() < 1e-6, "{kr}");
        assert_eq!(
            fresnel_kr(unit([1.0, -0.1, 0.0]), [0.0, 1.0, 0.0], 1.5),
            1.0
        );
    }

    #[test]
    fn rotation_follows_the_right_hand_rule() {
        let q = rotate_about(
            [1.0, 0.0, 0.0],
            std::f32::consts::FRAC_PI_2,
            [0.0; 3],
            [0.0, 0.0, 1.0],
        );
        assert!(norm(sub(q, [0.0, 1.0, 0.0])) < 1e-6, "{q:?}");
    }

    #[test]
    fn segment_distance_clamps_to_the_ends() {
        assert_eq!(
            segment_distance([0.0; 3], [2.0, 0.0, 0.0], [1.0, 3.0, 0.0]),
            3.0
        );
        assert_eq!(
            segment_distance([0.0; 3], [2.0, 0.0, 0.0], [5.0, 4.0, 0.0]),
            5.0
        );
    }
}
