//! Per-point arithmetic on the VM's values: triples as `[f32; 3]` and matrices as `[f32; 16]`
//! in RenderMan's row-vector order (the translation in elements 12-14), so that every
//! built-in is written once as a function of plain values.

use chiaro_math::Matrix4;

pub type V3 = [f32; 3];
pub type M16 = [f32; 16];

pub const IDENTITY: M16 = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

#[inline(always)]
pub fn dot(a: V3, b: V3) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub fn scale(a: V3, s: f32) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub fn length(a: V3) -> f32 {
    dot(a, a).sqrt()
}

/// The unit vector along `a`; the zero vector stays zero (as PRMan and Aqsis give).
#[inline(always)]
pub fn normalize(a: V3) -> V3 {
    let l = length(a);
    if l > 0.0 {
        scale(a, 1.0 / l)
    } else {
        [0.0; 3]
    }
}

crate::simd::dispatched! {
    /// Normalizes triples held in three planes of `n` into `out` (three planes), scaled by
    /// `sign`: a loop over slices, so it vectorises; zero vectors stay zero.
    pub fn normalize_planes(v: &[f32], n: usize, sign: f32, out: &mut [f32]) {
        let (x, rest) = v.split_at(n);
        let (y, z) = rest.split_at(n);
        let (ox, rest) = out.split_at_mut(n);
        let (oy, oz) = rest.split_at_mut(n);
        let inputs = x.iter().zip(y).zip(&z[..n]);
        let outputs = ox.iter_mut().zip(oy.iter_mut()).zip(oz[..n].iter_mut());
        for (((x, y), z), ((ox, oy), oz)) in inputs.zip(outputs) {
            let len = (x * x + y * y + z * z).sqrt();
            let s = if len > 0.0 { sign / len } else { 0.0 };
            (*ox, *oy, *oz) = (x * s, y * s, z * s);
        }
    }
}

/// `a · b`: `a` applied first, as RenderMan's row vectors multiply.
pub fn mat_mul(a: &M16, b: &M16) -> M16 {
    std::array::from_fn(|k| {
        let (i, j) = (k / 4, k % 4);
        (0..4).map(|m| a[i * 4 + m] * b[m * 4 + j]).sum()
    })
}

fn to_matrix4(m: &M16) -> Matrix4 {
    Matrix4::from_rib(m)
}

/// The inverse; a singular matrix gives all zeros.
pub fn mat_inverse(m: &M16) -> M16 {
    to_matrix4(m)
        .inverse()
        .map_or([0.0; 16], |inv| inv.to_rib())
}

pub fn determinant(m: &M16) -> f32 {
    let a: [[f64; 4]; 4] =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(m[i * 4 + j])));
    let minor = |r: usize, c: usize| -> f64 {
        let rows: Vec<usize> = (0..4).filter(|x| *x != r).collect();
        let cols: Vec<usize> = (0..4).filter(|x| *x != c).collect();
        let e = |i: usize, j: usize| a[rows[i]][cols[j]];
        e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
            - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
            + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
    };
    (0..4)
        .map(|c| if c % 2 == 0 { 1.0 } else { -1.0 } * a[0][c] * minor(0, c))
        .sum::<f64>() as f32
}

/// `p · M` with the homogeneous divide.
#[inline]
pub fn transform_point(m: &M16, p: V3) -> V3 {
    let r: [f32; 4] =
        std::array::from_fn(|j| p[0] * m[j] + p[1] * m[4 + j] + p[2] * m[8 + j] + m[12 + j]);
    let w = if r[3] != 0.0 { r[3] } else { 1.0 };
    [r[0] / w, r[1] / w, r[2] / w]
}

/// `v · M` without translation.
#[inline]
pub fn transform_vector(m: &M16, v: V3) -> V3 {
    std::array::from_fn(|j| v[0] * m[j] + v[1] * m[4 + j] + v[2] * m[8 + j])
}

/// Normals transform by the inverse transpose: `n · (M⁻¹)ᵀ`, given `M⁻¹`.
#[inline]
pub fn transform_normal(inverse: &M16, n: V3) -> V3 {
    std::array::from_fn(|j| {
        n[0] * inverse[j * 4] + n[1] * inverse[j * 4 + 1] + n[2] * inverse[j * 4 + 2]
    })
}

/// `x^e` for `x` in [0, 1] and `e >= 0`, the power in every highlight, as `2^(e·log2 x)`
/// with polynomial `log2` and `2^f` and no branch, so a loop of them vectorises where
/// libm's `powf` is a call per point. The relative error is about 1e-7 per unit of the
/// result's `log2` (below 2e-5 down to 1e-30; smaller results flush to 0).
#[inline(always)]
pub fn pow01(x: f32, e: f32) -> f32 {
    // log2(x) = k + log2(m), m in [√½, √2), by the series of atanh((m - 1) / (m + 1)).
    let bits = x.max(f32::MIN_POSITIVE).to_bits();
    let high = (bits & 0x007f_ffff) > 0x0035_04f3;
    let k = (bits >> 23) as i32 - 127 + i32::from(high);
    let m = f32::from_bits((bits & 0x007f_ffff) | if high { 0x3f00_0000 } else { 0x3f80_0000 });
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let series = t * (2.0 + t2 * (2.0 / 3.0 + t2 * (0.4 + t2 * (2.0 / 7.0 + t2 * (2.0 / 9.0)))));
    let log2 = k as f32 + series * std::f32::consts::LOG2_E;
    // 2^y = 2^i · e^((y - i) ln 2), with i the nearest integer to y (y <= 0 here).
    let y = (e * log2).max(-126.0);
    let i = -((0.5 - y) as i32);
    let z = (y - i as f32) * std::f32::consts::LN_2;
    let p = 1.0
        + z * (1.0
            + z * (0.5
                + z * (1.0 / 6.0 + z * (1.0 / 24.0 + z * (1.0 / 120.0 + z * (1.0 / 720.0))))));
    let r = p * f32::from_bits(((i + 127) as u32) << 23);
    if x <= 0.0 {
        if e == 0.0 {
            1.0
        } else {
            0.0
        }
    } else if y <= -126.0 {
        0.0
    } else {
        r
    }
}

pub fn from_matrix4(m: &Matrix4) -> M16 {
    m.to_rib()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_the_identity() {
        let m = from_matrix4(
            &(Matrix4::rotate(30.0, 1.0, 2.0, 3.0) * Matrix4::translate(1.0, -2.0, 5.0)),
        );
        let p = mat_mul(&m, &mat_inverse(&m));
        for (a, b) in p.iter().zip(IDENTITY.iter()) {
            assert!((a - b).abs() < 1e-5, "{p:?}");
        }
    }

    #[test]
    fn determinant_of_a_scale_is_the_product() {
        let m = from_matrix4(&Matrix4::scale(2.0, 3.0, 4.0));
        assert!((determinant(&m) - 24.0).abs() < 1e-5);
        let r = from_matrix4(&Matrix4::rotate(77.0, 0.3, 1.0, 0.2));
        assert!((determinant(&r) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn pow01_matches_powf() {
        let mut worst: f32 = 0.0;
        for j in 0..=4000 {
            let x = j as f32 / 4000.0;
            for e in [0.0f32, 0.5, 1.0, 2.0, 8.0, 10.0, 33.3, 100.0, 1000.0] {
                let (want, got) = (x.powf(e), pow01(x, e));
                if want > 1e-30 {
                    worst = worst.max(((got - want) / want).abs());
                } else {
                    assert!(got < 1e-29, "{x}^{e}: {got}");
                }
            }
        }
        assert!(worst < 2e-5, "relative error {worst}");
        assert_eq!(
            (pow01(0.0, 10.0), pow01(1.0, 10.0), pow01(0.5, 1.0)),
            (0.0, 1.0, 0.5)
        );
    }

    #[test]
    fn normals_stay_perpendicular_under_a_shear() {
        let mut m = IDENTITY;
        m[4] = 2.0; // y adds 2 to x
        let inv = mat_inverse(&m);
        let (t, n) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let (t2, n2) = (transform_vector(&m, t), transform_normal(&inv, n));
        assert!(dot(t2, n2).abs() < 1e-6);
        assert_eq!(transform_point(&m, [0.0, 1.0, 0.0]), [2.0, 1.0, 0.0]);
    }
}
