//! Building the hierarchy over primitives known only by their boxes. First a binary tree by
//! the binned surface area heuristic (Wald 2007, "On fast construction of SAH-based bounding
//! volume hierarchies": the centroids binned along each axis, the cheapest of the bin
//! boundaries taken), over primitive references kept in one array and partitioned in place,
//! so every pass reads memory in order. Then the tree is collapsed into eight-wide nodes,
//! each taking the largest-area descendants of a binary node until it has eight children,
//! as Embree's BVH8 is built from a binary build.

use crate::bounds::{greater, lesser, Bounds};
use crate::node::{Child, Node, WIDTH};

/// Bins per axis, at most: a node of `n` references bins them into `4 + n / 20` of these
/// (`bins_for`), as Embree does.
const BINS: usize = 16;
/// The fewest references whose two halves are built in parallel: below, a task costs more
/// than it saves.
const PARALLEL: usize = 4096;
/// The cost of visiting a node against that of testing one primitive, for the heuristic.
const TRAVERSAL_COST: f32 = 1.0;

/// A primitive's box and its index, what the build sorts: the box's corners in four
/// lanes each, the index in the fourth lane of `lo` (Embree's `PrimRef`), so growing a
/// bin by a reference is one vector minimum and one maximum, and a reference is 32 bytes.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct PrimRef {
    lo: [f32; 4],
    hi: [f32; 4],
}

impl PrimRef {
    /// A bin before anything is put in it.
    const EMPTY: PrimRef = PrimRef {
        lo: [f32::INFINITY; 4],
        hi: [f32::NEG_INFINITY; 4],
    };

    fn new(b: &Bounds, id: u32) -> PrimRef {
        let [x, y, z] = b.min;
        let [a, c, d] = b.max;
        PrimRef {
            lo: [x, y, z, f32::from_bits(id)],
            hi: [a, c, d, 0.0],
        }
    }

    fn id(&self) -> u32 {
        self.lo[3].to_bits()
    }

    fn bounds(&self) -> Bounds {
        Bounds {
            min: [self.lo[0], self.lo[1], self.lo[2]],
            max: [self.hi[0], self.hi[1], self.hi[2]],
        }
    }

    /// The bin `self` grown to hold `r` (the fourth lanes mean nothing in a bin).
    #[inline]
    fn holding(self, r: &PrimRef) -> PrimRef {
        PrimRef {
            lo: lesser(r.lo, self.lo),
            hi: greater(r.hi, self.hi),
        }
    }

    /// Twice the centroid along `k` (the factor is folded into the bin scale).
    #[inline]
    fn center2(&self, k: usize) -> f32 {
        self.lo[k] + self.hi[k]
    }

    #[inline]
    fn centers2(&self) -> [f32; 3] {
        std::array::from_fn(|k| self.center2(k))
    }
}

/// The boxes around `refs`' boxes and around their doubled centroids.
fn boxes_of(refs: &[PrimRef]) -> (Bounds, Bounds) {
    refs.iter()
        .fold((Bounds::EMPTY, Bounds::EMPTY), |(b, c), r| {
            (b.union(r.bounds()), c.with_point(r.centers2()))
        })
}

/// The two sides of a split: the boxes around each side's boxes and around each side's
/// doubled centroids, found while binning and partitioning, so a child takes no pass over
/// its references before its own binning.
struct Sides {
    left: (Bounds, Bounds),
    right: (Bounds, Bounds),
}

/// The cheapest split: its axis, where it cuts, its cost in units of one leaf test, and the
/// boxes around each side's boxes.
struct Best {
    axis: usize,
    at: Cut,
    cost: f32,
    left: Bounds,
    right: Bounds,
}

/// A node of the binary tree.
enum Binary {
    Leaf {
        bounds: Bounds,
        start: u32,
        count: u32,
    },
    Inner {
        bounds: Bounds,
        children: [u32; 2],
    },
}

impl Binary {
    /// The node as it is once its list is appended to another at `base`.
    fn moved(self, base: u32) -> Binary {
        match self {
            Binary::Inner { bounds, children } => Binary::Inner {
                bounds,
                children: children.map(|c| c + base),
            },
            leaf => leaf,
        }
    }

    fn bounds(&self) -> Bounds {
        match self {
            Binary::Leaf { bounds, .. } | Binary::Inner { bounds, .. } => *bounds,
        }
    }
}

/// The tree: eight-wide nodes (the root first) and the primitives in leaf order.
pub(crate) struct Tree {
    pub nodes: Vec<Node>,
    pub order: Vec<u32>,
    pub bounds: Bounds,
}

/// Builds the tree over primitives with these boxes, tested `packet` at a time in a leaf
/// (a leaf costs one test per packet begun; a packet's size is taken to the next power of
/// two); an empty box (a degenerate primitive) is left out.
pub(crate) fn build(boxes: &[Bounds], packet: usize) -> Tree {
    let packet = Packets(packet.max(1).next_power_of_two().trailing_zeros());
    let mut refs: Vec<PrimRef> = boxes
        .iter()
        .enumerate()
        .filter(|(_, b)| !b.is_empty())
        .map(|(i, b)| PrimRef::new(b, i as u32))
        .collect();
    let mut binary = Vec::with_capacity(2 * refs.len() / packet.most() + 1);
    let (bounds, centers) = boxes_of(&refs);
    if !refs.is_empty() {
        split(&mut refs, 0, (bounds, centers), packet, &mut binary);
    }
    let order = refs.iter().map(PrimRef::id).collect();
    let mut nodes = Vec::with_capacity(binary.len() / 2 + 1);
    if let Some(root) = binary.len().checked_sub(1) {
        collapse(&binary, root as u32, &mut nodes);
    } else {
        nodes.push(Node::EMPTY);
    }
    Tree {
        nodes,
        order,
        bounds,
    }
}

/// The binary subtree over `refs`, the references from `start` on, whose boxes make
/// `bounds` and doubled centroids `centers`; returns its index in `out` (children come
/// before their parent). With more than one thread, halves of `PARALLEL` references or
/// more are built side by side, the right one into a list of its own appended after the
/// left's: the list's order differs, the tree `collapse` makes from the root does not.
fn split(
    refs: &mut [PrimRef],
    start: usize,
    (bounds, centers): (Bounds, Bounds),
    packet: Packets,
    out: &mut Vec<Binary>,
) -> u32 {
    let count = refs.len();
    let tests = |n: usize| packet.tests(n as u32);
    let leaf = |out: &mut Vec<Binary>| {
        out.push(Binary::Leaf {
            bounds,
            start: start as u32,
            count: count as u32,
        });
        (out.len() - 1) as u32
    };
    // A split costs at least a node's visit: where a leaf would take no more tests than
    // that, none is cheaper and the search is left out (it was a fifth of the build's
    // instructions, in the tree's last levels).
    let most = packet.most();
    if count <= 1 || (count <= most && tests(count) <= TRAVERSAL_COST) {
        return leaf(out);
    }
    // Halves the list as it is: every centroid in one place.
    let halve = |refs: &[PrimRef]| {
        let mid = count / 2;
        let sides = Sides {
            left: boxes_of(&refs[..mid]),
            right: boxes_of(&refs[mid..]),
        };
        (mid, sides)
    };
    let (mid, sides) = match best_split(refs, bounds, centers, packet) {
        Some(best) if count > most || best.cost < tests(count) => {
            let (n, left, right) = partition(refs, best.axis, best.at);
            if n == 0 || n == count {
                halve(refs)
            } else {
                let sides = Sides {
                    left: (best.left, left),
                    right: (best.right, right),
                };
                (n, sides)
            }
        }
        None if count > most => halve(refs),
        _ => return leaf(out),
    };
    let (on_left, on_right) = refs.split_at_mut(mid);
    let (left, right) = if count >= PARALLEL && rayon::current_num_threads() > 1 {
        let mut theirs = Vec::new();
        let (left, right) = rayon::join(
            || split(on_left, start, sides.left, packet, out),
            || split(on_right, start + mid, sides.right, packet, &mut theirs),
        );
        let base = out.len() as u32;
        out.extend(theirs.into_iter().map(|b| b.moved(base)));
        (left, right + base)
    } else {
        let left = split(on_left, start, sides.left, packet, out);
        (left, split(on_right, start + mid, sides.right, packet, out))
    };
    out.push(Binary::Inner {
        bounds,
        children: [left, right],
    });
    (out.len() - 1) as u32
}

/// Primitives tested together in a leaf, as a power of two (`1 << self.0`).
#[derive(Clone, Copy)]
struct Packets(u32);

impl Packets {
    /// The most primitives a leaf holds: one packet. Leaves of two packets of triangles had
    /// the heuristic keep pairs a ray tested both of where it needed one (the height
    /// field's incoherent rays 12% slower, its coherent ones 7%); leaves of four blocks of
    /// a grid, each tested on its own, made its coherent rays a third slower than its
    /// triangles'.
    fn most(self) -> usize {
        1 << self.0
    }

    /// The tests of a leaf of `n` primitives, for the heuristic: a shift, where a division
    /// by a packet size only known when running took a tenth of finding the splits.
    #[inline]
    fn tests(self, n: u32) -> f32 {
        ((n + (1 << self.0) - 1) >> self.0) as f32
    }
}

/// How many bins a node of `n` references sorts them into along each axis. Most nodes are
/// near the leaves, where sixteen bins cost three sweeps of sixteen a node whatever its
/// size (two fifths of the build) for splits no better than four bins find there.
fn bins_for(n: usize) -> usize {
    (4 + n / 20).min(BINS)
}

/// The scale taking twice a centroid's offset from the centroids' box into `bins` bins.
fn bin_scale(lo: f32, hi: f32, bins: usize) -> f32 {
    let extent = hi - lo;
    if extent > 0.0 {
        bins as f32 * (1.0 - 1e-5) / extent
    } else {
        0.0
    }
}

/// Where one axis is cut: the least doubled centroid, the bin scale, the last bin and the
/// last bin on the left.
#[derive(Clone, Copy)]
struct Cut {
    lo: f32,
    scale: f32,
    top: usize,
    last: usize,
}

#[inline]
fn bin_of(c2: f32, lo: f32, scale: f32, top: usize) -> usize {
    // Through `i32`, whose conversion is one instruction and two fixes where `usize`'s is
    // six; a NaN centroid bins at 0.
    (((c2 - lo) * scale) as i32).clamp(0, top as i32) as usize
}

/// The cheapest split of `refs` (whose doubled centroids lie in `centers`, whose boxes make
/// `bounds`); `None` when the centroids all coincide.
fn best_split(refs: &[PrimRef], bounds: Bounds, centers: Bounds, packet: Packets) -> Option<Best> {
    let (lo, hi) = (centers.min, centers.max);
    let n = bins_for(refs.len());
    let top = n - 1;
    let scale: [f32; 3] = std::array::from_fn(|k| bin_scale(lo[k], hi[k], n));
    if scale.iter().all(|s| *s == 0.0) {
        return None;
    }
    let mut counts = [[0u32; BINS]; 3];
    let mut bins = [[PrimRef::EMPTY; BINS]; 3];
    for r in refs {
        for k in 0..3 {
            let b = bin_of(r.center2(k), lo[k], scale[k], top);
            counts[k][b] += 1;
            bins[k][b] = bins[k][b].holding(r);
        }
    }
    let parent = bounds.half_area().max(f32::MIN_POSITIVE);
    let mut best: Option<Best> = None;
    // The sweeps take the `n` bins in use, as references: converting all sixteen of each
    // axis to boxes first was a fifth of finding the splits of `rays_hd`'s 23,000 blocks,
    // most of whose nodes hold a few.
    for k in (0..3).filter(|k| scale[*k] > 0.0) {
        let (bins, counts) = (&bins[k][..n], &counts[k][..n]);
        // Boxes and counts of the right side, from the right.
        let mut right_box = [PrimRef::EMPTY; BINS];
        let mut right_count = [0u32; BINS];
        let (mut b, mut c) = (PrimRef::EMPTY, 0);
        for i in (1..n).rev() {
            b = b.holding(&bins[i]);
            c += counts[i];
            right_box[i] = b;
            right_count[i] = c;
        }
        let (mut b, mut c) = (PrimRef::EMPTY, 0);
        for i in 0..top {
            b = b.holding(&bins[i]);
            c += counts[i];
            let (n_left, n_right) = (c, right_count[i + 1]);
            if n_left == 0 || n_right == 0 {
                continue;
            }
            // The children's area-weighted tests: what the split costs beyond the visit,
            // times the parent's area, which is divided once for the best (a division for
            // each bin boundary was some 7% of the build's time).
            let (left, right) = (b.bounds(), right_box[i + 1].bounds());
            let cost =
                left.half_area() * packet.tests(n_left) + right.half_area() * packet.tests(n_right);
            if best.as_ref().is_none_or(|best| cost < best.cost) {
                best = Some(Best {
                    axis: k,
                    at: Cut {
                        lo: lo[k],
                        scale: scale[k],
                        top,
                        last: i,
                    },
                    cost,
                    left,
                    right,
                });
            }
        }
    }
    best.map(|b| Best {
        cost: TRAVERSAL_COST + b.cost / parent,
        ..b
    })
}

/// Puts the references whose centroid bins at or left of the cut first; returns how many,
/// and the boxes around each side's doubled centroids.
fn partition(refs: &mut [PrimRef], axis: usize, cut: Cut) -> (usize, Bounds, Bounds) {
    let left = |r: &PrimRef| bin_of(r.center2(axis), cut.lo, cut.scale, cut.top) <= cut.last;
    let (mut on_left, mut on_right) = (Bounds::EMPTY, Bounds::EMPTY);
    let (mut i, mut j) = (0, refs.len());
    while i < j {
        let c = refs[i].centers2();
        if left(&refs[i]) {
            on_left = on_left.with_point(c);
            i += 1;
        } else {
            on_right = on_right.with_point(c);
            j -= 1;
            refs.swap(i, j);
        }
    }
    (i, on_left, on_right)
}

/// Writes the eight-wide node for binary node `at` (and its subtree) into `out`; returns
/// its index.
fn collapse(binary: &[Binary], at: u32, out: &mut Vec<Node>) -> u32 {
    let index = out.len();
    out.push(Node::EMPTY);
    let mut kids: Vec<u32> = match &binary[at as usize] {
        Binary::Inner { children, .. } => children.to_vec(),
        Binary::Leaf { .. } => vec![at],
    };
    // Opens the inner child of largest area until there are eight.
    while kids.len() < WIDTH {
        let widest = kids
            .iter()
            .enumerate()
            .filter(|(_, k)| matches!(binary[**k as usize], Binary::Inner { .. }))
            .max_by(|a, b| {
                let area = |k: &u32| binary[*k as usize].bounds().half_area();
                area(a.1).total_cmp(&area(b.1))
            })
            .map(|(i, _)| i);
        let Some(i) = widest else { break };
        let Binary::Inner { children, .. } = &binary[kids[i] as usize] else {
            break;
        };
        kids[i] = children[0];
        kids.push(children[1]);
    }
    let mut node = Node::EMPTY;
    for (slot, k) in kids.iter().enumerate() {
        let b = &binary[*k as usize];
        let child = match b {
            Binary::Leaf { start, count, .. } => Child::Leaf {
                start: *start,
                count: *count,
            },
            Binary::Inner { .. } => Child::Node(collapse(binary, *k, out)),
        };
        node.set(slot, b.bounds(), child);
    }
    out[index] = node;
    index as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_boxes(n: usize) -> Vec<Bounds> {
        (0..n)
            .map(|i| {
                let x = (i * 7919 % n) as f32;
                Bounds::of_points(&[[x, 0.0, 0.0], [x + 0.5, 1.0, 1.0]])
            })
            .collect()
    }

    /// Every primitive sits in exactly one leaf of at most `packet`, and each node's box
    /// holds its children's.
    fn check(tree: &Tree, boxes: &[Bounds], packet: usize) {
        let mut seen = vec![0; boxes.len()];
        let mut stack = vec![0u32];
        while let Some(n) = stack.pop() {
            let node = &tree.nodes[n as usize];
            for slot in 0..WIDTH {
                let Some((b, child)) = node.get(slot) else {
                    continue;
                };
                match child {
                    Child::Node(c) => {
                        for s in 0..WIDTH {
                            if let Some((cb, _)) = tree.nodes[c as usize].get(s) {
                                assert_eq!(cb.union(b), b);
                            }
                        }
                        stack.push(c);
                    }
                    Child::Leaf { start, count } => {
                        assert!(count as usize <= packet);
                        for &p in &tree.order[start as usize..(start + count) as usize] {
                            seen[p as usize] += 1;
                            assert_eq!(boxes[p as usize].union(b), b);
                        }
                    }
                }
            }
        }
        assert!(seen.iter().all(|s| *s == 1), "{seen:?}");
    }

    #[test]
    fn every_primitive_lands_in_one_leaf_inside_its_ancestors() {
        for n in [1, 2, 5, 9, 100, 1000, 3 * PARALLEL] {
            let boxes = unit_boxes(n);
            check(&build(&boxes, 1), &boxes, 1);
            check(&build(&boxes, 4), &boxes, 4);
        }
    }

    #[test]
    fn one_thread_and_two_build_the_same_tree() {
        let boxes = unit_boxes(5 * PARALLEL);
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let tree = pool.install(|| build(&boxes, 4));
            (format!("{:?}", tree.nodes), tree.order)
        };
        assert_eq!(on(1), on(2));
    }

    #[test]
    fn coincident_primitives_still_split_into_small_leaves() {
        let boxes = vec![Bounds::of_points(&[[0.0; 3], [1.0; 3]]); 100];
        let tree = build(&boxes, 1);
        check(&tree, &boxes, 1);
        assert!(tree.nodes.len() > 1);
    }

    #[test]
    fn empty_boxes_are_left_out() {
        let mut boxes = unit_boxes(10);
        boxes[3] = Bounds::EMPTY;
        let tree = build(&boxes, 1);
        assert_eq!(tree.order.len(), 9);
        assert!(!tree.order.contains(&3));
        assert!(build(&[], 1).order.is_empty());
    }
}
