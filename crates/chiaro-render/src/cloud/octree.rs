//! The hierarchy of disks that a gather walks: near the shading point it opens nodes down to
//! single disks, far away it takes a whole subtree as one splat, so the cost of a gather
//! grows with the logarithm of the cloud rather than with its size.

use chiaro_math::{Point3, Vector3};

use super::microbuffer::{Frame, Sides};

/// One baked surface point taken as a disk.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Element {
    pub p: Point3,
    /// Unit normal, the side it faces.
    pub n: Vector3,
    /// Disk area; radius `sqrt(area / π)`.
    pub area: f32,
    /// Light leaving the front side (radiance); 0 for occlusion only.
    pub radiosity: [f32; 3],
}

impl Element {
    /// The radius a near disk is intersected with: the half diagonal of the square of the
    /// same area, not the disk's own radius. Bakers tile surfaces with disks of the area of
    /// their micropolygons, and equal-area disks on a square grid leave a tenth of the
    /// surface uncovered at the grid's corners, holes that the texels' central rays would
    /// see through right next to a wall. The overlap this gives instead is harmless: a texel
    /// keeps only its nearest hit.
    pub(super) fn reach(&self) -> f32 {
        (self.area * 0.5).sqrt()
    }
}

/// More elements than this and a node is split.
const LEAF_SIZE: usize = 8;

/// Deeper than this a node stays a leaf whatever it holds, so that many coincident points
/// (a degenerate bake) cannot recurse without end.
pub(super) const MAX_DEPTH: u32 = 20;

/// What a subtree looks like from far away.
///
/// The projected area towards a direction is kept as six numbers, the area projected onto
/// each of ±x, ±y, ±z of the node's own frame (z along its area-weighted mean normal), back
/// faces clipped: `A(+x) = Σ Aᵢ max(0, nᵢ.x)`. Towards a unit `w` the front-facing projected
/// area is then estimated as `Σ_k |w_k| A(sign(w_k) axis_k)`, which is exact wherever each
/// `w_k nᵢ_k` has the same sign, never negative and never below the true value (it is
/// `Σᵢ Aᵢ Σ_k max(0, w_k nᵢ_k)`, at least `Σᵢ Aᵢ max(0, w·nᵢ)`). In the world's axes a flat cluster turned
/// between them (a wall at 37°) was seen as much from its back as its front, obliquely:
/// its front and back estimates summed to its whole area where it showed a quarter, and
/// the light of a sphere's inside came out a tenth short. In the node's own frame a flat
/// cluster is exact from everywhere and a curved one nearly so; a closed one (a ball,
/// whose mean normal is nothing) keeps the bound the axes give. Low-order spherical
/// harmonics (Christensen's choice) are smoother for round clusters but need nine
/// coefficients per quantity and ring behind flat clusters: an open floor would occlude
/// itself.
///
/// The light leaving the cluster is kept the same way, as projected power per axis
/// (`Σ Aᵢ max(0, nᵢ.x) Bᵢ`), rather than as one area-weighted mean: a cluster seen from
/// behind then gives the dark it should, not the mean of faces turned away.
#[derive(Clone, Copy, Debug)]
pub(super) struct Node {
    /// Bounds of the disks (centres widened by their reach), for telling whether the
    /// shading point is inside the cluster, where no far-field estimate holds.
    pub lo: Point3,
    pub hi: Point3,
    /// Where every disk of the node lies in one plane and faces one way: the plane (its
    /// unit normal and offset along it) and the height over it within which a point meets
    /// them all edge-on (a floor around a point on it): the node is then passed over
    /// whole rather than opened down to each of its disks.
    pub plane: Option<(Vector3, f32, f32)>,
    /// Area-weighted centroid.
    pub centroid: Point3,
    /// The centroid of each of the six projections (weighted by projected area): where
    /// the splat of the whole node is centred is their mean as the viewer sees them
    /// (`centre_towards`). A node holding a floor and the foot of a wall, seen from the
    /// floor, shows only the wall: centred on all its area, on the floor's mostly, its
    /// splat fell on the horizon, half of it below, and the wall's occlusion came out half
    /// what it is.
    centres: [Point3; 6],
    /// The frame the projections are kept in: z along the mean normal.
    frame: Frame,
    /// Projected area onto +x, −x, +y, −y, +z, −z of `frame`.
    pub projected: [f32; 6],
    /// Projected power (area × radiosity) onto the same six directions.
    pub power: [[f32; 3]; 6],
    /// First child in `Octree::nodes`, or for a leaf first element in `Octree::elements`.
    pub first: u32,
    /// Elements in the subtree; a leaf's are `first..first + count`.
    pub count: u32,
    /// Children, all consecutive from `first`; 0 for a leaf.
    pub children: u8,
}

impl Node {
    fn summarise(elements: &[Element], first: usize) -> Node {
        let inf = f32::INFINITY;
        let mut lo = Point3::new(inf, inf, inf);
        let mut hi = Point3::new(-inf, -inf, -inf);
        let mut area = 0.0f32;
        let mut weighted = [0.0f32; 3];
        let mut plain = [0.0f32; 3];
        let mut projected = [0.0f32; 6];
        let mut power = [[0.0f32; 3]; 6];
        let mut centres = [Vector3::default(); 6];
        let mean = elements
            .iter()
            .fold(Vector3::default(), |m, e| m + e.n * e.area);
        let frame = Frame::new(
            if mean.length() > 1e-6 * elements.iter().map(|e| e.area).sum::<f32>() {
                mean.normalize()
            } else {
                Vector3::new(0.0, 0.0, 1.0)
            },
        );
        for e in elements {
            let r = e.reach();
            lo = Point3::new(
                lo.x.min(e.p.x - r),
                lo.y.min(e.p.y - r),
                lo.z.min(e.p.z - r),
            );
            hi = Point3::new(
                hi.x.max(e.p.x + r),
                hi.y.max(e.p.y + r),
                hi.z.max(e.p.z + r),
            );
            area += e.area;
            let p = [e.p.x, e.p.y, e.p.z];
            let n = frame.local(e.n);
            for k in 0..3 {
                weighted[k] += e.area * p[k];
                plain[k] += p[k];
                let (face, along) = if n[k] >= 0.0 {
                    (2 * k, n[k])
                } else {
                    (2 * k + 1, -n[k])
                };
                let a = e.area * along;
                projected[face] += a;
                centres[face] = centres[face] + (e.p - Point3::default()) * a;
                for (c, b) in power[face].iter_mut().zip(e.radiosity) {
                    *c += a * b;
                }
            }
        }
        let centroid = if area > 0.0 {
            Point3::new(weighted[0] / area, weighted[1] / area, weighted[2] / area)
        } else {
            let count = elements.len().max(1) as f32;
            Point3::new(plain[0] / count, plain[1] / count, plain[2] / count)
        };
        let plane = flat_plane(elements, mean, centroid);
        let centres = std::array::from_fn(|face| {
            if projected[face] > 0.0 {
                Point3::default() + centres[face] * (1.0 / projected[face])
            } else {
                centroid
            }
        });
        Node {
            lo,
            hi,
            plane,
            centroid,
            centres,
            frame,
            projected,
            power,
            first: first as u32,
            count: elements.len() as u32,
            children: 0,
        }
    }

    /// The estimated projected area of the front faces (towards `w`, the unit direction
    /// from the node to the viewer) and of the back faces.
    pub fn projected_towards(&self, w: Vector3) -> (f32, f32) {
        let mut front = 0.0;
        let mut back = 0.0;
        for (k, c) in self.frame.local(w).into_iter().enumerate() {
            let (towards, away) = if c >= 0.0 {
                (2 * k, 2 * k + 1)
            } else {
                (2 * k + 1, 2 * k)
            };
            front += c.abs() * self.projected[towards];
            back += c.abs() * self.projected[away];
        }
        (front, back)
    }

    /// Where the faces `sides` lets occlude, seen from `w` (the unit direction from the
    /// node to the viewer), are on the whole: their projections' centroids weighed as
    /// `projected_towards` weighs their areas.
    pub fn centre_towards(&self, w: Vector3, sides: Sides) -> Point3 {
        let mut sum = Vector3::default();
        let mut weight = 0.0;
        for (k, c) in self.frame.local(w).into_iter().enumerate() {
            let (towards, away) = if c >= 0.0 {
                (2 * k, 2 * k + 1)
            } else {
                (2 * k + 1, 2 * k)
            };
            let faces = [(towards, Sides::Front), (away, Sides::Back)];
            for (face, side) in faces {
                if sides == side || sides == Sides::Both {
                    let a = c.abs() * self.projected[face];
                    sum = sum + (self.centres[face] - Point3::default()) * a;
                    weight += a;
                }
            }
        }
        if weight > 0.0 {
            Point3::default() + sum * (1.0 / weight)
        } else {
            self.centroid
        }
    }

    /// The estimated power leaving the front faces towards `w`.
    pub fn power_towards(&self, w: Vector3) -> [f32; 3] {
        let mut out = [0.0; 3];
        for (k, c) in self.frame.local(w).into_iter().enumerate() {
            let towards = if c >= 0.0 { 2 * k } else { 2 * k + 1 };
            for (o, p) in out.iter_mut().zip(self.power[towards]) {
                *o += c.abs() * p;
            }
        }
        out
    }

    pub fn contains(&self, p: Point3) -> bool {
        p.x >= self.lo.x
            && p.x <= self.hi.x
            && p.y >= self.lo.y
            && p.y <= self.hi.y
            && p.z >= self.lo.z
            && p.z <= self.hi.z
    }

    /// Distance from `p` to the nearest point of the bounds, 0 inside.
    pub fn distance_to(&self, p: Point3) -> f32 {
        let dx = (self.lo.x - p.x).max(p.x - self.hi.x).max(0.0);
        let dy = (self.lo.y - p.y).max(p.y - self.hi.y).max(0.0);
        let dz = (self.lo.z - p.z).max(p.z - self.hi.z).max(0.0);
        (dx * dx + dy * dy + dz * dz).sqrt()
    }
}

/// The plane of `elements` where they are flat (`Node::plane`): all normals along their
/// mean `mean` (area-weighted, not normalised), through `centroid`, and the height over it
/// within which a point meets every one of them edge-on, as `element` has it (a
/// thousandth of the least disk's reach, less the slab's own thickness).
fn flat_plane(
    elements: &[Element],
    mean: Vector3,
    centroid: Point3,
) -> Option<(Vector3, f32, f32)> {
    let n = mean.normalize();
    if n.length() == 0.0 || elements.iter().any(|e| e.n.dot(n) < FLAT) {
        return None;
    }
    let offset = n.dot(centroid - Point3::default());
    let thickness = elements
        .iter()
        .map(|e| (n.dot(e.p - Point3::default()) - offset).abs())
        .fold(0.0, f32::max);
    let least = elements
        .iter()
        .map(Element::reach)
        .fold(f32::INFINITY, f32::min);
    let within = 1e-3 * least - thickness;
    (within > 0.0).then_some((n, offset, within))
}

/// The least cosine between a flat node's normals and their mean.
const FLAT: f32 = 1.0 - 1e-6;

/// Baked disks in an octree: nodes in one `Vec` with each node's children consecutive,
/// elements reordered so that every node's lie in one run, so a gather touches memory in
/// order and holds no pointers.
pub(crate) struct Octree {
    pub(super) nodes: Vec<Node>,
    pub(super) elements: Vec<Element>,
}

impl Octree {
    pub fn build(mut elements: Vec<Element>) -> Octree {
        let mut nodes = Vec::with_capacity(elements.len() / 4 + 1);
        if !elements.is_empty() {
            nodes.push(Node::summarise(&elements, 0));
            split(&mut nodes, 0, &mut elements, 0, 0);
        }
        Octree { nodes, elements }
    }
}

/// Splits node `index` (already summarised, holding `elements`, which start at `first` in
/// the final order) at the middle of the bounds of its centres.
fn split(nodes: &mut Vec<Node>, index: usize, elements: &mut [Element], first: usize, depth: u32) {
    if elements.len() <= LEAF_SIZE || depth >= MAX_DEPTH {
        return;
    }
    let inf = f32::INFINITY;
    let (mut lo, mut hi) = ([inf; 3], [-inf; 3]);
    for e in elements.iter() {
        for (k, c) in [e.p.x, e.p.y, e.p.z].into_iter().enumerate() {
            lo[k] = lo[k].min(c);
            hi[k] = hi[k].max(c);
        }
    }
    let mid = [
        0.5 * (lo[0] + hi[0]),
        0.5 * (lo[1] + hi[1]),
        0.5 * (lo[2] + hi[2]),
    ];
    let octant = |e: &Element| {
        usize::from(e.p.x > mid[0])
            | usize::from(e.p.y > mid[1]) << 1
            | usize::from(e.p.z > mid[2]) << 2
    };
    elements.sort_unstable_by_key(octant);
    let mut counts = [0usize; 8];
    for e in elements.iter() {
        counts[octant(e)] += 1;
    }
    let occupied = counts.iter().filter(|&&c| c > 0).count();
    if occupied < 2 {
        return;
    }
    let child = nodes.len();
    nodes[index].first = child as u32;
    nodes[index].children = occupied as u8;
    let mut start = 0;
    let mut runs = [(0usize, 0usize); 8];
    for (slot, c) in counts.into_iter().filter(|&c| c > 0).enumerate() {
        nodes.push(Node::summarise(&elements[start..start + c], first + start));
        runs[slot] = (start, c);
        start += c;
    }
    for (i, &(start, c)) in runs[..occupied].iter().enumerate() {
        split(
            nodes,
            child + i,
            &mut elements[start..start + c],
            first + start,
            depth + 1,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element(x: f32, y: f32, z: f32) -> Element {
        Element {
            p: Point3::new(x, y, z),
            n: Vector3::new(0.0, 0.0, 1.0),
            area: 1.0,
            radiosity: [1.0, 2.0, 3.0],
        }
    }

    #[test]
    fn every_element_is_in_exactly_one_leaf_and_nodes_sum_their_children() {
        let mut elements = Vec::new();
        for i in 0..37 {
            for j in 0..23 {
                elements.push(element(
                    i as f32 * 0.3,
                    j as f32 * 0.7,
                    ((i * j) % 5) as f32,
                ));
            }
        }
        let octree = Octree::build(elements);
        assert_eq!(octree.elements.len(), 37 * 23);
        let mut seen = vec![0u32; octree.elements.len()];
        for node in &octree.nodes {
            if node.children == 0 {
                assert!(node.count as usize <= LEAF_SIZE);
                for s in &mut seen[node.first as usize..(node.first + node.count) as usize] {
                    *s += 1;
                }
            } else {
                let children = &octree.nodes
                    [node.first as usize..node.first as usize + node.children as usize];
                let sum: f32 = children.iter().map(|c| c.projected[4]).sum();
                assert!((sum - node.projected[4]).abs() < 1e-3 * node.projected[4]);
                assert_eq!(children.iter().map(|c| c.count).sum::<u32>(), node.count);
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
        let root = &octree.nodes[0];
        assert_eq!(root.projected[4], (37 * 23) as f32);
        assert_eq!(root.projected[5], 0.0);
        let up = root.projected_towards(Vector3::new(0.0, 0.0, 1.0));
        assert_eq!(up, ((37 * 23) as f32, 0.0));
        assert_eq!(
            root.power_towards(Vector3::new(0.0, 0.0, 1.0))[2],
            (3 * 37 * 23) as f32
        );
    }

    #[test]
    fn coincident_points_stop_splitting() {
        let octree = Octree::build(vec![element(1.0, 1.0, 1.0); 1000]);
        assert_eq!(octree.nodes.len(), 1);
        assert_eq!(octree.nodes[0].count, 1000);
        assert!(Octree::build(Vec::new()).elements.is_empty());
    }
}
