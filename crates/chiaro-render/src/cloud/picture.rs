//! A point cloud as a picture (`chiaro ptviewer --picture`): its points seen along one of
//! the axes of its space, each a disc of its own radius, the nearest in front, coloured by
//! the cloud's first colour channel (PRMan's ptviewer shows `_radiosity` so), else by its
//! normal (`0.5 + n / 2`). The picture frames the cloud's box with a margin of a point.

use super::file::{Cloud, Type};
use crate::film::Film;

/// Where a picture looks from: along which axis of the cloud's space, and from which side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct View {
    pub axis: usize,
    /// Whether the eye is on the axis's positive side, looking towards negative.
    pub from_positive: bool,
}

impl View {
    /// `x`, `-x`, `y`, `-y`, `z` or `-z`: the side of the cloud the eye is on.
    pub fn named(name: &str) -> Option<View> {
        let (sign, axis) = match name.strip_prefix('-') {
            Some(rest) => (false, rest),
            None => (true, name.strip_prefix('+').unwrap_or(name)),
        };
        let axis = ["x", "y", "z"].iter().position(|a| *a == axis)?;
        Some(View {
            axis,
            from_positive: sign,
        })
    }
}

/// The picture of `cloud` seen from `view`, `size` pixels across its longer side.
pub fn picture(cloud: &Cloud, view: View, size: usize) -> Film {
    // The eye looks along `forward`; the picture's up is the cloud's y (z when looking
    // along y) and its right `up × forward`, as a left-handed camera has them.
    let sign = if view.from_positive { -1.0 } else { 1.0 };
    let mut forward = [0.0f32; 3];
    forward[view.axis] = sign;
    let up = if view.axis == 1 {
        [0.0, 0.0, 1.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let right = [
        up[1] * forward[2] - up[2] * forward[1],
        up[2] * forward[0] - up[0] * forward[2],
        up[0] * forward[1] - up[1] * forward[0],
    ];
    let dot = |a: [f32; 3], f: &[f32]| a[0] * f[0] + a[1] * f[1] + a[2] * f[2];
    let colour = cloud
        .channels
        .iter()
        .position(|c| c.kind == Type::Color)
        .and_then(|i| cloud.channel(&cloud.channels[i].name))
        .map(|(at, _)| at);
    let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    let place = |f: &[f32]| [dot(right, f), dot(up, f)];
    for f in cloud.points() {
        let q = place(f);
        for k in 0..2 {
            lo[k] = lo[k].min(q[k] - f[6]);
            hi[k] = hi[k].max(q[k] + f[6]);
        }
    }
    let size = size.max(1);
    let (w_world, h_world) = ((hi[0] - lo[0]).max(1e-6), (hi[1] - lo[1]).max(1e-6));
    let scale = size as f32 / w_world.max(h_world);
    let (width, height) = if cloud.is_empty() {
        (size, size)
    } else {
        (
            ((w_world * scale).ceil() as usize).clamp(1, size),
            ((h_world * scale).ceil() as usize).clamp(1, size),
        )
    };
    let mut pixels = vec![[0.0f32; 4]; width * height];
    let mut nearest = vec![f32::NEG_INFINITY; width * height];
    for f in cloud.points() {
        let q = place(f);
        let depth = -dot(forward, f);
        let (cx, cy) = ((q[0] - lo[0]) * scale, (hi[1] - q[1]) * scale);
        let r = (f[6] * scale).max(0.5);
        let c = match colour {
            Some(at) => [f[at], f[at + 1], f[at + 2]],
            None => [0.5 + f[3] / 2.0, 0.5 + f[4] / 2.0, 0.5 + f[5] / 2.0],
        };
        let (x0, x1) = (
            (cx - r).floor().max(0.0) as usize,
            ((cx + r).ceil() as usize).min(width),
        );
        let (y0, y1) = (
            (cy - r).floor().max(0.0) as usize,
            ((cy + r).ceil() as usize).min(height),
        );
        for y in y0..y1 {
            for x in x0..x1 {
                let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
                let k = y * width + x;
                if dx * dx + dy * dy <= r * r && depth > nearest[k] {
                    nearest[k] = depth;
                    pixels[k] = [c[0], c[1], c[2], 1.0];
                }
            }
        }
    }
    Film {
        width,
        height,
        origin: (0, 0),
        pixels,
        extra: Vec::new(),
        channels: Vec::new(),
        depth: None,
        deep: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cloud::file::Channel;

    #[test]
    fn the_nearest_point_shows_in_its_colour() {
        // Two points one behind the other along z, red in front (z = 1), green behind.
        let cloud = Cloud {
            channels: vec![Channel {
                name: "_radiosity".into(),
                kind: Type::Color,
            }],
            data: vec![
                0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, //
                0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0,
            ],
        };
        let film = picture(&cloud, View::named("z").unwrap(), 8);
        assert_eq!((film.width, film.height), (8, 8));
        assert_eq!(film.pixels[4 * 8 + 4], [1.0, 0.0, 0.0, 1.0]);
        let behind = picture(&cloud, View::named("-z").unwrap(), 8);
        assert_eq!(behind.pixels[4 * 8 + 4], [0.0, 1.0, 0.0, 1.0]);
        assert_eq!(film.pixels[0], [0.0; 4], "the disc's corner is empty");
        assert_eq!(View::named("w"), None);
    }
}
