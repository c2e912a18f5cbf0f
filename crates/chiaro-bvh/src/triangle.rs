//! The ray/triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection"
//! (JCGT 2013): the triangle is moved into a space where the ray runs along +z from the
//! origin, and the edge functions there decide the hit. A ray through an edge or a vertex
//! shared by two triangles hits at least one of them, so no ray slips through a diced
//! surface's seams (the speckles a less careful test leaves). Edge functions that come out
//! exactly zero are recomputed in double precision, as the paper does.

/// A ray set up for the test: the axes permuted so `z` is the direction's largest, and
/// the shear taking the direction to +z.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TriangleRay {
    pub org: [f32; 3],
    pub k: [usize; 3],
    pub shear: [f32; 3],
}

/// Where a ray meets a triangle: the distance and the barycentrics of the second and third
/// vertices (the point is `(1 - u - v) a + u b + v c`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TriangleHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
}

impl TriangleRay {
    pub fn new(org: [f32; 3], dir: [f32; 3]) -> TriangleRay {
        let abs = dir.map(f32::abs);
        let kz = if abs[0] >= abs[1] && abs[0] >= abs[2] {
            0
        } else if abs[1] >= abs[2] {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        // Keeps the winding: a negative z would mirror the triangle.
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / dir[kz];
        TriangleRay {
            org,
            k: [kx, ky, kz],
            shear: [dir[kx] * sz, dir[ky] * sz, sz],
        }
    }

    /// The hit with the triangle `(a, b, c)` between `tnear` and `tfar`, either side facing:
    /// the paper's test one triangle at a time, the reference `hit_packet` is checked against.
    #[cfg(test)]
    pub fn hit(&self, tri: &[[f32; 3]; 3], tnear: f32, tfar: f32) -> Option<TriangleHit> {
        let [kx, ky, kz] = self.k;
        let [sx, sy, sz] = self.shear;
        let rel = |p: &[f32; 3]| [p[0] - self.org[0], p[1] - self.org[1], p[2] - self.org[2]];
        let (a, b, c) = (rel(&tri[0]), rel(&tri[1]), rel(&tri[2]));
        let (ax, ay) = (a[kx] - sx * a[kz], a[ky] - sy * a[kz]);
        let (bx, by) = (b[kx] - sx * b[kz], b[ky] - sy * b[kz]);
        let (cx, cy) = (c[kx] - sx * c[kz], c[ky] - sy * c[kz]);
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let d = |p: f32, q: f32, r: f32, s: f32| {
                (f64::from(p) * f64::from(q) - f64::from(r) * f64::from(s)) as f32
            };
            u = d(cx, by, cy, bx);
            v = d(ax, cy, ay, cx);
            w = d(bx, ay, by, ax);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let (az, bz, cz) = (sz * a[kz], sz * b[kz], sz * c[kz]);
        let t = u * az + v * bz + w * cz;
        // `t / det` within the range, without dividing: the sign of `det` flips the test.
        let (t_signed, det_abs) = if det < 0.0 { (-t, -det) } else { (t, det) };
        if t_signed < tnear * det_abs || t_signed > tfar * det_abs {
            return None;
        }
        let inv = 1.0 / det;
        Some(TriangleHit {
            t: t * inv,
            u: v * inv,
            v: w * inv,
        })
    }
}

/// Eight triangles, coordinates by vertex, axis and lane, so one ray meets all eight in the
/// same vector instructions (Embree's `Triangle8`); an unused lane is NaN, which no ray hits
/// (its edge functions are NaN, never zero, so it takes no second test either). Eight, not
/// four: AVX2 tests eight in the instructions of four, and leaves of eight make the tree a
/// level shallower.
#[derive(Clone, Debug)]
pub(crate) struct Packet {
    pub v: [[[f32; LANES]; 3]; 3],
}

/// Triangles a packet holds.
pub(crate) const LANES: usize = 8;

impl Packet {
    pub const EMPTY: Packet = Packet {
        v: [[[f32::NAN; LANES]; 3]; 3],
    };

    pub fn set(&mut self, lane: usize, tri: &[[f32; 3]; 3]) {
        for (vertex, p) in tri.iter().enumerate() {
            for (k, x) in p.iter().enumerate() {
                self.v[vertex][k][lane] = *x;
            }
        }
    }

    /// Lane `lane`'s triangle.
    #[cfg(test)]
    pub fn get(&self, lane: usize) -> [[f32; 3]; 3] {
        std::array::from_fn(|vertex| std::array::from_fn(|k| self.v[vertex][k][lane]))
    }
}

impl TriangleRay {
    /// The nearest hit among a packet's triangles between `tnear` and `tfar`, and its lane.
    /// `WIDE` where the caller was compiled for AVX2.
    #[inline(always)]
    pub fn hit_packet<const WIDE: bool>(
        &self,
        p: &Packet,
        tnear: f32,
        tfar: f32,
    ) -> Option<(usize, TriangleHit)> {
        #[cfg(target_arch = "x86_64")]
        if WIDE {
            // SAFETY: `WIDE` is set only in code compiled for AVX2, which runs only where
            // the processor has it (`Accel::traverse`).
            return unsafe { nearest_avx2(p.v.map(|a| self.sheared_avx2(&a)), tnear, tfar) };
        }
        let [a, b, c] = &p.v;
        nearest(
            [self.sheared(a), self.sheared(b), self.sheared(c)],
            tnear,
            tfar,
        )
    }

    /// `sheared` of eight points in AVX2, the same operations in the same order.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn sheared_avx2(&self, p: &[[f32; LANES]; 3]) -> [std::arch::x86_64::__m256; 3] {
        use std::arch::x86_64::*;
        let [kx, ky, kz] = self.k;
        let [sx, sy, sz] = self.shear;
        let o = self.org;
        // SAFETY: each axis holds eight floats.
        let row = |k: usize| unsafe { _mm256_loadu_ps(p[k].as_ptr()) };
        let z = _mm256_sub_ps(row(kz), _mm256_set1_ps(o[kz]));
        let along = |k: usize, s: f32| {
            _mm256_sub_ps(
                _mm256_sub_ps(row(k), _mm256_set1_ps(o[k])),
                _mm256_mul_ps(_mm256_set1_ps(s), z),
            )
        };
        [
            along(kx, sx),
            along(ky, sy),
            _mm256_mul_ps(_mm256_set1_ps(sz), z),
        ]
    }

    /// The points `x`, `y`, `z` (by axis, `N` of them) in the ray's space: sheared `x` and
    /// `y`, scaled `z`.
    #[inline(always)]
    pub fn sheared<const N: usize>(&self, p: &[[f32; N]; 3]) -> [[f32; N]; 3] {
        let [kx, ky, kz] = self.k;
        let [sx, sy, sz] = self.shear;
        let o = self.org;
        let mut out = [[0.0f32; N]; 3];
        for i in 0..N {
            let z = p[kz][i] - o[kz];
            out[0][i] = (p[kx][i] - o[kx]) - sx * z;
            out[1][i] = (p[ky][i] - o[ky]) - sy * z;
            out[2][i] = sz * z;
        }
        out
    }
}

/// The nearest hit between `tnear` and `tfar` among `N` triangles in the ray's space (per
/// vertex, the sheared x, y and scaled z of each lane), and its lane: the edge functions
/// of the watertight test, those exactly zero recomputed in double precision.
#[inline(always)]
pub(crate) fn nearest<const N: usize>(
    sh: [[[f32; N]; 3]; 3],
    tnear: f32,
    tfar: f32,
) -> Option<(usize, TriangleHit)> {
    let [[ax, ay, az], [bx, by, bz], [cx, cy, cz]] = sh;
    // Plain loops, not `from_fn`, whose closures the compiler left as calls at eight lanes.
    let (mut u, mut v, mut w) = ([0.0f32; N], [0.0f32; N], [0.0f32; N]);
    let mut zero = false;
    for i in 0..N {
        u[i] = cx[i] * by[i] - cy[i] * bx[i];
        v[i] = ax[i] * cy[i] - ay[i] * cx[i];
        w[i] = bx[i] * ay[i] - by[i] * ax[i];
        zero |= undecided(u[i], v[i], w[i]);
    }
    if zero {
        let d = |p: f32, q: f32, r: f32, s: f32| {
            (f64::from(p) * f64::from(q) - f64::from(r) * f64::from(s)) as f32
        };
        for i in 0..N {
            if undecided(u[i], v[i], w[i]) {
                u[i] = d(cx[i], by[i], cy[i], bx[i]);
                v[i] = d(ax[i], cy[i], ay[i], cx[i]);
                w[i] = d(bx[i], ay[i], by[i], ax[i]);
            }
        }
    }
    // Which lanes hit within the range, in all lanes at once (branch-free, so the compiler
    // makes it vector instructions): most triangles a ray tests it misses, and a lane at a
    // time that took a branch per comparison.
    let (mut det, mut t, mut met) = ([0.0f32; N], [0.0f32; N], [false; N]);
    for i in 0..N {
        det[i] = u[i] + v[i] + w[i];
        t[i] = u[i] * az[i] + v[i] * bz[i] + w[i] * cz[i];
        let outside = ((u[i] < 0.0) | (v[i] < 0.0) | (w[i] < 0.0))
            & ((u[i] > 0.0) | (v[i] > 0.0) | (w[i] > 0.0));
        let (t_signed, det_abs) = if det[i] < 0.0 {
            (-t[i], -det[i])
        } else {
            (t[i], det[i])
        };
        met[i] = !outside
            & (det[i] != 0.0)
            & (t_signed >= tnear * det_abs)
            & (t_signed <= tfar * det_abs);
    }
    let bits = met
        .iter()
        .enumerate()
        .fold(0u32, |b, (i, m)| b | u32::from(*m) << i);
    pick(bits, &t, &det, &v, &w)
}

/// Whether a lane's edge functions need the test in double precision: one is exactly
/// zero, and the others do not already put the ray outside. A difference of two rounded
/// products that is not zero has the sign of the exact difference (rounding is monotonic),
/// so two of opposite signs stay so in double precision: the lane misses either way. A
/// degenerate triangle (two corners one point, as at a sphere's poles) has one function
/// zero and two of opposite signs for every ray, and had sent every test of its packet to
/// the plain code.
#[inline(always)]
fn undecided(u: f32, v: f32, w: f32) -> bool {
    let outside = ((u < 0.0) | (v < 0.0) | (w < 0.0)) & ((u > 0.0) | (v > 0.0) | (w > 0.0));
    ((u == 0.0) | (v == 0.0) | (w == 0.0)) & !outside
}

/// The nearest of the lanes in `bits` (whose triangles the ray meets within its range):
/// the ordering test without a division, then the hit's distance and barycentrics.
#[inline(always)]
fn pick<const N: usize>(
    mut bits: u32,
    t: &[f32; N],
    det: &[f32; N],
    v: &[f32; N],
    w: &[f32; N],
) -> Option<(usize, TriangleHit)> {
    let mut best: Option<(usize, f32, f32)> = None;
    while bits != 0 {
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let (t_signed, det_abs) = if det[i] < 0.0 {
            (-t[i], -det[i])
        } else {
            (t[i], det[i])
        };
        if best.is_some_and(|(_, t, _)| t_signed > t * det_abs) {
            continue;
        }
        // As the single test divides: the same bits from both.
        best = Some((i, t[i] * (1.0 / det[i]), det[i]));
    }
    best.map(|(i, t, det)| {
        let inv = 1.0 / det;
        (
            i,
            TriangleHit {
                t,
                u: v[i] * inv,
                v: w[i] * inv,
            },
        )
    })
}

/// `nearest`, kept out of `nearest_avx2`'s body: inlined there, it made that too large for
/// the compiler to inline into the walk.
#[cold]
#[inline(never)]
fn nearest_cold(sh: [[[f32; 8]; 3]; 3], tnear: f32, tfar: f32) -> Option<(usize, TriangleHit)> {
    nearest(sh, tnear, tfar)
}

/// `nearest` of eight lanes in AVX2 intrinsics, from the corners as vectors: the same
/// operations in the same order (no fused products), so the same bits. Lanes `undecided`,
/// which few tests meet, go to the plain test for its second test in double precision.
/// The compiler had made the plain loops' comparisons a byte a lane.
///
/// # Safety
/// Only for code compiled for AVX2: always inlined, it takes the caller's features (left
/// to the compiler as a function of the feature, it stayed a call of its own, its nine
/// vectors passed through memory).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn nearest_avx2(
    sh: [[std::arch::x86_64::__m256; 3]; 3],
    tnear: f32,
    tfar: f32,
) -> Option<(usize, TriangleHit)> {
    use std::arch::x86_64::*;
    // SAFETY: a vector of eight floats is eight floats.
    let store = |x: __m256| unsafe { std::mem::transmute::<__m256, [f32; 8]>(x) };
    let [[ax, ay, az], [bx, by, bz], [cx, cy, cz]] = sh;
    let cross = |p: __m256, q: __m256, r: __m256, s: __m256| {
        _mm256_sub_ps(_mm256_mul_ps(p, q), _mm256_mul_ps(r, s))
    };
    let (u, v, w) = (
        cross(cx, by, cy, bx),
        cross(ax, cy, ay, cx),
        cross(bx, ay, by, ax),
    );
    let zero = _mm256_setzero_ps();
    let each = |f: &dyn Fn(__m256) -> __m256| _mm256_or_ps(_mm256_or_ps(f(u), f(v)), f(w));
    let outside = _mm256_and_ps(
        each(&|x| _mm256_cmp_ps::<_CMP_LT_OQ>(x, zero)),
        each(&|x| _mm256_cmp_ps::<_CMP_GT_OQ>(x, zero)),
    );
    // `undecided`, in all lanes.
    let zeros = each(&|x| _mm256_cmp_ps::<_CMP_EQ_OQ>(x, zero));
    if _mm256_movemask_ps(_mm256_andnot_ps(outside, zeros)) != 0 {
        return nearest_cold(sh.map(|corner| corner.map(store)), tnear, tfar);
    }
    let det = _mm256_add_ps(_mm256_add_ps(u, v), w);
    let t = _mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(u, az), _mm256_mul_ps(v, bz)),
        _mm256_mul_ps(w, cz),
    );
    // `t` and `det` with the sign of `det` taken off (a zero `det` is not met either way).
    let sign = _mm256_and_ps(det, _mm256_set1_ps(-0.0));
    let (t_signed, det_abs) = (_mm256_xor_ps(t, sign), _mm256_xor_ps(det, sign));
    let within = _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GE_OQ>(t_signed, _mm256_mul_ps(_mm256_set1_ps(tnear), det_abs)),
        _mm256_cmp_ps::<_CMP_LE_OQ>(t_signed, _mm256_mul_ps(_mm256_set1_ps(tfar), det_abs)),
    );
    let met = _mm256_andnot_ps(
        outside,
        _mm256_and_ps(_mm256_cmp_ps::<_CMP_NEQ_UQ>(det, zero), within),
    );
    let bits = _mm256_movemask_ps(met) as u32;
    if bits == 0 {
        return None;
    }
    pick(bits, &store(t), &store(det), &store(v), &store(w))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn a_ray_hits_a_triangle_where_its_barycentrics_say() {
        let r = TriangleRay::new([0.25, 0.5, 2.0], [0.0, 0.0, -1.0]);
        let h = r.hit(&TRI, 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        assert!(
            (h.u - 0.25).abs() < 1e-6 && (h.v - 0.5).abs() < 1e-6,
            "{h:?}"
        );
        // From below, through the back face.
        let up = TriangleRay::new([0.25, 0.5, -1.0], [0.0, 0.0, 1.0]);
        assert!((up.hit(&TRI, 0.0, f32::INFINITY).unwrap().t - 1.0).abs() < 1e-6);
        assert!(r.hit(&TRI, 0.0, 1.5).is_none(), "beyond tfar");
        assert!(r.hit(&TRI, 2.5, 9.0).is_none(), "before tnear");
        let off = TriangleRay::new([0.75, 0.5, 2.0], [0.0, 0.0, -1.0]);
        assert!(off.hit(&TRI, 0.0, f32::INFINITY).is_none());
    }

    #[test]
    fn a_ray_through_a_shared_edge_hits_one_of_its_triangles() {
        // Two triangles sharing the diagonal of the unit square; rays along the diagonal
        // and through its ends, from slanted directions.
        let second = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        for i in 0..=64 {
            let s = i as f32 / 64.0;
            let p = [1.0 - s, s, 0.0];
            for dir in [[0.3, -0.2, -1.0], [-0.7, 0.1, -0.4], [0.0, 0.0, -1.0]] {
                let org = [p[0] - dir[0] * 3.0, p[1] - dir[1] * 3.0, 3.0 * -dir[2]];
                let r = TriangleRay::new(org, dir);
                let hits = [TRI, second]
                    .iter()
                    .filter(|t| r.hit(t, 0.0, f32::INFINITY).is_some())
                    .count();
                assert!(hits >= 1, "slipped through at s = {s}, dir {dir:?}");
            }
        }
    }

    #[test]
    fn a_packet_gives_the_nearest_of_the_single_tests() {
        let mut g = 0x9E37_79B9u32;
        let mut next = || {
            g = g.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (g >> 8) as f32 / 16_777_216.0 * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let mut packet = Packet::EMPTY;
            let used = 1 + (next().abs() * 7.99) as usize;
            // A fifth of them degenerate, two corners one point, as at a sphere's poles.
            let tris: Vec<[[f32; 3]; 3]> = (0..used)
                .map(|_| {
                    let mut t: [[f32; 3]; 3] =
                        std::array::from_fn(|_| std::array::from_fn(|_| next()));
                    if next() > 0.6 {
                        t[1] = t[0];
                    }
                    t
                })
                .collect();
            for (lane, t) in tris.iter().enumerate() {
                packet.set(lane, t);
                assert_eq!(packet.get(lane), *t);
            }
            let r = TriangleRay::new([next() * 3.0, next() * 3.0, 3.0], [next(), next(), -1.0]);
            let single = tris
                .iter()
                .enumerate()
                .filter_map(|(i, t)| r.hit(t, 0.0, f32::INFINITY).map(|h| (i, h)))
                .min_by(|a, b| a.1.t.total_cmp(&b.1.t));
            let both = r.hit_packet::<false>(&packet, 0.0, f32::INFINITY);
            assert_eq!(both.map(|(i, _)| i), single.map(|(i, _)| i));
            if let (Some((_, a)), Some((_, b))) = (both, single) {
                assert_eq!(a, b);
            }
            #[cfg(target_arch = "x86_64")]
            if chiaro_math::cpu::avx2() {
                assert_eq!(r.hit_packet::<true>(&packet, 0.0, f32::INFINITY), both);
            }
        }
    }

    #[test]
    fn a_ray_in_the_triangles_plane_misses() {
        let r = TriangleRay::new([-1.0, 0.2, 0.0], [1.0, 0.0, 0.0]);
        assert!(r.hit(&TRI, 0.0, f32::INFINITY).is_none());
    }
}
