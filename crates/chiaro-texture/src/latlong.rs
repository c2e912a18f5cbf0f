//! Latitude-longitude environment maps as the RI spec lays them out
//! (`MakeLatLongEnvironment`): longitude 0 at the left edge and 360° at the right, latitude
//! 90° at the top and −90° at the bottom, the direction of each point
//! `(cos lon · cos lat, sin lon · cos lat, sin lat)`. A direction's place is `s = lon / 2π`,
//! `t = 1/2 − lat / π`; its footprint comes from how the place moves with the direction
//! (the derivatives of the map, so a footprint across the seam at `s = 0` stays small).

use std::f32::consts::{PI, TAU};

use crate::lookup::Footprint;

/// The place of direction `d` in a lat-long map, if it is one (not zero, finite).
pub fn place(d: [f32; 3]) -> Option<[f32; 2]> {
    let n = unit(d)?;
    let lon = n[1].atan2(n[0]);
    let lat = n[2].clamp(-1.0, 1.0).asin();
    Some([(lon / TAU).rem_euclid(1.0), 0.5 - lat / PI])
}

/// The place of `d` and the footprint that its changes to the next point along `u` and
/// along `v` (`du`, `dv`) cover.
pub fn around(d: [f32; 3], du: [f32; 3], dv: [f32; 3]) -> Option<([f32; 2], Footprint)> {
    let at = place(d)?;
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let n = d.map(|x| x / length);
    // How s and t move with a change of the direction: the change's part across `n`,
    // over the length, turned into longitude and latitude.
    let rho = (n[0] * n[0] + n[1] * n[1]).sqrt().max(1e-6);
    let moved = |delta: [f32; 3]| {
        let along = n[0] * delta[0] + n[1] * delta[1] + n[2] * delta[2];
        let dn: [f32; 3] = std::array::from_fn(|k| (delta[k] - n[k] * along) / length);
        let dlon = (n[0] * dn[1] - n[1] * dn[0]) / (rho * rho);
        let dlat = dn[2] / rho;
        [dlon / TAU, -dlat / PI]
    };
    Some((at, Footprint::axes([moved(du), moved(dv)])))
}

/// The place at the middle of four directions and the footprint of their places, each
/// taken on the side of the seam at `s = 0` nearer the middle's.
pub fn corners(c: [[f32; 3]; 4]) -> Option<([f32; 2], Footprint)> {
    let units: Vec<[f32; 3]> = c.iter().map(|d| unit(*d)).collect::<Option<_>>()?;
    let middle = std::array::from_fn(|k| units.iter().map(|u| u[k]).sum::<f32>());
    let centre = place(middle)?;
    let mut at = [[0.0f32; 2]; 4];
    for (a, u) in at.iter_mut().zip(&units) {
        let [s, t] = place(*u)?;
        let ds = (s - centre[0] + 0.5).rem_euclid(1.0) - 0.5;
        *a = [centre[0] + ds, t];
    }
    let (footprint, _) = Footprint::corners(at);
    Some((centre, footprint))
}

/// `d` of unit length, if it has a length.
fn unit(d: [f32; 3]) -> Option<[f32; 3]> {
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    (length > 0.0 && length.is_finite()).then(|| d.map(|x| x / length))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direction(s: f32, t: f32) -> [f32; 3] {
        let (lon, lat) = (TAU * s, PI * (0.5 - t));
        [lon.cos() * lat.cos(), lon.sin() * lat.cos(), lat.sin()]
    }

    #[test]
    fn a_direction_is_placed_where_the_spec_draws_it() {
        let near =
            |a: [f32; 2], b: [f32; 2]| (a[0] - b[0]).abs() < 1e-5 && (a[1] - b[1]).abs() < 1e-5;
        assert!(near(place([1.0, 0.0, 0.0]).unwrap(), [0.0, 0.5]));
        assert!(near(place([0.0, 2.0, 0.0]).unwrap(), [0.25, 0.5]));
        assert!(near(place([-1.0, 0.0, 0.0]).unwrap(), [0.5, 0.5]));
        assert!(near(place([0.0, -1.0, 0.0]).unwrap(), [0.75, 0.5]));
        assert_eq!(place([0.0, 0.0, 3.0]).unwrap()[1], 0.0);
        assert_eq!(place([0.0, 0.0, -1.0]).unwrap()[1], 1.0);
        for (s, t) in [(0.1, 0.3), (0.6, 0.8), (0.97, 0.45)] {
            assert!(near(place(direction(s, t)).unwrap(), [s, t]), "{s} {t}");
        }
        assert!(place([0.0; 3]).is_none() && place([f32::NAN, 0.0, 1.0]).is_none());
    }

    #[test]
    fn a_footprint_follows_the_map_even_across_its_seam() {
        for (s, t) in [(0.3, 0.4), (0.999, 0.6), (0.0005, 0.5)] {
            let (h, k) = (1e-3, 2e-3);
            let d = direction(s, t);
            let (du, dv) = (direction(s + h, t), direction(s, t + k));
            let du = std::array::from_fn(|i| du[i] - d[i]);
            let dv = std::array::from_fn(|i| dv[i] - d[i]);
            let (_, f) = around(d, du, dv).unwrap();
            let want = Footprint::axes([[h, 0.0], [0.0, k]]);
            let (a, b) = (format!("{f:?}"), format!("{want:?}"));
            let close = f.near(&want, 1e-3);
            assert!(close, "at {s}: {a} against {b}");
        }
    }

    #[test]
    fn four_directions_across_the_seam_make_a_small_footprint() {
        let c = [(0.995, 0.5), (0.005, 0.5), (0.995, 0.51), (0.005, 0.51)]
            .map(|(s, t)| direction(s, t));
        let (centre, f) = corners(c).unwrap();
        assert!(centre[0] < 0.001 || centre[0] > 0.999, "{centre:?}");
        assert!(
            f.near(&Footprint::axes([[0.01, 0.0], [0.0, 0.01]]), 1e-2),
            "{f:?}"
        );
    }
}
