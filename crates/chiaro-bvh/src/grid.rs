//! Grids of quads, as a renderer dices them (Embree's grid geometry): each grid kept as its
//! points, in blocks of 2 × 2 quads, a block one primitive of the tree. A block's nine
//! points stand for eight triangles, which the test meets in one pass of eight lanes: a
//! third of the memory of the same triangles in packets (each of which holds its three
//! points), and fewer leaves a ray tests (`rays_hd`: 3.3 blocks a ray, where it tested 4.9
//! packets of four triangles). A hit is told by the grid and where it lies
//! across it, from 0 to 1 along each direction, as Embree tells it.

use crate::bounds::Bounds;
#[cfg(target_arch = "x86_64")]
use crate::triangle::nearest_avx2;
use crate::triangle::{nearest, TriangleHit, TriangleRay};

/// A grid among a geometry's points: `(nu + 1) × (nv + 1)` of them from `first` on, `u`
/// running fastest. Quad `(i, j)` has the points `k = first + j (nu + 1) + i`, `k + 1`,
/// `k + nu + 2` and `k + nu + 1`, and is met as the triangles `(k, k + 1, k + nu + 2)`
/// and `(k, k + nu + 2, k + nu + 1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Grid {
    pub first: u32,
    pub nu: u32,
    pub nv: u32,
}

/// Up to 2 × 2 quads of a grid: its 3 × 3 points by axis, row by row (a block at a grid's
/// last column or row has NaN for the points past it: its quads there have edge functions
/// of NaN, which no ray meets and which take no second test in double precision, as a
/// repeated point's zeros would), the
/// grid among all of the scene's, and the place of its first quad, `j nu + i`. Two cache
/// lines.
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct Block {
    pub v: [[f32; 9]; 3],
    pub grid: u32,
    pub cell: u32,
}

/// A grid as the scene keeps it: the geometry it came with, its place in that
/// geometry's list, and its size.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Shape {
    pub geometry: u32,
    pub index: u32,
    pub nu: u32,
    pub nv: u32,
}

/// Per lane, the block's points that make the triangle's three corners: quad `q` (of the
/// four, row by row) is lanes `2q` and `2q + 1`, its first point `k`, its triangles
/// `(k, k + 1, k + 4)` and `(k, k + 4, k + 3)` in the block's rows of three.
const CORNERS: [[usize; 8]; 3] = [
    [0, 0, 1, 1, 3, 3, 4, 4],
    [1, 4, 2, 5, 4, 7, 5, 8],
    [4, 3, 5, 4, 7, 6, 8, 7],
];

impl Block {
    /// The blocks of a grid of `points`, as grid number `grid` of the scene's; none when a
    /// point lies outside the list.
    pub fn of(points: &[[f32; 3]], g: Grid, grid: u32) -> Option<Vec<Block>> {
        let (nu, nv) = (g.nu as usize, g.nv as usize);
        let last = g.first as usize + (nu + 1) * (nv + 1);
        if nu == 0 || nv == 0 || last > points.len() {
            return None;
        }
        let at = |i: usize, j: usize| points[g.first as usize + j * (nu + 1) + i];
        let mut out = Vec::with_capacity(nu.div_ceil(2) * nv.div_ceil(2));
        for j in (0..nv).step_by(2) {
            for i in (0..nu).step_by(2) {
                let mut v = [[f32::NAN; 9]; 3];
                for r in 0..3.min(nv + 1 - j) {
                    for c in 0..3.min(nu + 1 - i) {
                        let p = at(i + c, j + r);
                        for k in 0..3 {
                            v[k][3 * r + c] = p[k];
                        }
                    }
                }
                out.push(Block {
                    v,
                    grid,
                    cell: (j * nu + i) as u32,
                });
            }
        }
        Some(out)
    }

    pub fn bounds(&self) -> Bounds {
        Bounds {
            min: std::array::from_fn(|k| self.v[k].iter().copied().fold(f32::INFINITY, f32::min)),
            max: std::array::from_fn(|k| {
                self.v[k].iter().copied().fold(f32::NEG_INFINITY, f32::max)
            }),
        }
    }

    /// The nearest of the block's triangles the ray meets between `tnear` and `tfar`: its
    /// lane and the barycentrics there. `WIDE` where the caller was compiled for AVX2.
    #[inline(always)]
    pub fn hit<const WIDE: bool>(
        &self,
        ray: &TriangleRay,
        tnear: f32,
        tfar: f32,
    ) -> Option<(usize, TriangleHit)> {
        #[cfg(target_arch = "x86_64")]
        if WIDE {
            // SAFETY: `WIDE` is set only in code compiled for AVX2, which runs only where
            // the processor has it (`Accel::traverse`).
            return unsafe { nearest_avx2(self.corners_avx2(ray), tnear, tfar) };
        }
        nearest(self.corners(ray), tnear, tfar)
    }

    /// Per corner and axis, the eight triangles' points in the ray's space.
    #[inline(always)]
    fn corners(&self, ray: &TriangleRay) -> [[[f32; 8]; 3]; 3] {
        let sh = ray.sheared(&self.v);
        // Plain loops over constant indices (`from_fn` here was left as calls).
        let mut corners = [[[0.0f32; 8]; 3]; 3];
        for (c, corner) in corners.iter_mut().enumerate() {
            for (k, axis) in corner.iter_mut().enumerate() {
                for (i, x) in axis.iter_mut().enumerate() {
                    *x = sh[k][CORNERS[c][i]];
                }
            }
        }
        corners
    }

    /// `corners` in AVX2, as vectors: the first eight points of an axis in one vector,
    /// sheared as the plain loop shears them (no fused products, so the same bits), and
    /// each corner's lanes one permutation of it, the ninth point blended in where a lane
    /// takes it. The compiler made the plain loop's gathers a scalar move each.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn corners_avx2(&self, ray: &TriangleRay) -> [[std::arch::x86_64::__m256; 3]; 3] {
        use std::arch::x86_64::*;
        let [kx, ky, kz] = ray.k;
        let [sx, sy, sz] = ray.shear;
        let o = ray.org;
        // SAFETY: each axis holds nine floats; the first eight are loaded.
        let row = |a: usize| unsafe { _mm256_loadu_ps(self.v[a].as_ptr()) };
        let z = _mm256_sub_ps(row(kz), _mm256_set1_ps(o[kz]));
        let z8 = self.v[kz][8] - o[kz];
        let x = _mm256_sub_ps(
            _mm256_sub_ps(row(kx), _mm256_set1_ps(o[kx])),
            _mm256_mul_ps(_mm256_set1_ps(sx), z),
        );
        let y = _mm256_sub_ps(
            _mm256_sub_ps(row(ky), _mm256_set1_ps(o[ky])),
            _mm256_mul_ps(_mm256_set1_ps(sy), z),
        );
        let axes = [x, y, _mm256_mul_ps(_mm256_set1_ps(sz), z)];
        let ninth = [
            (self.v[kx][8] - o[kx]) - sx * z8,
            (self.v[ky][8] - o[ky]) - sy * z8,
            sz * z8,
        ];
        let index = |c: usize| {
            let i = CORNERS[c].map(|i| (i % 8) as i32);
            _mm256_setr_epi32(i[0], i[1], i[2], i[3], i[4], i[5], i[6], i[7])
        };
        std::array::from_fn(|c| {
            let at = index(c);
            std::array::from_fn(|k| {
                let lanes = _mm256_permutevar8x32_ps(axes[k], at);
                let nine = _mm256_set1_ps(ninth[k]);
                // The lanes whose point is the ninth: the last of corner 1, the seventh of
                // corner 2 (`CORNERS`).
                match c {
                    1 => _mm256_blend_ps::<0b1000_0000>(lanes, nine),
                    2 => _mm256_blend_ps::<0b0100_0000>(lanes, nine),
                    _ => lanes,
                }
            })
        })
    }

    /// Where lane `lane`'s hit lies across the grid of `shape`, from 0 to 1 along `u` and
    /// `v`.
    pub fn across(&self, shape: &Shape, lane: usize, h: &TriangleHit) -> (f32, f32) {
        let q = lane / 2;
        let i = self.cell % shape.nu + (q % 2) as u32;
        let j = self.cell / shape.nu + (q / 2) as u32;
        // Within the quad: the first triangle's corners are (0, 0), (1, 0), (1, 1), the
        // second's (0, 0), (1, 1), (0, 1).
        let (s, t) = if lane.is_multiple_of(2) {
            (h.u + h.v, h.v)
        } else {
            (h.u, h.u + h.v)
        };
        (
            ((i as f32 + s) / shape.nu as f32).clamp(0.0, 1.0),
            ((j as f32 + t) / shape.nv as f32).clamp(0.0, 1.0),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bumpy grid of `nu × nv` quads over the unit square.
    fn bumpy(nu: usize, nv: usize) -> Vec<[f32; 3]> {
        let mut points = Vec::new();
        for j in 0..=nv {
            for i in 0..=nu {
                let (x, y) = (i as f32 / nu as f32, j as f32 / nv as f32);
                points.push([x, y, 0.1 * (7.0 * x).sin() * (5.0 * y).cos()]);
            }
        }
        points
    }

    /// A grid of `nu × nv` quads from the list's first point.
    fn whole(nu: usize, nv: usize) -> Grid {
        Grid {
            first: 0,
            nu: nu as u32,
            nv: nv as u32,
        }
    }

    #[test]
    fn a_grid_of_odd_size_is_blocks_covering_every_quad_once() {
        let (nu, nv) = (5, 3);
        let points = bumpy(nu, nv);
        let g = whole(nu, nv);
        let blocks = Block::of(&points, g, 0).unwrap();
        assert_eq!(blocks.len(), 3 * 2);
        // Triangles of some area, by lane: those past the grid's edge (NaN points) have none.
        let area = |b: &Block, lane: usize| {
            let p = |c: usize| -> [f32; 3] { std::array::from_fn(|k| b.v[k][CORNERS[c][lane]]) };
            let (a, e, f) = (p(0), p(1), p(2));
            let (x, y): ([f32; 3], [f32; 3]) = (
                std::array::from_fn(|k| e[k] - a[k]),
                std::array::from_fn(|k| f[k] - a[k]),
            );
            let n = [
                x[1] * y[2] - x[2] * y[1],
                x[2] * y[0] - x[0] * y[2],
                x[0] * y[1] - x[1] * y[0],
            ];
            n[0] * n[0] + n[1] * n[1] + n[2] * n[2]
        };
        let triangles: usize = blocks
            .iter()
            .map(|b| (0..8).filter(|&lane| area(b, lane) > 0.0).count())
            .sum();
        assert_eq!(triangles, 2 * nu * nv);
        assert!(
            Block::of(&points[1..], g, 0).is_none(),
            "a point out of the list"
        );
    }

    #[test]
    fn a_ray_meets_a_block_where_its_triangles_put_it() {
        let (nu, nv) = (4, 4);
        let points = bumpy(nu, nv);
        let g = whole(nu, nv);
        let shape = Shape {
            geometry: 0,
            index: 0,
            nu: nu as u32,
            nv: nv as u32,
        };
        let blocks = Block::of(&points, g, 0).unwrap();
        for n in 0..400 {
            let (x, y) = (
                0.1 + 0.8 * (n % 20) as f32 / 20.0 + 0.013,
                0.1 + 0.8 * (n / 20) as f32 / 20.0 + 0.029,
            );
            let ray = TriangleRay::new([x, y, 2.0], [0.01, -0.02, -1.0]);
            let met: Vec<(f32, f32, f32)> = blocks
                .iter()
                .filter_map(|b| {
                    let (lane, h) = b.hit::<false>(&ray, 0.0, f32::INFINITY)?;
                    let (u, v) = b.across(&shape, lane, &h);
                    Some((h.t, u, v))
                })
                .collect();
            assert_eq!(met.len(), 1, "{x} {y}: {met:?}");
            #[cfg(target_arch = "x86_64")]
            if chiaro_math::cpu::avx2() {
                for b in &blocks {
                    // SAFETY: the processor has AVX2; `stored` holds eight floats.
                    let wide = unsafe { b.corners_avx2(&ray) }.map(|corner| {
                        corner.map(|x| {
                            let mut stored = [0.0f32; 8];
                            unsafe { std::arch::x86_64::_mm256_storeu_ps(stored.as_mut_ptr(), x) };
                            stored
                        })
                    });
                    assert_eq!(wide, b.corners(&ray));
                    assert_eq!(
                        b.hit::<true>(&ray, 0.0, f32::INFINITY),
                        b.hit::<false>(&ray, 0.0, f32::INFINITY)
                    );
                }
            }
            let (t, u, v) = met[0];
            // Straight down the surface is within the facets' straying of x and y.
            let hit = [x + 0.01 * t, y - 0.02 * t];
            assert!((u - hit[0]).abs() < 1e-5 && (v - hit[1]).abs() < 1e-5);
        }
    }
}
