//! A balanced kd-tree of things at points (Jensen's layout for photon maps): photon maps
//! and point clouds find the nearest of their points with it.

/// Something kept in a kd-tree at a point.
pub trait Located: Copy {
    fn at(&self) -> [f32; 3];
}

/// The items in a left-balanced tree: item `i`'s children are `2i + 1` and `2i + 2`, each
/// node split along its `axes` entry.
#[derive(Clone, Debug)]
pub struct KdTree<T> {
    items: Vec<T>,
    axes: Vec<u8>,
}

impl<T> Default for KdTree<T> {
    fn default() -> KdTree<T> {
        KdTree {
            items: Vec::new(),
            axes: Vec::new(),
        }
    }
}

pub(crate) fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn distance2(a: [f32; 3], b: [f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d)
}

impl<T: Located> KdTree<T> {
    /// The tree of `items` (in an order of its own).
    pub fn new(mut items: Vec<T>) -> KdTree<T> {
        let n = items.len();
        let mut tree = vec![None; n];
        let mut axes = vec![0u8; n];
        balance(&mut items, 0, &mut tree, &mut axes);
        KdTree {
            items: tree.into_iter().flatten().collect(),
            axes,
        }
    }

    pub fn items(&self) -> &[T] {
        &self.items
    }

    /// The nearest items to `p` closer than `radius`, as (squared distance, index into
    /// `items`), at most `count`, kept as a max-heap by distance in `near`.
    pub fn nearest(&self, p: [f32; 3], count: usize, radius: f32, near: &mut Vec<(f32, usize)>) {
        if count == 0 || self.items.is_empty() {
            return;
        }
        let mut reach = radius * radius;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            if i >= self.items.len() {
                continue;
            }
            let at = self.items[i].at();
            let axis = self.axes[i] as usize;
            let along = p[axis] - at[axis];
            let (near_side, far_side) = if along < 0.0 {
                (2 * i + 1, 2 * i + 2)
            } else {
                (2 * i + 2, 2 * i + 1)
            };
            let d2 = distance2(p, at);
            if d2 < reach {
                push(near, (d2, i), count);
                if near.len() == count {
                    reach = near[0].0;
                }
            }
            if along * along < reach {
                stack.push(far_side);
            }
            stack.push(near_side);
        }
    }
}

/// Adds `item` to the max-heap `heap` of at most `most` items.
fn push(heap: &mut Vec<(f32, usize)>, item: (f32, usize), most: usize) {
    let less = |a: &(f32, usize), b: &(f32, usize)| a.0 < b.0;
    if heap.len() < most {
        heap.push(item);
        let mut i = heap.len() - 1;
        while i > 0 {
            let parent = (i - 1) / 2;
            if less(&heap[parent], &heap[i]) {
                heap.swap(parent, i);
                i = parent;
            } else {
                break;
            }
        }
        return;
    }
    if !less(&item, &heap[0]) {
        return;
    }
    heap[0] = item;
    let mut i = 0;
    loop {
        let (l, r) = (2 * i + 1, 2 * i + 2);
        let mut largest = i;
        if l < heap.len() && less(&heap[largest], &heap[l]) {
            largest = l;
        }
        if r < heap.len() && less(&heap[largest], &heap[r]) {
            largest = r;
        }
        if largest == i {
            break;
        }
        heap.swap(i, largest);
        i = largest;
    }
}

/// The size of the left subtree of a left-balanced tree of `n` nodes: the tree is filled
/// level by level, so it sits in an array without gaps.
fn left_size(n: usize) -> usize {
    if n <= 1 {
        return 0;
    }
    let levels = usize::BITS - n.leading_zeros();
    let full_below = (1usize << (levels - 1)) - 1;
    let last = n - full_below;
    let half_last = 1usize << (levels - 2);
    (full_below - 1) / 2 + last.min(half_last)
}

/// The corners of the box around `items` (infinite and inside out for none).
pub fn extent<T: Located>(items: &[T]) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in items {
        let at = p.at();
        for k in 0..3 {
            lo[k] = lo[k].min(at[k]);
            hi[k] = hi[k].max(at[k]);
        }
    }
    (lo, hi)
}

/// Puts `items` in the subtree rooted at `node`: the median along the axis of their widest
/// extent at the root, those below it to the left, those above to the right.
fn balance<T: Located>(items: &mut [T], node: usize, tree: &mut [Option<T>], axes: &mut [u8]) {
    if items.is_empty() {
        return;
    }
    let (lo, hi) = extent(items);
    let axis = (0..3)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap_or(0);
    let median = left_size(items.len());
    items.select_nth_unstable_by(median, |a, b| a.at()[axis].total_cmp(&b.at()[axis]));
    tree[node] = Some(items[median]);
    axes[node] = axis as u8;
    let (left, rest) = items.split_at_mut(median);
    balance(left, 2 * node + 1, tree, axes);
    balance(&mut rest[1..], 2 * node + 2, tree, axes);
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    impl Located for [f32; 3] {
        fn at(&self) -> [f32; 3] {
            *self
        }
    }

    /// A number in [0, 1) scattered by `i` and `salt`: points spread over a cube.
    pub(crate) fn hash(i: u32, salt: u32) -> f32 {
        let mut x = i.wrapping_mul(0x9e37_79b9) ^ salt.wrapping_mul(0x85eb_ca6b);
        x ^= x >> 15;
        x = x.wrapping_mul(0x2c1b_3c6d);
        x ^= x >> 12;
        (x >> 8) as f32 / (1u32 << 24) as f32
    }

    #[test]
    fn the_tree_finds_the_same_nearest_items_as_a_search_of_them_all() {
        let points: Vec<[f32; 3]> = (0..2000)
            .map(|i| [hash(i, 1), hash(i, 2), hash(i, 3)])
            .collect();
        let tree = KdTree::new(points);
        for q in 0..50 {
            let p = [hash(q, 7), hash(q, 8), hash(q, 9)];
            let mut near = Vec::new();
            tree.nearest(p, 20, 0.3, &mut near);
            let mut found: Vec<f32> = near.iter().map(|(d, _)| *d).collect();
            found.sort_by(f32::total_cmp);
            let mut all: Vec<f32> = tree
                .items()
                .iter()
                .map(|x| distance2(p, *x))
                .filter(|d| *d < 0.09)
                .collect();
            all.sort_by(f32::total_cmp);
            all.truncate(20);
            assert_eq!(found, all, "query {q}");
        }
    }

    #[test]
    fn left_balanced_trees_fill_their_levels_in_order() {
        assert_eq!(
            (1..=7).map(left_size).collect::<Vec<_>>(),
            [0, 1, 1, 2, 3, 3, 3]
        );
        assert_eq!(left_size(10), 6);
    }
}
