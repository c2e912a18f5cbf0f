//! Directions within a cone around an axis, for the rays `gather` casts and those of
//! `trace` and `transmission` given `"samples"` and `"samplecone"`: a point of the unit
//! square (a stratified sample, `hammersley.rs`) taken to a direction, spread evenly over
//! the cone's solid angle or as the cosine of its angle to the axis.

/// How the rays spread over the cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Spread {
    Cosine,
    Uniform,
}

/// A unit direction within the cone of `cos_max` around `w` (with `u`, `v` across it) for
/// the point `(s, t)` of the unit square.
pub(super) fn in_cone(
    frame: [[f32; 3]; 3],
    cos_max: f32,
    spread: Spread,
    (s, t): (f32, f32),
) -> [f32; 3] {
    let cos = match spread {
        Spread::Uniform => 1.0 - s * (1.0 - cos_max),
        // Cosine-weighted: sin² θ is uniform up to the cone's, a hemisphere at most.
        Spread::Cosine => {
            let c = cos_max.max(0.0);
            (1.0 - s * (1.0 - c * c)).max(0.0).sqrt()
        }
    };
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * t;
    let (a, b) = (sin * phi.cos(), sin * phi.sin());
    let [u, v, w] = frame;
    std::array::from_fn(|k| a * u[k] + b * v[k] + cos * w[k])
}

/// `w` of unit length with two unit vectors across it; `None` for no direction.
pub(crate) fn frame_around(d: [f32; 3]) -> Option<[[f32; 3]; 3]> {
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if !(length > 0.0 && length.is_finite()) {
        return None;
    }
    let w = d.map(|x| x / length);
    let a = if w[0].abs() > 0.9 {
        [0.0, 1.0, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let cross = |a: [f32; 3], b: [f32; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let u = cross(a, w);
    let ul = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = u.map(|x| x / ul);
    Some([u, cross(w, u), w])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hammersley;

    fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[test]
    fn directions_stay_in_their_cone_and_cover_it() {
        let axes = frame_around([0.0, 0.0, 2.0]).expect("a direction");
        assert_eq!(axes[2], [0.0, 0.0, 1.0]);
        let cos_max = 0.5f32;
        for spread in [Spread::Cosine, Spread::Uniform] {
            let mut least = 1.0f32;
            for i in 0..64 {
                let d = in_cone(axes, cos_max, spread, hammersley::base(i, 64));
                assert!((dot(d, d) - 1.0).abs() < 1e-5);
                let c = dot(d, axes[2]);
                assert!(c >= cos_max - 1e-5, "{c}");
                least = least.min(c);
            }
            assert!(least < 0.55, "the samples reach the cone's edge: {least}");
        }
    }

    #[test]
    fn cosine_spread_has_the_mean_cosine_of_the_cosine_distribution() {
        // Over a hemisphere, a cosine-weighted direction's mean cos θ is 2/3; a uniform
        // one's is 1/2.
        let axes = frame_around([0.3, -0.2, 0.9]).expect("a direction");
        let mean = |spread| {
            (0..1024)
                .map(|i| {
                    dot(
                        in_cone(axes, 0.0, spread, hammersley::base(i, 1024)),
                        axes[2],
                    )
                })
                .sum::<f32>()
                / 1024.0
        };
        assert!((mean(Spread::Cosine) - 2.0 / 3.0).abs() < 1e-3);
        assert!((mean(Spread::Uniform) - 0.5).abs() < 1e-3);
    }

    #[test]
    fn no_direction_has_no_frame() {
        assert!(frame_around([0.0; 3]).is_none());
        assert!(frame_around([f32::NAN, 0.0, 1.0]).is_none());
    }
}
