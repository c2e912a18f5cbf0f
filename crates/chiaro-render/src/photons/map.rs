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

use crate::kdtree::{dot, KdTree, Located};

/// One photon where it landed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Photon {
    pub p: [f32; 3],
    /// The unit direction it travelled in.
    pub dir: [f32; 3],
    pub power: [f32; 3],
}

/// The photons of one map, in a kd-tree.
#[derive(Clone, Debug, Default)]
pub struct PhotonMap {
    tree: KdTree<Photon>,
}

impl Located for Photon {
    fn at(&self) -> [f32; 3] {
        self.p
    }
}

/// A photon map file: its first line, and a photon's floats.
const FILE: crate::floatfile::Kind = crate::floatfile::Kind {
    header: b"chiaro photon map 1\n",
    name: "photon map",
    records: "photons",
    floats: 9,
};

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
        PhotonMap {
            tree: KdTree::new(photons),
        }
    }

    pub fn len(&self) -> usize {
        self.photons().len()
    }

    pub fn is_empty(&self) -> bool {
        self.photons().is_empty()
    }

    pub fn photons(&self) -> &[Photon] {
        self.tree.items()
    }

    /// The sum of the photons' power.
    pub fn power(&self) -> [f32; 3] {
        let mut sum = [0.0f64; 3];
        for p in self.photons() {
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
        self.tree.nearest(p, gather.count, gather.radius, &mut near);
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
            let photon = &self.photons()[*i];
            if dot(photon.dir, n) < 0.0 {
                for (s, c) in sum.iter_mut().zip(photon.power) {
                    *s += c;
                }
            }
        }
        sum.map(|s| s / (std::f32::consts::PI * r2))
    }

    /// The map moved by `m` (a point's and a direction's transformation).
    pub fn moved(&self, m: &Matrix4) -> PhotonMap {
        let photons = self.photons().iter().map(|p| moved(p, m)).collect();
        PhotonMap::new(photons)
    }

    /// Writes the map to `path`, each photon moved by `to_world`.
    pub fn write(&self, path: &Path, to_world: &Matrix4) -> std::io::Result<()> {
        let floats = self.photons().iter().flat_map(|p| {
            let p = moved(p, to_world);
            p.p.into_iter().chain(p.dir).chain(p.power)
        });
        FILE.write(path, self.len(), floats)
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
            self.len()
        );
        for p in self.photons() {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::tests::hash;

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
}
