//! Cube-face environment maps (`MakeCubeFaceEnvironment`, `txmake -envcube`): six square
//! pictures, each what a camera at the cube's centre sees looking along one axis with a 90°
//! field of view, RenderMan's left-handed camera (as `Projection "perspective" "fov" [90]`
//! renders it): the four faces around `y` with `+y` up, the face looking along `+y` with
//! `-z` up and the one looking along `−y` with `+z` up. That is the convention of RenderMan
//! and OpenGL: a direction's face is its longest axis, and its place on the face
//!
//! | face | `s` grows with | `t` (down the picture) grows with |
//! |---|---|---|
//! | `+x` | `−z` | `−y` |
//! | `−x` | `+z` | `−y` |
//! | `+y` | `+x` | `+z` |
//! | `−y` | `+x` | `−z` |
//! | `+z` | `+x` | `−y` |
//! | `−z` | `−x` | `−y` |
//!
//! over the axis' length. The file Chiaro writes lays the faces out 3 across and 2 down,
//! `+x −x +y` over `−y +z −z`, tagged `"CubeFace Environment"`; each face is its own
//! pyramid, clamped at its edges, so filtering never reads an unrelated face beside it in
//! the file (a footprint wider than the rest of its face is cut at the face's edge).

use std::path::Path;

use crate::decode::{Envmap, Image};
use crate::lookup::Footprint;
use crate::mip::{MipMap, Wrap};

/// The six faces, `+x −x +y −y +z −z`.
#[derive(Clone, Debug)]
pub struct CubeMap {
    pub faces: [MipMap; 6],
}

/// For each face: the axis it looks along and its sign, then the axes (and signs) `s` and
/// `t` grow with.
const FACES: [(usize, f32, usize, f32, usize, f32); 6] = [
    (0, 1.0, 2, -1.0, 1, -1.0),
    (0, -1.0, 2, 1.0, 1, -1.0),
    (1, 1.0, 0, 1.0, 2, 1.0),
    (1, -1.0, 0, 1.0, 2, -1.0),
    (2, 1.0, 0, 1.0, 1, -1.0),
    (2, -1.0, 0, -1.0, 1, -1.0),
];

impl CubeMap {
    /// The faces of a picture laid out as Chiaro writes a cube map.
    pub fn new(image: Image) -> Result<CubeMap, String> {
        let n = image.height / 2;
        if n == 0 || image.width != 3 * n || image.height != 2 * n {
            return Err(format!(
                "a cube-face map is 3 faces across and 2 down, not {} × {}",
                image.width, image.height
            ));
        }
        let c = image.channels;
        let faces = std::array::from_fn(|f| {
            let (x0, y0) = ((f % 3) * n, (f / 3) * n);
            let face = Image::from_fn(n, n, c, |x, y| {
                let at = ((y0 + y) * image.width + x0 + x) * c;
                image.data[at..at + c].to_vec()
            });
            MipMap::new(
                Image {
                    depth: image.depth,
                    ..face
                },
                [Wrap::Clamp; 2],
            )
        });
        Ok(CubeMap { faces })
    }
}

/// The face a direction points at and its place there, if it is a direction.
pub fn place(d: [f32; 3]) -> Option<(usize, [f32; 2])> {
    let a = d.map(f32::abs);
    let axis = if a[0] >= a[1] && a[0] >= a[2] {
        0
    } else if a[1] >= a[2] {
        1
    } else {
        2
    };
    if !(a[axis] > 0.0 && a[axis].is_finite()) {
        return None;
    }
    let face = 2 * axis + usize::from(d[axis] < 0.0);
    Some((face, on_face(face, d)?))
}

/// Where a direction meets the plane of `face`, in the face's `s` and `t` (beyond 0 to 1
/// off the face); `None` for a direction that does not point to the face's side.
fn on_face(face: usize, d: [f32; 3]) -> Option<[f32; 2]> {
    let (axis, sign, sa, ss, ta, ts) = FACES[face];
    let ma = d[axis] * sign;
    (ma > 0.0).then(|| [(ss * d[sa] / ma + 1.0) * 0.5, (ts * d[ta] / ma + 1.0) * 0.5])
}

/// The face and place of `d` and the footprint its changes to the next point along `u`
/// and `v` (`du`, `dv`) cover on that face.
pub fn around(d: [f32; 3], du: [f32; 3], dv: [f32; 3]) -> Option<(usize, [f32; 2], Footprint)> {
    let (face, st) = place(d)?;
    let moved = |delta: [f32; 3]| {
        on_face(face, std::array::from_fn(|k| d[k] + delta[k]))
            .map_or([0.0; 2], |p| [p[0] - st[0], p[1] - st[1]])
    };
    Some((face, st, Footprint::axes([moved(du), moved(dv)])))
}

/// The face and place of the middle of four directions and the footprint of their places
/// on that face.
pub fn corners(c: [[f32; 3]; 4]) -> Option<(usize, [f32; 2], Footprint)> {
    let unit = |d: [f32; 3]| {
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        (l > 0.0 && l.is_finite()).then(|| d.map(|x| x / l))
    };
    let units: Vec<[f32; 3]> = c.iter().map(|d| unit(*d)).collect::<Option<_>>()?;
    let middle = std::array::from_fn(|k| units.iter().map(|u| u[k]).sum::<f32>());
    let (face, centre) = place(middle)?;
    let mut at = [centre; 4];
    for (a, u) in at.iter_mut().zip(&units) {
        *a = on_face(face, *u).unwrap_or(centre);
    }
    let (footprint, _) = Footprint::corners(at);
    Some((face, centre, footprint))
}

/// The six faces (`+x −x +y −y +z −z`), each seen with the field of view `fov` (degrees,
/// 90 or more: a wider face gives filters room at its edges), laid out as one picture of
/// 90° faces the size of the first.
pub fn layout(faces: &[Image; 6], fov: f32) -> Result<Image, String> {
    let first = &faces[0];
    let (n, c) = (first.width, first.channels);
    for (f, face) in faces.iter().enumerate() {
        if face.width != face.height || face.width != n || face.channels != c {
            return Err(format!(
                "the faces of a cube map are squares of one size and one set of channels: face {} is {} × {} of {} channels, the first {n} × {n} of {c}",
                f + 1,
                face.width,
                face.height,
                face.channels
            ));
        }
    }
    if !(90.0 - 1e-3..180.0).contains(&fov) {
        return Err(format!(
            "a cube map's faces see at least 90° and less than 180°, not {fov}°"
        ));
    }
    // A 90° face's edge at ±1 is at ±1 / tan(fov / 2) of the given face's half width.
    let shrink = 1.0 / (fov.to_radians() * 0.5).tan();
    let mut data = vec![0.0f32; 6 * n * n * c];
    let width = 3 * n;
    // Where texel `i` of a 90° face lies on the given face, in its `s` or `t`.
    let to = |i: usize| (((i as f32 + 0.5) / n as f32 * 2.0 - 1.0) * shrink + 1.0) * 0.5;
    for (f, face) in faces.iter().enumerate() {
        let (x0, y0) = ((f % 3) * n, (f / 3) * n);
        let face = MipMap::new(face.clone(), [Wrap::Clamp; 2]);
        for y in 0..n {
            for x in 0..n {
                let at = ((y0 + y) * width + x0 + x) * c;
                face.bilinear(0, [to(x), to(y)], 1.0, 0, &mut data[at..at + c]);
            }
        }
    }
    let mut image = Image::new(width, 2 * n, c, data);
    (image.depth, image.envmap) = (first.depth, Some(Envmap::Cube));
    Ok(image)
}

/// Writes six faces as a cube-face environment map.
pub fn make_cube(faces: &[Image; 6], fov: f32, to: &Path) -> Result<(), String> {
    let image = layout(faces, fov)?;
    crate::make::make_kind(&image, [Wrap::Clamp; 2], "CubeFace Environment", None, to)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_axis_falls_in_the_middle_of_its_face() {
        let axes = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        for (f, d) in axes.iter().enumerate() {
            assert_eq!(place(*d), Some((f, [0.5, 0.5])));
        }
        assert!(place([0.0; 3]).is_none());
        // Looking along +z, +x is to the right and +y up; along +y, -z is up.
        assert_eq!(place([0.5, 0.5, 1.0]), Some((4, [0.75, 0.25])));
        assert_eq!(place([0.5, 1.0, -0.5]), Some((2, [0.75, 0.25])));
        assert_eq!(place([1.0, -0.5, 0.5]), Some((0, [0.25, 0.75])));
    }

    #[test]
    fn faces_are_laid_out_three_by_two_and_read_back_apart() {
        let faces: [Image; 6] = std::array::from_fn(|f| {
            Image::from_fn(8, 8, 1, move |x, _| vec![f as f32 + x as f32 / 8.0])
        });
        let atlas = layout(&faces, 90.0).unwrap();
        assert_eq!((atlas.width, atlas.height), (24, 16));
        let cube = CubeMap::new(atlas).unwrap();
        for (f, face) in cube.faces.iter().enumerate() {
            let mut out = [0.0];
            face.bilinear(0, [0.5 / 8.0, 0.5], 1.0, 0, &mut out);
            assert!((out[0] - f as f32).abs() < 1e-6, "face {f}: {}", out[0]);
        }
        assert!(CubeMap::new(Image::from_fn(10, 4, 1, |_, _| vec![0.0])).is_err());
    }

    #[test]
    fn a_wider_face_is_cut_to_ninety_degrees() {
        // At 120° the 90° face spans the middle 1 / tan(60°) = 0.577 of the picture.
        let ramp = Image::from_fn(64, 64, 1, |x, _| vec![(x as f32 + 0.5) / 64.0]);
        let faces: [Image; 6] = std::array::from_fn(|_| ramp.clone());
        let atlas = layout(&faces, 120.0).unwrap();
        let k = 1.0 / 60f32.to_radians().tan();
        let left = atlas.data[0];
        assert!(
            (left - (0.5 - 0.5 * k * (63.0 / 64.0))).abs() < 0.01,
            "{left}"
        );
        assert!(layout(&faces, 60.0).is_err());
    }

    #[test]
    fn a_footprint_follows_the_face_it_is_on() {
        let (f, st, fp) = around([0.0, 0.0, 1.0], [0.01, 0.0, 0.0], [0.0, 0.01, 0.0]).unwrap();
        assert_eq!((f, st), (4, [0.5, 0.5]));
        let (f2, st2, fp2) = corners([
            [-0.005, -0.005, 1.0],
            [0.005, -0.005, 1.0],
            [-0.005, 0.005, 1.0],
            [0.005, 0.005, 1.0],
        ])
        .unwrap();
        assert_eq!(f2, 4);
        assert!((st2[0] - 0.5).abs() < 1e-6 && (st2[1] - 0.5).abs() < 1e-6);
        // Both cover 0.005 either way.
        let square = Footprint::axes([[0.005, 0.0], [0.0, 0.005]]);
        assert!(
            fp.near(&square, 0.01) && fp2.near(&square, 0.01),
            "{fp:?} {fp2:?}"
        );
    }
}
