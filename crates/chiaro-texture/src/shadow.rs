//! Depth-map shadows (RI spec §15.7.3): a map of the depth, from a light's camera, of the
//! nearest surface at each texel, with the two matrices that place a world-space point in
//! it, as PRMan's shadow maps carry them: world to the map's camera (whose `z` is the depth
//! the map holds) and world to its screen, normalized so the screen window spans −1 to 1
//! (`s = (x + 1) / 2`, `t = (1 − y) / 2`). A lookup is percentage-closer filtering: the
//! share of stratified samples over the point's footprint in the map where the map holds
//! something nearer than the point, less a bias, so a surface does not shadow itself.

use crate::decode::Image;

/// A 4 × 4 matrix that points (as rows, `p · M`) are multiplied by.
pub type Matrix = [[f32; 4]; 4];

/// A shadow map: depths (rows top to bottom), and its matrices from world space.
#[derive(Clone, Debug)]
pub struct ShadowMap {
    width: usize,
    height: usize,
    depth: Vec<f32>,
    to_camera: Matrix,
    to_screen: Matrix,
}

impl ShadowMap {
    /// The map of a file's image: its first channel, and the matrices the file carries.
    pub fn new(image: Image) -> Result<ShadowMap, String> {
        let Some([to_camera, to_screen]) = image.shadow else {
            return Err("it is no shadow map (it carries no camera matrices)".to_owned());
        };
        let depth = image.data.iter().step_by(image.channels).copied().collect();
        Ok(ShadowMap {
            width: image.width,
            height: image.height,
            depth,
            to_camera,
            to_screen,
        })
    }

    pub fn resolution(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The matrices from world space to the map's camera and to its screen.
    pub fn matrices(&self) -> [Matrix; 2] {
        [self.to_camera, self.to_screen]
    }

    /// Where a world-space point falls in the map, and its depth from the map's camera;
    /// `None` behind the camera.
    pub fn place(&self, p: [f32; 3]) -> Option<([f32; 2], f32)> {
        let z = apply(&self.to_camera, p)[2];
        let [x, y, _, w] = apply(&self.to_screen, p);
        (w > 0.0 && z > 0.0).then(|| ([(x / w + 1.0) * 0.5, (1.0 - y / w) * 0.5], z))
    }

    /// The share of `samples` points spread evenly over the box `half` either side of `st`
    /// (in `s` and `t`) where the map holds a surface nearer than `z - bias`; each point
    /// jittered within its stratum by `seed`. Outside the map nothing shadows.
    pub fn occlusion(
        &self,
        st: [f32; 2],
        half: [f32; 2],
        z: f32,
        bias: f32,
        samples: usize,
        seed: u32,
    ) -> f32 {
        let side = (samples.max(1) as f32).sqrt().ceil() as usize;
        let mut hidden = 0;
        let mut state = seed.wrapping_mul(0x9e37_79b9) ^ 0x85eb_ca6b;
        for j in 0..side {
            for i in 0..side {
                let (a, b) = (next(&mut state), next(&mut state));
                let s = st[0] + half[0] * (2.0 * (i as f32 + a) / side as f32 - 1.0);
                let t = st[1] + half[1] * (2.0 * (j as f32 + b) / side as f32 - 1.0);
                if self.depth_at(s, t).is_some_and(|d| d < z - bias) {
                    hidden += 1;
                }
            }
        }
        hidden as f32 / (side * side) as f32
    }

    /// The depth the map holds at `(s, t)`, if that is inside it.
    fn depth_at(&self, s: f32, t: f32) -> Option<f32> {
        let (x, y) = (
            (s * self.width as f32).floor(),
            (t * self.height as f32).floor(),
        );
        let inside = x >= 0.0 && y >= 0.0 && x < self.width as f32 && y < self.height as f32;
        inside.then(|| self.depth[y as usize * self.width + x as usize])
    }
}

/// `p · M` for a point, all four coordinates.
pub fn apply(m: &Matrix, p: [f32; 3]) -> [f32; 4] {
    std::array::from_fn(|k| p[0] * m[0][k] + p[1] * m[1][k] + p[2] * m[2][k] + m[3][k])
}

/// A number in [0, 1) from a small generator's state.
fn next(state: &mut u32) -> f32 {
    *state ^= *state << 13;
    *state ^= *state >> 17;
    *state ^= *state << 5;
    (*state >> 8) as f32 / (1u32 << 24) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map from a camera at the origin looking down +z with a screen of ±1 at z = 1:
    /// a square of depth 2 over the left half, nothing (far) over the right.
    fn map() -> ShadowMap {
        let identity = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        // Perspective: x and y over z.
        let screen = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, 0.0],
        ];
        let mut image = Image::from_fn(64, 64, 1, |x, _| vec![if x < 32 { 2.0 } else { f32::MAX }]);
        image.shadow = Some([identity, screen]);
        ShadowMap::new(image).unwrap()
    }

    #[test]
    fn a_point_behind_what_the_map_holds_is_in_shadow() {
        let m = map();
        let (st, z) = m.place([-1.0, 0.5, 4.0]).unwrap();
        assert!((st[0] - 0.375).abs() < 1e-6 && (st[1] - 0.4375).abs() < 1e-6 && z == 4.0);
        assert_eq!(m.occlusion(st, [0.0; 2], z, 0.05, 16, 7), 1.0);
        // In front of the square, or beside it: lit.
        let (st, z) = m.place([-0.5, 0.0, 1.0]).unwrap();
        assert_eq!(m.occlusion(st, [0.0; 2], z, 0.05, 16, 7), 0.0);
        let (st, z) = m.place([2.0, 0.0, 4.0]).unwrap();
        assert_eq!(m.occlusion(st, [0.0; 2], z, 0.05, 16, 7), 0.0);
        assert!(m.place([0.0, 0.0, -1.0]).is_none());
    }

    #[test]
    fn a_footprint_across_the_edge_is_shadowed_by_the_share_it_covers() {
        let m = map();
        // Centred on the square's edge (s = 0.5), a quarter of the map wide: half hidden.
        let v = m.occlusion([0.5, 0.5], [0.125, 0.125], 4.0, 0.05, 256, 3);
        assert!((v - 0.5).abs() < 0.07, "{v}");
        let v = m.occlusion([0.375, 0.5], [0.25, 0.1], 4.0, 0.05, 256, 3);
        assert!((v - 0.75).abs() < 0.07, "{v}");
    }
}
