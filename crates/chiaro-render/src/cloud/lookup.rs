//! `texture3d(file, P, N, "name", value, ...)`: the values of a point cloud's channels at a
//! point, blended from the cloud's points nearest it that face its way.
//!
//! The nearest points (at most `NEAREST`, within twice the cloud's largest radius or the
//! call's `"filterradius"` times `"filterscale"`, whichever is more) each weigh
//! `(1 − d²/h²)²`, `h²` twice the farthest one's squared distance (or the filter's radius
//! where that is more): a kernel as wide as the points are sparse there, so the thin
//! micropolygons at a sphere's pole, whose discs are small for how far apart they lie,
//! still reach the points between them. A point counts only where its normal is on the
//! side of the query's: the two faces of a thin wall do not mix. Where no point is near,
//! the values are 0 and so is the result; else the result is 1.

use chiaro_math::{Matrix4, Point3, Vector3};
use chiaro_vm::RendererCall;

use super::Loaded;
use crate::calls::visited;

/// How many of the nearest points a look-up blends at most.
const NEAREST: usize = 8;

/// Answers the call from `cloud`, positions moved into its space by `to_cloud`; what
/// cannot be answered is said.
pub(crate) fn texture3d(call: &mut RendererCall<'_>, loaded: &Loaded, to_cloud: &Matrix4) {
    let n = call.grid.len();
    let (Some((_, p)), normal) = (call.args.get(1), call.args.get(2).map(|(_, s)| *s)) else {
        return;
    };
    let p = *p;
    let mut radius = 0.0f32;
    let mut scale = 1.0f32;
    let mut wanted: Vec<(usize, usize, usize)> = Vec::new();
    for i in (3..call.args.len()).step_by(2) {
        let (Some(Some(name)), Some((layout, value))) = (call.strings.get(i), call.args.get(i + 1))
        else {
            continue;
        };
        match name.as_str() {
            "filterradius" => radius = value.at(0, 0),
            "filterscale" => scale = value.at(0, 0),
            "coordsystem" | "maxdepth" => {}
            _ => match loaded.cloud.channel(name) {
                Some((at, kind)) if kind.comps() == layout.comps => {
                    wanted.push((i + 1, at, kind.comps()))
                }
                Some((_, kind)) => call.said.push(format!(
                    "texture3d() reads \"{name}\", a {} in this cloud, into a value of {} floats: it is left as it was",
                    kind.name(),
                    layout.comps
                )),
                None => call.said.push(format!(
                    "texture3d() finds no channel \"{name}\" in this cloud (it has {}): it is left as it was",
                    super::file::names(&loaded.cloud.channels)
                )),
            },
        }
    }
    let normals = to_cloud
        .inverse()
        .map(|m| m.transpose())
        .unwrap_or(Matrix4::IDENTITY);
    let mut outputs: Vec<Vec<f32>> = wanted.iter().map(|(_, _, c)| vec![0.0; c * n]).collect();
    let mut found = vec![0.0f32; n];
    let mut near = Vec::with_capacity(NEAREST);
    let reach = (2.0 * loaded.max_radius).max(radius * scale);
    let points = loaded.tree.items();
    let stride = loaded.cloud.stride();
    for lane in visited(call.lanes) {
        let q = to_cloud.transform_point(Point3::from_slice(&p.get::<3>(lane)));
        let facing = normal
            .map(|s| {
                normals
                    .transform_vector(Vector3::from_slice(&s.get::<3>(lane)))
                    .normalize()
            })
            .unwrap_or_default();
        near.clear();
        loaded
            .tree
            .nearest([q.x, q.y, q.z], NEAREST, reach, &mut near);
        let farthest = near.iter().map(|(d2, _)| *d2).fold(0.0, f32::max);
        let h2 = (2.0 * farthest).max(radius * radius * scale * scale);
        let mut sum = 0.0f32;
        for (d2, index) in &near {
            let at = points[*index].index as usize * stride;
            let point = &loaded.cloud.data[at..at + stride];
            let nn = Vector3::new(point[3], point[4], point[5]);
            if facing.dot(nn) < 0.0 {
                continue;
            }
            let x = 1.0 - d2 / h2;
            if x <= 0.0 {
                continue;
            }
            let w = x * x;
            sum += w;
            for (out, (_, from, comps)) in outputs.iter_mut().zip(&wanted) {
                for k in 0..*comps {
                    out[k * n + lane] += w * point[from + k];
                }
            }
        }
        if sum > 0.0 {
            found[lane] = 1.0;
            for (out, (_, _, comps)) in outputs.iter_mut().zip(&wanted) {
                for k in 0..*comps {
                    out[k * n + lane] /= sum;
                }
            }
        }
    }
    if let Some((layout, out)) = call.result.as_mut() {
        let plane = layout.plane(n);
        for lane in visited(call.lanes) {
            out[lane.min(plane.saturating_sub(1))] = found[lane];
        }
    }
    call.outputs.extend(
        wanted
            .iter()
            .zip(outputs)
            .map(|((arg, _, _), values)| (*arg, values)),
    );
}
