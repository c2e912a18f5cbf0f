//! PRMan's `bake3d(file, displaychannels, P, N, ...)`: each shaded point (or, with
//! `"interpolate" 1`, each micropolygon's middle) is kept as the frame shades, with its
//! radius and the channels the call names, and each file written when the world ends.
//!
//! A point's radius is `"radius"` where the call gives one, else that of the disc as large
//! as the surface it stands for (the area its `u` and `v` steps span, shared with the next
//! grid on an edge, or the micropolygon's own with `"interpolate"`), times
//! `"radiusscale"`: so the discs' areas sum to the surface's, as point-based occlusion
//! needs them to.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Mutex;

use chiaro_math::{Matrix4, Point3, Vector3};
use chiaro_vm::RendererCall;

use super::file::{names, Channel, Cloud, Type};
use crate::calls::visited;

/// The points baked into each file this world, by the file.
#[derive(Default)]
pub struct Baking {
    files: Mutex<HashMap<PathBuf, Cloud>>,
}

/// What one call bakes, as read from its optional parameters.
struct Asked<'c> {
    radius: Option<chiaro_vm::Src<'c>>,
    scale: f32,
    interpolate: bool,
    /// The channels, in the call's order, and their values.
    channels: Vec<(Channel, chiaro_vm::Src<'c>)>,
}

fn asked<'c>(call: &RendererCall<'c>, said: &mut Vec<String>) -> Asked<'c> {
    let mut asked = Asked {
        radius: None,
        scale: 1.0,
        interpolate: false,
        channels: Vec::new(),
    };
    for i in (4..call.args.len()).step_by(2) {
        let (Some(Some(name)), Some((layout, value))) = (call.strings.get(i), call.args.get(i + 1))
        else {
            continue;
        };
        match name.as_str() {
            "radius" => asked.radius = Some(*value),
            "radiusscale" => asked.scale = value.at(0, 0),
            "interpolate" => asked.interpolate = value.at(0, 0) != 0.0,
            "coordsystem" => {}
            _ => {
                let kind = match (layout.base, layout.comps) {
                    (chiaro_bytecode::Base::Float, 1) => Some(Type::Float),
                    (chiaro_bytecode::Base::Color, 3) => Some(Type::Color),
                    (chiaro_bytecode::Base::Point, 3) => Some(Type::Point),
                    (chiaro_bytecode::Base::Vector, 3) => Some(Type::Vector),
                    (chiaro_bytecode::Base::Normal, 3) => Some(Type::Normal),
                    _ => None,
                };
                match kind {
                    Some(kind) if !layout.array => asked.channels.push((
                        Channel {
                            name: name.clone(),
                            kind,
                        },
                        *value,
                    )),
                    _ => said.push(format!(
                        "bake3d() keeps floats, colours, points, vectors and normals: \"{name}\" is none of them and is not baked"
                    )),
                }
            }
        }
    }
    asked
}

/// A point's position, normal and channel values laid out as a cloud's point.
struct Point {
    p: Point3,
    n: Vector3,
    area: f32,
    lane: usize,
    /// Where the values come from: one lane, or the four corners of a micropolygon.
    from: Vec<usize>,
}

impl Baking {
    /// `bake3d()` over the points the call visits, into `to`, positions moved into the
    /// space the call names (`space` gives named spaces' matrices to camera space); the
    /// result (1 where baked) is set, and what is wrong with the call, if anything, said.
    pub(crate) fn bake3d(
        &self,
        call: &mut RendererCall<'_>,
        to: PathBuf,
        space: impl Fn(&str) -> Option<Matrix4>,
    ) {
        let mut said = Vec::new();
        let asked = asked(call, &mut said);
        let wanted = call.strings.get(1).cloned().flatten().unwrap_or_default();
        let wanted: Vec<&str> = wanted
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|w| !w.is_empty())
            .collect();
        let channels: Vec<&(Channel, chiaro_vm::Src<'_>)> = asked
            .channels
            .iter()
            .filter(|(c, _)| wanted.is_empty() || wanted.contains(&c.name.as_str()))
            .collect();
        for w in &wanted {
            if !channels.iter().any(|(c, _)| c.name == *w) {
                said.push(format!(
                    "bake3d() is asked for the channel \"{w}\" but given no value of that name: it is not baked"
                ));
            }
        }
        let Some(to_space) = super::cloud_space(call, 4, &space) else {
            call.said.extend(said);
            return;
        };
        let points = self.points(call, &asked, &to_space);
        let cloud_channels: Vec<Channel> = channels.iter().map(|(c, _)| c.clone()).collect();
        let mut files = self.files.lock().unwrap_or_else(|e| e.into_inner());
        let cloud = files.entry(to).or_insert_with(|| Cloud {
            channels: cloud_channels.clone(),
            data: Vec::new(),
        });
        let baked = cloud.channels == cloud_channels;
        if !baked {
            said.push(format!(
                "bake3d() gives this file the channels {} where it had {}: these points are left out",
                names(&cloud_channels),
                names(&cloud.channels)
            ));
        } else {
            for point in &points {
                let radius = match asked.radius {
                    Some(r) => r.at(0, point.lane),
                    None => (point.area / std::f32::consts::PI).sqrt(),
                } * asked.scale;
                cloud.data.extend([point.p.x, point.p.y, point.p.z]);
                cloud.data.extend([point.n.x, point.n.y, point.n.z, radius]);
                for (c, value) in &channels {
                    let mut v = [0.0f32; 3];
                    for lane in &point.from {
                        for (k, x) in v.iter_mut().enumerate().take(c.kind.comps()) {
                            *x += value.at(k, *lane);
                        }
                    }
                    let share = 1.0 / point.from.len() as f32;
                    let mut v = v.map(|x| x * share);
                    if matches!(c.kind, Type::Point | Type::Vector | Type::Normal) {
                        v = moved(c.kind, v, &to_space);
                    }
                    cloud.data.extend_from_slice(&v[..c.kind.comps()]);
                }
            }
        }
        drop(files);
        if let Some((layout, out)) = call.result.as_mut() {
            let plane = layout.plane(call.grid.len());
            for lane in visited(call.lanes) {
                out[lane.min(plane.saturating_sub(1))] = f32::from(u8::from(baked));
            }
        }
        call.said.extend(said);
    }

    /// The points the call bakes, in the space `to_space` leads to: its visited points,
    /// or the middles of the micropolygons all of whose corners it visits.
    fn points(&self, call: &RendererCall<'_>, asked: &Asked<'_>, to_space: &Matrix4) -> Vec<Point> {
        let (Some((_, p)), Some((_, n))) = (call.args.get(2), call.args.get(3)) else {
            return Vec::new();
        };
        let grid = call.grid;
        let count = grid.len();
        let normals = to_space
            .inverse()
            .map(|m| m.transpose())
            .unwrap_or(Matrix4::IDENTITY);
        let at: Vec<Point3> = (0..count)
            .map(|i| to_space.transform_point(Point3::from_slice(&p.get::<3>(i))))
            .collect();
        let normal = |i: usize| {
            normals
                .transform_vector(Vector3::from_slice(&n.get::<3>(i)))
                .normalize()
        };
        let on = visited(call.lanes);
        if asked.interpolate && grid.nu >= 2 && grid.block_rows >= 2 {
            let mut lit = vec![false; count];
            on.iter().for_each(|i| lit[*i] = true);
            let nu = grid.nu;
            let mut points = Vec::new();
            for j in 0..grid.nv.saturating_sub(1) {
                if (j + 1) % grid.block_rows == 0 {
                    continue;
                }
                for i in 0..nu - 1 {
                    let k = [
                        j * nu + i,
                        j * nu + i + 1,
                        (j + 1) * nu + i + 1,
                        (j + 1) * nu + i,
                    ];
                    if !k.iter().all(|x| lit[*x]) {
                        continue;
                    }
                    let c = k
                        .iter()
                        .fold(Vector3::default(), |s, x| s + (at[*x] - Point3::default()))
                        * 0.25;
                    let (d1, d2) = (at[k[2]] - at[k[0]], at[k[3]] - at[k[1]]);
                    let n = k.iter().fold(Vector3::default(), |s, x| s + normal(*x));
                    points.push(Point {
                        p: Point3::default() + c,
                        n: n.normalize(),
                        area: 0.5 * d1.cross(d2).length(),
                        lane: k[0],
                        from: k.to_vec(),
                    });
                }
            }
            return points;
        }
        on.into_iter()
            .map(|i| {
                let step = |along_u: bool| neighbour_step(&at, grid, i, along_u);
                Point {
                    p: at[i],
                    n: normal(i),
                    area: step(true).cross(step(false)).length() * share(grid, i),
                    lane: i,
                    from: vec![i],
                }
            })
            .collect()
    }

    /// Writes every file baked into and forgets them; what went wrong with each.
    pub fn write_all(&self) -> Vec<String> {
        let files = std::mem::take(&mut *self.files.lock().unwrap_or_else(|e| e.into_inner()));
        let mut names: Vec<_> = files.keys().cloned().collect();
        names.sort();
        names
            .into_iter()
            .filter_map(|path| {
                files[&path]
                    .write(&path)
                    .err()
                    .map(|e| format!("cannot write the point cloud {} ({e})", path.display()))
            })
            .collect()
    }
}

/// The share of its micropolygons' area a grid's point stands for: a point on the grid's
/// edge is shared with the next grid's (which bakes it again), half of it each, a corner's
/// a quarter; so the discs' areas sum to the surface's.
fn share(grid: &chiaro_vm::Grid, i: usize) -> f32 {
    let (nu, rows) = (grid.nu.max(1), grid.block_rows.max(1));
    let (iu, iv) = (i % nu, (i / nu) % rows);
    let half = |edge: bool| if edge { 0.5 } else { 1.0 };
    half(nu > 1 && (iu == 0 || iu == nu - 1)) * half(rows > 1 && (iv == 0 || iv == rows - 1))
}

/// The step from point `i` of the grid to its neighbour along `u` (or `v`), within its
/// block: a micropolygon's side there.
fn neighbour_step(at: &[Point3], grid: &chiaro_vm::Grid, i: usize, along_u: bool) -> Vector3 {
    let (nu, rows) = (grid.nu.max(1), grid.block_rows.max(1));
    let (iu, iv) = (i % nu, i / nu);
    let (a, b) = if along_u {
        match (iu + 1 < nu, iu > 0) {
            (true, _) => (i + 1, i),
            (false, true) => (i, i - 1),
            _ => return Vector3::default(),
        }
    } else {
        match ((iv + 1) % rows != 0, iv % rows != 0) {
            (true, _) if i + nu < at.len() => (i + nu, i),
            (_, true) => (i, i - nu),
            _ => return Vector3::default(),
        }
    };
    at[a] - at[b]
}

/// A point's, vector's or normal's value moved into the bake's space.
fn moved(kind: Type, v: [f32; 3], m: &Matrix4) -> [f32; 3] {
    let out = match kind {
        Type::Point => {
            let p = m.transform_point(Point3::from_slice(&v));
            Vector3::new(p.x, p.y, p.z)
        }
        Type::Normal => m
            .inverse()
            .map(|i| i.transpose())
            .unwrap_or(Matrix4::IDENTITY)
            .transform_vector(Vector3::from_slice(&v)),
        _ => m.transform_vector(Vector3::from_slice(&v)),
    };
    [out.x, out.y, out.z]
}
