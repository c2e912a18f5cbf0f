//! `noise::noise3` of eight points at once with AVX2, for the VM's loops over a grid (the
//! form `fbm` and `ripple` call, a fifth of their renders). Scalar, the lattice hash's
//! 32-bit multiplies and the gradient lookups keep the noise to one point at a time;
//! AVX2 has both for eight lanes (`vpmulld`, `vpermps`), which the x86-64 baseline the
//! project builds for lacks, so this is chosen at run time where the processor has it.
//! The operations are those of `noise::noise3` in the same order, without fused
//! multiply-adds, so every lane gives the scalar function's bits (the tests check it).

use std::arch::x86_64::*;

use crate::noise::{seed, AXIS_PRIME, BOUND, GRAD3};

/// Points worked at once.
pub const LANES: usize = 8;

/// The largest coordinate whose cell `_mm256_cvttps_epi32` finds as `noise::split` does
/// (beyond it, and for NaN, the scalar cast saturates where the vector one does not).
const LARGEST: f32 = 2_147_483_520.0;

/// One axis of the cells around eight coordinates: the hash of the lower and upper
/// lattice planes and the offsets from both.
#[derive(Clone, Copy)]
struct Axis {
    lo: __m256i,
    hi: __m256i,
    t: __m256,
    t1: __m256,
}

#[target_feature(enable = "avx2")]
fn axis(x: __m256, prime: u32) -> Axis {
    let i = _mm256_cvttps_epi32(x);
    // One less where truncation went up (negative coordinates): the floor.
    let above = _mm256_cmp_ps::<_CMP_LT_OQ>(x, _mm256_cvtepi32_ps(i));
    let i = _mm256_add_epi32(i, _mm256_castps_si256(above));
    let t = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
    let t = _mm256_and_ps(
        _mm256_min_ps(t, _mm256_set1_ps(1.0)),
        _mm256_cmp_ps::<_CMP_GE_OQ>(t, _mm256_setzero_ps()),
    );
    let p = _mm256_set1_epi32(prime as i32);
    Axis {
        lo: _mm256_mullo_epi32(i, p),
        hi: _mm256_mullo_epi32(_mm256_add_epi32(i, _mm256_set1_epi32(1)), p),
        t,
        t1: _mm256_sub_ps(t, _mm256_set1_ps(1.0)),
    }
}

/// `noise::mix`, lane by lane.
#[target_feature(enable = "avx2")]
fn mix(h: __m256i) -> __m256i {
    let h = _mm256_xor_si256(h, _mm256_srli_epi32::<16>(h));
    let h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x7FEB_352D));
    let h = _mm256_xor_si256(h, _mm256_srli_epi32::<15>(h));
    let h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x846C_A68B_u32 as i32));
    _mm256_xor_si256(h, _mm256_srli_epi32::<16>(h))
}

/// One component of `GRAD3` as two vectors of eight rows.
#[derive(Clone, Copy)]
struct Table {
    low: __m256,
    high: __m256,
}

#[target_feature(enable = "avx2")]
fn table(c: usize) -> Table {
    let row = |k: usize| GRAD3[k][c];
    Table {
        low: _mm256_setr_ps(
            row(0),
            row(1),
            row(2),
            row(3),
            row(4),
            row(5),
            row(6),
            row(7),
        ),
        high: _mm256_setr_ps(
            row(8),
            row(9),
            row(10),
            row(11),
            row(12),
            row(13),
            row(14),
            row(15),
        ),
    }
}

/// Row `index` (0 to 15) of a table, lane by lane.
#[target_feature(enable = "avx2")]
fn lookup(t: Table, index: __m256i, upper: __m256) -> __m256 {
    let low = _mm256_permutevar8x32_ps(t.low, index);
    let high = _mm256_permutevar8x32_ps(t.high, index);
    _mm256_blendv_ps(low, high, upper)
}

#[target_feature(enable = "avx2")]
fn fade(t: __m256) -> __m256 {
    let inner = _mm256_add_ps(
        _mm256_mul_ps(
            t,
            _mm256_sub_ps(_mm256_mul_ps(t, _mm256_set1_ps(6.0)), _mm256_set1_ps(15.0)),
        ),
        _mm256_set1_ps(10.0),
    );
    _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(t, t), t), inner)
}

#[target_feature(enable = "avx2")]
fn lerp(a: __m256, b: __m256, t: __m256) -> __m256 {
    _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)))
}

/// `noise::noise3([x[k], y[k], z[k]], channel)` into `out[k]` for each of eight lanes, or
/// `false` (and nothing written) where a coordinate is NaN or too large for the vector
/// cell search: the caller takes those points one at a time.
#[target_feature(enable = "avx2")]
pub fn noise3(p: [&[f32; LANES]; 3], channel: u32, out: &mut [f32; LANES]) -> bool {
    let [x, y, z] = p.map(|c| _mm256_setr_ps(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]));
    let limit = _mm256_set1_ps(LARGEST);
    let magnitude = |v: __m256| _mm256_andnot_ps(_mm256_set1_ps(-0.0), v);
    let inside = _mm256_and_ps(
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(magnitude(x), limit),
            _mm256_cmp_ps::<_CMP_LT_OQ>(magnitude(y), limit),
        ),
        _mm256_cmp_ps::<_CMP_LT_OQ>(magnitude(z), limit),
    );
    if _mm256_movemask_ps(inside) != 0xFF {
        return false;
    }
    let (ax, ay, az) = (
        axis(x, AXIS_PRIME[0]),
        axis(y, AXIS_PRIME[1]),
        axis(z, AXIS_PRIME[2]),
    );
    let s = _mm256_set1_epi32(seed(3, channel) as i32);
    let grads = [table(0), table(1), table(2)];
    // The corners in `noise::cube`'s order: four (x, y) corners on the near z face, then
    // the same four on the far one.
    let corner = |c: usize| -> __m256 {
        let pick = |a: &Axis, upper: bool| if upper { (a.hi, a.t1) } else { (a.lo, a.t) };
        let (hx, dx) = pick(&ax, c & 1 != 0);
        let (hy, dy) = pick(&ay, c & 2 != 0);
        let (hz, dz) = pick(&az, c & 4 != 0);
        let h = mix(_mm256_xor_si256(
            _mm256_xor_si256(_mm256_xor_si256(hx, hy), hz),
            s,
        ));
        let index = _mm256_and_si256(h, _mm256_set1_epi32(15));
        let eight = _mm256_set1_epi32(8);
        let upper = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(index, eight), eight));
        let (gx, gy, gz) = (
            lookup(grads[0], index, upper),
            lookup(grads[1], index, upper),
            lookup(grads[2], index, upper),
        );
        _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(gx, dx), _mm256_mul_ps(gy, dy)),
            _mm256_mul_ps(gz, dz),
        )
    };
    let w = fade(az.t);
    let face = |c: usize| lerp(corner(c), corner(c + 4), w);
    let n = [face(0), face(1), face(2), face(3)];
    let u = fade(ax.t);
    let v = lerp(lerp(n[0], n[1], u), lerp(n[2], n[3], u), fade(ay.t));
    let v = _mm256_add_ps(
        _mm256_set1_ps(0.5),
        _mm256_mul_ps(v, _mm256_set1_ps(0.5 / BOUND[2])),
    );
    // `f32::clamp(0, 1)`, compare by compare.
    let v = _mm256_blendv_ps(
        v,
        _mm256_setzero_ps(),
        _mm256_cmp_ps::<_CMP_LT_OQ>(v, _mm256_setzero_ps()),
    );
    let one = _mm256_set1_ps(1.0);
    let v = _mm256_blendv_ps(v, one, _mm256_cmp_ps::<_CMP_GT_OQ>(v, one));
    // SAFETY: `out` is eight floats, and the store needs no alignment.
    unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_points_give_the_bits_of_one_at_a_time() {
        if !crate::simd::avx2() {
            println!("no AVX2 here: nothing to compare");
            return;
        }
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = |scale: f32| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            ((state >> 40) as f32 / 16_777_216.0 - 0.5) * scale
        };
        let odd = [f32::NAN, f32::INFINITY, -3e9, -0.0, 1e-30, 7.0, -7.0, 2.1e9];
        let mut fell_back = 0;
        for round in 0..4000 {
            let scale = [2.0, 40.0, 1e4, 1e7, 4e9][round % 5];
            let mut p = [[0.0; LANES]; 3];
            for axis in p.iter_mut() {
                for v in axis.iter_mut() {
                    *v = next(scale);
                }
            }
            if round % 40 == 0 {
                p[round % 3][round % LANES] = odd[(round / 40) % odd.len()];
            }
            for channel in 0..3 {
                let mut out = [0.0; LANES];
                // SAFETY: `available` said the processor has AVX2.
                if !unsafe { noise3([&p[0], &p[1], &p[2]], channel, &mut out) } {
                    fell_back += 1;
                    continue;
                }
                for k in 0..LANES {
                    let one = crate::noise::noise3([p[0][k], p[1][k], p[2][k]], channel);
                    assert_eq!(out[k].to_bits(), one.to_bits(), "{p:?} lane {k}");
                }
            }
        }
        // The coordinates beyond the vector cell search are declined, not computed.
        assert!(fell_back > 0 && fell_back < 4000 * 3 / 2, "{fell_back}");
    }
}
