//! The options of a frame (RI spec §4.1): resolution, exposure, quantization, displays and
//! the imager, with the spec's defaults.

use chiaro_vm::{Answer, Instance};

use crate::camera::CameraOptions;
use crate::filter::Filter;

/// `Exposure gain gamma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exposure {
    pub gain: f32,
    pub gamma: f32,
}

/// `Quantize "rgba" one min max dither`: how colour (or depth) becomes integers; `one == 0`
/// keeps floats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantize {
    pub one: i32,
    pub min: i32,
    pub max: i32,
    pub dither: f32,
}

/// One `Display` request.
#[derive(Clone, Debug, PartialEq)]
pub struct Display {
    /// The file name, `+` removed.
    pub name: String,
    /// The driver: `file`, `tiff`, `png`, `framebuffer`...
    pub driver: String,
    /// `rgb`, `rgba`, `a`, `z`...
    pub mode: String,
    /// The `"string type"` parameter: the sample type of a float format (EXR's `half` or
    /// `float`), kept as written so the driver can name a value it does not know.
    pub sample_type: Option<String>,
    /// The display's own `"quantize" [zero one min max]` (and `"dither"`), over the frame's.
    pub quantize: Option<Quantize>,
}

/// Everything a frame's film needs to know.
#[derive(Clone, Debug)]
pub struct FrameOptions {
    /// Resolution, projection, screen window, clipping.
    pub camera: CameraOptions,
    /// `PixelSamples x y`.
    pub pixel_samples: (usize, usize),
    pub filter: Filter,
    /// `Option "limits" "gridsize"`.
    pub grid_size: usize,
    /// `Option "limits" "bucketsize"` (square buckets: the first number). 32 by default,
    /// as Pixie has it (PRMan's is 16): the pictures are the same whatever the size, and
    /// at 32 fewer grids reach several buckets and a bucket's filter margin is a smaller
    /// share of its samples (a sixth less time on `spheres_10k`, no more memory).
    pub bucket_size: usize,
    /// `Option "limits" "eyesplits"`: how often a piece crossing the eye plane is split
    /// before it is culled.
    pub eye_splits: u32,
    /// `Option "trace" "maxdepth"` (AIR's `Option "render" "max_raylevel"`): the most rays
    /// in a row.
    pub max_ray_depth: u32,
    /// `Hider "raytrace"`: what each pixel sample sees is found by a camera ray
    /// (`rays::camera`), not by the REYES hider.
    pub raytraced: bool,
    /// `Hider "photon" "emit" n`: the frame sends `n` photons into its surfaces' photon
    /// map files and renders no picture.
    pub photons: Option<u32>,
    /// `Option "statistics" "endofframe"`: print what each frame did.
    pub statistics: bool,
    pub exposure: Exposure,
    pub color: Quantize,
    /// `Quantize "z"`: floats unless asked.
    pub depth: Quantize,
    pub displays: Vec<Display>,
    /// The `Imager` shader with its parameters, found when the request was read.
    pub imager: Option<Instance>,
    /// `Option "searchpath" "texture"`: folders a texture's name is looked for in, after
    /// the working folder and before the scene's own.
    pub texture_path: Vec<String>,
    /// `Option "shadow" "bias"`: the bias of shadow-map lookups that give none.
    pub shadow_bias: Option<f32>,
    /// `Option "limits" "deepshadowerror"`: how far a deep shadow map's compressed
    /// functions may stray from the light its texels' samples let through (PRMan's
    /// default, 0.01).
    pub deep_shadow_error: f32,
    /// `Option "limits" "texturememory"` (given in KB, held in bytes): the most memory the
    /// tiles of the world's made textures take.
    pub texture_memory: usize,
}

impl Default for FrameOptions {
    fn default() -> FrameOptions {
        FrameOptions {
            camera: CameraOptions::default(),
            pixel_samples: (2, 2),
            filter: Filter::default(),
            grid_size: 256,
            bucket_size: 32,
            eye_splits: crate::plan::EYE_SPLITS,
            max_ray_depth: crate::visibility::MAX_DEPTH,
            raytraced: false,
            photons: None,
            statistics: false,
            exposure: Exposure {
                gain: 1.0,
                gamma: 1.0,
            },
            color: Quantize {
                one: 255,
                min: 0,
                max: 255,
                dither: 0.5,
            },
            depth: Quantize {
                one: 0,
                min: 0,
                max: 0,
                dither: 0.0,
            },
            displays: Vec::new(),
            imager: None,
            texture_path: Vec::new(),
            shadow_bias: None,
            deep_shadow_error: 0.01,
            texture_memory: crate::textures::TEXTURE_MEMORY,
        }
    }
}

impl FrameOptions {
    /// The answer to `option(name, ...)` in a shader.
    pub fn answer(&self, name: &str) -> Option<Answer> {
        match name {
            "Format" => Some(Answer::Floats(vec![
                self.camera.xres as f32,
                self.camera.yres as f32,
                self.camera.pixel_aspect,
            ])),
            "FrameAspectRatio" => Some(Answer::Floats(vec![self.camera.aspect()])),
            "Clipping" => Some(Answer::Floats(vec![self.camera.near, self.camera.far])),
            _ => None,
        }
    }

    /// The displays to write: the ones asked for, or `chiaro.tif` as PRMan writes
    /// `ri.pic` when a scene names none.
    pub fn outputs(&self) -> Vec<Display> {
        if self.displays.is_empty() {
            vec![Display {
                name: "chiaro.tif".into(),
                driver: "file".into(),
                mode: "rgba".into(),
                sample_type: None,
                quantize: None,
            }]
        } else {
            self.displays.clone()
        }
    }
}
