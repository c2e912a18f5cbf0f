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
    /// the paper's test one triangle at a time, the reference `hit4` is checked against.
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

/// Four triangles, coordinates by vertex, axis and lane, so one ray meets all four in the
/// same vector instructions (Embree's `Triangle4`); an unused lane is all zeros, which no
/// ray hits (its edge functions and determinant are zero).
#[derive(Clone, Debug, Default)]
pub(crate) struct Packet {
    pub v: [[[f32; 4]; 3]; 3],
}

impl Packet {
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
    #[inline(always)]
    pub fn hit4(&self, p: &Packet, tnear: f32, tfar: f32) -> Option<(usize, TriangleHit)> {
        let [a, b, c] = &p.v;
        nearest(
            [self.sheared(a), self.sheared(b), self.sheared(c)],
            tnear,
            tfar,
        )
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
        zero |= (u[i] == 0.0) | (v[i] == 0.0) | (w[i] == 0.0);
    }
    if zero {
        let d = |p: f32, q: f32, r: f32, s: f32| {
            (f64::from(p) * f64::from(q) - f64::from(r) * f64::from(s)) as f32
        };
        for i in 0..N {
            if u[i] == 0.0 || v[i] == 0.0 || w[i] == 0.0 {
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
    if !met.iter().any(|m| *m) {
        return None;
    }
    let mut best: Option<(usize, f32, f32)> = None;
    for i in (0..N).filter(|i| met[*i]) {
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
            let mut packet = Packet::default();
            let used = 1 + (next().abs() * 3.99) as usize;
            let tris: Vec<[[f32; 3]; 3]> = (0..used)
                .map(|_| std::array::from_fn(|_| std::array::from_fn(|_| next())))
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
            let both = r.hit4(&packet, 0.0, f32::INFINITY);
            assert_eq!(both.map(|(i, _)| i), single.map(|(i, _)| i));
            if let (Some((_, a)), Some((_, b))) = (both, single) {
                assert_eq!(a, b);
            }
        }
    }

    #[test]
    fn a_ray_in_the_triangles_plane_misses() {
        let r = TriangleRay::new([-1.0, 0.2, 0.0], [1.0, 0.0, 0.0]);
        assert!(r.hit(&TRI, 0.0, f32::INFINITY).is_none());
    }
}
