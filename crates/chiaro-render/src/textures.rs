//! `texture()` (RI spec §15.7.1) and `environment()` on latitude-longitude maps (§15.7.2):
//! the texture a shader names, found through `Option "searchpath" "texture"` and the
//! scene's own folders, opened once a world (`chiaro_texture::Files`; a made texture read
//! a tile at a time as lookups need them, within `Option "limits" "texturememory"`,
//! `chiaro_texture::TileCache`), and looked up over the footprint each point covers in it:
//! the grid's differences of `s` and `t` to the next point along `u` and along `v` (what a
//! micropolygon spans), or the four corners the call gives. So a texture is as sharp as the
//! shading rate lets it be, and its detail finer than a micropolygon filters to its mean
//! instead of flickering.
//!
//! Of the optional parameters, `"blur"`, `"sblur"`, `"tblur"`, `"width"`, `"swidth"`,
//! `"twidth"`, `"fill"` (per point), `"filter"` (`"box"`, `"gaussian"`) and `"lerp"` are
//! heeded; `"samples"` asks nothing of this filter (its probes follow the footprint) and is
//! said so, once, as are names it does not know. A file read directly (not made by
//! `MakeTexture` or a texture tool) wraps `"periodic"`, as BMRT read plain TIFFs.
//!
//! `environment()`'s footprint is where the grid's differences of its direction fall on
//! the map, lat-long or cube-face as the file says (`chiaro_texture::Environment`), or its
//! four directions'. Environment maps are cached apart from textures, so one file read both
//! ways wraps as each needs.
//!
//! `shadow()` is percentage-closer filtering of a shadow map (`chiaro_texture::ShadowMap`,
//! which a frame displaying `"shadow"` writes, or a deep one of `"deepshad"`) over where the
//! grid's differences of `P` fall in the map, in a float or per colour channel.
//!
//! `MakeTexture`, `MakeLatLongEnvironment`, `MakeCubeFaceEnvironment` and `MakeShadow`
//! write their maps into the output folder, as displays are written, where lookups then
//! find them (after the working folder, before the search path). `MakeBump` and `bump()`
//! are obsolete (RI 3.2) and said to be.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use chiaro_math::{Matrix4, Point3};
use chiaro_ri::{Ctx, ParamList};
use chiaro_texture::{
    Environment, Files, Filter, Footprint, Image, Kind, Lookup, MipMap, Resample, ShadowMap,
    TileCache, Wrap,
};
use chiaro_vm::{Answer, Grid, Plane, RendererCall, Src};

use crate::calls::{optional, visited};

/// How much memory the tiles of a world's textures take at most where
/// `Option "limits" "texturememory"` says nothing: 256 MB.
pub(crate) const TEXTURE_MEMORY: usize = 256 << 20;

/// What a `Make...` request makes: a texture of the given wrap modes, a lat-long
/// environment map, a cube-face one of six pictures seen with a field of view (degrees),
/// or a shadow map of a depth picture.
pub(crate) enum Made<'a> {
    Texture([&'a str; 2]),
    LatLong,
    Cube(f32),
    Shadow,
}

/// The textures of the world being rendered, the folder textures are made in, the scenes'
/// folders to look in, and the file each name was found to mean (a grid's call looks once,
/// not in every folder again).
pub struct Texturing {
    files: Files<MipMap>,
    /// The tiles of the made textures and environment maps read so far, within `memory`
    /// bytes.
    tiles: Arc<TileCache>,
    memory: usize,
    environments: Files<Environment>,
    shadows: Files<ShadowMap>,
    made: PathBuf,
    scenes: Vec<PathBuf>,
    found: Mutex<HashMap<String, Option<PathBuf>>>,
    /// What shaders `bake()` this world, written when it ends.
    pub(crate) baked: crate::bakefile::Samples,
    /// The point clouds this world bakes (`bake3d()`) and reads.
    pub(crate) clouds: crate::cloud::Clouds,
}

impl Texturing {
    /// Textures made in (and read from) the output folder `made`.
    pub fn new(made: &Path) -> Texturing {
        Texturing {
            files: Files::new(),
            tiles: Arc::new(TileCache::new(TEXTURE_MEMORY)),
            memory: TEXTURE_MEMORY,
            environments: Files::new(),
            shadows: Files::new(),
            made: made.to_owned(),
            scenes: Vec::new(),
            found: Mutex::default(),
            baked: Default::default(),
            clouds: Default::default(),
        }
    }

    /// Looks in `folder` too, after the search path (a scene's own folder).
    pub fn add_scene_folder(&mut self, folder: &Path) {
        if !self.scenes.iter().any(|s| s == folder) {
            self.scenes.push(folder.to_owned());
        }
    }

    /// Forgets the files read: the next world reads them again (a pass before it may have
    /// written them).
    pub fn forget(&mut self) {
        self.files = Files::new();
        self.tiles = Arc::new(TileCache::new(self.memory));
        self.environments = Files::new();
        self.shadows = Files::new();
        self.found = Mutex::default();
    }

    /// Holds the tiles of the next world's textures within `bytes` (`Option "limits"
    /// "texturememory"`), forgetting what was read.
    pub fn hold_within(&mut self, bytes: usize) {
        self.memory = bytes;
        self.forget();
    }

    /// The texture in a file, wrapping periodically where the file says nothing.
    fn open_texture(&self, file: &Path) -> Result<MipMap, String> {
        MipMap::open(file, [Wrap::Periodic; 2], &self.tiles)
    }

    /// What the tile cache has read this world.
    pub fn tile_stats(&self) -> chiaro_texture::TileStats {
        self.tiles.stats()
    }

    /// Where a file the renderer makes by `name` goes: in the output folder, unless the
    /// name is a path of its own.
    pub(crate) fn output_file(&self, name: &str) -> PathBuf {
        self.made.join(name)
    }

    /// Where a file a frame made earlier (a cache, a photon map) is read from: found as a
    /// texture is (`find`), else beside the frame's pictures, where it would be written.
    pub(crate) fn made_file(&self, name: &str, path: &[String]) -> PathBuf {
        self.find(name, path)
            .unwrap_or_else(|| self.output_file(name))
    }

    /// The file a texture's name means: the name itself where it is a path that exists,
    /// else the first of the output folder, the folders of `path` (the search path) and
    /// the scenes' folders that holds it.
    pub(crate) fn find(&self, name: &str, path: &[String]) -> Option<PathBuf> {
        let mut found = self.found.lock().unwrap_or_else(PoisonError::into_inner);
        found
            .entry(name.to_owned())
            .or_insert_with(|| self.look_for(name, path))
            .clone()
    }

    /// `find`, looking: only files are found (an empty name would find a folder).
    fn look_for(&self, name: &str, path: &[String]) -> Option<PathBuf> {
        let own = Path::new(name);
        if name.is_empty() {
            return None;
        }
        if own.is_absolute() || own.is_file() {
            return own.is_file().then(|| own.to_owned());
        }
        std::iter::once(self.made.clone())
            .chain(path.iter().map(PathBuf::from))
            .chain(self.scenes.iter().cloned())
            .map(|folder| folder.join(name))
            .find(|p| p.is_file())
    }

    /// The depth map `name` (a shadow map, found as textures are and read once), for a
    /// blobby's repelling plane; why not where it cannot be had.
    pub(crate) fn depth_map(
        &self,
        name: &str,
        path: &[String],
    ) -> Result<Arc<Result<ShadowMap, String>>, String> {
        let file = self
            .find(name, path)
            .ok_or_else(|| format!("no such file (looked in {})", self.places(path)))?;
        let loaded = self.shadows.get_with(&file, ShadowMap::open);
        match loaded.as_ref() {
            Ok(map) if map.is_deep() => Err("a deep shadow map holds no one depth".to_owned()),
            Ok(_) => Ok(loaded),
            Err(why) => Err(format!("cannot read \"{}\": {why}", file.display())),
        }
    }

    /// What the file `name` means was made into by `make` (cached in `files`), for a call
    /// of `call.function`; where it is not found or cannot be read, that is said once for
    /// the call with what it gives `instead`, and `None`.
    fn open<T>(
        &self,
        call: &mut RendererCall<'_>,
        files: &Files<T>,
        name: &str,
        path: &[String],
        load: impl FnOnce(&Path) -> Result<T, String>,
        instead: &str,
    ) -> Option<Arc<Result<T, String>>> {
        let function = call.function;
        let Some(file) = self.find(name, path) else {
            call.said.push(format!(
                "{function}() finds no \"{name}\" (looked in {}): {instead}",
                self.places(path)
            ));
            return None;
        };
        let loaded = files.get_with(&file, load);
        if let Err(why) = loaded.as_ref() {
            call.said.push(format!(
                "{function}() cannot read \"{}\" ({why}): {instead}",
                file.display()
            ));
            return None;
        }
        Some(loaded)
    }

    /// Answers `texture(name[channel], ...)` into the call's result (float or colour):
    /// zero where the file cannot be found or read, said once with the reason.
    pub(crate) fn texture(&self, call: &mut RendererCall<'_>, path: &[String]) -> bool {
        let Some((at, count)) = Coordinates::of(call) else {
            call.said.push(
                "texture() without `s` and `t` here reads nothing: the result is 0".to_owned(),
            );
            zero(call);
            return true;
        };
        let grid = call.grid;
        let load = |file: &Path| self.open_texture(file);
        self.look_up(call, path, count, (&self.files, load), |map, i| {
            let (st, footprint) = at.footprint(grid, i);
            Some((map, st, footprint))
        })
    }

    /// Answers `environment(name[channel], R)` (or its four-direction form) from a
    /// latitude-longitude map (`chiaro_texture::latlong`), `R` in the space the shader
    /// gives it in; a file not made as one is read as one, periodic across.
    pub(crate) fn environment(&self, call: &mut RendererCall<'_>, path: &[String]) -> bool {
        let given = fixed(call);
        let grid = call.grid;
        let count = given.len();
        let step = |d: &Src<'_>, i: usize, along_u: bool| -> [f32; 3] {
            std::array::from_fn(|k| difference(d, k, grid, i, along_u))
        };
        let files = (&self.environments, |file: &Path| {
            Environment::open(file, &self.tiles)
        });
        match given.as_slice() {
            [r] => self.look_up(call, path, count, files, |map, i| {
                map.around(r.get::<3>(i), step(r, i, true), step(r, i, false))
            }),
            [r1, r2, r3, r4] => self.look_up(call, path, count, files, |map, i| {
                map.corners([r1, r2, r3, r4].map(|r| r.get::<3>(i)))
            }),
            _ => false,
        }
    }

    /// The environment map `name`, found as textures are and read once, for the
    /// directions of rays that meet nothing (`occlusion()`'s and `indirectdiffuse()`'s);
    /// `None` (said, as the call's, with what it does `instead`) where it cannot be had.
    pub(crate) fn environment_map(
        &self,
        call: &mut RendererCall<'_>,
        (name, path): (&str, &[String]),
        instead: &str,
    ) -> Option<Arc<Result<Environment, String>>> {
        let load = |file: &Path| Environment::open(file, &self.tiles);
        self.open(call, &self.environments, name, path, load, instead)
    }

    /// Answers a lookup into the call's result (float or colour) from the file its first
    /// argument names, made by `load` into what `files` caches: the coordinates take
    /// `count` arguments after the name, and `at` gives each point the pyramid it reads,
    /// its place there and its footprint (`None`: the point reads nothing). Zero where the
    /// file cannot be found or read, said once with the reason.
    fn look_up<T>(
        &self,
        call: &mut RendererCall<'_>,
        path: &[String],
        count: usize,
        (files, load): (&Files<T>, impl FnOnce(&Path) -> Result<T, String>),
        at: impl for<'m> Fn(&'m T, usize) -> Option<(&'m MipMap, [f32; 2], Footprint)>,
    ) -> bool {
        let Some(Some(name)) = call.strings.first().cloned() else {
            return false;
        };
        let n = call.grid.len();
        let lanes = visited(call.lanes);
        let first = call.channels.first().copied().unwrap_or(0) as usize;
        let (lookup, per_point) = options(call, count, first);
        zero(call);
        let Some(loaded) = self.open(call, files, &name, path, load, "the result is 0") else {
            return true;
        };
        let Ok(file) = loaded.as_ref() else {
            return true;
        };
        let Some((layout, out)) = call.result.as_mut() else {
            return true;
        };
        let (plane, comps) = (layout.plane(n), layout.comps.min(3));
        let mut texel = [0.0f32; 3];
        for &lane in &lanes {
            let Some((map, st, footprint)) = at(file, lane) else {
                continue;
            };
            let lookup = per_point.at(lookup, lane);
            map.filtered(st, footprint, &lookup, &mut texel[..comps]);
            for (k, v) in texel[..comps].iter().enumerate() {
                out[k * plane + lane] = *v;
            }
        }
        let function = call.function;
        for problem in self.tiles.problems() {
            call.said.push(format!("{function}(): {problem}"));
        }
        true
    }
}

/// What an environment map holds along direction `d`, filtered over the footprint its
/// changes `du` and `dv` span.
pub(crate) fn environment_along(
    map: &Environment,
    d: [f32; 3],
    du: [f32; 3],
    dv: [f32; 3],
) -> [f32; 3] {
    let mut texel = [0.0f32; 3];
    if let Some((mip, st, footprint)) = map.around(d, du, dv) {
        mip.filtered(st, footprint, &Lookup::default(), &mut texel);
    }
    texel
}

impl Texturing {
    /// `textureinfo()`: of a texture that can be read, its `"resolution"` (two floats),
    /// `"type"` (`"texture"`, `"environment"` or `"shadow"`, as its file says) and
    /// `"channels"`; of a shadow map, deep or not, its `"viewingmatrix"` (world to its
    /// camera) and `"projectionmatrix"` (world to its screen, −1 to 1 across). Other names
    /// answer nothing.
    pub(crate) fn info(&self, texture: &str, name: &str, path: &[String]) -> Option<Answer> {
        let file = self.find(texture, path)?;
        let ((w, h), kind, channels) = if chiaro_texture::is_deep(&file) {
            let loaded = self.shadows.get_with(&file, ShadowMap::open);
            let map = loaded.as_ref().as_ref().ok()?;
            (map.resolution(), Kind::Shadow(map.matrices()), 3)
        } else {
            let loaded = self.files.get_with(&file, |p| self.open_texture(p));
            let map = loaded.as_ref().as_ref().ok()?;
            (map.resolution(), map.kind(), map.channels())
        };
        let matrix = |m: &chiaro_texture::Matrix| Answer::Floats(m.as_flattened().to_vec());
        match (name, kind) {
            ("resolution", _) => Some(Answer::Floats(vec![w as f32, h as f32])),
            ("type", _) => Some(Answer::Strings(vec![match kind {
                Kind::Texture => "texture".to_owned(),
                Kind::Environment => "environment".to_owned(),
                Kind::Shadow(_) => "shadow".to_owned(),
            }])),
            ("channels", _) => Some(Answer::Floats(vec![channels as f32])),
            ("viewingmatrix", Kind::Shadow([camera, _])) => Some(matrix(&camera)),
            ("projectionmatrix", Kind::Shadow([_, screen])) => Some(matrix(&screen)),
            _ => None,
        }
    }
}

/// A shadow lookup's bias where neither the call nor `Option "shadow" "bias"` gives one:
/// how much nearer than a point, in the map's camera units, a surface in the map must be
/// to shadow it.
const SHADOW_BIAS: f32 = 0.05;

impl Texturing {
    /// Answers `shadow(name, P)` (or its four-point form) from a shadow map
    /// (`chiaro_texture::ShadowMap`) into the call's float result: the share of the point's
    /// footprint in the map (what the grid's differences of `P` span there, times
    /// `"width"`, plus `"blur"`) where something lies nearer the light than the point, by
    /// more than `"bias"`, from `"samples"` stratified samples (16 unless asked).
    /// `to_world` takes the shader's current space to world space.
    pub(crate) fn shadow(
        &self,
        call: &mut RendererCall<'_>,
        path: &[String],
        to_world: &Matrix4,
        bias: Option<f32>,
    ) -> bool {
        let Some(Some(name)) = call.strings.first().cloned() else {
            return false;
        };
        let given = fixed(call);
        let (lanes, grid) = (visited(call.lanes), call.grid);
        let mut options = ShadowOptions {
            samples: 16,
            bias: bias.unwrap_or(SHADOW_BIAS),
            blur: 0.0,
            width: [1.0; 2],
        };
        for p in optional(&call.args, &call.strings, 1 + given.len()) {
            let v = p.value.at(0, 0);
            match p.name.as_str() {
                "samples" => options.samples = v.round().clamp(1.0, 1024.0) as usize,
                "bias" => options.bias = v,
                "blur" => options.blur = v.max(0.0),
                "width" => options.width = [v.max(0.0); 2],
                "swidth" => options.width[0] = v.max(0.0),
                "twidth" => options.width[1] = v.max(0.0),
                other => call.said.push(format!(
                    "shadow() does not heed \"{other}\" yet: it is passed over"
                )),
            }
        }
        zero(call);
        let instead = "nothing is shadowed";
        let Some(loaded) = self.open(call, &self.shadows, &name, path, ShadowMap::open, instead)
        else {
            return true;
        };
        let Ok(map) = loaded.as_ref() else {
            return true;
        };
        let n = call.grid.len();
        let Some((layout, out)) = call.result.as_mut() else {
            return true;
        };
        let (plane, comps) = (layout.plane(n), layout.comps.min(3));
        let world = |p: [f32; 3]| {
            let q = to_world.transform_point(Point3::new(p[0], p[1], p[2]));
            [q.x, q.y, q.z]
        };
        for &lane in &lanes {
            let found = match given.as_slice() {
                [p] => {
                    let at = p.get::<3>(lane);
                    let beside = |along_u: bool| {
                        let d: [f32; 3] =
                            std::array::from_fn(|k| difference(p, k, grid, lane, along_u));
                        world(std::array::from_fn(|k| at[k] + d[k]))
                    };
                    map.place(world(at)).map(|(st, z)| {
                        let spans = [beside(true), beside(false)].map(|q| {
                            map.place(q)
                                .map_or([0.0; 2], |(o, _)| [o[0] - st[0], o[1] - st[1]])
                        });
                        let half = [0, 1].map(|k| {
                            0.5 * options.width[k] * (spans[0][k].abs() + spans[1][k].abs())
                                + 0.5 * options.blur
                        });
                        (st, z, half)
                    })
                }
                [a, b, c, d] => {
                    let placed: Option<Vec<([f32; 2], f32)>> = [a, b, c, d]
                        .iter()
                        .map(|p| map.place(world(p.get::<3>(lane))))
                        .collect();
                    placed.map(|corners| {
                        let mid = |k: usize| corners.iter().map(|(st, _)| st[k]).sum::<f32>() / 4.0;
                        let st = [mid(0), mid(1)];
                        let z = corners.iter().map(|(_, z)| z).sum::<f32>() / 4.0;
                        let half = [0, 1].map(|k| {
                            let (lo, hi) = corners
                                .iter()
                                .fold((f32::MAX, f32::MIN), |(lo, hi), (p, _)| {
                                    (lo.min(p[k]), hi.max(p[k]))
                                });
                            0.5 * options.width[k] * (hi - lo) + 0.5 * options.blur
                        });
                        (st, z, half)
                    })
                }
                _ => None,
            };
            if let Some((st, z, half)) = found {
                let seed =
                    st[0].to_bits() ^ st[1].to_bits().rotate_left(16) ^ z.to_bits().rotate_left(8);
                let stopped = map.occlusion(st, half, z, options.bias, options.samples, seed);
                if comps == 1 {
                    out[lane] = (stopped[0] + stopped[1] + stopped[2]) / 3.0;
                } else {
                    for (k, v) in stopped.iter().enumerate().take(comps) {
                        out[k * plane + lane] = *v;
                    }
                }
            }
        }
        true
    }
}

/// A shadow lookup's parameters.
struct ShadowOptions {
    samples: usize,
    bias: f32,
    blur: f32,
    width: [f32; 2],
}

/// Where the call reads: `s` and `t` (the shader's own, or passed), whose footprint is
/// the grid's differences of them, or four corners.
enum Coordinates<'a> {
    Point(Src<'a>, Src<'a>),
    Corners([Src<'a>; 8]),
}

impl<'a> Coordinates<'a> {
    /// The call's coordinates, and how many arguments they take after the name: those up
    /// to its first optional parameter's name (none, two or eight).
    fn of(call: &RendererCall<'a>) -> Option<(Coordinates<'a>, usize)> {
        let given = fixed(call);
        let at = match given.len() {
            0 => Coordinates::Point(call.global("s")?, call.global("t")?),
            2 => Coordinates::Point(given[0], given[1]),
            8 => Coordinates::Corners(std::array::from_fn(|i| given[i])),
            _ => return None,
        };
        Some((at, given.len()))
    }

    /// Where point `i` reads, and over what.
    fn footprint(&self, grid: &Grid, i: usize) -> ([f32; 2], Footprint) {
        match self {
            Coordinates::Point(s, t) => {
                let step = |x: &Src<'_>, along_u: bool| difference(x, 0, grid, i, along_u);
                let axes = [
                    [step(s, true), step(t, true)],
                    [step(s, false), step(t, false)],
                ];
                ([s.at(0, i), t.at(0, i)], Footprint::axes(axes))
            }
            Coordinates::Corners(c) => {
                let corner = |k: usize| [c[2 * k].at(0, i), c[2 * k + 1].at(0, i)];
                let (footprint, centre) = Footprint::corners(std::array::from_fn(corner));
                (centre, footprint)
            }
        }
    }
}

/// `bump()`, which RI 3.2 keeps only for old shaders (its bump maps are made by the
/// obsolete `MakeBump`): zero, said once for the call with what to write instead.
pub(crate) fn bump(call: &mut RendererCall<'_>) -> bool {
    zero(call);
    call.said.push(
        "bump() is obsolete (RI spec 3.2): it gives 0; read a height with texture() and move P along N in a displacement shader instead".to_owned(),
    );
    true
}

/// Zero at every point the call visits, in every component of its result: what a lookup
/// gives where it reads nothing.
fn zero(call: &mut RendererCall<'_>) {
    let (n, lanes) = (call.grid.len(), visited(call.lanes));
    if let Some((layout, out)) = call.result.as_mut() {
        for values in out.chunks_exact_mut(layout.plane(n)) {
            for &lane in &lanes {
                values[lane] = 0.0;
            }
        }
    }
}

/// A lookup's arguments after the name up to its first optional parameter's name: its
/// coordinates or directions.
fn fixed<'a>(call: &RendererCall<'a>) -> Vec<Src<'a>> {
    call.args
        .iter()
        .skip(1)
        .take_while(|(l, _)| l.base != chiaro_bytecode::Base::String)
        .map(|(_, s)| *s)
        .collect()
}

/// Component `k` of `x` at the next point along `u` (or `v`) less at point `i`: 0 where
/// `x` is the same everywhere.
fn difference(x: &Src<'_>, k: usize, grid: &Grid, i: usize, along_u: bool) -> f32 {
    match x.plane(k) {
        Plane::Varying(values) if values.len() == grid.len() => {
            grid.difference(values, 0, i, along_u)
        }
        _ => 0.0,
    }
}

/// The optional parameters that may differ from point to point.
#[derive(Default)]
struct PerPoint<'a> {
    sblur: Option<Src<'a>>,
    tblur: Option<Src<'a>>,
    swidth: Option<Src<'a>>,
    twidth: Option<Src<'a>>,
    fill: Option<Src<'a>>,
}

impl PerPoint<'_> {
    /// `lookup` with point `i`'s values.
    fn at(&self, lookup: Lookup, i: usize) -> Lookup {
        let get = |v: &Option<Src<'_>>, otherwise: f32| v.map_or(otherwise, |v| v.at(0, i));
        Lookup {
            blur: [
                get(&self.sblur, lookup.blur[0]),
                get(&self.tblur, lookup.blur[1]),
            ],
            width: [
                get(&self.swidth, lookup.width[0]),
                get(&self.twidth, lookup.width[1]),
            ],
            fill: get(&self.fill, lookup.fill),
            ..lookup
        }
    }
}

/// The call's optional parameters from after its coordinates (`count` of them) on: the
/// uniform ones in a `Lookup` (reading from channel `first`), the others per point.
fn options<'a>(call: &mut RendererCall<'a>, count: usize, first: usize) -> (Lookup, PerPoint<'a>) {
    let mut lookup = Lookup {
        first,
        ..Lookup::default()
    };
    let mut per = PerPoint::default();
    let params = optional(&call.args, &call.strings, 1 + count);
    for p in params {
        let v = Some(p.value);
        match p.name.as_str() {
            "blur" => (per.sblur, per.tblur) = (v, v),
            "sblur" => per.sblur = v,
            "tblur" => per.tblur = v,
            "width" => (per.swidth, per.twidth) = (v, v),
            "swidth" => per.swidth = v,
            "twidth" => per.twidth = v,
            "fill" => per.fill = v,
            "lerp" => lookup.lerp = p.value.at(0, 0) != 0.0,
            "filter" => match p.text.as_deref().and_then(Filter::named) {
                Some(filter) => lookup.filter = filter,
                None => call.said.push(format!(
                    "{}() filters with \"box\" or \"gaussian\", not {}: \"gaussian\" is used",
                    call.function,
                    p.text
                        .as_deref()
                        .map_or("a number".to_owned(), |t| format!("\"{t}\""))
                )),
            },
            "samples" => call.said.push(format!(
                "{}() needs no \"samples\": its probes follow each point's footprint",
                call.function
            )),
            other => call.said.push(format!(
                "{}() does not know the parameter \"{other}\": it is passed over",
                call.function
            )),
        }
    }
    (lookup, per)
}

impl Texturing {
    /// The folders a name is looked for in, for a message.
    fn places(&self, path: &[String]) -> String {
        let mut all: Vec<String> = Vec::new();
        let folders = [".".to_owned(), self.made.display().to_string()]
            .into_iter()
            .chain(path.iter().cloned())
            .chain(self.scenes.iter().map(|s| s.display().to_string()));
        for folder in folders {
            if !all.contains(&folder) {
                all.push(folder);
            }
        }
        all.join(", ")
    }

    /// `MakeTexture picture texture swrap twrap filter swidth twidth`,
    /// `MakeLatLongEnvironment picture texture filter swidth twidth`,
    /// `MakeCubeFaceEnvironment px nx py ny pz nz texture fov filter swidth twidth` and
    /// `MakeShadow picture texture` (a depth picture of Chiaro's, which carries its
    /// camera's matrices): the pictures (found as a texture is) written as what `made` says
    /// into the output folder, a texture's and a lat-long map's smaller MIP levels with them,
    /// made with the request's filter and widths. A cube map's faces get their levels of
    /// 2 × 2 means when read (apart, so one face's texels never blur into another's): its
    /// filter is said to be passed over.
    pub(crate) fn make(
        &mut self,
        ctx: &mut Ctx<'_>,
        made: Made<'_>,
        (pictures, texture): (&[&str], &str),
        (filter, widths): (&str, [f32; 2]),
        params: &ParamList,
        path: &[String],
    ) {
        let request = match made {
            Made::Texture(_) => "MakeTexture",
            Made::LatLong => "MakeLatLongEnvironment",
            Made::Cube(_) => "MakeCubeFaceEnvironment",
            Made::Shadow => "MakeShadow",
        };
        let wrap = match made {
            Made::Texture(modes) => Some(modes.map(|name| {
                Wrap::named(name).unwrap_or_else(|| {
                    ctx.warning(
                        "REN0071",
                        format!("`MakeTexture` knows the wrap modes \"black\", \"clamp\" and \"periodic\", not \"{name}\": \"black\" is used"),
                    );
                    Wrap::Black
                })
            })),
            Made::LatLong | Made::Cube(_) | Made::Shadow => None,
        };
        let kind = match filter {
            "separable-catmull-rom" => Some(Resample::CatmullRom),
            "lanczos" => Some(Resample::Sinc),
            other => Resample::named(other),
        };
        let levels = match (&made, kind) {
            (Made::Cube(_), _) if filter != "box" => {
                ctx.warning(
                    "REN0072",
                    format!("`{request}` makes each face's MIP levels of 2 × 2 means when it is read: the filter \"{filter}\" is passed over"),
                );
                None
            }
            (_, Some(kind)) => Some(kind),
            (_, None) => {
                ctx.warning(
                    "REN0072",
                    format!("`{request}` knows the filters box, triangle, gaussian, catmull-rom, mitchell and sinc, not \"{filter}\": gaussian is used"),
                );
                Some(Resample::Gaussian)
            }
        };
        let level_filter = levels.map(|kind| {
            let widths = widths.map(|w| if w > 0.0 { w } else { kind.natural_width() });
            (kind, widths)
        });
        for p in params.iter() {
            ctx.warning(
                "REN0072",
                format!(
                    "`{request}` does not heed \"{}\": it is passed over",
                    p.name
                ),
            );
        }
        let mut found = Vec::new();
        for picture in pictures {
            let Some(from) = self.look_for(picture, path) else {
                ctx.error(
                    "REN0070",
                    format!(
                        "`{request}` finds no picture \"{picture}\" (looked in {})",
                        self.places(path)
                    ),
                );
                return;
            };
            found.push(from);
        }
        let to = self.made.join(texture);
        let images: Result<Vec<Image>, String> = found
            .iter()
            .map(|from| {
                chiaro_texture::read(from).map_err(|why| format!("{}: {why}", from.display()))
            })
            .collect();
        let written = images.and_then(|images| match (&made, wrap, images.as_slice()) {
            (Made::Texture(_), Some(wrap), [image]) => chiaro_texture::make_texture(
                image,
                wrap,
                level_filter.unwrap_or((Resample::Box, [1.0; 2])),
                &to,
            ),
            (Made::Shadow, _, [image]) => chiaro_texture::make_shadow(image, &to),
            (Made::Cube(fov), _, faces) => {
                let faces: &[Image; 6] = faces.try_into().map_err(|_| "six faces are needed")?;
                chiaro_texture::cube::make_cube(faces, *fov, &to)
            }
            (_, _, [image]) => chiaro_texture::make_latlong(
                image,
                level_filter.unwrap_or((Resample::Box, [1.0; 2])),
                &to,
            ),
            _ => Err(format!("{request} takes one picture")),
        });
        match written {
            // What was read of a file of the same name is let go, and where names led.
            Ok(()) => self.forget(),
            Err(why) => ctx.error(
                "REN0070",
                format!("`{request}` makes no texture \"{}\": {why}", to.display()),
            ),
        }
    }
}
