//! The camera of RI spec §4.1.1: camera space (left-handed, looking down +z), the
//! projection to screen space, and screen space mapped through the screen window to NDC and
//! raster space. Matrices follow RenderMan's row vectors: `p · M`.

use chiaro_math::{Matrix4, Point3, Vector3};

/// How camera space projects to the screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `Projection "perspective" "fov" [degrees]`.
    Perspective { fov: f32 },
    /// `Projection "orthographic"`.
    Orthographic,
}

/// The camera options as a scene sets them.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraOptions {
    pub projection: Projection,
    /// `ScreenWindow left right bottom top`; `None` is the spec's default for the frame
    /// aspect ratio.
    pub screen_window: Option<[f32; 4]>,
    /// `FrameAspectRatio`; `None` is the resolution's.
    pub frame_aspect: Option<f32>,
    pub xres: usize,
    pub yres: usize,
    pub pixel_aspect: f32,
    /// `Clipping near far`.
    pub near: f32,
    pub far: f32,
    /// `ClippingPlane`s in camera space: a point on each and the normal pointing to the
    /// side that is clipped away.
    pub clipping_planes: Vec<(Point3, Vector3)>,
    /// `CropWindow xmin xmax ymin ymax`, in fractions of the image.
    pub crop: [f32; 4],
}

impl Default for CameraOptions {
    /// The spec's defaults: orthographic, 640×480 square pixels, clipping from epsilon to
    /// infinity.
    fn default() -> CameraOptions {
        CameraOptions {
            projection: Projection::Orthographic,
            screen_window: None,
            frame_aspect: None,
            xres: 640,
            yres: 480,
            pixel_aspect: 1.0,
            near: f32::EPSILON,
            far: f32::INFINITY,
            clipping_planes: Vec::new(),
            crop: [0.0, 1.0, 0.0, 1.0],
        }
    }
}

/// A camera ready to project: every space it defines, as matrices from camera space.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub camera_from_world: Matrix4,
    pub screen_from_camera: Matrix4,
    pub raster_from_screen: Matrix4,
    pub ndc_from_screen: Matrix4,
    /// The product of the two before it, kept since every point diced is projected by it.
    pub raster_from_camera: Matrix4,
    /// `[left, right, bottom, top]` actually used.
    pub screen_window: [f32; 4],
    pub xres: usize,
    pub yres: usize,
    pub near: f32,
    pub far: f32,
    /// As `CameraOptions::clipping_planes`.
    pub clipping_planes: Vec<(Point3, Vector3)>,
}

impl CameraOptions {
    /// The frame aspect ratio: as set, or from the resolution and pixel aspect.
    pub fn aspect(&self) -> f32 {
        self.frame_aspect
            .filter(|a| *a > 0.0)
            .unwrap_or_else(|| self.xres as f32 * self.pixel_aspect / self.yres.max(1) as f32)
    }

    /// The screen window: as set, or the spec's default (`[-a, a, -1, 1]` for a frame wider
    /// than tall, `[-1, 1, -1/a, 1/a]` otherwise).
    pub fn window(&self) -> [f32; 4] {
        self.screen_window.unwrap_or_else(|| {
            let a = self.aspect();
            if a >= 1.0 {
                [-a, a, -1.0, 1.0]
            } else {
                [-1.0, 1.0, -1.0 / a, 1.0 / a]
            }
        })
    }

    /// The camera for a world seen through `camera_from_world`.
    pub fn camera(&self, camera_from_world: Matrix4) -> Camera {
        let screen_from_camera = match self.projection {
            Projection::Perspective { fov } => Matrix4::perspective(f64::from(fov)),
            Projection::Orthographic => Matrix4::IDENTITY,
        };
        let [l, r, b, t] = self.window().map(f64::from);
        let (w, h) = (self.xres as f64, self.yres as f64);
        // NDC: x from 0 at the left of the window to 1 at the right, y from 0 at the top.
        let ndc_from_screen =
            Matrix4::translate(-l, -t, 0.0) * Matrix4::scale(1.0 / (r - l), 1.0 / (b - t), 1.0);
        let raster_from_screen = ndc_from_screen * Matrix4::scale(w, h, 1.0);
        Camera {
            camera_from_world,
            screen_from_camera,
            raster_from_screen,
            ndc_from_screen,
            raster_from_camera: screen_from_camera * raster_from_screen,
            screen_window: self.window(),
            xres: self.xres,
            yres: self.yres,
            near: self.near,
            far: self.far,
            clipping_planes: self.clipping_planes.clone(),
        }
    }

    /// The pixels `CropWindow` keeps: `[x0, y0, x1, y1)`, those whose index lies from
    /// `ceil(res · min)` to `ceil(res · max) - 1` (RI spec §4.1.1), at least one each way.
    pub fn crop_pixels(&self) -> [usize; 4] {
        let [a, b, c, d] = self.crop.map(|v| v.clamp(0.0, 1.0));
        // A hair below each product, so 0.6 · 380 in floats is still 228.
        let edge = |res: usize, f: f32| {
            (f64::from(res as u32) * f64::from(f) - 1e-4)
                .ceil()
                .max(0.0) as usize
        };
        let span = |lo: f32, hi: f32, res: usize| {
            let first = edge(res, lo).min(res.saturating_sub(1));
            let end = edge(res, hi).clamp(first + 1, res.max(1));
            (first, end)
        };
        let (x0, x1) = span(a, b, self.xres);
        let (y0, y1) = span(c, d, self.yres);
        [x0, y0, x1, y1]
    }
}

impl Camera {
    /// What a shadow map made from this camera carries (`chiaro_texture::ShadowMap`): the
    /// matrices from world space to camera space and to the screen, the screen window
    /// normalized to span −1 to 1 each way.
    pub fn shadow_views(&self) -> [chiaro_texture::Matrix; 2] {
        let [l, r, b, t] = self.screen_window.map(f64::from);
        let normalized = Matrix4::translate(-(l + r) * 0.5, -(b + t) * 0.5, 0.0)
            * Matrix4::scale(2.0 / (r - l), 2.0 / (t - b), 1.0);
        let screen = self.camera_from_world * self.screen_from_camera * normalized;
        [self.camera_from_world, screen].map(|m| m.m.map(|row| row.map(|x| x as f32)))
    }
    /// Whether the projection divides by depth (so nothing at or behind the eye plane can
    /// be projected), as `Projection "perspective"` does and `"orthographic"` does not.
    pub fn perspective(&self) -> bool {
        self.screen_from_camera.m[2][3] != 0.0
    }

    /// Whether a camera-space point is clipped away by a `ClippingPlane`.
    pub fn clipped(&self, p: Point3) -> bool {
        self.clipping_planes
            .iter()
            .any(|(at, n)| (p - *at).dot(*n) > 0.0)
    }

    /// A camera-space point in raster coordinates (x right, y down, in pixels); its depth
    /// is the camera-space z.
    pub fn to_raster(&self, p: Point3) -> Point3 {
        let r = self.raster_from_camera.transform_point(p);
        Point3::new(r.x, r.y, p.z)
    }

    /// The matrix taking points of a named camera-derived space to camera space (the
    /// shaders' "current"), or `None` for a name the camera does not define.
    pub fn space_to_camera(&self, name: &str) -> Option<Matrix4> {
        match name {
            "camera" | "current" | "eye" => Some(Matrix4::IDENTITY),
            "world" => Some(self.camera_from_world),
            "screen" => self.screen_from_camera.inverse(),
            "NDC" => (self.screen_from_camera * self.ndc_from_screen).inverse(),
            "raster" => self.raster_from_camera.inverse(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Point3, b: Point3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn a_perspective_camera_puts_the_axis_at_the_centre_and_the_fov_at_the_edges() {
        let opts = CameraOptions {
            projection: Projection::Perspective { fov: 90.0 },
            xres: 640,
            yres: 480,
            ..CameraOptions::default()
        };
        let cam = opts.camera(Matrix4::IDENTITY);
        assert_eq!(
            cam.screen_window,
            [-640.0 / 480.0, 640.0 / 480.0, -1.0, 1.0]
        );
        assert!(close(
            cam.to_raster(Point3::new(0.0, 0.0, 5.0)),
            Point3::new(320.0, 240.0, 5.0)
        ));
        // With fov 90 the shorter side (y) spans ±z: y = z is the top edge, raster y = 0.
        assert!(close(
            cam.to_raster(Point3::new(0.0, 2.0, 2.0)),
            Point3::new(320.0, 0.0, 2.0)
        ));
        // x grows to the right; the window's left edge is x = -a z.
        let a = 640.0 / 480.0;
        assert!(close(
            cam.to_raster(Point3::new(-a, 0.0, 1.0)),
            Point3::new(0.0, 240.0, 1.0)
        ));
    }

    #[test]
    fn an_orthographic_camera_maps_the_window_onto_the_image() {
        let opts = CameraOptions {
            screen_window: Some([-2.0, 2.0, -1.0, 1.0]),
            xres: 400,
            yres: 200,
            ..CameraOptions::default()
        };
        let cam = opts.camera(Matrix4::IDENTITY);
        assert!(close(
            cam.to_raster(Point3::new(-2.0, 1.0, 3.0)),
            Point3::new(0.0, 0.0, 3.0)
        ));
        assert!(close(
            cam.to_raster(Point3::new(1.0, -0.5, 3.0)),
            Point3::new(300.0, 150.0, 3.0)
        ));
    }

    #[test]
    fn named_spaces_come_back_to_camera_space() {
        let opts = CameraOptions {
            projection: Projection::Perspective { fov: 60.0 },
            ..CameraOptions::default()
        };
        let world = Matrix4::translate(0.0, 0.0, 5.0);
        let cam = opts.camera(world);
        let p = Point3::new(0.3, -0.2, 4.0);
        for space in ["raster", "NDC", "screen"] {
            let to = cam.space_to_camera(space).unwrap().inverse().unwrap();
            let back = cam
                .space_to_camera(space)
                .unwrap()
                .transform_point(to.transform_point(p));
            assert!(close(back, p), "{space}");
        }
        // A world point at the origin is 5 in front of the camera.
        let w = cam.space_to_camera("world").unwrap();
        assert!(close(
            w.transform_point(Point3::new(0.0, 0.0, 0.0)),
            Point3::new(0.0, 0.0, 5.0)
        ));
        assert!(cam.space_to_camera("nowhere").is_none());
    }
}
