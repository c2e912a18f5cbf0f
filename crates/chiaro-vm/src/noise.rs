//! The Shading Language's lattice noises: `noise`, `pnoise` and `cellnoise` (RenderMan
//! Interface Specification 3.2, §15.1), as pure scalar functions that the VM calls once per
//! shading point and output component.
//!
//! `noise` is gradient noise after Perlin, "Improving Noise" (SIGGRAPH 2002): every integer
//! lattice point gets a pseudo-random gradient, a point's value blends the corners' linear
//! ramps with the quintic fade 6t⁵ − 15t⁴ + 10t³, so the function is C2 continuous and exactly
//! 0.5 at every lattice point. Gradients are picked by hashing the lattice index rather than
//! through a 256-entry permutation, so the lattice never repeats within the `i32` range and a
//! `channel` number can be folded into the hash: the three components of a colour- or
//! point-valued noise are then independent noises rather than shifted copies of one. `pnoise`
//! wraps the lattice index modulo the period before hashing, and `cellnoise` hashes the cell
//! index straight into a uniform value in [0, 1).
//!
//! Each dimension's output is scaled by the worst case of its gradient set over every possible
//! hash outcome (checked by the tests), so results lie in [0, 1] without clamping; the final
//! clamp only guards rounding. No input panics: NaN and infinite coordinates give finite,
//! in-range values.

/// Odd multipliers that spread a lattice index over the hash input, one per axis (the 32-bit
/// primes of xxHash).
pub(crate) const AXIS_PRIME: [u32; 4] = [0x9E37_79B1, 0x85EB_CA77, 0xC2B2_AE3D, 0x27D4_EB2F];

// cos and sin of 11.25° and 33.75°, from which the 2D gradients are built.
const C11: f32 = 0.980_785_3;
const S11: f32 = 0.195_090_32;
const C34: f32 = 0.831_469_6;
const S34: f32 = 0.555_570_2;

/// 2D gradients: 16 unit vectors at angles (k + ½)·22.5°, so that none lies along an axis.
const GRAD2: [[f32; 2]; 16] = [
    [C11, S11],
    [C34, S34],
    [S34, C34],
    [S11, C11],
    [-S11, C11],
    [-S34, C34],
    [-C34, S34],
    [-C11, S11],
    [-C11, -S11],
    [-C34, -S34],
    [-S34, -C34],
    [-S11, -C11],
    [S11, -C11],
    [S34, -C34],
    [C34, -S34],
    [C11, -S11],
];

/// 3D gradients: Perlin's twelve cube-edge directions, padded to sixteen by repeating four of
/// them as he does, so that four hash bits pick one.
pub(crate) const GRAD3: [[f32; 3]; 16] = [
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [1.0, -1.0, 0.0],
    [-1.0, -1.0, 0.0],
    [1.0, 0.0, 1.0],
    [-1.0, 0.0, 1.0],
    [1.0, 0.0, -1.0],
    [-1.0, 0.0, -1.0],
    [0.0, 1.0, 1.0],
    [0.0, -1.0, 1.0],
    [0.0, 1.0, -1.0],
    [0.0, -1.0, -1.0],
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [0.0, -1.0, 1.0],
    [0.0, -1.0, -1.0],
];

/// 4D gradients: the 32 directions with one zero and three ±1 components.
const GRAD4: [[f32; 4]; 32] = [
    [0.0, 1.0, 1.0, 1.0],
    [0.0, -1.0, 1.0, 1.0],
    [0.0, 1.0, -1.0, 1.0],
    [0.0, -1.0, -1.0, 1.0],
    [0.0, 1.0, 1.0, -1.0],
    [0.0, -1.0, 1.0, -1.0],
    [0.0, 1.0, -1.0, -1.0],
    [0.0, -1.0, -1.0, -1.0],
    [1.0, 0.0, 1.0, 1.0],
    [-1.0, 0.0, 1.0, 1.0],
    [1.0, 0.0, -1.0, 1.0],
    [-1.0, 0.0, -1.0, 1.0],
    [1.0, 0.0, 1.0, -1.0],
    [-1.0, 0.0, 1.0, -1.0],
    [1.0, 0.0, -1.0, -1.0],
    [-1.0, 0.0, -1.0, -1.0],
    [1.0, 1.0, 0.0, 1.0],
    [-1.0, 1.0, 0.0, 1.0],
    [1.0, -1.0, 0.0, 1.0],
    [-1.0, -1.0, 0.0, 1.0],
    [1.0, 1.0, 0.0, -1.0],
    [-1.0, 1.0, 0.0, -1.0],
    [1.0, -1.0, 0.0, -1.0],
    [-1.0, -1.0, 0.0, -1.0],
    [1.0, 1.0, 1.0, 0.0],
    [-1.0, 1.0, 1.0, 0.0],
    [1.0, -1.0, 1.0, 0.0],
    [-1.0, -1.0, 1.0, 0.0],
    [1.0, 1.0, -1.0, 0.0],
    [-1.0, 1.0, -1.0, 0.0],
    [1.0, -1.0, -1.0, 0.0],
    [-1.0, -1.0, -1.0, 0.0],
];

/// The largest |value| each dimension's raw noise can reach, whatever the hash picks: the
/// maximum over the cell of Σ corner weight × max over the gradient set of |gradient · offset|.
pub(crate) const BOUND: [f32; 4] = [0.5, 0.695_353, 1.036_354, 1.536_583];

/// One axis of the lattice cell around a coordinate: the hash contributions of its lower and
/// upper lattice planes, and the coordinate's offset from the lower plane, in [0, 1].
#[derive(Clone, Copy)]
struct Axis {
    lo: u32,
    hi: u32,
    t: f32,
}

impl Axis {
    #[inline]
    fn new(x: f32, prime: u32) -> Axis {
        let (i, t) = split(x);
        Axis {
            lo: (i as u32).wrapping_mul(prime),
            hi: (i.wrapping_add(1) as u32).wrapping_mul(prime),
            t,
        }
    }

    #[inline]
    fn periodic(x: f32, period: f32, prime: u32) -> Axis {
        let (i, t) = split(x);
        let period = (period.round() as i32).max(1);
        let lo = i.rem_euclid(period);
        let hi = if lo + 1 == period { 0 } else { lo + 1 };
        Axis {
            lo: (lo as u32).wrapping_mul(prime),
            hi: (hi as u32).wrapping_mul(prime),
            t,
        }
    }
}

/// Splits a coordinate into its cell index (the floor, saturating far out) and its offset in
/// the cell. The offset is clamped into [0, 1] so that NaN, infinities and saturated indices
/// still give a finite offset.
#[inline]
fn split(x: f32) -> (i32, f32) {
    let i = x as i32;
    let i = i.wrapping_sub(i32::from(x < i as f32));
    let t = x - i as f32;
    (i, if t >= 0.0 { t.min(1.0) } else { 0.0 })
}

/// A 32-bit integer mix with full avalanche (the "lowbias32" xorshift-multiply finaliser).
#[inline]
fn mix(mut h: u32) -> u32 {
    h ^= h >> 16;
    h = h.wrapping_mul(0x7FEB_352D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846C_A68B);
    h ^ (h >> 16)
}

/// The hash seed of one function in one channel; `kind` tells the functions apart (1 to 4:
/// gradient noise of that many dimensions, 5 to 8: cell noise), so that none repeats another.
#[inline]
pub(crate) fn seed(kind: u32, channel: u32) -> u32 {
    mix(channel.wrapping_mul(0x9E37_79B9).wrapping_add(kind))
}

#[inline]
fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + t * (b - a)
}

/// Maps raw noise in [-bound, bound] to [0, 1].
#[inline]
fn finish(n: f32, bound: f32) -> f32 {
    (0.5 + n * (0.5 / bound)).clamp(0.0, 1.0)
}

/// The 1D gradient is the hash read as a fraction in [-1, 1).
#[inline]
fn grad1(h: u32, d: f32) -> f32 {
    (h as i32) as f32 * (1.0 / 2_147_483_648.0) * d
}

#[inline]
fn grad2(h: u32, dx: f32, dy: f32) -> f32 {
    let g = GRAD2[(h & 15) as usize];
    g[0] * dx + g[1] * dy
}

#[inline]
fn grad3(h: u32, dx: f32, dy: f32, dz: f32) -> f32 {
    let g = GRAD3[(h & 15) as usize];
    g[0] * dx + g[1] * dy + g[2] * dz
}

#[inline]
fn grad4(h: u32, dx: f32, dy: f32, dz: f32, dw: f32) -> f32 {
    let g = GRAD4[(h & 31) as usize];
    g[0] * dx + g[1] * dy + g[2] * dz + g[3] * dw
}

#[inline]
fn gradient1(x: Axis, seed: u32) -> f32 {
    let a = grad1(mix(x.lo ^ seed), x.t);
    let b = grad1(mix(x.hi ^ seed), x.t - 1.0);
    lerp(a, b, fade(x.t))
}

#[inline]
fn gradient2(x: Axis, y: Axis, seed: u32) -> f32 {
    let xy = [x.lo ^ y.lo, x.hi ^ y.lo, x.lo ^ y.hi, x.hi ^ y.hi];
    let dx = [x.t, x.t - 1.0, x.t, x.t - 1.0];
    let dy = [y.t, y.t, y.t - 1.0, y.t - 1.0];
    let n: [f32; 4] = std::array::from_fn(|i| grad2(mix(xy[i] ^ seed), dx[i], dy[i]));
    let u = fade(x.t);
    lerp(lerp(n[0], n[1], u), lerp(n[2], n[3], u), fade(y.t))
}

/// Blends the eight corners of a cell; `grad` turns a corner's hash and offset into its ramp
/// value, which lets the 4D noise reuse this for each of its two 3D slices. The corners are
/// worked as four (x, y) lanes per z face: laid out so, the optimiser vectorises them well
/// whether or not it inlines this, where a corner-by-corner layout ran twice as slow inlined.
#[inline]
fn cube(x: Axis, y: Axis, z: Axis, seed: u32, grad: impl Fn(u32, f32, f32, f32) -> f32) -> f32 {
    let xy = [x.lo ^ y.lo, x.hi ^ y.lo, x.lo ^ y.hi, x.hi ^ y.hi];
    let dx = [x.t, x.t - 1.0, x.t, x.t - 1.0];
    let dy = [y.t, y.t, y.t - 1.0, y.t - 1.0];
    let face = |hz: u32, dz: f32| -> [f32; 4] {
        std::array::from_fn(|i| grad(mix(xy[i] ^ hz ^ seed), dx[i], dy[i], dz))
    };
    let near = face(z.lo, z.t);
    let far = face(z.hi, z.t - 1.0);
    let w = fade(z.t);
    let n: [f32; 4] = std::array::from_fn(|i| lerp(near[i], far[i], w));
    let u = fade(x.t);
    lerp(lerp(n[0], n[1], u), lerp(n[2], n[3], u), fade(y.t))
}

#[inline]
fn gradient3(x: Axis, y: Axis, z: Axis, seed: u32) -> f32 {
    cube(x, y, z, seed, grad3)
}

#[inline]
fn gradient4(x: Axis, y: Axis, z: Axis, w: Axis, seed: u32) -> f32 {
    let (t, t1) = (w.t, w.t - 1.0);
    let lo = cube(x, y, z, seed ^ w.lo, |h, dx, dy, dz| {
        grad4(h, dx, dy, dz, t)
    });
    let hi = cube(x, y, z, seed ^ w.hi, |h, dx, dy, dz| {
        grad4(h, dx, dy, dz, t1)
    });
    lerp(lo, hi, fade(t))
}

/// Hashes a cell index, one coordinate per round, into [0, 1).
#[inline]
fn cell(cells: &[i32], seed: u32) -> f32 {
    let h = cells.iter().fold(seed, |h, &i| mix(h ^ i as u32));
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// 1D gradient noise of `x`: in [0, 1], 0.5 at every integer.
pub fn noise1(x: f32, channel: u32) -> f32 {
    let n = gradient1(Axis::new(x, AXIS_PRIME[0]), seed(1, channel));
    finish(n, BOUND[0])
}

/// 2D gradient noise of (`x`, `y`): in [0, 1], 0.5 at every integer lattice point.
pub fn noise2(x: f32, y: f32, channel: u32) -> f32 {
    let n = gradient2(
        Axis::new(x, AXIS_PRIME[0]),
        Axis::new(y, AXIS_PRIME[1]),
        seed(2, channel),
    );
    finish(n, BOUND[1])
}

/// 3D gradient noise of the point `p`: in [0, 1], 0.5 at every integer lattice point.
pub fn noise3(p: [f32; 3], channel: u32) -> f32 {
    let n = gradient3(
        Axis::new(p[0], AXIS_PRIME[0]),
        Axis::new(p[1], AXIS_PRIME[1]),
        Axis::new(p[2], AXIS_PRIME[2]),
        seed(3, channel),
    );
    finish(n, BOUND[2])
}

/// 4D gradient noise of the point `p` and the fourth coordinate `w` (usually time): in
/// [0, 1], 0.5 at every integer lattice point.
pub fn noise4(p: [f32; 3], w: f32, channel: u32) -> f32 {
    let n = gradient4(
        Axis::new(p[0], AXIS_PRIME[0]),
        Axis::new(p[1], AXIS_PRIME[1]),
        Axis::new(p[2], AXIS_PRIME[2]),
        Axis::new(w, AXIS_PRIME[3]),
        seed(4, channel),
    );
    finish(n, BOUND[3])
}

/// [`noise1`] repeating with `period`, which is rounded to the nearest integer and taken as at
/// least 1.
pub fn pnoise1(x: f32, period: f32, channel: u32) -> f32 {
    let n = gradient1(Axis::periodic(x, period, AXIS_PRIME[0]), seed(1, channel));
    finish(n, BOUND[0])
}

/// [`noise2`] repeating with period `px` in `x` and `py` in `y`, each rounded to the nearest
/// integer and taken as at least 1.
pub fn pnoise2(x: f32, y: f32, px: f32, py: f32, channel: u32) -> f32 {
    let n = gradient2(
        Axis::periodic(x, px, AXIS_PRIME[0]),
        Axis::periodic(y, py, AXIS_PRIME[1]),
        seed(2, channel),
    );
    finish(n, BOUND[1])
}

/// [`noise3`] repeating with `period` per axis, each rounded to the nearest integer and taken
/// as at least 1.
pub fn pnoise3(p: [f32; 3], period: [f32; 3], channel: u32) -> f32 {
    let n = gradient3(
        Axis::periodic(p[0], period[0], AXIS_PRIME[0]),
        Axis::periodic(p[1], period[1], AXIS_PRIME[1]),
        Axis::periodic(p[2], period[2], AXIS_PRIME[2]),
        seed(3, channel),
    );
    finish(n, BOUND[2])
}

/// [`noise4`] repeating with `period` per axis of `p` and `pw` in `w`, each rounded to the
/// nearest integer and taken as at least 1.
pub fn pnoise4(p: [f32; 3], w: f32, period: [f32; 3], pw: f32, channel: u32) -> f32 {
    let n = gradient4(
        Axis::periodic(p[0], period[0], AXIS_PRIME[0]),
        Axis::periodic(p[1], period[1], AXIS_PRIME[1]),
        Axis::periodic(p[2], period[2], AXIS_PRIME[2]),
        Axis::periodic(w, pw, AXIS_PRIME[3]),
        seed(4, channel),
    );
    finish(n, BOUND[3])
}

/// Cell noise of `x`: a uniform pseudo-random value in [0, 1), constant for each `floor(x)`.
pub fn cellnoise1(x: f32, channel: u32) -> f32 {
    cell(&[split(x).0], seed(5, channel))
}

/// Cell noise of (`x`, `y`): uniform in [0, 1), constant over each unit cell.
pub fn cellnoise2(x: f32, y: f32, channel: u32) -> f32 {
    cell(&[split(x).0, split(y).0], seed(6, channel))
}

/// Cell noise of the point `p`: uniform in [0, 1), constant over each unit cube.
pub fn cellnoise3(p: [f32; 3], channel: u32) -> f32 {
    let cells = [split(p[0]).0, split(p[1]).0, split(p[2]).0];
    cell(&cells, seed(7, channel))
}

/// Cell noise of the point `p` and fourth coordinate `w`: uniform in [0, 1), constant over each
/// unit hypercube.
pub fn cellnoise4(p: [f32; 3], w: f32, channel: u32) -> f32 {
    let cells = [split(p[0]).0, split(p[1]).0, split(p[2]).0, split(w).0];
    cell(&cells, seed(8, channel))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (PCG-style LCG, top bits) for test points.
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 40) as f32 / 16_777_216.0
        }

        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * self.unit()
        }

        fn point(&mut self, lo: f32, hi: f32) -> [f32; 4] {
            [0; 4].map(|_| self.range(lo, hi))
        }
    }

    fn noise(dims: usize, p: [f32; 4], channel: u32) -> f32 {
        match dims {
            1 => noise1(p[0], channel),
            2 => noise2(p[0], p[1], channel),
            3 => noise3([p[0], p[1], p[2]], channel),
            _ => noise4([p[0], p[1], p[2]], p[3], channel),
        }
    }

    fn pnoise(dims: usize, p: [f32; 4], period: [f32; 4], channel: u32) -> f32 {
        let (q, t) = ([p[0], p[1], p[2]], [period[0], period[1], period[2]]);
        match dims {
            1 => pnoise1(p[0], period[0], channel),
            2 => pnoise2(p[0], p[1], period[0], period[1], channel),
            3 => pnoise3(q, t, channel),
            _ => pnoise4(q, p[3], t, period[3], channel),
        }
    }

    fn cellnoise(dims: usize, p: [f32; 4], channel: u32) -> f32 {
        match dims {
            1 => cellnoise1(p[0], channel),
            2 => cellnoise2(p[0], p[1], channel),
            3 => cellnoise3([p[0], p[1], p[2]], channel),
            _ => cellnoise4([p[0], p[1], p[2]], p[3], channel),
        }
    }

    fn correlation(pairs: &[(f32, f32)]) -> f64 {
        let n = pairs.len() as f64;
        let (mut sa, mut sb, mut saa, mut sbb, mut sab) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &(a, b) in pairs {
            let (a, b) = (f64::from(a), f64::from(b));
            sa += a;
            sb += b;
            saa += a * a;
            sbb += b * b;
            sab += a * b;
        }
        let cov = sab / n - (sa / n) * (sb / n);
        let var_a = saa / n - (sa / n) * (sa / n);
        let var_b = sbb / n - (sb / n) * (sb / n);
        cov / (var_a * var_b).sqrt()
    }

    fn shifted(mut p: [f32; 4], axis: usize, by: f32) -> [f32; 4] {
        p[axis] += by;
        p
    }

    #[test]
    fn one_half_at_every_lattice_point() {
        let ints = [
            -1_000_000.0,
            -37.0,
            -2.0,
            -1.0,
            -0.0,
            0.0,
            1.0,
            2.0,
            5.0,
            123_456.0,
        ];
        let mut rng = Rng(1);
        for dims in 1..=4 {
            for channel in [0, 1, 2, 7, u32::MAX] {
                for _ in 0..500 {
                    let p = [0; 4].map(|_| ints[(rng.unit() * ints.len() as f32) as usize]);
                    assert_eq!(noise(dims, p, channel), 0.5, "noise{dims} at {p:?}");
                    let period = [3.0, 4.0, 5.0, 2.0];
                    assert_eq!(pnoise(dims, p, period, channel), 0.5, "pnoise{dims}");
                }
            }
        }
    }

    #[test]
    fn range_mean_and_spread() {
        let mut rng = Rng(2);
        for dims in 1..=4 {
            let (mut lo, mut hi, mut sum) = (1.0f32, 0.0f32, 0.0f64);
            let count = 100_000;
            for _ in 0..count {
                let v = noise(dims, rng.point(-500.0, 500.0), 0);
                assert!((0.0..=1.0).contains(&v), "noise{dims} gave {v}");
                lo = lo.min(v);
                hi = hi.max(v);
                sum += f64::from(v);
            }
            let mean = sum / f64::from(count);
            assert!((mean - 0.5).abs() < 0.02, "noise{dims} mean {mean}");
            assert!(
                lo <= 0.25 && hi >= 0.75,
                "noise{dims} spans only [{lo}, {hi}]"
            );
        }
    }

    /// Σ corner weight × max over `grads` of |gradient · offset|: the largest raw value any
    /// hash could give at `t` in the cell.
    fn worst_case(t: &[f64], grads: &[Vec<f64>]) -> f64 {
        let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
        (0..1usize << t.len())
            .map(|corner| {
                let up = |k: usize| (corner >> k) & 1 == 1;
                let weight: f64 = (0..t.len())
                    .map(|k| if up(k) { fade(t[k]) } else { 1.0 - fade(t[k]) })
                    .product();
                let ramp = |g: &Vec<f64>| {
                    let d = (0..t.len()).map(|k| if up(k) { t[k] - 1.0 } else { t[k] });
                    g.iter().zip(d).map(|(a, b)| a * b).sum::<f64>().abs()
                };
                weight * grads.iter().map(ramp).fold(0.0, f64::max)
            })
            .sum()
    }

    #[test]
    fn bounds_are_the_worst_case_of_each_gradient_set() {
        let widen = |g: &[f32]| g.iter().map(|&x| f64::from(x)).collect::<Vec<_>>();
        let sets: [Vec<Vec<f64>>; 4] = [
            // 1D gradients are any value in [-1, 1).
            vec![vec![1.0]],
            GRAD2.iter().map(|g| widen(g)).collect(),
            GRAD3.iter().map(|g| widen(g)).collect(),
            GRAD4.iter().map(|g| widen(g)).collect(),
        ];
        for (dims, grads) in (1..=4).zip(&sets) {
            let steps = [1000, 100, 24, 10][dims - 1];
            let mut worst = 0.0f64;
            for index in 0..(steps + 1usize).pow(dims as u32) {
                let t: Vec<f64> = (0..dims)
                    .map(|k| (index / (steps + 1).pow(k as u32)) % (steps + 1))
                    .map(|i| i as f64 / steps as f64)
                    .collect();
                worst = worst.max(worst_case(&t, grads));
            }
            let bound = f64::from(BOUND[dims - 1]);
            assert!(worst <= bound, "{dims}D reaches {worst} > {bound}");
            assert!(
                worst >= 0.99 * bound,
                "{dims}D bound {bound} is loose: {worst}"
            );
        }
    }

    #[test]
    fn continuous_under_small_steps() {
        let mut rng = Rng(3);
        let eps = 1e-4;
        for dims in 1..=4 {
            for i in 0..20_000 {
                let mut p = rng.point(-100.0, 100.0);
                let axis = i % dims;
                if i % 4 == 0 {
                    p[axis] = p[axis].round() - eps / 2.0;
                }
                if i % 40 == 0 {
                    p[axis] = -eps / 2.0;
                }
                let (a, b) = (noise(dims, p, 0), noise(dims, shifted(p, axis, eps), 0));
                assert!(
                    (a - b).abs() < 1e-3,
                    "noise{dims} jumps {a} -> {b} at {p:?}"
                );
                let period = [2.0, 3.0, 5.0, 3.0];
                let q = shifted(p, axis, eps);
                let (a, b) = (pnoise(dims, p, period, 0), pnoise(dims, q, period, 0));
                assert!(
                    (a - b).abs() < 1e-3,
                    "pnoise{dims} jumps {a} -> {b} at {p:?}"
                );
            }
        }
    }

    #[test]
    fn smooth_across_cell_faces() {
        let mut rng = Rng(4);
        let h = 1e-2;
        for dims in 1..=4 {
            for i in 0..2_000 {
                let axis = i % dims;
                let mut p = rng.point(-8.0, 8.0);
                p[axis] = (i % 9) as f32 - 4.0;
                let f = |x: f32| noise(dims, shifted(p, axis, x), 1);
                let (left, right) = ((f(0.0) - f(-h)) / h, (f(h) - f(0.0)) / h);
                assert!(
                    (left - right).abs() < 0.02,
                    "noise{dims} kinks: {left} vs {right}"
                );
                let curvature = (f(h) - 2.0 * f(0.0) + f(-h)) / (h * h);
                assert!(
                    curvature.abs() < 0.5,
                    "noise{dims} curves {curvature} at a face"
                );
            }
        }
    }

    #[test]
    fn channels_are_decorrelated() {
        let mut rng = Rng(5);
        for dims in 1..=4 {
            let points: Vec<[f32; 4]> = (0..20_000).map(|_| rng.point(-1e5, 1e5)).collect();
            for (a, b) in [(0, 1), (1, 2), (0, 2)] {
                let pairs: Vec<(f32, f32)> = points
                    .iter()
                    .map(|&p| (noise(dims, p, a), noise(dims, p, b)))
                    .collect();
                let r = correlation(&pairs);
                assert!(
                    r.abs() < 0.1,
                    "noise{dims} channels {a}, {b} correlate: {r}"
                );
                let pairs: Vec<(f32, f32)> = points
                    .iter()
                    .map(|&p| (cellnoise(dims, p, a), cellnoise(dims, p, b)))
                    .collect();
                let r = correlation(&pairs);
                assert!(
                    r.abs() < 0.05,
                    "cellnoise{dims} channels {a}, {b} correlate: {r}"
                );
            }
        }
    }

    #[test]
    fn pnoise_repeats_with_rounded_period() {
        let mut rng = Rng(6);
        let period = [2.4, 3.0, 5.0, 2.6];
        let rounded = [2.0, 3.0, 5.0, 3.0];
        for dims in 1..=4 {
            let mut unit_shift = 0.0f32;
            for i in 0..4_000 {
                let p = rng.point(-20.0, 20.0);
                let axis = i % dims;
                let v = pnoise(dims, p, period, 0);
                assert_eq!(
                    v,
                    pnoise(dims, p, rounded, 0),
                    "pnoise{dims} period rounding"
                );
                unit_shift =
                    unit_shift.max((pnoise(dims, shifted(p, axis, 1.0), period, 0) - v).abs());
                for k in -3..=3 {
                    let q = shifted(p, axis, k as f32 * rounded[axis]);
                    let w = pnoise(dims, q, period, 0);
                    assert!(
                        (v - w).abs() <= 1e-5,
                        "pnoise{dims} {v} vs {w} at {p:?}, {q:?}"
                    );
                }
            }
            assert!(unit_shift > 0.05, "pnoise{dims} repeats with period 1");
        }
    }

    #[test]
    fn pnoise_periods_below_one_act_as_one() {
        let mut rng = Rng(7);
        for dims in 1..=4 {
            for _ in 0..1_000 {
                let p = rng.point(-10.0, 10.0);
                let one = pnoise(dims, p, [1.0; 4], 2);
                for odd in [0.4, 0.0, -3.0, f32::NAN, f32::NEG_INFINITY] {
                    assert_eq!(
                        pnoise(dims, p, [odd; 4], 2),
                        one,
                        "pnoise{dims} period {odd}"
                    );
                }
                let q = p.map(|x| x + 1.0);
                assert!((pnoise(dims, q, [1.0; 4], 2) - one).abs() <= 1e-5);
            }
        }
    }

    #[test]
    fn pnoise_matches_noise_within_the_first_period() {
        let mut rng = Rng(8);
        let period = [6.0, 7.0, 8.0, 9.0];
        for dims in 1..=4 {
            for channel in 0..3 {
                for _ in 0..2_000 {
                    let p = rng.point(0.0, 5.0);
                    assert_eq!(pnoise(dims, p, period, channel), noise(dims, p, channel));
                }
            }
        }
    }

    #[test]
    fn cellnoise_is_uniform_and_constant_per_cell() {
        let mut rng = Rng(9);
        for dims in 1..=4 {
            let count = 100_000u32;
            let mut bins = [0u32; 10];
            let mut sum = 0.0f64;
            let mut neighbours = Vec::new();
            for i in 0..count {
                let cell = rng.point(-1e6, 1e6).map(f32::floor);
                let v = cellnoise(dims, cell, 0);
                assert!((0.0..1.0).contains(&v), "cellnoise{dims} gave {v}");
                let inside = cell.map(|c| c + 0.9 * rng.unit());
                assert_eq!(
                    cellnoise(dims, inside, 0),
                    v,
                    "cellnoise{dims} varies in a cell"
                );
                bins[(v * 10.0) as usize] += 1;
                sum += f64::from(v);
                let next = cellnoise(dims, shifted(cell, i as usize % dims, 1.0), 0);
                assert_ne!(next, v, "cellnoise{dims} repeats next to {cell:?}");
                neighbours.push((v, next));
            }
            let mean = sum / f64::from(count);
            assert!((mean - 0.5).abs() < 0.01, "cellnoise{dims} mean {mean}");
            for (bin, &n) in bins.iter().enumerate() {
                let expected = count / 10;
                assert!(
                    n.abs_diff(expected) < expected / 20,
                    "cellnoise{dims} bin {bin}: {n}"
                );
            }
            let r = correlation(&neighbours);
            assert!(r.abs() < 0.05, "cellnoise{dims} neighbours correlate: {r}");
        }
    }

    #[test]
    fn odd_inputs_give_values_in_range() {
        let odd = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
            f32::MIN,
            1e30,
            -1e30,
            3e9,
            -3e9,
            16_777_217.0,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
        ];
        let mut rng = Rng(10);
        for dims in 1..=4 {
            for &x in &odd {
                for axis in 0..dims {
                    let p = rng.point(-50.0, 50.0);
                    let mut q = p;
                    q[axis] = x;
                    let n = noise(dims, q, 1);
                    assert!((0.0..=1.0).contains(&n), "noise{dims} of {q:?} gave {n}");
                    let c = cellnoise(dims, q, 1);
                    assert!((0.0..1.0).contains(&c), "cellnoise{dims} of {q:?} gave {c}");
                    for period in [[4.0; 4], [x; 4]] {
                        let n = pnoise(dims, q, period, 1);
                        assert!((0.0..=1.0).contains(&n), "pnoise{dims} of {q:?} gave {n}");
                        let n = pnoise(dims, p, period, 1);
                        assert!((0.0..=1.0).contains(&n), "pnoise{dims} period {x} gave {n}");
                    }
                }
            }
        }
        assert_eq!(noise1(f32::NAN, 0), 0.5);
        assert_eq!(noise3([f32::NAN; 3], 2), 0.5);
    }

    /// Best time per call of `f` over SoA coordinate arrays, the way the VM calls it.
    fn time_per_call(f: impl Fn(f32, f32, f32, f32) -> f32) -> f64 {
        use std::hint::black_box;
        use std::time::Instant;
        let mut rng = Rng(11);
        let n = 4096;
        let axes: Vec<Vec<f32>> = (0..4)
            .map(|_| (0..n).map(|_| rng.range(-100.0, 100.0)).collect())
            .collect();
        let mut out = vec![0.0; n];
        let rounds = 100;
        let mut best = f64::INFINITY;
        for _ in 0..100 {
            let start = Instant::now();
            for _ in 0..rounds {
                for (i, v) in black_box(&mut out).iter_mut().enumerate() {
                    *v = f(axes[0][i], axes[1][i], axes[2][i], axes[3][i]);
                }
            }
            best = best.min(start.elapsed().as_nanos() as f64 / (rounds * n) as f64);
        }
        black_box(out);
        best
    }

    #[test]
    #[ignore = "timing: cargo test --release -- --ignored --nocapture"]
    fn time_calls() {
        let per = [
            ("noise1", time_per_call(|x, _, _, _| noise1(x, 0))),
            ("noise2", time_per_call(|x, y, _, _| noise2(x, y, 0))),
            ("noise3", time_per_call(|x, y, z, _| noise3([x, y, z], 0))),
            (
                "noise4",
                time_per_call(|x, y, z, w| noise4([x, y, z], w, 0)),
            ),
            (
                "pnoise3",
                time_per_call(|x, y, z, _| pnoise3([x, y, z], [8.0; 3], 0)),
            ),
            (
                "cellnoise3",
                time_per_call(|x, y, z, _| cellnoise3([x, y, z], 0)),
            ),
        ];
        for (name, ns) in per {
            println!("{name}: {ns:.1} ns per call");
        }
    }
}
