//! 4×4 matrices in RenderMan's row-vector convention: a point is a row `[x y z 1]`, transformed
//! as `p · M`, so the translation sits in the last row, exactly as `Transform [...]` lists it.
//! Stored in `f64` so long `ConcatTransform` chains do not drift.

use std::ops::Mul;

use crate::vector::{Point3, Vector3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Matrix4 {
    pub m: [[f64; 4]; 4],
}

impl Matrix4 {
    pub const IDENTITY: Matrix4 = Matrix4 {
        m: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };

    /// From the 16 numbers of a RIB `Transform`, in the order RIB writes them.
    pub fn from_rib(v: &[f32; 16]) -> Matrix4 {
        let mut m = [[0.0; 4]; 4];
        for (i, x) in v.iter().enumerate() {
            m[i / 4][i % 4] = f64::from(*x);
        }
        Matrix4 { m }
    }

    /// The 16 numbers in RIB order.
    pub fn to_rib(&self) -> [f32; 16] {
        std::array::from_fn(|i| self.m[i / 4][i % 4] as f32)
    }

    pub fn translate(dx: f64, dy: f64, dz: f64) -> Matrix4 {
        let mut t = Matrix4::IDENTITY;
        t.m[3] = [dx, dy, dz, 1.0];
        t
    }

    pub fn scale(sx: f64, sy: f64, sz: f64) -> Matrix4 {
        let mut t = Matrix4::IDENTITY;
        t.m[0][0] = sx;
        t.m[1][1] = sy;
        t.m[2][2] = sz;
        t
    }

    /// Rotation by `degrees` about the axis `(x, y, z)` (RI spec `Rotate`), counter-clockwise
    /// when looking down the axis towards the origin in a right-handed frame.
    pub fn rotate(degrees: f64, x: f64, y: f64, z: f64) -> Matrix4 {
        let len = (x * x + y * y + z * z).sqrt();
        if len == 0.0 {
            return Matrix4::IDENTITY;
        }
        let (x, y, z) = (x / len, y / len, z / len);
        let (s, c) = degrees.to_radians().sin_cos();
        let t = 1.0 - c;
        // The transpose of the column-vector form, because points are rows here.
        Matrix4 {
            m: [
                [t * x * x + c, t * x * y + s * z, t * x * z - s * y, 0.0],
                [t * x * y - s * z, t * y * y + c, t * y * z + s * x, 0.0],
                [t * x * z + s * y, t * y * z - s * x, t * z * z + c, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
        }
    }

    /// The perspective of RI spec `Perspective fov`: after the divide by `w = z`, a point at
    /// the edge of the field of view lands on `x = ±1`.
    pub fn perspective(fov_degrees: f64) -> Matrix4 {
        let f = 1.0 / (fov_degrees.to_radians() * 0.5).tan();
        Matrix4 {
            m: [
                [f, 0.0, 0.0, 0.0],
                [0.0, f, 0.0, 0.0],
                [0.0, 0.0, 1.0, 1.0],
                [0.0, 0.0, -1.0, 0.0],
            ],
        }
    }

    pub fn transpose(&self) -> Matrix4 {
        Matrix4 {
            m: std::array::from_fn(|i| std::array::from_fn(|j| self.m[j][i])),
        }
    }

    /// The determinant of the linear part (the upper 3 × 3, what turns vectors): negative
    /// where the transformation mirrors, which reverses the turn of a triangle's corners.
    pub fn linear_determinant(&self) -> f64 {
        let m = &self.m;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }

    /// Whether it moves points without the homogeneous divide (no perspective part).
    pub fn is_affine(&self) -> bool {
        (0..3).all(|r| self.m[r][3] == 0.0) && self.m[3][3] == 1.0
    }

    /// The inverse by Gauss-Jordan elimination with partial pivoting; `None` when singular.
    pub fn inverse(&self) -> Option<Matrix4> {
        let mut a = self.m;
        let mut inv = Matrix4::IDENTITY.m;
        for col in 0..4 {
            let pivot = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
            if a[pivot][col].abs() < 1e-300 {
                return None;
            }
            a.swap(col, pivot);
            inv.swap(col, pivot);
            let p = a[col][col];
            for k in 0..4 {
                a[col][k] /= p;
                inv[col][k] /= p;
            }
            for row in 0..4 {
                if row != col {
                    let f = a[row][col];
                    for k in 0..4 {
                        a[row][k] -= f * a[col][k];
                        inv[row][k] -= f * inv[col][k];
                    }
                }
            }
        }
        Some(Matrix4 { m: inv })
    }

    /// `p · M` with the homogeneous divide.
    #[inline]
    pub fn transform_point(&self, p: Point3) -> Point3 {
        let (x, y, z) = (f64::from(p.x), f64::from(p.y), f64::from(p.z));
        let m = &self.m;
        let r: [f64; 4] =
            std::array::from_fn(|j| x * m[0][j] + y * m[1][j] + z * m[2][j] + m[3][j]);
        // One division, not three: the products differ from the quotients by an f64
        // rounding, far below what the f32 result keeps.
        let inv = if r[3] != 0.0 { 1.0 / r[3] } else { 1.0 };
        Point3::new(
            (r[0] * inv) as f32,
            (r[1] * inv) as f32,
            (r[2] * inv) as f32,
        )
    }

    /// `v · M` without translation.
    pub fn transform_vector(&self, v: Vector3) -> Vector3 {
        let a = [f64::from(v.x), f64::from(v.y), f64::from(v.z)];
        let r: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| a[i] * self.m[i][j]).sum());
        Vector3::new(r[0] as f32, r[1] as f32, r[2] as f32)
    }
}

/// `A * B` applies `A` first, then `B`, as row vectors do: `p · A · B`.
impl Mul for Matrix4 {
    type Output = Matrix4;
    fn mul(self, b: Matrix4) -> Matrix4 {
        Matrix4 {
            m: std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..4).map(|k| self.m[i][k] * b.m[k][j]).sum())
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mirror_turns_the_linear_determinant_negative_and_a_perspective_is_not_affine() {
        let m = Matrix4::rotate(30.0, 1.0, 2.0, 3.0) * Matrix4::translate(1.0, 2.0, 3.0);
        assert!((m.linear_determinant() - 1.0).abs() < 1e-12 && m.is_affine());
        let mirror = Matrix4::scale(2.0, -1.0, 3.0);
        assert!((mirror.linear_determinant() + 6.0).abs() < 1e-12);
        assert!(!Matrix4::perspective(40.0).is_affine());
    }

    fn close(a: Point3, b: Point3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn rotate_z_by_90_takes_x_to_y() {
        let r = Matrix4::rotate(90.0, 0.0, 0.0, 1.0);
        assert!(close(
            r.transform_point(Point3::new(1.0, 0.0, 0.0)),
            Point3::new(0.0, 1.0, 0.0)
        ));
    }

    #[test]
    fn composition_order_matches_rib() {
        // `Translate 1 0 0` then `Scale 2 2 2` in a RIB: the scale applies to the object first.
        let ctm = Matrix4::scale(2.0, 2.0, 2.0) * Matrix4::translate(1.0, 0.0, 0.0);
        assert!(close(
            ctm.transform_point(Point3::new(1.0, 0.0, 0.0)),
            Point3::new(3.0, 0.0, 0.0)
        ));
    }

    #[test]
    fn inverse_undoes_and_singular_is_none() {
        let m = Matrix4::rotate(33.0, 1.0, 2.0, 3.0) * Matrix4::translate(4.0, -5.0, 6.0);
        let p = Point3::new(0.3, 0.7, -2.0);
        let back = m.inverse().unwrap().transform_point(m.transform_point(p));
        assert!(close(back, p));
        assert!(Matrix4::scale(1.0, 0.0, 1.0).inverse().is_none());
        assert_eq!(
            Matrix4::from_rib(&Matrix4::IDENTITY.to_rib()),
            Matrix4::IDENTITY
        );
        assert_eq!(m.transpose().transpose(), m);
    }

    #[test]
    fn perspective_maps_field_of_view_edge_to_one() {
        let p = Matrix4::perspective(90.0).transform_point(Point3::new(2.0, 0.0, 2.0));
        assert!((p.x - 1.0).abs() < 1e-6);
        let v = Matrix4::translate(5.0, 5.0, 5.0).transform_vector(Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(v, Vector3::new(1.0, 2.0, 3.0));
    }
}
