//! A grid's topology and the derivatives taken over it. A grid is `nu × nv` points, `u`
//! running fastest; `Du` of a value is its forward difference along `u` divided by `du`,
//! and the backward difference on the last column, as REYES renderers compute it (Cook,
//! Carpenter and Catmull 1987; PRMan and Aqsis do the same). A ray hit is shaded as a 2×2
//! grid (the hit and its neighbours in `u` and `v`), so derivatives mean the same there.
//! Small pieces of geometry (a mesh's faces a pixel wide) shade together as one grid of
//! blocks: rows of blocks share nothing, so no difference is taken across a block's edge.

/// The shape of a grid and the parametric step between its points.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub nu: usize,
    pub nv: usize,
    /// The step in `u` from each point to the next (one per point).
    pub du: Vec<f32>,
    pub dv: Vec<f32>,
    /// Rows in each block of the grid (`nv` for a grid of one block): differences along
    /// `v` stay inside a block.
    pub block_rows: usize,
    /// The points whose results nothing will see, by point (empty: none known), as the
    /// hider knows them before shading (behind what the bucket already holds): the code
    /// runs there as anywhere, but a renderer call may leave its costly work undone
    /// there (rays are not cast).
    pub hidden: Vec<bool>,
}

impl Grid {
    /// A grid with the same steps everywhere.
    pub fn regular(nu: usize, nv: usize, du: f32, dv: f32) -> Grid {
        let n = nu * nv;
        Grid {
            nu,
            nv,
            du: vec![du; n],
            dv: vec![dv; n],
            block_rows: nv,
            hidden: Vec::new(),
        }
    }

    /// `count` blocks of `nu × rows` points one after the other, each its own piece of
    /// surface with the steps `du`, `dv` of its points (one per point).
    pub fn blocks(nu: usize, rows: usize, count: usize, du: Vec<f32>, dv: Vec<f32>) -> Grid {
        Grid {
            nu,
            nv: rows * count,
            du,
            dv,
            block_rows: rows.max(1),
            hidden: Vec::new(),
        }
    }

    /// Points in all.
    pub fn len(&self) -> usize {
        self.nu * self.nv
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours a difference along `u` (or `v`) takes at point `i`, first minus
    /// second, and the step between them; `None` on a grid one point wide.
    #[inline]
    fn pair(&self, i: usize, along_u: bool) -> Option<(usize, usize, f32)> {
        let (iu, iv) = (i % self.nu.max(1), i / self.nu.max(1));
        if along_u {
            if self.nu < 2 {
                return None;
            }
            let (a, b) = if iu + 1 < self.nu {
                (i + 1, i)
            } else {
                (i, i - 1)
            };
            Some((a, b, self.du[b]))
        } else {
            if self.block_rows < 2 {
                return None;
            }
            let (a, b) = if (iv + 1) % self.block_rows != 0 {
                (i + self.nu, i)
            } else {
                (i, i - self.nu)
            };
            Some((a, b, self.dv[b]))
        }
    }

    /// The derivative along `u` (or `v`) at point `i` of component `k` of a varying value
    /// laid out in planes of `len()` points.
    #[inline]
    pub fn derivative(&self, values: &[f32], k: usize, i: usize, along_u: bool) -> f32 {
        let n = self.len();
        match self.pair(i, along_u) {
            Some((a, b, step)) if step != 0.0 => (values[k * n + a] - values[k * n + b]) / step,
            _ => 0.0,
        }
    }

    /// The difference (not divided by the step) along `u` or `v`: `Du(x) * du`.
    #[inline]
    pub fn difference(&self, values: &[f32], k: usize, i: usize, along_u: bool) -> f32 {
        let n = self.len();
        match self.pair(i, along_u) {
            Some((a, b, _)) => values[k * n + a] - values[k * n + b],
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_linear_function_are_exact_everywhere() {
        // x = 3u + 5v on a 4 × 3 grid with du = 0.25, dv = 0.5.
        let g = Grid::regular(4, 3, 0.25, 0.5);
        let x: Vec<f32> = (0..12)
            .map(|i| 3.0 * (i % 4) as f32 * 0.25 + 5.0 * (i / 4) as f32 * 0.5)
            .collect();
        for i in 0..12 {
            assert!((g.derivative(&x, 0, i, true) - 3.0).abs() < 1e-5, "{i}");
            assert!((g.derivative(&x, 0, i, false) - 5.0).abs() < 1e-5, "{i}");
            assert!((g.difference(&x, 0, i, true) - 0.75).abs() < 1e-5, "{i}");
        }
    }

    #[test]
    fn the_last_column_takes_the_backward_difference() {
        // x = u², forward differences at 0 and 1, backward at the last point.
        let g = Grid::regular(3, 1, 1.0, 1.0);
        let x = [0.0, 1.0, 4.0];
        let d: Vec<f32> = (0..3).map(|i| g.derivative(&x, 0, i, true)).collect();
        assert_eq!(d, vec![1.0, 3.0, 3.0]);
        assert_eq!(g.derivative(&x, 0, 1, false), 0.0);
    }

    #[test]
    fn differences_along_v_stay_inside_their_block() {
        // Two blocks of 2 × 2 points: y = 10 × block + v within each.
        let g = Grid::blocks(2, 2, 2, vec![1.0; 8], vec![1.0; 8]);
        let y = [0.0, 0.0, 1.0, 1.0, 10.0, 10.0, 11.0, 11.0];
        for i in 0..8 {
            assert_eq!(g.derivative(&y, 0, i, false), 1.0, "{i}");
            assert_eq!(g.derivative(&y, 0, i, true), 0.0, "{i}");
        }
    }
}
