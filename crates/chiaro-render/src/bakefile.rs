//! PRMan's (and BMRT's) `bake(file, s, t, value)`: each shaded point's value at its
//! `(s, t)` is kept as the frame shades, and the samples of each file written when the
//! world ends; `chiaro txmake -bake N file.bake out.tex` makes them a texture of N × N
//! texels (Gritz's recipe for texture baking, SIGGRAPH 2002).
//!
//! The file is text of Chiaro's own, in the recipe's layout: a first line `chiaro bake
//! N` (N the floats of a value, 1 or 3), then one line a sample: `s t` and the value.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use chiaro_vm::RendererCall;

use crate::calls::visited;

/// The samples of each bake file of a world, by the file they go to.
#[derive(Default)]
pub struct Samples {
    files: Mutex<HashMap<PathBuf, Baked>>,
}

/// One file's samples: the floats of a value, and `s`, `t` and the value of each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Baked {
    pub comps: usize,
    pub samples: Vec<f32>,
}

impl Samples {
    /// `bake(file, s, t, value)` over the points the call visits, into `to`; what is
    /// wrong with the call, if anything.
    pub(crate) fn bake(&self, call: &RendererCall<'_>, to: PathBuf) -> Option<String> {
        let (Some((_, s)), Some((_, t)), Some((layout, value))) =
            (call.args.get(1), call.args.get(2), call.args.get(3))
        else {
            return Some("bake() takes a file, s, t and a value".into());
        };
        let comps = layout.comps.min(3);
        let mut files = self.files.lock().unwrap_or_else(|e| e.into_inner());
        let file = files.entry(to).or_insert_with(|| Baked {
            comps,
            samples: Vec::new(),
        });
        if file.comps != comps {
            return Some(format!(
                "bake() gives this file values of {comps} floats where it had {}: these are left out",
                file.comps
            ));
        }
        for lane in visited(call.lanes) {
            file.samples.push(s.get::<1>(lane)[0]);
            file.samples.push(t.get::<1>(lane)[0]);
            match comps {
                1 => file.samples.push(value.get::<1>(lane)[0]),
                _ => file.samples.extend(value.get::<3>(lane)),
            }
        }
        None
    }

    /// Writes every file baked into and forgets them; what went wrong with each.
    pub fn write_all(&self) -> Vec<String> {
        let files = std::mem::take(&mut *self.files.lock().unwrap_or_else(|e| e.into_inner()));
        let mut problems = Vec::new();
        let mut names: Vec<_> = files.keys().cloned().collect();
        names.sort();
        for path in names {
            if let Err(e) = write(&path, &files[&path]) {
                problems.push(format!(
                    "cannot write the bake file {} ({e})",
                    path.display()
                ));
            }
        }
        problems
    }
}

fn write(path: &Path, baked: &Baked) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let mut text = format!("chiaro bake {}\n", baked.comps);
    for sample in baked.samples.chunks(2 + baked.comps) {
        let words: Vec<String> = sample.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(text, "{}", words.join(" "));
    }
    std::fs::write(path, text)
}

/// The samples of a bake file.
pub fn read(path: &Path) -> Result<Baked, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let mut lines = text.lines();
    let comps = lines
        .next()
        .and_then(|l| l.strip_prefix("chiaro bake "))
        .and_then(|n| n.trim().parse::<usize>().ok())
        .filter(|n| (1..=3).contains(n))
        .ok_or("it is not a Chiaro bake file (its first line is not `chiaro bake N`)")?;
    let mut samples = Vec::new();
    for (i, line) in lines.enumerate() {
        let numbers: Vec<f32> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| format!("line {} is not numbers", i + 2))?;
        if numbers.len() != 2 + comps {
            return Err(format!(
                "line {} has {} numbers, not s, t and {comps}",
                i + 2,
                numbers.len()
            ));
        }
        samples.extend(numbers);
    }
    Ok(Baked { comps, samples })
}

/// The samples laid out over a square of `size` texels: each texel the mean of the
/// samples around it, weighed as their distance from its centre (each sample shared
/// bilinearly among the four texels it lies between), texels without one the mean of
/// their filled neighbours, outwards until all are filled; `comps` floats a texel, rows
/// from `t` = 0.
pub fn texels(baked: &Baked, size: usize) -> Vec<f32> {
    let comps = baked.comps;
    let mut sum = vec![0.0f32; size * size * comps];
    let mut weight = vec![0.0f32; size * size];
    for sample in baked.samples.chunks_exact(2 + comps) {
        if !(sample[0].is_finite() && sample[1].is_finite()) {
            continue;
        }
        let (x, y) = (sample[0] * size as f32 - 0.5, sample[1] * size as f32 - 0.5);
        let (i, j) = (x.floor(), y.floor());
        let (fx, fy) = (x - i, y - j);
        for (di, dj, w) in [
            (0, 0, (1.0 - fx) * (1.0 - fy)),
            (1, 0, fx * (1.0 - fy)),
            (0, 1, (1.0 - fx) * fy),
            (1, 1, fx * fy),
        ] {
            let (ti, tj) = (i as i64 + di, j as i64 + dj);
            if w <= 0.0 || !(0..size as i64).contains(&ti) || !(0..size as i64).contains(&tj) {
                continue;
            }
            let at = tj as usize * size + ti as usize;
            for k in 0..comps {
                sum[at * comps + k] += w * sample[2 + k];
            }
            weight[at] += w;
        }
    }
    for (at, w) in weight.iter().enumerate() {
        if *w > 0.0 {
            for k in 0..comps {
                sum[at * comps + k] /= *w;
            }
        }
    }
    let mut filled: Vec<bool> = weight.iter().map(|w| *w > 0.0).collect();
    fill_outwards(&mut sum, &mut filled, (size, size, comps), usize::MAX);
    sum
}

/// Texels not `filled` (rows of `width`, `comps` floats each) take the mean of their
/// filled neighbours across and down, ring by ring outwards, `rings` at most or until no
/// more can be: what a map of a primitive holds past the primitive's edge.
pub(crate) fn fill_outwards(
    values: &mut [f32],
    filled: &mut [bool],
    (width, height, comps): (usize, usize, usize),
    rings: usize,
) {
    for _ in 0..rings {
        let before = filled.to_vec();
        let mut grew = false;
        for y in 0..height {
            for x in 0..width {
                let at = y * width + x;
                if before[at] {
                    continue;
                }
                let near = [
                    (x > 0).then(|| at - 1),
                    (x + 1 < width).then(|| at + 1),
                    (y > 0).then(|| at - width),
                    (y + 1 < height).then(|| at + width),
                ];
                let near: Vec<usize> = near.into_iter().flatten().filter(|n| before[*n]).collect();
                if near.is_empty() {
                    continue;
                }
                for k in 0..comps {
                    let sum: f32 = near.iter().map(|n| values[n * comps + k]).sum();
                    values[at * comps + k] = sum / near.len() as f32;
                }
                filled[at] = true;
                grew = true;
            }
        }
        if !grew {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_fill_their_texels_and_the_empty_ones_take_their_neighbours() {
        let baked = Baked {
            comps: 1,
            samples: vec![0.1, 0.1, 1.0, 0.12, 0.1, 3.0, 0.9, 0.9, 5.0],
        };
        let t = texels(&baked, 4);
        // The second sample lies nearer the first texel's centre: it weighs more.
        assert!(
            t[0] > 2.0 && t[0] < 3.0,
            "two samples by the first texel: {}",
            t[0]
        );
        assert!((t[15] - 5.0).abs() < 1e-6);
        assert!(t.iter().all(|x| (1.999..=5.001).contains(x)), "{t:?}");
    }

    #[test]
    fn a_bake_file_reads_back_what_was_written() {
        let dir = std::env::temp_dir().join(format!("chiaro-bake-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.bake");
        let baked = Baked {
            comps: 3,
            samples: vec![0.25, 0.5, 1.0, 0.5, 0.25],
        };
        write(&path, &baked).unwrap();
        assert_eq!(read(&path).unwrap(), baked);
        std::fs::write(&path, "chiaro bake 3\n0.1 0.2 0.3\n").unwrap();
        assert!(read(&path).unwrap_err().contains("line 2"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
