//! A photon map: the photons stored on diffuse surfaces, in a balanced kd-tree (Jensen's),
//! and the irradiance they say at a point: the power of the nearest photons arriving on
//! its side of the surface over the disc that holds them.
//!
//! The file is Chiaro's own, in world space so a later pass may move the camera: the line
//! `chiaro photon map 1`, the number of photons (a 64-bit little-endian integer), then each
//! photon as 9 little-endian 32-bit floats: where it landed, the direction it travelled
//! (a unit vector) and its power (red, green, blue). `chiaro ptviewer` shows one.

use std::path::Path;

use chiaro_math::{Matrix4, Point3, Vector3};

/// One photon where it landed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Photon {
    pub p: [f32; 3],
    /// The unit direction it travelled in.
    pub dir: [f32; 3],
    pub power: [f32; 3],
}

/// The photons of one map, in a balanced kd-tree: photon `i`'s children are `2i + 1` and
/// `2i + 2`, each node split along its `axes` entry.
#[derive(Clone, Debug, Default)]
pub struct PhotonMap {
    photons: Vec<Photon>,
    axes: Vec<u8>,
}

/// A photon map file: its first line, and a photon's floats.
const FILE: crate::floatfile::Kind = crate::floatfile::Kind {
    header: b"chiaro photon map 1\n",
    name: "photon map",
    records: "photons",
    floats: 9,
};

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn distance2(a: [f32; 3], b: [f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d)
}

/// What a look-up gathers: how many photons at most, and how far at most.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gather {
    pub count: usize,
    pub radius: f32,
}

impl PhotonMap {
    /// The map of `photons`, its tree built.
    pub fn new(mut photons: Vec<Photon>) -> PhotonMap {
        photons.retain(|p| p.p.iter().chain(&p.power).all(|x| x.is_finite()));
        let n = photons.len();
        let mut tree = vec![None; n];
        let mut axes = vec![0u8; n];
        balance(&mut photons, 0, &mut tree, &mut axes);
        PhotonMap {
            photons: tree.into_iter().flatten().collect(),
            axes,
        }
    }

    pub fn len(&self) -> usize {
        self.photons.len()
    }

    pub fn is_empty(&self) -> bool {
        self.photons.is_empty()
    }

    pub fn photons(&self) -> &[Photon] {
        &self.photons
    }

    /// The sum of the photons' power.
    pub fn power(&self) -> [f32; 3] {
        let mut sum = [0.0f64; 3];
        for p in &self.photons {
            for (s, c) in sum.iter_mut().zip(p.power) {
                *s += f64::from(c);
            }
        }
        sum.map(|s| s as f32)
    }

    /// The irradiance at `p` on the side of the surface its unit normal `n` faces: the
    /// power of the nearest photons (at most `gather.count`, within `gather.radius`) that
    /// arrived from that side, over the disc reaching the farthest of them.
    pub fn irradiance(&self, p: [f32; 3], n: [f32; 3], gather: Gather) -> [f32; 3] {
        let mut near = Vec::with_capacity(gather.count.min(4096));
        self.nearest(p, gather, &mut near);
        let Some(r2) = near.iter().map(|(d, _)| *d).reduce(f32::max) else {
            return [0.0; 3];
        };
        // Fewer than asked: the disc is the whole reach, not the farthest photon's.
        let r2 = if near.len() < gather.count {
            gather.radius * gather.radius
        } else {
            r2
        };
        if !r2.is_finite() || r2 <= 0.0 {
            return [0.0; 3];
        }
        let mut sum = [0.0f32; 3];
        for (_, i) in &near {
            let photon = &self.photons[*i];
            if dot(photon.dir, n) < 0.0 {
                for (s, c) in sum.iter_mut().zip(photon.power) {
                    *s += c;
                }
            }
        }
        sum.map(|s| s / (std::f32::consts::PI * r2))
    }

    /// The nearest photons to `p` within the gather, as (squared distance, index), at most
    /// `gather.count`, kept as a max-heap by distance.
    fn nearest(&self, p: [f32; 3], gather: Gather, near: &mut Vec<(f32, usize)>) {
        if gather.count == 0 || self.photons.is_empty() {
            return;
        }
        let mut reach = gather.radius * gather.radius;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            if i >= self.photons.len() {
                continue;
            }
            let photon = &self.photons[i];
            let axis = self.axes[i] as usize;
            let along = p[axis] - photon.p[axis];
            let (near_side, far_side) = if along < 0.0 {
                (2 * i + 1, 2 * i + 2)
            } else {
                (2 * i + 2, 2 * i + 1)
            };
            let d2 = distance2(p, photon.p);
            if d2 < reach {
                push(near, (d2, i), gather.count);
                if near.len() == gather.count {
                    reach = near[0].0;
                }
            }
            if along * along < reach {
                stack.push(far_side);
            }
            stack.push(near_side);
        }
    }

    /// The map moved by `m` (a point's and a direction's transformation).
    pub fn moved(&self, m: &Matrix4) -> PhotonMap {
        let photons = self.photons.iter().map(|p| moved(p, m)).collect();
        PhotonMap::new(photons)
    }

    /// Writes the map to `path`, each photon moved by `to_world`.
    pub fn write(&self, path: &Path, to_world: &Matrix4) -> std::io::Result<()> {
        let floats = self.photons.iter().flat_map(|p| {
            let p = moved(p, to_world);
            p.p.into_iter().chain(p.dir).chain(p.power)
        });
        FILE.write(path, self.photons.len(), floats)
    }

    /// The map of the file at `path`, as it is stored (world space).
    pub fn read(path: &Path) -> Result<PhotonMap, String> {
        let photons = FILE
            .read(path)?
            .chunks_exact(FILE.floats)
            .map(|f| {
                let three = |at: usize| [f[at], f[at + 1], f[at + 2]];
                Photon {
                    p: three(0),
                    dir: three(3),
                    power: three(6),
                }
            })
            .collect();
        Ok(PhotonMap::new(photons))
    }

    /// The map as an ASCII PLY file: each photon a vertex with its direction as a normal
    /// and its power as float colours (`red`, `green`, `blue`), as point-cloud viewers
    /// read them.
    pub fn ply(&self) -> String {
        let mut text = format!(
            "ply\nformat ascii 1.0\ncomment Chiaro photon map, world space\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty float red\nproperty float green\nproperty float blue\nend_header\n",
            self.photons.len()
        );
        for p in &self.photons {
            let f: Vec<String> =
                p.p.iter()
                    .chain(&p.dir)
                    .chain(&p.power)
                    .map(|x| format!("{x}"))
                    .collect();
            text.push_str(&f.join(" "));
            text.push('\n');
        }
        text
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

fn moved(p: &Photon, m: &Matrix4) -> Photon {
    let q = m.transform_point(Point3::new(p.p[0], p.p[1], p.p[2]));
    let d = m
        .transform_vector(Vector3::new(p.dir[0], p.dir[1], p.dir[2]))
        .normalize();
    Photon {
        p: [q.x, q.y, q.z],
        dir: [d.x, d.y, d.z],
        power: p.power,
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

/// The corners of the box around `photons` (infinite and inside out for none).
pub fn extent(photons: &[Photon]) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in photons {
        for k in 0..3 {
            lo[k] = lo[k].min(p.p[k]);
            hi[k] = hi[k].max(p.p[k]);
        }
    }
    (lo, hi)
}

/// Puts `photons` in the subtree rooted at `node`: the median along the axis of their
/// widest extent at the root, those below it to the left, those above to the right.
fn balance(photons: &mut [Photon], node: usize, tree: &mut [Option<Photon>], axes: &mut [u8]) {
    if photons.is_empty() {
        return;
    }
    let (lo, hi) = extent(photons);
    let axis = (0..3)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap_or(0);
    let median = left_size(photons.len());
    photons.select_nth_unstable_by(median, |a, b| a.p[axis].total_cmp(&b.p[axis]));
    tree[node] = Some(photons[median]);
    axes[node] = axis as u8;
    let (left, rest) = photons.split_at_mut(median);
    balance(left, 2 * node + 1, tree, axes);
    balance(&mut rest[1..], 2 * node + 2, tree, axes);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hash(i: u32, salt: u32) -> f32 {
        let mut x = i.wrapping_mul(0x9e37_79b9) ^ salt.wrapping_mul(0x85eb_ca6b);
        x ^= x >> 15;
        x = x.wrapping_mul(0x2c1b_3c6d);
        x ^= x >> 12;
        (x >> 8) as f32 / (1u32 << 24) as f32
    }

    fn scattered(n: u32) -> Vec<Photon> {
        (0..n)
            .map(|i| Photon {
                p: [hash(i, 1), hash(i, 2), hash(i, 3)],
                dir: [0.0, -1.0, 0.0],
                power: [1.0, 0.5, 0.25],
            })
            .collect()
    }

    #[test]
    fn the_tree_finds_the_same_nearest_photons_as_a_search_of_them_all() {
        let map = PhotonMap::new(scattered(2000));
        for q in 0..50 {
            let p = [hash(q, 7), hash(q, 8), hash(q, 9)];
            let gather = Gather {
                count: 20,
                radius: 0.3,
            };
            let mut near = Vec::new();
            map.nearest(p, gather, &mut near);
            let mut found: Vec<f32> = near.iter().map(|(d, _)| *d).collect();
            found.sort_by(f32::total_cmp);
            let mut all: Vec<f32> = map
                .photons()
                .iter()
                .map(|ph| distance2(p, ph.p))
                .filter(|d| *d < 0.09)
                .collect();
            all.sort_by(f32::total_cmp);
            all.truncate(20);
            assert_eq!(found, all, "query {q}");
        }
    }

    #[test]
    fn photons_spread_evenly_over_a_plane_give_their_power_per_area() {
        // 40 000 photons of power 1/40 000 on the unit square: irradiance 1 in the middle.
        let n = 200;
        let photons: Vec<Photon> = (0..n * n)
            .map(|i| Photon {
                p: [
                    ((i % n) as f32 + 0.5) / n as f32,
                    0.0,
                    ((i / n) as f32 + 0.5) / n as f32,
                ],
                dir: [0.0, -1.0, 0.0],
                power: [1.0 / (n * n) as f32; 3],
            })
            .collect();
        let map = PhotonMap::new(photons);
        assert!((map.power()[0] - 1.0).abs() < 1e-4);
        let gather = Gather {
            count: 200,
            radius: 1.0,
        };
        let up = map.irradiance([0.5, 0.0, 0.5], [0.0, 1.0, 0.0], gather);
        assert!((up[0] - 1.0).abs() < 0.05, "{up:?}");
        let down = map.irradiance([0.5, 0.0, 0.5], [0.0, -1.0, 0.0], gather);
        assert_eq!(down, [0.0; 3], "photons from the other side do not count");
    }

    #[test]
    fn a_map_written_reads_back_in_world_space() {
        let map = PhotonMap::new(scattered(100));
        let dir = std::env::temp_dir().join(format!("chiaro-photons-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("map.cpm");
        let shift = Matrix4::translate(1.0, 2.0, 3.0);
        map.write(&path, &shift).unwrap();
        let back = PhotonMap::read(&path).unwrap();
        assert_eq!(back.len(), 100);
        let sum = |m: &PhotonMap| m.photons().iter().map(|p| p.p[1]).sum::<f32>();
        assert!((sum(&back) - sum(&map) - 200.0).abs() < 1e-2);
        std::fs::write(&path, b"not a map").unwrap();
        assert!(PhotonMap::read(&path).unwrap_err().contains("not a Chiaro"));
        std::fs::remove_dir_all(&dir).unwrap();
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
