//! Stratified sample sets for area lights and `gather`: a Hammersley set of the unit
//! square rotated per point (Cranley and Patterson), the rotation hashed from the point's
//! position and a salt (the light, the call). The same bits come out at any thread count,
//! and where two grids share an edge their points there draw the same samples.

/// A 32-bit mix of two words (the finaliser of MurmurHash3 over their sum and product).
fn mix(a: u32, b: u32) -> u32 {
    let mut h = a.wrapping_mul(0x9e37_79b9) ^ b.wrapping_add(0x7f4a_7c15).rotate_left(16);
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^ (h >> 16)
}

/// A number in [0, 1) from 24 bits of a hash.
fn unit(h: u32) -> f32 {
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// The base-2 radical inverse of `i` (van der Corput), in [0, 1).
fn radical_inverse(i: u32) -> f32 {
    unit(i.reverse_bits())
}

/// Sample `sample` of a set of `count`, before rotation.
pub(crate) fn base(sample: u32, count: u32) -> (f32, f32) {
    (
        (sample as f32 + 0.5) / count.max(1) as f32,
        radical_inverse(sample),
    )
}

/// The rotation of the set at point `p`.
pub(crate) fn rotation(p: [f32; 3], salt: u32) -> (f32, f32) {
    let key = key(p, salt);
    (unit(mix(key, 1)), unit(mix(key, 2)))
}

/// A point's key for `jittered`: its position's bits hashed with a salt.
pub(crate) fn key(p: [f32; 3], salt: u32) -> u32 {
    p.iter().fold(salt, |h, x| mix(h, x.to_bits()))
}

/// A place within stratum `i` of a point's strata (both in [0, 1)), from its `key`.
pub(crate) fn jittered(key: u32, i: u32) -> (f32, f32) {
    let h = mix(key, i.wrapping_mul(2).wrapping_add(3));
    (unit(h), unit(mix(h, 0x6a09_e667)))
}

/// A base sample moved by a rotation, wrapped into the square.
pub(crate) fn rotated(base: (f32, f32), by: (f32, f32)) -> (f32, f32) {
    ((base.0 + by.0).fract(), (base.1 + by.1).fract())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotated_set_keeps_one_sample_in_each_row_and_each_column_of_its_strata() {
        // 16 samples of a Hammersley set: along u and along v apart, they lie 1/16 from
        // their neighbours round the square's wrap, as before the rotation.
        let by = rotation([0.25, -1.0, 3.0], 7);
        let set: Vec<(f32, f32)> = (0..16).map(|i| rotated(base(i, 16), by)).collect();
        for axis in [0, 1] {
            let mut x: Vec<f32> = set.iter().map(|s| [s.0, s.1][axis]).collect();
            assert!(x.iter().all(|x| (0.0..1.0).contains(x)));
            x.sort_by(f32::total_cmp);
            for k in 0..16 {
                let gap = (x[(k + 1) % 16] - x[k]).rem_euclid(1.0);
                assert!((gap - 1.0 / 16.0).abs() < 1e-5, "axis {axis}: {x:?}");
            }
        }
    }

    #[test]
    fn rotations_differ_between_points_and_repeat_at_one() {
        let a = rotation([1.0, 2.0, 3.0], 0);
        assert_eq!(a, rotation([1.0, 2.0, 3.0], 0));
        assert_ne!(a, rotation([1.0, 2.0, 3.5], 0));
        assert_ne!(a, rotation([1.0, 2.0, 3.0], 1));
    }
}
