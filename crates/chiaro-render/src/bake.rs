//! BakeAIR's baking: a primitive carrying `"constant string bakemap_X" "name"` has its
//! value `X` (a global such as `P`, `N`, `Ci`, `Cs`, or an output variable of its surface
//! shader) laid out over its own texture coordinates `(s, t)` in the picture of the
//! `Display` called `name`, rather than seen by the camera: the map a later frame reads
//! back with `texture(name, s, t)` gives the value the primitive had there.
//!
//! The primitive is diced in its own parameters, `Attribute "divide" "u"` and `"v"`
//! micropolygons across (or one a texel of the map where unsaid), shaded as the camera
//! would shade it (its lights, displacement, the view from the camera), and each
//! micropolygon drawn into the map by its corners' `(s, t)`, its values interpolated
//! across it. Positions and normals are baked in the primitive's object space, so they
//! stay where the object is wherever the camera goes (the tutorial's hair grows from
//! them). A request naming no display of the frame is passed over, as AIR passes them
//! over: the same geometry is read by the later passes that use the maps. Texels the primitive does not reach take the mean of their reached neighbours,
//! two texels deep, so a filtered look-up at its edge does not darken; their alpha stays 0.

use std::sync::Arc;

use chiaro_geom::Piece;
use chiaro_math::{Matrix4, Point3, Vector3};
use chiaro_vm::Report;

use crate::aov::{mode, Channel, Mode};
use crate::film::Film;
use crate::options::{Display, FrameOptions};
use crate::reyes::{Hider, Primitive};
use crate::scene::FrameServices;

/// The most micropolygons a piece is diced into along either direction for baking.
const MOST: usize = 2048;

/// The most points a piece is shaded in at once for baking: a map of 2048 texels a side
/// diced whole would be four million.
const GRID: usize = 65536;

/// How many texels deep the values of a map spread past the primitive's edge.
const SPREAD: usize = 2;

/// A map being baked: its texels' values (`comps` each) and how much of each the
/// primitive covers.
struct Map {
    width: usize,
    height: usize,
    comps: usize,
    values: Vec<f32>,
    covered: Vec<bool>,
}

/// A primitive's request to bake: the variable, and the display it goes to.
pub(crate) type Asked = (String, String);

/// The floats of the value of the variable a request names.
fn comps_of(name: &str) -> usize {
    crate::aov::global_comps(name).unwrap_or(3)
}

/// By point of a diced and shaded piece, its `(s, t)`: the shaded `s` and `t`.
fn placed(aov: &[f32], n: usize, comps: usize) -> Vec<[f32; 2]> {
    (0..n)
        .map(|i| [aov[comps * n + i], aov[(comps + 1) * n + i]])
        .collect()
}

impl Map {
    fn new(width: usize, height: usize, comps: usize) -> Map {
        Map {
            width,
            height,
            comps,
            values: vec![0.0; width * height * comps],
            covered: vec![false; width * height],
        }
    }

    /// Draws the triangle of texture places `st` and values `v` into the map: each texel
    /// whose centre it holds takes the values interpolated there.
    fn triangle(&mut self, st: [[f32; 2]; 3], v: [&[f32]; 3]) {
        let (w, h) = (self.width as f32, self.height as f32);
        let p = st.map(|[s, t]| [s * w, t * h]);
        let area =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        if !area.is_finite() || area.abs() < 1e-12 {
            return;
        }
        let lo = |k: usize| p.iter().map(|q| q[k]).fold(f32::INFINITY, f32::min);
        let hi = |k: usize| p.iter().map(|q| q[k]).fold(f32::NEG_INFINITY, f32::max);
        let (x0, x1) = (
            (lo(0) - 0.5).ceil().max(0.0),
            (hi(0) - 0.5).floor().min(w - 1.0),
        );
        let (y0, y1) = (
            (lo(1) - 0.5).ceil().max(0.0),
            (hi(1) - 0.5).floor().min(h - 1.0),
        );
        if x0 > x1 || y0 > y1 {
            return;
        }
        let edge = |a: [f32; 2], b: [f32; 2], c: [f32; 2]| {
            (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        };
        for y in y0 as usize..=y1 as usize {
            for x in x0 as usize..=x1 as usize {
                let c = [x as f32 + 0.5, y as f32 + 0.5];
                let b = [
                    edge(p[1], p[2], c) / area,
                    edge(p[2], p[0], c) / area,
                    edge(p[0], p[1], c) / area,
                ];
                if b.iter().any(|x| *x < -1e-5) {
                    continue;
                }
                let at = y * self.width + x;
                let texel = &mut self.values[at * self.comps..(at + 1) * self.comps];
                for (k, value) in texel.iter_mut().enumerate() {
                    *value = b[0] * v[0][k] + b[1] * v[1][k] + b[2] * v[2][k];
                }
                self.covered[at] = true;
            }
        }
    }

    /// The texels next to the primitive take the mean of their covered neighbours,
    /// `SPREAD` texels deep.
    fn spread(&mut self) {
        let mut reached = self.covered.clone();
        let size = (self.width, self.height, self.comps);
        crate::bakefile::fill_outwards(&mut self.values, &mut reached, size, SPREAD);
    }

    /// The map as a film for `display`: a variable's values as that channel (and as the
    /// colour), a colour mode's as the colour; alpha where the primitive is.
    fn film(self, display: &Display) -> Film {
        let n = self.width * self.height;
        let rgba = (0..n)
            .map(|i| {
                let v = &self.values[i * self.comps..(i + 1) * self.comps];
                let c = |k: usize| v.get(k).or(v.first()).copied().unwrap_or(0.0);
                [c(0), c(1), c(2), if self.covered[i] { 1.0 } else { 0.0 }]
            })
            .collect();
        let (extra, channels) = match mode(&display.mode) {
            Mode::Variable(name, _) => (
                self.values,
                vec![Channel {
                    name,
                    comps: self.comps,
                    offset: 0,
                }],
            ),
            Mode::Color(..) => (Vec::new(), Vec::new()),
        };
        Film {
            pixels: rgba,
            extra,
            channels,
            ..Film::empty(self.width, self.height)
        }
    }
}

/// The micropolygons across a piece's `u` and `v` for baking into a map of `width` by
/// `height`: `"divide"`'s counts shared among the primitive's pieces by their parameter
/// extent, else about one a texel.
fn counts(piece: &Piece, prim: &Primitive<'_>, (width, height): (usize, usize)) -> (usize, usize) {
    let number = |name: &str| match prim.attributes.user.get(name) {
        Some(chiaro_vm::Answer::Floats(f)) => f.first().copied().filter(|x| *x >= 1.0),
        _ => None,
    };
    let (du, dv) = (piece.u[1] - piece.u[0], piece.v[1] - piece.v[0]);
    let u = number("divide:u");
    let v = number("divide:v").or(u);
    let along = |given: Option<f32>, texels: usize, extent: f32| {
        let whole = given.unwrap_or(texels as f32);
        ((whole * extent).ceil() as usize).clamp(1, MOST)
    };
    (along(u, width, du), along(v, height, dv))
}

/// Bakes each primitive's requests (`asked`, by primitive) into the maps of the frame's
/// displays they name, its shaders answered by `services` of that primitive (its rays
/// too: occlusion bakes); the baked displays with their films, what the shaders
/// reported, and what is said of requests that cannot share a map.
pub(crate) fn bake<'f>(
    asked: &[(usize, Vec<Asked>)],
    (prims, pieces): (&[Primitive<'_>], &[Arc<Vec<Piece>>]),
    hider: &Hider<'_>,
    options: &FrameOptions,
    services: &dyn Fn(usize) -> FrameServices<'f>,
) -> (Vec<(Display, Film)>, Report, Vec<String>) {
    let mut report = Report::new();
    let mut said = Vec::new();
    let size = (options.camera.xres.max(1), options.camera.yres.max(1));
    let mut baked = Vec::new();
    let displays = options.outputs();
    for display in &displays {
        let wanting: Vec<(usize, &str)> = asked
            .iter()
            .flat_map(|(prim, list)| {
                list.iter()
                    .filter(|(_, map)| *map == display.name)
                    .map(move |(var, _)| (*prim, var.as_str()))
            })
            .collect();
        let Some(&(_, first)) = wanting.first() else {
            continue;
        };
        let mut map = Map::new(size.0, size.1, comps_of(first));
        for &(p, var) in &wanting {
            let prim = &prims[p];
            let comps = comps_of(var);
            if comps != map.comps {
                said.push(format!(
                    "`bakemap_{var}` bakes {comps} floats a texel into \"{}\", which another primitive fills with {}: it is left out",
                    display.name, map.comps
                ));
                continue;
            }
            let channels = [
                Channel {
                    name: var.to_owned(),
                    comps,
                    offset: 0,
                },
                Channel {
                    name: "s".into(),
                    comps: 1,
                    offset: comps,
                },
                Channel {
                    name: "t".into(),
                    comps: 1,
                    offset: comps + 1,
                },
            ];
            let object = prim.object_to_camera.inverse().unwrap_or(Matrix4::IDENTITY);
            let parts = pieces[p]
                .iter()
                .flat_map(|piece| crate::rays::fit(piece.clone(), counts(piece, prim, size), GRID));
            for (piece, nu, nv) in parts {
                let d = piece.dice(nu + 1, nv + 1);
                let mut frame = services(p);
                let s = hider.shade_diced(prim, &d, &channels, &mut frame, &mut report);
                report.merge(std::mem::take(&mut frame.report));
                crate::scene::flush(&frame.printed);
                let n = (nu + 1) * (nv + 1);
                let st = placed(&s.aov, n, comps);
                let values: Vec<Vec<f32>> = (0..n)
                    .map(|i| {
                        let v: Vec<f32> = (0..comps).map(|k| s.aov[k * n + i]).collect();
                        in_object(var, v, &object, &prim.object_to_camera)
                    })
                    .collect();
                for j in 0..nv {
                    for i in 0..nu {
                        let [a, b, c, e] = [
                            j * (nu + 1) + i,
                            j * (nu + 1) + i + 1,
                            (j + 1) * (nu + 1) + i,
                            (j + 1) * (nu + 1) + i + 1,
                        ];
                        map.triangle([st[a], st[b], st[e]], [&values[a], &values[b], &values[e]]);
                        map.triangle([st[a], st[e], st[c]], [&values[a], &values[e], &values[c]]);
                    }
                }
                d.recycle();
                s.recycle();
            }
        }
        map.spread();
        baked.push((display.clone(), map.film(display)));
    }
    said.sort();
    said.dedup();
    (baked, report, said)
}

/// A shaded value moved into the primitive's object space where it is a position or a
/// normal (`P`, `Ng`, `N`); others as they are.
fn in_object(
    name: &str,
    v: Vec<f32>,
    object_from_camera: &Matrix4,
    object_to_camera: &Matrix4,
) -> Vec<f32> {
    match (name, v.as_slice()) {
        ("P", [x, y, z]) => {
            let q = object_from_camera.transform_point(Point3::new(*x, *y, *z));
            vec![q.x, q.y, q.z]
        }
        ("N" | "Ng", [x, y, z]) => {
            let n = object_to_camera
                .transpose()
                .transform_vector(Vector3::new(*x, *y, *z))
                .normalize();
            vec![n.x, n.y, n.z]
        }
        _ => v,
    }
}
