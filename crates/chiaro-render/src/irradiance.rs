//! Ward and Heckbert's irradiance cache, for `occlusion()` and `indirectdiffuse()`: a
//! hemisphere's answer is worked out at some points (records) and read between them,
//! each record carrying how fast its answer changes as the point moves (translation
//! gradient) and as its normal turns (rotation gradient), so the answer between records is
//! a first-order extrapolation of each, weighed by how near it is.
//!
//! A record answers for points within `maxerror` of its validity radius (the harmonic
//! mean distance of what its rays met, kept between a few pixels and `"maxpixeldist"`
//! pixels where it is); its weight falls to nought at that edge, so the answer changes
//! smoothly where a record stops counting. Records are found through a hash of cubes: a
//! record is filed in the cubes its reach touches at the level whose cube is at least its
//! reach, so a point looks in one cube a level.
//!
//! A frame's caches are shared by the threads that shade it: which points become records
//! depends on the order buckets are shaded in, as in PRMan and Pixie (below the noise of
//! the records' own samples).
//!
//! A cache with a `"handle"` and a `"filemode"` of `"r"` starts from the records of that
//! file, and of `"w"` is written to it when the frame is done (`"rw"` both), so a later
//! frame, or another shot of the same world, reads what this one worked out. The file is
//! Chiaro's own: the line `chiaro irradiance cache 1`, the number of records (a 64-bit
//! little-endian integer), then each record as 34 little-endian 32-bit floats (position,
//! normal, radius, value, rotation and translation gradients by channel, the six extras),
//! in world space, so the camera may move between the frame that writes it and the one
//! that reads it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, RwLock};

use chiaro_math::{Matrix4, Point3, Vector3};

/// One worked-out answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Record {
    pub p: [f32; 3],
    /// The unit normal it was worked out around.
    pub n: [f32; 3],
    /// Its validity radius.
    pub radius: f32,
    pub value: [f32; 3],
    /// By channel, how the value changes as the normal turns about each axis.
    pub rotation: [[f32; 3]; 3],
    /// By channel, how the value changes as the point moves.
    pub translation: [[f32; 3]; 3],
    /// What the call gives besides through its output parameters (`occlusion()`'s sky
    /// seen and the mean open direction), read between records without gradients.
    pub extra: [f32; 6],
}

/// What the records say at a point: the value, and the extras.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Estimate {
    pub value: [f32; 3],
    pub extra: [f32; 6],
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

impl Record {
    /// Ward's error of reading this record at `p` with normal `n`: the distance over the
    /// radius and the normals' divergence; `None` where it is `maxerror` or more, or
    /// where the record lies in front of the point (in a crease it does not see).
    fn error(&self, p: [f32; 3], n: [f32; 3], maxerror: f32) -> Option<f32> {
        let d = sub(p, self.p);
        let far = dot(d, d);
        let reach = maxerror * self.radius;
        if far >= reach * reach {
            return None;
        }
        let along = dot(d, [n[0] + self.n[0], n[1] + self.n[1], n[2] + self.n[2]]) * 0.5;
        if along < -0.05 * self.radius {
            return None;
        }
        let turn = (1.0 - dot(n, self.n)).max(0.0).sqrt();
        let e = far.sqrt() / self.radius + turn;
        (e < maxerror).then_some(e)
    }

    /// The record's answer carried to `p` and `n` by its gradients.
    fn extrapolated(&self, p: [f32; 3], n: [f32; 3]) -> [f32; 3] {
        let d = sub(p, self.p);
        let turn = cross(self.n, n);
        std::array::from_fn(|c| {
            self.value[c] + dot(turn, self.rotation[c]) + dot(d, self.translation[c])
        })
    }
}

/// The answers read from the records near a point: their weighed sum and total weight.
#[derive(Clone, Copy, Default)]
pub(crate) struct Blend {
    sum: [f32; 3],
    extra: [f32; 6],
    weight: f32,
}

impl Blend {
    /// Adds what `record` says at `p`, `n`, where it is within `maxerror`.
    pub fn add(&mut self, record: &Record, p: [f32; 3], n: [f32; 3], maxerror: f32) {
        let Some(e) = record.error(p, n, maxerror) else {
            return;
        };
        // Falling from 1 at the record to nought at the edge of its reach, so answers
        // change smoothly where a record stops counting, and near records blend rather
        // than the nearest standing alone (Ward's 1 / error), which showed each record's
        // noise as a blotch.
        let w = 1.0 - e / maxerror;
        let v = record.extrapolated(p, n);
        for (sum, v) in self.sum.iter_mut().zip(v) {
            *sum += w * v;
        }
        for (sum, v) in self.extra.iter_mut().zip(record.extra) {
            *sum += w * v;
        }
        self.weight += w;
    }

    /// Adds what each of `records` says at `p`, `n`.
    pub fn add_all(&mut self, records: &[Record], p: [f32; 3], n: [f32; 3], maxerror: f32) {
        for record in records {
            self.add(record, p, n, maxerror);
        }
    }

    /// The records' mean, where some counted.
    pub fn mean(&self) -> Option<Estimate> {
        (self.weight > 0.0).then(|| Estimate {
            value: self.sum.map(|s| s / self.weight),
            extra: self.extra.map(|s| s / self.weight),
        })
    }

    /// Whether the records that counted weigh `MIN_WEIGHT` together: enough to answer.
    pub fn enough(&self) -> bool {
        self.weight >= MIN_WEIGHT
    }
}

/// How much the records reaching a point must weigh together for it to read them: about
/// two, each near it, so each point's answer is a mean of several records' and their noise
/// (a record is worked out from as many rays as a point would be) is averaged away rather
/// than shown a record's reach at a time.
const MIN_WEIGHT: f32 = 2.0;

/// A cube of the hash: its level (its side is `2^level`) and place.
type Cube = (i8, [i32; 3]);

/// A hasher for cubes (a multiply-and-rotate of their words): the cache is looked in at
/// every shaded point, where the standard hasher was a tenth of the frame.
#[derive(Default)]
struct CubeHasher(u64);

impl std::hash::Hasher for CubeHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }

    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x517c_c1b7_2722_0a95);
    }

    fn write_i32(&mut self, word: i32) {
        self.write_u64(word as u32 as u64);
    }

    fn write_i8(&mut self, word: i8) {
        self.write_u64(word as u8 as u64);
    }
}

type Cubes = HashMap<Cube, Vec<u32>, std::hash::BuildHasherDefault<CubeHasher>>;

/// The records of one kind of question (one function, its settings and cache handle).
#[derive(Default)]
pub(crate) struct Cache {
    records: Vec<Record>,
    cubes: Cubes,
    /// How far each record's answers reach.
    reaches: Vec<f32>,
    /// The levels some record is filed at, ascending, and the records of each.
    levels: Vec<i8>,
    by_level: Vec<Vec<u32>>,
}

/// The cube of `level` a point lies in.
fn cube_of(p: [f32; 3], level: i8) -> [i32; 3] {
    let side = (level as f32).exp2();
    p.map(|x| (x / side).floor().clamp(i32::MIN as f32, i32::MAX as f32) as i32)
}

impl Cache {
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Files a record whose answers reach `maxerror` of its radius.
    pub fn insert(&mut self, record: Record, maxerror: f32) {
        let reach = (record.radius * maxerror).max(1e-30);
        let level = reach.log2().ceil().clamp(-100.0, 100.0) as i8;
        let lower = cube_of(record.p.map(|x| x - reach), level);
        let upper = cube_of(record.p.map(|x| x + reach), level);
        let index = self.records.len() as u32;
        self.records.push(record);
        self.reaches.push(reach);
        for x in lower[0]..=upper[0] {
            for y in lower[1]..=upper[1] {
                for z in lower[2]..=upper[2] {
                    self.cubes
                        .entry((level, [x, y, z]))
                        .or_default()
                        .push(index);
                }
            }
        }
        let at = match self.levels.binary_search(&level) {
            Ok(at) => at,
            Err(at) => {
                self.levels.insert(at, level);
                self.by_level.insert(at, Vec::new());
                at
            }
        };
        self.by_level[at].push(index);
    }

    /// The records whose reach may touch the box from `lo` to `hi` (a grid's points):
    /// those filed in the cubes it overlaps, or at a level whose cubes it overlaps more
    /// of than the level has records, those of the level whose reach touches it.
    pub fn within(&self, lo: [f32; 3], hi: [f32; 3]) -> Vec<Record> {
        let mut found: Vec<u32> = Vec::new();
        for (&level, members) in self.levels.iter().zip(&self.by_level) {
            let (a, b) = (cube_of(lo, level), cube_of(hi, level));
            // Saturating: a box far wider than a level's cubes has more than i64 holds.
            let cubes: i64 = (0..3)
                .map(|k| i64::from(b[k]) - i64::from(a[k]) + 1)
                .fold(1, i64::saturating_mul);
            if cubes > members.len() as i64 {
                found.extend(members.iter().copied().filter(|&i| {
                    let (r, reach) = (&self.records[i as usize], self.reaches[i as usize]);
                    (0..3).all(|k| r.p[k] + reach >= lo[k] && r.p[k] - reach <= hi[k])
                }));
                continue;
            }
            for x in a[0]..=b[0] {
                for y in a[1]..=b[1] {
                    for z in a[2]..=b[2] {
                        if let Some(list) = self.cubes.get(&(level, [x, y, z])) {
                            found.extend_from_slice(list);
                        }
                    }
                }
            }
        }
        found.sort_unstable();
        found.dedup();
        found.iter().map(|&i| self.records[i as usize]).collect()
    }
}

/// What tells one cache from another: the function, the settings its answers depend on
/// (as bits), and its `"handle"`.
#[derive(Clone, Debug, Hash, PartialEq, Eq)]
pub(crate) struct Key {
    pub function: &'static str,
    pub settings: String,
    pub handle: String,
}

/// Where a cache is written when the frame is done, and how its records reach world space.
#[derive(Clone)]
pub(crate) struct Written {
    pub path: PathBuf,
    pub to_world: Matrix4,
}

/// A frame's caches, and the files some are to be written to.
#[derive(Default)]
pub(crate) struct Caches {
    caches: Mutex<HashMap<Key, Arc<RwLock<Cache>>>>,
    written: Mutex<HashMap<Key, Written>>,
}

/// A cache file: its first line, and a record's floats.
const FILE: crate::floatfile::Kind = crate::floatfile::Kind {
    header: b"chiaro irradiance cache 1\n",
    name: "irradiance cache",
    records: "records",
    floats: 34,
};

/// `m` applied to a record: its position as a point, its normal, gradients and open
/// direction as directions (the camera's move being rigid).
fn moved(r: &Record, m: &Matrix4) -> Record {
    let vector = |v: [f32; 3]| {
        let w = m.transform_vector(Vector3::new(v[0], v[1], v[2]));
        [w.x, w.y, w.z]
    };
    let p = m.transform_point(Point3::new(r.p[0], r.p[1], r.p[2]));
    let dir = vector([r.extra[3], r.extra[4], r.extra[5]]);
    Record {
        p: [p.x, p.y, p.z],
        n: vector(r.n),
        rotation: r.rotation.map(vector),
        translation: r.translation.map(vector),
        extra: [r.extra[0], r.extra[1], r.extra[2], dir[0], dir[1], dir[2]],
        ..*r
    }
}

impl Cache {
    /// Writes the records to `path`, moved by `to_world`.
    pub fn write(&self, path: &Path, to_world: &Matrix4) -> std::io::Result<()> {
        let floats = self.records.iter().flat_map(|r| {
            let r = moved(r, to_world);
            let mut f = Vec::with_capacity(FILE.floats);
            f.extend(r.p.iter().chain(&r.n).chain(std::iter::once(&r.radius)));
            f.extend(r.value.iter().chain(r.rotation.iter().flatten()));
            f.extend(r.translation.iter().flatten().chain(&r.extra));
            f
        });
        FILE.write(path, self.records.len(), floats)
    }

    /// The records of the file at `path`, moved by `from_world` and filed for `maxerror`.
    pub fn read(path: &Path, from_world: &Matrix4, maxerror: f32) -> Result<Cache, String> {
        let floats = FILE.read(path)?;
        let mut cache = Cache::default();
        for f in floats.chunks_exact(FILE.floats) {
            let three = |at: usize| [f[at], f[at + 1], f[at + 2]];
            let record = Record {
                p: three(0),
                n: three(3),
                radius: f[6],
                value: three(7),
                rotation: [three(10), three(13), three(16)],
                translation: [three(19), three(22), three(25)],
                extra: [f[28], f[29], f[30], f[31], f[32], f[33]],
            };
            if f.iter().all(|x| x.is_finite()) && record.radius > 0.0 {
                cache.insert(moved(&record, from_world), maxerror);
            }
        }
        Ok(cache)
    }
}

impl Caches {
    /// The cache for `key`, made empty where there is none yet (or `fill`ed where a file
    /// gives it records).
    pub fn get(&self, key: &Key, fill: impl FnOnce() -> Cache) -> Arc<RwLock<Cache>> {
        let mut caches = self.caches.lock().unwrap_or_else(|e| e.into_inner());
        caches
            .entry(key.clone())
            .or_insert_with(|| Arc::new(RwLock::new(fill())))
            .clone()
    }

    /// Every cache, with its key.
    pub fn all(&self) -> Vec<(Key, Arc<RwLock<Cache>>)> {
        let caches = self.caches.lock().unwrap_or_else(|e| e.into_inner());
        caches.iter().map(|(k, c)| (k.clone(), c.clone())).collect()
    }

    /// Has the cache of `key` written to a file when the frame is done.
    pub fn write_when_done(&self, key: &Key, written: Written) {
        let mut files = self.written.lock().unwrap_or_else(|e| e.into_inner());
        files.entry(key.clone()).or_insert(written);
    }

    /// Writes the caches that asked to be written; what went wrong with each file.
    pub fn write_files(&self) -> Vec<String> {
        let files = self.written.lock().unwrap_or_else(|e| e.into_inner());
        let mut problems = Vec::new();
        for (key, written) in files.iter() {
            let Some(cache) = self
                .caches
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .get(key)
                .cloned()
            else {
                continue;
            };
            let cache = cache.read().unwrap_or_else(|e| e.into_inner());
            if let Err(e) = cache.write(&written.path, &written.to_world) {
                problems.push(format!(
                    "cannot write the irradiance cache {} ({e})",
                    written.path.display()
                ));
            }
        }
        problems
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(p: [f32; 3], value: f32) -> Record {
        Record {
            p,
            n: [0.0, 0.0, 1.0],
            radius: 1.0,
            value: [value; 3],
            rotation: [[0.0; 3]; 3],
            translation: [[0.0; 3]; 3],
            extra: [0.0; 6],
        }
    }

    #[test]
    fn a_record_answers_within_its_reach_and_fades_at_its_edge() {
        let mut cache = Cache::default();
        cache.insert(record([0.0; 3], 0.25), 0.5);
        let at = |x: f32| {
            let p = [x, 0.0, 0.0];
            let mut b = Blend::default();
            b.add_all(&cache.within(p, p), p, [0.0, 0.0, 1.0], 0.5);
            b
        };
        assert_eq!(at(0.1).sum.map(|s| s / at(0.1).weight), [0.25; 3]);
        assert!(at(0.49).weight < 0.1 * at(0.1).weight);
        assert_eq!(at(0.51).weight, 0.0);
        assert_eq!(at(-3.0).weight, 0.0);
        assert!(!at(0.1).enough(), "one record alone is not enough");
    }

    #[test]
    fn records_are_found_from_any_cube_their_reach_touches() {
        let mut cache = Cache::default();
        // Reaches of 0.3 and 3: filed at different levels, across cube boundaries.
        cache.insert(record([0.99, 0.99, 0.0], 1.0), 0.3);
        let mut far = record([40.0, 0.0, 0.0], 2.0);
        far.radius = 10.0;
        cache.insert(far, 0.3);
        let answer = |p: [f32; 3]| {
            let mut b = Blend::default();
            b.add_all(&cache.within(p, p), p, [0.0, 0.0, 1.0], 0.3);
            b.mean().map(|e| e.value)
        };
        let all = cache.within([-100.0; 3], [100.0; 3]);
        assert_eq!(
            all.len(),
            2,
            "a box wider than a level's cubes finds its records too"
        );
        assert_eq!(answer([1.2, 1.1, 0.0]), Some([1.0; 3]));
        assert_eq!(answer([0.8, 0.8, 0.0]), Some([1.0; 3]));
        assert_eq!(answer([42.9, 0.0, 0.0]), Some([2.0; 3]));
        assert_eq!(answer([37.1, 0.0, 0.0]), Some([2.0; 3]));
        assert_eq!(answer([20.0, 0.0, 0.0]), None);
    }

    #[test]
    fn gradients_carry_a_record_to_nearby_points_and_normals() {
        let mut r = record([0.0; 3], 0.5);
        r.translation[0] = [0.1, 0.0, 0.0];
        r.rotation[0] = [0.0, 0.2, 0.0];
        let v = r.extrapolated([0.5, 0.0, 0.0], [0.0, 0.0, 1.0]);
        assert!((v[0] - 0.55).abs() < 1e-6 && v[1] == 0.5);
        // Turning the normal towards +x is a turn about +y.
        let n = [0.1f32.sin(), 0.0, 0.1f32.cos()];
        let v = r.extrapolated([0.0; 3], n);
        assert!((v[0] - (0.5 + 0.2 * 0.1f32.sin())).abs() < 1e-6);
    }

    #[test]
    fn a_cache_written_to_a_file_reads_back_where_the_camera_moved() {
        let mut cache = Cache::default();
        let mut r = record([1.0, 2.0, 3.0], 0.25);
        r.translation[1] = [0.5, 0.0, 0.0];
        r.extra = [0.1, 0.2, 0.3, 0.0, 1.0, 0.0];
        cache.insert(r, 0.5);
        let path = std::env::temp_dir().join(format!("chiaro-irr-{}.irr", std::process::id()));
        let turn = Matrix4::rotate(90.0, 0.0, 0.0, 1.0);
        cache.write(&path, &turn).expect("written");
        let back = Cache::read(&path, &turn.inverse().expect("a turn"), 0.5).expect("read");
        let _ = std::fs::remove_file(&path);
        let got = back.records[0];
        for (a, b) in got
            .p
            .iter()
            .chain(&got.translation[1])
            .chain(&got.extra)
            .zip(r.p.iter().chain(&r.translation[1]).chain(&r.extra))
        {
            assert!((a - b).abs() < 1e-5, "{got:?}");
        }
        assert_eq!(got.value, r.value);
        std::fs::write(&path, b"chiaro irradiance cache 1\n\x05\0\0\0\0\0\0\0").expect("written");
        let short = Cache::read(&path, &Matrix4::IDENTITY, 0.5);
        let _ = std::fs::remove_file(&path);
        assert!(short.err().is_some_and(|e| e.contains("says 5 records")));
    }

    #[test]
    fn a_record_in_front_of_a_point_is_not_read() {
        // A record on a wall above a point on the floor, normals apart: out of reach.
        let r = record([0.0, 0.0, 0.3], 1.0);
        assert!(r.error([0.0; 3], [0.0, 0.0, 1.0], 0.5).is_none());
        assert!(r.error([0.0, 0.0, 0.6], [0.0, 0.0, 1.0], 0.5).is_some());
    }
}
