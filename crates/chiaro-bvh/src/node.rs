//! The eight-wide node: its children's boxes stored axis by axis, so one ray meets all eight
//! in a few vector instructions (Embree's BVH8 layout), and the children as one word each.

use crate::bounds::Bounds;

/// A child of a node: another node, or a leaf's run of primitives in the tree's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Child {
    Node(u32),
    Leaf { start: u32, count: u32 },
}

/// A leaf's word: the top bit, then its first primitive, then its count in four bits.
const LEAF: u32 = 1 << 31;

impl Child {
    #[inline]
    pub fn decode(word: u32) -> Child {
        if word & LEAF == 0 {
            Child::Node(word)
        } else {
            Child::Leaf {
                start: (word & !LEAF) >> 4,
                count: word & 15,
            }
        }
    }

    fn encode(self) -> u32 {
        match self {
            Child::Node(n) => n,
            Child::Leaf { start, count } => LEAF | start << 4 | count,
        }
    }
}

/// Children per node.
pub(crate) const WIDTH: usize = 8;

/// The most primitives a tree can hold: a leaf's first one has 27 bits.
pub(crate) const MAX_PRIMITIVES: usize = 1 << 27;

/// Eight children's boxes as six rows, `rows[axis][child]` their least coordinates and
/// `rows[3 + axis][child]` their greatest; an unused slot has an empty box (no ray meets
/// it). A node starts a cache line, so its 224 bytes take four.
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct Node {
    pub rows: [[f32; WIDTH]; 6],
    pub child: [u32; WIDTH],
}

impl Node {
    pub const EMPTY: Node = Node {
        rows: [
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [0; WIDTH],
    };

    pub fn set(&mut self, slot: usize, b: Bounds, child: Child) {
        for k in 0..3 {
            self.rows[k][slot] = b.min[k];
            self.rows[3 + k][slot] = b.max[k];
        }
        self.child[slot] = child.encode();
    }

    /// Rewrites each leaf child through `f` (a leaf's run moved to another list).
    pub fn map_leaves(&mut self, mut f: impl FnMut(u32, u32) -> (u32, u32)) {
        for word in &mut self.child {
            if let Child::Leaf { start, count } = Child::decode(*word) {
                let (start, count) = f(start, count);
                *word = Child::Leaf { start, count }.encode();
            }
        }
    }

    /// A used slot's box and child.
    #[cfg(test)]
    pub fn get(&self, slot: usize) -> Option<(Bounds, Child)> {
        let b = Bounds {
            min: std::array::from_fn(|k| self.rows[k][slot]),
            max: std::array::from_fn(|k| self.rows[3 + k][slot]),
        };
        (!b.is_empty()).then(|| (b, Child::decode(self.child[slot])))
    }
}

/// A ray as the box test wants it: per axis, the origin, the reciprocal direction, and the
/// rows of a node holding the planes it enters and leaves a box by.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxRay {
    org: [f32; 3],
    inv: [f32; 3],
    /// `inv` widened by `FAR_WIDEN`, for the far planes: as many roundings as widening
    /// each distance (four), and no multiplication after the planes on the way from one
    /// node to the next.
    inv_far: [f32; 3],
    /// Per axis, the row of a node's planes the ray enters its boxes by: the greatest
    /// coordinates where the ray runs towards minus, else the least; always below 6.
    near: [usize; 3],
    /// Per axis, the other row; always below 6.
    far: [usize; 3],
    tnear: f32,
}

/// `1 + 2γ(3)` of Ize's robust traversal: widening the far distance by this keeps a ray
/// from slipping between the rounded slabs of boxes that share a face.
const FAR_WIDEN: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

impl BoxRay {
    pub fn new(org: [f32; 3], dir: [f32; 3], tnear: f32) -> BoxRay {
        let inv: [f32; 3] = std::array::from_fn(|k| 1.0 / dir[k]);
        let negative: [bool; 3] = std::array::from_fn(|k| inv[k] < 0.0);
        BoxRay {
            org,
            inv,
            inv_far: inv.map(|i| i * FAR_WIDEN),
            near: std::array::from_fn(|k| if negative[k] { 3 + k } else { k }),
            far: std::array::from_fn(|k| if negative[k] { k } else { 3 + k }),
            tnear,
        }
    }

    /// The distances at which the ray enters the eight boxes, `INFINITY` for those it misses
    /// or meets only beyond `tfar`, and a mask of the boxes it meets (bit `i` for box `i`).
    #[inline(always)]
    pub fn enter(&self, node: &Node, tfar: f32) -> ([f32; WIDTH], u32) {
        let mut near = [self.tnear; WIDTH];
        let mut far = [tfar * FAR_WIDEN; WIDTH];
        for k in 0..3 {
            let (a, b) = (&node.rows[self.near[k]], &node.rows[self.far[k]]);
            for i in 0..WIDTH {
                // A ray parallel to an axis gets ±infinity from the slab it is outside of
                // (so it misses) and NaN where it lies in a slab's plane, which these
                // comparisons pass over (that plane does not cut the interval); written so,
                // each is one `maxps` or `minps`, where `f32::max` is three instructions.
                let (t0, t1) = (
                    (a[i] - self.org[k]) * self.inv[k],
                    (b[i] - self.org[k]) * self.inv_far[k],
                );
                near[i] = if t0 > near[i] { t0 } else { near[i] };
                far[i] = if t1 < far[i] { t1 } else { far[i] };
            }
        }
        let mut mask = 0;
        for i in 0..WIDTH {
            mask |= u32::from(near[i] <= far[i]) << i;
        }
        let t = std::array::from_fn(|i| {
            if near[i] <= far[i] {
                near[i]
            } else {
                f32::INFINITY
            }
        });
        (t, mask)
    }
}

impl BoxRay {
    /// `enter` in the code for the processor at hand: where the caller was compiled for
    /// AVX2 (`WIDE`), eight boxes an axis in one vector and the mask in one instruction,
    /// which the compiler does not find in the plain loops (it builds the mask a byte at a
    /// time).
    #[inline(always)]
    pub fn enter_for<const WIDE: bool>(&self, node: &Node, tfar: f32) -> ([f32; WIDTH], u32) {
        #[cfg(target_arch = "x86_64")]
        if WIDE {
            // SAFETY: `WIDE` is set only in code compiled for AVX2, which runs only where
            // the processor has it (`Accel::traverse`).
            return unsafe { self.enter_avx2(node, tfar) };
        }
        self.enter(node, tfar)
    }

    /// `enter` in AVX2 intrinsics: `maxps` and `minps` give their second operand where the
    /// first is NaN, as the plain loop's comparisons do. The rows are picked by index, not
    /// by the ray's signs (a branch or a conditional move a plane, on the path from one
    /// node's load to the next).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn enter_avx2(&self, node: &Node, tfar: f32) -> ([f32; WIDTH], u32) {
        use std::arch::x86_64::*;
        let mut near = _mm256_set1_ps(self.tnear);
        let mut far = _mm256_set1_ps(tfar * FAR_WIDEN);
        for k in 0..3 {
            // SAFETY: `BoxRay::new` makes every row index below 6, and each row holds
            // eight floats.
            let (a, b) = unsafe {
                (
                    _mm256_loadu_ps(node.rows.get_unchecked(self.near[k]).as_ptr()),
                    _mm256_loadu_ps(node.rows.get_unchecked(self.far[k]).as_ptr()),
                )
            };
            let org = _mm256_set1_ps(self.org[k]);
            let t0 = _mm256_mul_ps(_mm256_sub_ps(a, org), _mm256_set1_ps(self.inv[k]));
            let t1 = _mm256_mul_ps(_mm256_sub_ps(b, org), _mm256_set1_ps(self.inv_far[k]));
            near = _mm256_max_ps(t0, near);
            far = _mm256_min_ps(t1, far);
        }
        let met = _mm256_cmp_ps::<_CMP_LE_OQ>(near, far);
        let t = _mm256_blendv_ps(_mm256_set1_ps(f32::INFINITY), near, met);
        let mut out = [0.0f32; WIDTH];
        // SAFETY: `out` holds eight floats.
        unsafe { _mm256_storeu_ps(out.as_mut_ptr(), t) };
        (out, _mm256_movemask_ps(met) as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn children_encode_and_decode() {
        for c in [
            Child::Node(0),
            Child::Node(12345),
            Child::Leaf { start: 0, count: 1 },
            Child::Leaf {
                start: (MAX_PRIMITIVES - 1) as u32,
                count: 8,
            },
        ] {
            assert_eq!(Child::decode(c.encode()), c);
        }
    }

    #[test]
    fn a_ray_enters_the_boxes_it_crosses_at_their_near_faces() {
        let mut node = Node::EMPTY;
        let unit = |x: f32| Bounds::of_points(&[[x, 0.0, 0.0], [x + 1.0, 1.0, 1.0]]);
        node.set(0, unit(2.0), Child::Node(1));
        node.set(1, unit(5.0), Child::Node(2));
        node.set(2, unit(-3.0), Child::Node(3));
        let ray = BoxRay::new([0.0, 0.5, 0.5], [1.0, 0.0, 0.0], 0.0);
        let (t, mask) = ray.enter(&node, f32::INFINITY);
        assert_eq!(mask, 0b11);
        assert_eq!(t[0], 2.0);
        assert_eq!(t[1], 5.0);
        assert_eq!(t[2], f32::INFINITY, "behind the ray");
        assert_eq!(t[3], f32::INFINITY, "an empty slot");
        assert_eq!(ray.enter(&node, 4.0).0[1], f32::INFINITY, "beyond tfar");
        // Running along a face: the parallel axes' NaN products do not cut the interval.
        let grazing = BoxRay::new([0.0, 0.0, 0.5], [1.0, 0.0, 0.0], 0.0);
        assert_eq!(grazing.enter(&node, f32::INFINITY).0[0], 2.0);
        let outside = BoxRay::new([0.0, 2.0, 0.5], [1.0, 0.0, 0.0], 0.0);
        for r in [ray, grazing, outside] {
            for tfar in [f32::INFINITY, 4.0] {
                assert_eq!(r.enter_for::<true>(&node, tfar), r.enter(&node, tfar));
            }
        }
        assert_eq!(
            outside.enter(&node, f32::INFINITY),
            ([f32::INFINITY; WIDTH], 0)
        );
    }
}
