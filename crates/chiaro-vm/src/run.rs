//! Running a shader on a grid: give it its parameters and globals, run the parameter
//! defaults and then the body, and read what it wrote. An `Instance` is a shader with the
//! parameter values a scene gave it, as `Surface "plastic" "Kd" [0.8]` makes one.

use std::borrow::Cow;
use std::sync::{Arc, OnceLock};

use chiaro_bytecode::{Base, Reg};
use chiaro_math::Matrix4;

use crate::data::{broadcast, Layout, Strings};
use crate::exec::{Exec, Inputs, KEPT_GLOBALS};
use crate::grid::Grid;
use crate::lanes::Mask;
use crate::load::{RunBuffers, Shader};
use crate::report::{Report, Site};
use crate::services::{Answer, Emission, LightParam, LightQuery, LightSample, RendererServices};
use chiaro_diag::closest;
use chiaro_math::buffers;

/// Turns one loop may take by default: far beyond any pattern's octaves, near enough to
/// stop a `while (1)` within seconds.
pub const DEFAULT_LOOP_LIMIT: u64 = 10_000_000;

/// A value handed to a run.
#[derive(Clone, Copy, Debug)]
pub enum Input<'a> {
    /// One value for the whole grid (a float, a triple, a matrix, or an array's elements).
    Uniform(&'a [f32]),
    /// One value per point, in planes: component `k` of point `i` at `k * n + i`.
    Varying(&'a [f32]),
    Strings(&'a [&'a str]),
}

/// One shader on one grid.
pub struct Run<'s> {
    shader: &'s Shader,
    n: usize,
    regs: Vec<Vec<f32>>,
    /// The register file is a finished run's, not yet cleared of what it left.
    stale: bool,
    strings: Strings,
    /// Parameter values from the scene, applied after the defaults are computed: each
    /// its range of `param_values` (one buffer for all, not one allocation each).
    params: Vec<(Reg, std::ops::Range<usize>)>,
    param_values: Vec<f32>,
    /// Globals given that the shader does not use.
    inputs: Inputs<'s>,
    given: Vec<Reg>,
    /// Buffers a run's `Exec` works in, kept from run to run with the registers.
    fresh: Vec<bool>,
    lanes: Vec<bool>,
    spaces: Vec<(&'s str, Matrix4)>,
    seed: u64,
    first_point: u64,
    flip_normals: bool,
    debug: bool,
    /// The `L` a light's `illuminate` or `solar` set (for a light that never names `L`).
    emitted_l: Option<Vec<f32>>,
    /// The points the light's `illuminate` or `solar` ran for.
    lit: Option<Vec<bool>>,
    loop_limit: u64,
}

impl<'s> Run<'s> {
    /// A run of `shader` over `n` points, every register zero but the constants.
    pub fn new(shader: &'s Shader, n: usize) -> Run<'s> {
        let (buffers, stale) = shader.registers(n);
        let RunBuffers {
            regs,
            given,
            fresh,
            lanes,
        } = buffers;
        Run {
            shader,
            n,
            regs,
            stale,
            strings: Strings::new(Arc::clone(&shader.strings)),
            params: Vec::new(),
            param_values: Vec::new(),
            inputs: Default::default(),
            given,
            fresh,
            lanes,
            spaces: Vec::new(),
            seed: 0,
            first_point: 0,
            flip_normals: false,
            debug: false,
            emitted_l: None,
            lit: None,
            loop_limit: DEFAULT_LOOP_LIMIT,
        }
    }

    pub fn shader(&self) -> &Shader {
        self.shader
    }

    /// The register contents `input` gives for a register laid out as `l`.
    fn contents(&mut self, name: &str, l: &Layout, input: Input<'_>) -> Result<Vec<f32>, String> {
        let mut out = buffers::with_room(l.floats(self.n));
        match self.push(name, l, input, &mut out) {
            Ok(()) => Ok(out),
            Err(e) => {
                buffers::give(out);
                Err(e)
            }
        }
    }

    /// Adds what `input` gives for a register laid out as `l` to the end of `out`.
    fn push(
        &mut self,
        name: &str,
        l: &Layout,
        input: Input<'_>,
        out: &mut Vec<f32>,
    ) -> Result<(), String> {
        let n = self.n;
        let values: Vec<f32>;
        let (data, varying) = match input {
            Input::Uniform(v) => (v, false),
            Input::Varying(v) => (v, true),
            Input::Strings(s) => {
                values = s.iter().map(|t| self.strings.add_text(t)).collect();
                (&values[..], false)
            }
        };
        if (l.base == Base::String) != matches!(input, Input::Strings(_)) {
            return Err(format!("`{name}` is a {}", l.base.name()));
        }
        let want = l.width() * if varying { n } else { 1 };
        if data.len() != want {
            return Err(format!(
                "`{name}` takes {want} values{}, not {}",
                if varying { " (one per point)" } else { "" },
                data.len()
            ));
        }
        match (varying, l.varying) {
            (false, false) => out.extend_from_slice(data),
            (false, true) => {
                for x in data {
                    out.resize(out.len() + n, *x);
                }
            }
            (true, true) => out.extend_from_slice(data),
            (true, false) => return Err(format!("`{name}` is uniform: it takes one value")),
        }
        Ok(())
    }

    /// Sets a parameter; it keeps this value whatever its default would be.
    pub fn set_param(&mut self, name: &str, input: Input<'_>) -> Result<(), String> {
        let Some((r, l)) = self.shader.param(name) else {
            let names = self.shader.program.params.iter().map(|p| p.name.as_str());
            let hint = closest(name, names)
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            return Err(format!(
                "`{}` has no parameter `{name}`{hint}",
                self.shader.name()
            ));
        };
        let mut values = std::mem::take(&mut self.param_values);
        let start = values.len();
        let pushed = self.push(name, &l, input, &mut values);
        if pushed.is_ok() {
            self.params.retain(|(p, _)| *p != r);
            self.params.push((r, start..values.len()));
        } else {
            values.truncate(start);
        }
        self.param_values = values;
        pushed
    }

    /// Sets a global (`P`, `N`, `Cs`...). One the shader does not use is kept for the
    /// lights (which need the surface's `P` and `N`) and for `faceforward`'s `Ng`.
    pub fn set_global(&mut self, name: &str, input: Input<'_>) -> Result<(), String> {
        self.global(name, input, None)
    }

    /// `set_global` for values that outlive the run: one the shader does not use is
    /// kept where it is rather than copied (a light's `Ps` and `N`, three planes each,
    /// copied into every light's run of every grid).
    pub fn lend_global(&mut self, name: &str, input: Input<'s>) -> Result<(), String> {
        let lent = match input {
            Input::Uniform(v) | Input::Varying(v) => Some(v),
            Input::Strings(_) => None,
        };
        self.global(name, input, lent)
    }

    fn global(
        &mut self,
        name: &str,
        input: Input<'_>,
        lent: Option<&'s [f32]>,
    ) -> Result<(), String> {
        match self.shader.global(name) {
            Some((r, l)) => {
                let mut buffer = std::mem::take(&mut self.regs[r.0 as usize]);
                buffer.clear();
                let filled = self.push(name, &l, input, &mut buffer);
                if filled.is_err() {
                    buffer.clear();
                    buffer.resize(l.floats(self.n), 0.0);
                }
                self.regs[r.0 as usize] = buffer;
                filled?;
                self.given.push(r);
            }
            None => {
                let Some(slot) = KEPT_GLOBALS.iter().position(|n| *n == name) else {
                    return Ok(());
                };
                let l = Layout {
                    base: Base::Vector,
                    comps: input_width(input, self.n),
                    len: 1,
                    array: false,
                    varying: matches!(input, Input::Varying(_)),
                };
                let v = match lent {
                    // What `contents` would copy: the values as given, when they fit.
                    Some(v) if v.len() == l.floats(self.n) => Cow::Borrowed(v),
                    _ => Cow::Owned(self.contents(name, &l, input)?),
                };
                if let Some(Cow::Owned(old)) = self.inputs[slot].replace(v) {
                    buffers::give(old);
                }
            }
        }
        Ok(())
    }

    /// A space the shader itself defines: `"shader"` (where it was declared) and
    /// `"object"` (the primitive's), as matrices to `"current"` space.
    pub fn set_space(&mut self, name: &'s str, to_current: Matrix4) {
        self.spaces.retain(|(n, _)| *n != name);
        self.spaces.push((name, to_current));
    }

    /// Seeds `random()`: point `i` of this grid draws as point `first_point + i`.
    pub fn set_seed(&mut self, seed: u64, first_point: u64) {
        self.seed = seed;
        self.first_point = first_point;
    }

    /// Makes `calculatenormal` turn its normals round (the primitive's orientation is the
    /// opposite of its coordinate system's handedness).
    pub fn set_flip_normals(&mut self, flip: bool) {
        self.flip_normals = flip;
    }

    /// How many turns one loop may take before it is stopped and reported.
    pub fn set_loop_limit(&mut self, turns: u64) {
        self.loop_limit = turns.max(1);
    }

    /// Reports every register read before it was written.
    pub fn set_debug(&mut self, debug: bool) {
        self.debug = debug;
    }

    /// Runs the defaults, then the body on the points of `mask` (all when `None`).
    pub fn execute(
        &mut self,
        grid: &Grid,
        services: &mut dyn RendererServices,
        report: &mut Report,
        mask: Option<&[bool]>,
    ) {
        let n = self.n;
        let shader = self.shader;
        let written = self.debug.then(|| {
            let mut w = vec![false; self.regs.len()];
            for (r, _) in &shader.constants {
                w[*r] = true;
            }
            for r in &self.given {
                w[r.0 as usize] = true;
            }
            w
        });
        let mut fresh = std::mem::take(&mut self.fresh);
        fresh.clear();
        if self.stale {
            // Points left off keep what they hold, which must not be a previous run's.
            let masked = mask.is_some_and(|m| m.iter().any(|on| !on));
            shader.zero_stale(&mut self.regs, &self.given, masked, &mut fresh);
        }
        // Run again, the registers hold this run's values.
        self.stale = true;
        let mut exec = Exec {
            shader,
            regs: &mut self.regs,
            strings: &mut self.strings,
            grid,
            n,
            mask: Mask::all_in(std::mem::take(&mut self.lanes), n),
            services,
            report,
            lights: None,
            light_dirs: Vec::new(),
            emitted_l: None,
            emitted: None,
            light: None,
            gathers: Vec::new(),
            given_params: &self.params,
            spaces: &self.spaces,
            inputs: &self.inputs,
            rng: self.seed,
            point_id: self.first_point,
            draws: Vec::new(),
            uniform_draws: 0,
            flip_normals: self.flip_normals,
            in_init: true,
            pc: 0,
            written,
            fresh,
            unanswered: Vec::new(),
            frames: Vec::new(),
            loop_limit: self.loop_limit,
        };
        exec.run(true);
        for (r, range) in &self.params {
            let mut value = exec.take(*r, &[]);
            value.clear();
            value.extend_from_slice(&self.param_values[range.clone()]);
            exec.put(*r, value);
        }
        match mask {
            Some(m) if m.len() == n => exec.mask.set_lanes(m),
            // `init` ran at the top level, so every point is still on.
            _ if exec.mask.is_full() && exec.mask.lanes().len() == n => {}
            _ => exec.mask = Mask::all(n),
        }

        exec.run(false);
        check_outputs(&mut exec);
        exec.light_dirs.drain(..).for_each(buffers::give);
        for l in exec.lights.take().unwrap_or_default() {
            [l.l, l.cl, l.ol].into_iter().for_each(buffers::give);
        }
        self.emitted_l = exec.emitted_l.take();
        self.lit = exec.emitted.take().map(|m| m.lanes().to_vec());
        self.fresh = std::mem::take(&mut exec.fresh);
        self.lanes = std::mem::replace(&mut exec.mask, Mask::all(0)).into_lanes();
    }

    /// A global's or parameter's layout and values after the run.
    pub fn get(&self, name: &str) -> Option<(Layout, &[f32])> {
        let (r, l) = self
            .shader
            .global(name)
            .or_else(|| self.shader.param(name))?;
        Some((l, &self.regs[r.0 as usize]))
    }

    /// The text a string register value names.
    pub fn text(&self, value: f32) -> &str {
        self.strings.text(value)
    }

    /// What a light shader left for the surfaces it lights, after `execute`, with its
    /// parameters when `params` asks. A varying `L`, `Cl` or `Ol` is handed over as it is,
    /// not copied (the run's register gets a spare buffer in its place, as a finished
    /// run's registers hold what they held).
    pub fn into_light_sample(mut self, params: bool) -> LightSample {
        let n = self.n;
        let outputs = &self.shader.outputs;
        let mut triple = |reg: Option<(Reg, Layout)>| -> Vec<f32> {
            match reg {
                Some((r, l)) if l.varying && self.regs[r.0 as usize].len() == 3 * n => {
                    std::mem::replace(&mut self.regs[r.0 as usize], buffers::take(3 * n))
                }
                Some((r, l)) => {
                    broadcast(&Layout { varying: true, ..l }, n, &self.regs[r.0 as usize])
                }
                None => buffers::zeros(3 * n),
            }
        };
        // The `L` of `illuminate` or `solar`, for a light that never names `L` itself.
        let l = match (self.emitted_l.take(), outputs.l) {
            (Some(emitted), None) => emitted,
            (emitted, l) => {
                if let Some(e) = emitted {
                    buffers::give(e);
                }
                triple(l)
            }
        };
        let cl = triple(outputs.cl);
        let ol = match outputs.ol {
            Some(_) => triple(outputs.ol),
            None => Vec::new(),
        };
        let value = |reg: Option<(Reg, Layout)>| reg.map(|(r, l)| (l, &self.regs[r.0 as usize]));
        let flag = |reg| value(reg).is_some_and(|(l, v)| l.base == Base::Float && v[0] != 0.0);
        let category = match value(outputs.category) {
            Some((l, v)) if l.base == Base::String => self.text(v[0]).to_owned(),
            _ => String::new(),
        };
        let wanted = if params {
            &self.shader.program.params[..]
        } else {
            &[]
        };
        let params = wanted
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let l = self.shader.layout(p.reg);
                let v = self.regs[p.reg.0 as usize].clone();
                let strings = if l.base == Base::String {
                    v.iter().map(|x| self.text(*x).to_owned()).collect()
                } else {
                    Vec::new()
                };
                LightParam {
                    name: Arc::clone(&self.shader.param_names[i]),
                    layout: l,
                    values: v,
                    strings,
                }
            })
            .collect();
        LightSample {
            emission: self.shader.emission(),
            l,
            cl,
            ol,
            lit: match self.shader.emission() {
                Emission::Ambient => Vec::new(),
                _ => self.lit.take().unwrap_or_else(|| vec![false; n]),
            },
            category,
            nondiffuse: flag(outputs.nondiffuse),
            nonspecular: flag(outputs.nonspecular),
            params,
        }
    }
}

impl Drop for Run<'_> {
    fn drop(&mut self) {
        self.shader.recycle(RunBuffers {
            regs: std::mem::take(&mut self.regs),
            given: std::mem::take(&mut self.given),
            fresh: std::mem::take(&mut self.fresh),
            lanes: std::mem::take(&mut self.lanes),
        });
        if let Some(l) = self.emitted_l.take() {
            buffers::give(l);
        }
        let inputs = self.inputs.iter_mut().filter_map(|v| match v.take() {
            Some(Cow::Owned(v)) => Some(v),
            _ => None,
        });
        inputs.for_each(buffers::give);
    }
}

fn input_width(input: Input<'_>, n: usize) -> usize {
    match input {
        Input::Uniform(v) => v.len().max(1),
        Input::Varying(v) => (v.len() / n.max(1)).max(1),
        Input::Strings(s) => s.len().max(1),
    }
}

/// Reports NaN and infinities the shader left in the globals it wrote.
fn check_outputs(exec: &mut Exec<'_>) {
    let shader = exec.shader;
    for g in shader.program.globals.iter().filter(|g| g.written) {
        let l = shader.layout(g.reg);
        let v = &exec.regs[g.reg.0 as usize];
        if all_finite(v) {
            continue;
        }
        let plane = l.plane(exec.n);
        let bad = (0..plane)
            .filter(|i| (0..l.width()).any(|k| !v[k * plane + i].is_finite()))
            .count();
        if bad > 0 {
            let site = Site {
                shader: shader.name().to_owned(),
                file: shader.program.files.first().cloned(),
                line: 0,
            };
            exec.report
                .add(site, format!("`{}` is NaN or infinite", g.name), bad);
        }
    }
}

crate::simd::dispatched! {
    /// One pass over a buffer before counting by point: NaN is rare, counting is not free,
    /// and this pass runs over every global every run writes.
    fn all_finite(v: &[f32]) -> bool {
        // Without its sign a value is NaN or infinite exactly when its bits are at least
        // infinity's: a maximum over integers, which vectorises where a fold of
        // `is_finite` did not.
        let worst = v.iter().fold(0u32, |m, x| m.max(x.to_bits() & 0x7fff_ffff));
        worst < f32::INFINITY.to_bits()
    }
}

/// A shader with the parameter values a scene gave it, and its own spaces.
#[derive(Clone, Debug)]
pub struct Instance {
    pub shader: Arc<Shader>,
    pub params: Vec<(String, Answer)>,
    pub spaces: Vec<(String, Matrix4)>,
    /// What it left at one point, for a light that leaves the same at all
    /// (`Shader::constant_light`).
    constant: Constant,
}

/// What a light that leaves the same at every point of every grid left at one point of its
/// first run: its later runs are copies of it (two runs of the standard lights for every
/// grid and every batch of ray hits were a twentieth of rendering `rays_hd`). A clone
/// starts empty, as its parameters may then change.
#[derive(Debug, Default)]
struct Constant(OnceLock<LightSample>);

impl Clone for Constant {
    fn clone(&self) -> Constant {
        Constant::default()
    }
}

impl Instance {
    pub fn new(shader: Arc<Shader>) -> Instance {
        Instance {
            shader,
            params: Vec::new(),
            spaces: Vec::new(),
            constant: Constant::default(),
        }
    }

    /// A run of this instance over `n` points with its parameters and spaces set; a
    /// parameter that does not fit is returned as a message, the others still set.
    pub fn start(&self, n: usize) -> (Run<'_>, Vec<String>) {
        let mut run = Run::new(&self.shader, n);
        let mut problems = Vec::new();
        for (name, value) in &self.params {
            let strings: Vec<&str>;
            let input = match value {
                Answer::Floats(v) => Input::Uniform(v),
                Answer::Strings(s) => {
                    strings = s.iter().map(String::as_str).collect();
                    Input::Strings(&strings)
                }
            };
            if let Err(e) = run.set_param(name, input) {
                problems.push(e);
            }
        }
        for (name, m) in &self.spaces {
            run.set_space(name, *m);
        }
        (run, problems)
    }

    /// What is wrong with the parameter values: names the shader lacks, values that do not
    /// fit (a renderer reports these where the instance was made).
    pub fn check(&self) -> Vec<String> {
        self.start(1).1
    }

    /// Where a light shader's `P` is when it has no shape: the origin of its `"shader"`
    /// space, in current space.
    fn origin(&self) -> [f32; 3] {
        self.spaces
            .iter()
            .find(|(s, _)| s == "shader")
            .map_or([0.0; 3], |(_, m)| {
                let o = m.transform_point(chiaro_math::Point3::new(0.0, 0.0, 0.0));
                [o.x, o.y, o.z]
            })
    }

    /// Runs this light shader for the points of `query` and returns what it left: from
    /// its origin, or for an area light from `on`, a point on its shape and the shape's
    /// normal there for each point lit (3 planes each).
    pub fn illuminate(
        &self,
        query: &LightQuery<'_>,
        on: Option<(&[f32], &[f32])>,
        services: &mut dyn RendererServices,
        report: &mut Report,
    ) -> LightSample {
        let n = query.grid.len();
        let constant = on.is_none() && !query.params && self.shader.constant_light();
        if let Some(one) = self.constant.0.get().filter(|_| constant) {
            return spread(one, n);
        }
        let origin = self.origin();
        let (mut run, _) = self.start(n);
        let _ = run.lend_global("Ps", Input::Varying(query.p));
        // The eye is at the origin of current space: `I` runs from it to `Ps`.
        let _ = run.lend_global("I", Input::Varying(query.p));
        match on {
            Some((p, normals)) => {
                let _ = run.lend_global("P", Input::Varying(p));
                let _ = run.lend_global("N", Input::Varying(normals));
            }
            None => {
                let _ = run.lend_global("P", Input::Uniform(&origin));
                let _ = run.lend_global("N", Input::Varying(query.n));
            }
        }
        run.execute(query.grid, services, report, None);
        let sample = run.into_light_sample(query.params);
        if constant && n > 0 {
            let _ = self.constant.0.set(first_point(&sample, n));
        }
        sample
    }
}

/// A light's sample of `n` points cut down to its first.
fn first_point(sample: &LightSample, n: usize) -> LightSample {
    let first = |v: &[f32]| match v.is_empty() {
        true => Vec::new(),
        false => vec![v[0], v[n], v[2 * n]],
    };
    reshaped(
        sample,
        first,
        sample.lit.first().map_or(Vec::new(), |lit| vec![*lit]),
    )
}

/// A light's sample of one point (`first_point`) as it is at `n`.
fn spread(one: &LightSample, n: usize) -> LightSample {
    let planes = |v: &[f32]| {
        let mut out = buffers::with_room(v.len() * n);
        for x in v {
            out.resize(out.len() + n, *x);
        }
        out
    };
    reshaped(
        one,
        planes,
        one.lit.first().map_or(Vec::new(), |lit| vec![*lit; n]),
    )
}

/// `sample` with its planes made anew by `planes` and the points lit `lit`. Field by
/// field: `..sample.clone()` copied the planes only to drop them.
fn reshaped(
    sample: &LightSample,
    planes: impl Fn(&[f32]) -> Vec<f32>,
    lit: Vec<bool>,
) -> LightSample {
    LightSample {
        emission: sample.emission,
        l: planes(&sample.l),
        cl: planes(&sample.cl),
        ol: planes(&sample.ol),
        lit,
        category: sample.category.clone(),
        nondiffuse: sample.nondiffuse,
        nonspecular: sample.nonspecular,
        params: sample.params.clone(),
    }
}
