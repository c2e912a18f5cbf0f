//! Loading a compiled shader: verify it, lay out its registers, flatten its constants, bind
//! each import to its implementation by name and signature, and find each loop's `continue`
//! point, so that running it needs no lookups.

use std::sync::{Arc, Mutex};

use chiaro_bytecode::{verify, Inst, LightLoop, Program, Reg, ShaderType, VerifyError};

use crate::builtins::{self, Impl};
use crate::data::{flatten, Layout, Str};
use crate::services::Emission;

/// A shader ready to run: load once, run on any number of grids.
#[derive(Debug)]
pub struct Shader {
    pub(crate) program: Program,
    pub(crate) layouts: Vec<Layout>,
    pub(crate) strings: Arc<Vec<Str>>,
    /// Constant registers and their values, one value each (broadcast when varying).
    pub(crate) constants: Vec<(usize, Vec<f32>)>,
    pub(crate) calls: Vec<Impl>,
    /// For each `Loop` of `init` and `code`, the pc of its `LoopNext` (indexed by pc).
    pub(crate) init_next: Vec<u32>,
    pub(crate) code_next: Vec<u32>,
    pub(crate) emission: Emission,
    /// Per register, where a run first writes it whole, when it does before reading it:
    /// only the others need zeros before a run starts, these at that write or when a
    /// skip passes it (`zero_stale`).
    pub(crate) written_first: Vec<Option<u32>>,
    /// Per register, whether nothing can read it: a temporary no instruction uses.
    pub(crate) unseen: Vec<bool>,
    /// Per instruction of `init`, the parameter whose default it computes, for a run
    /// given that parameter to skip (`overridable_defaults`).
    pub(crate) defaults: Vec<Option<Reg>>,
    /// Where a light leaves what its surfaces read, found once rather than by name at
    /// every grid.
    pub(crate) outputs: LightOutputs,
    /// Per register, whether it holds a constant.
    pub(crate) constant: Vec<bool>,
    /// The parameters' names, shared with the light samples that carry their values.
    pub(crate) param_names: Vec<Arc<str>>,
    /// The globals' and the parameters' names as `name_key`s, in the program's order: a
    /// renderer sets a dozen globals by name on every grid, and comparing names as text was
    /// a fiftieth of a lit grid's shading.
    global_keys: Vec<u64>,
    param_keys: Vec<u64>,
    /// Per `standard_slot`, the place of that global among the program's: the dozen a
    /// renderer sets on every grid are found by a `match` on the name and an index.
    standard: [Option<u32>; STANDARD_GLOBALS],
    /// Whether the code calls `lightsource()`, which reads the lights' parameters.
    pub(crate) reads_light_params: bool,
    /// Whether the code calls a built-in that reads other points of the grid
    /// (`builtins::NEIGHBOURLY`).
    reads_neighbours: bool,
    /// Whether, as a light, it leaves the same at every point of every grid
    /// (`constant_light`).
    constant_light: bool,
    /// Whether, as a surface, it leaves the same at every point (`uniform_surface`).
    uniform_surface: bool,
    /// Register files of finished runs, reused by the next (a grid's worth of buffers
    /// allocated once, not once per grid).
    pub(crate) pool: Mutex<Vec<RunBuffers>>,
}

/// A finished run's buffers, for the next run of its shader: the register file and the
/// lists a run keeps beside it (the registers it was given, those still fresh, its mask),
/// so a run allocates none of them.
#[derive(Debug, Default)]
pub(crate) struct RunBuffers {
    pub regs: Vec<Vec<f32>>,
    pub given: Vec<Reg>,
    pub fresh: Vec<bool>,
    pub lanes: Vec<bool>,
}

/// The registers of what a light hands its surfaces: `L`, `Cl` and `Ol`, and the
/// `__category`, `__nondiffuse` and `__nonspecular` it may declare (as globals or
/// parameters).
#[derive(Debug, Default)]
pub(crate) struct LightOutputs {
    pub l: Option<(Reg, Layout)>,
    pub cl: Option<(Reg, Layout)>,
    pub ol: Option<(Reg, Layout)>,
    pub category: Option<(Reg, Layout)>,
    pub nondiffuse: Option<(Reg, Layout)>,
    pub nonspecular: Option<(Reg, Layout)>,
}

/// Per instruction of `init`, the parameter it computes the default of when nothing else
/// depends on it: an instruction that only writes that parameter (a move, arithmetic, or a
/// transform), which no later instruction of `init` reads. A run whose scene gives the
/// parameter skips it: a light's `from = point "shader" (0, 0, 0)` costs a transform per
/// grid that the scene's `"from"` then overwrites. `init` with any block skips nothing.
fn overridable_defaults(program: &Program) -> Vec<Option<Reg>> {
    let init = &program.init;
    let mut out = vec![None; init.len()];
    let blocks = init.iter().any(|i| {
        matches!(
            i,
            Inst::If { .. } | Inst::Loop { .. } | Inst::Light { .. } | Inst::Function { .. }
        )
    });
    if blocks {
        return out;
    }
    let pure_call = |import: u32| {
        program
            .imports
            .get(import as usize)
            .is_some_and(|i| matches!(i.name.as_str(), "transform" | "vtransform" | "ntransform"))
    };
    for (pc, inst) in init.iter().enumerate() {
        let simple = match inst {
            Inst::Move { .. } | Inst::Unary { .. } | Inst::Binary { .. } | Inst::Compose { .. } => {
                true
            }
            Inst::Call { import, .. } => pure_call(*import),
            _ => false,
        };
        let Some(d) = inst.dst().filter(|_| simple) else {
            continue;
        };
        let param = program.params.iter().any(|p| p.reg == d);
        let read_later = init[pc + 1..].iter().any(|i| i.reads().contains(&d));
        if param && !read_later {
            out[pc] = Some(d);
        }
    }
    out
}

/// Where a run first writes each register whole before reading it (its place in `init`
/// then `code`, counted on through both), `None` for the others: the first instruction
/// touching it writes every active point (conservatively: a store to one element or a
/// call's output argument does not count). What a reused register held is never read
/// there, but where the mask leaves points off, or the write is skipped, so each is
/// zeroed only then (`Exec::take`, `Exec::settle_fresh`). Beside it, whether nothing can
/// ever read the register: no instruction touches it and it has no name to be asked by.
fn written_before_read(program: &Program) -> (Vec<Option<u32>>, Vec<bool>) {
    #[derive(Clone, Copy, PartialEq)]
    enum First {
        Untouched,
        Written,
        Read,
    }
    let mut first = vec![First::Untouched; program.registers.len()];
    let mut at = vec![None; program.registers.len()];
    // `illuminate` and `solar` set the whole of `L` before their body runs.
    let l = program
        .globals
        .iter()
        .find(|g| g.name == "L")
        .map(|g| g.reg);
    for (pc, inst) in program.init.iter().chain(&program.code).enumerate() {
        for r in inst.reads() {
            if let Some(f) = first
                .get_mut(r.0 as usize)
                .filter(|f| **f == First::Untouched)
            {
                *f = First::Read;
            }
        }
        let emits = matches!(
            inst,
            Inst::Light {
                kind: LightLoop::Illuminate | LightLoop::Solar,
                ..
            }
        );
        let whole = emits
            || matches!(
                inst,
                Inst::Move { .. }
                    | Inst::Unary { .. }
                    | Inst::Binary { .. }
                    | Inst::Compose { .. }
                    | Inst::Load { .. }
                    | Inst::Channel { .. }
                    | Inst::Call { .. }
            );
        if let Some(d) = inst.dst().or(l.filter(|_| emits)) {
            if let Some(f) = first
                .get_mut(d.0 as usize)
                .filter(|f| **f == First::Untouched)
            {
                *f = if whole { First::Written } else { First::Read };
                at[d.0 as usize] = Some(pc as u32);
            }
        }
    }
    let unseen = first
        .iter()
        .zip(&program.registers)
        .map(|(f, r)| *f == First::Untouched && r.name.is_none())
        .collect();
    let written = first
        .into_iter()
        .zip(at)
        .map(|(f, at)| at.filter(|_| f == First::Written))
        .collect();
    (written, unseen)
}

/// How many globals `standard_slot` knows.
const STANDARD_GLOBALS: usize = 26;

/// The slot of each global of the RI spec's shader types (and `Ps` of lights).
fn standard_slot(name: &str) -> Option<usize> {
    Some(match name {
        "P" => 0,
        "N" => 1,
        "Ng" => 2,
        "I" => 3,
        "E" => 4,
        "dPdu" => 5,
        "dPdv" => 6,
        "u" => 7,
        "v" => 8,
        "du" => 9,
        "dv" => 10,
        "s" => 11,
        "t" => 12,
        "Cs" => 13,
        "Os" => 14,
        "Ci" => 15,
        "Oi" => 16,
        "L" => 17,
        "Cl" => 18,
        "Ol" => 19,
        "Ps" => 20,
        "time" => 21,
        "dtime" => 22,
        "dPdtime" => 23,
        "alpha" => 24,
        "ncomps" => 25,
        _ => return None,
    })
}

/// A name's length and first seven bytes as one number, so finding a name compares
/// numbers: names of at most seven bytes (every global's) are equal exactly when their keys
/// are.
fn name_key(name: &str) -> u64 {
    let b = name.as_bytes();
    // Byte by byte: a copy of a variable length is a call of `memcpy`, dearer than the
    // few bytes of a global's name.
    let bytes = b.iter().take(7).enumerate();
    let k = bytes.fold(0u64, |k, (i, c)| k | u64::from(*c) << (8 * i));
    k | (b.len().min(255) as u64) << 56
}

/// The position of `name` among `keys`, `same` confirming a longer name's full text.
fn find_key(keys: &[u64], name: &str, same: impl Fn(usize) -> bool) -> Option<usize> {
    let k = name_key(name);
    let long = name.len() > 7;
    (0..keys.len()).find(|&i| keys[i] == k && (!long || same(i)))
}

/// The pc of each `Loop`'s own `LoopNext` (its `LoopEnd` when it has none).
fn continue_points(code: &[Inst]) -> Vec<u32> {
    let mut next = vec![0; code.len()];
    let mut open: Vec<usize> = Vec::new();
    for (pc, inst) in code.iter().enumerate() {
        match inst {
            Inst::Loop { end_at } => {
                next[pc] = *end_at;
                open.push(pc);
            }
            Inst::LoopNext => {
                if let Some(&l) = open.last() {
                    next[l] = pc as u32;
                }
            }
            Inst::LoopEnd => {
                open.pop();
            }
            _ => {}
        }
    }
    next
}

/// Every call's registers against its import's signature.
fn check_calls(program: &Program, layouts: &[Layout]) -> Result<(), Vec<VerifyError>> {
    let mut errors = Vec::new();
    for (section, code) in [("init", &program.init), ("code", &program.code)] {
        for (pc, inst) in code.iter().enumerate() {
            let Inst::Call { import, dst, args } = inst else {
                continue;
            };
            let Some(i) = program.imports.get(*import as usize) else {
                continue;
            };
            let dst = dst.map(|d| layouts[d.0 as usize]);
            let args: Vec<Layout> = args.iter().map(|a| layouts[a.0 as usize]).collect();
            if let Err(message) = builtins::check_call(&i.signature, dst.as_ref(), &args) {
                errors.push(VerifyError {
                    section,
                    pc: pc as u32,
                    message: format!(
                        "the call of `{}` does not fit `{}`: {message}",
                        i.name, i.signature
                    ),
                });
            }
        }
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

impl Shader {
    /// Loads a program after verifying it; the verifier's errors come back otherwise.
    pub fn load(program: Program) -> Result<Shader, Vec<VerifyError>> {
        verify(&program)?;
        let layouts: Vec<Layout> = program.registers.iter().map(Layout::of).collect();
        // Index 0 is "", so a string register no one wrote reads as empty.
        let mut strings = vec![Str {
            text: Arc::from(""),
            channel: 0,
        }];
        let mut intern = |s: &str| -> f32 {
            let i = match strings.iter().position(|x| &*x.text == s && x.channel == 0) {
                Some(i) => i,
                None => {
                    strings.push(Str {
                        text: Arc::from(s),
                        channel: 0,
                    });
                    strings.len() - 1
                }
            };
            f32::from_bits(i as u32)
        };
        let mut constants = Vec::new();
        for (r, v) in &program.constants {
            let mut flat = Vec::new();
            flatten(v, &mut flat, &mut intern);
            constants.push((r.0 as usize, flat));
        }
        let calls = program
            .imports
            .iter()
            .map(|i| builtins::find(&i.name))
            .collect();
        check_calls(&program, &layouts)?;
        let lights = |kind| {
            program
                .code
                .iter()
                .any(|i| matches!(i, Inst::Light { kind: k, .. } if *k == kind))
        };
        let emission = if lights(LightLoop::Solar) {
            Emission::Distant
        } else if lights(LightLoop::Illuminate) {
            Emission::Local
        } else {
            Emission::Ambient
        };
        let (written_first, unseen) = written_before_read(&program);
        let defaults = overridable_defaults(&program);
        let mut constant = vec![false; layouts.len()];
        for (r, _) in &constants {
            constant[*r] = true;
        }
        let param_names = program
            .params
            .iter()
            .map(|p| Arc::from(p.name.as_str()))
            .collect();
        let global_keys = program.globals.iter().map(|g| name_key(&g.name)).collect();
        let mut standard = [None; STANDARD_GLOBALS];
        for (i, g) in program.globals.iter().enumerate() {
            if let Some(s) = standard_slot(&g.name) {
                standard[s].get_or_insert(i as u32);
            }
        }
        let param_keys = program.params.iter().map(|p| name_key(&p.name)).collect();
        let reads_light_params = program.imports.iter().any(|i| i.name == "lightsource");
        let reads_neighbours = program
            .imports
            .iter()
            .any(|i| builtins::NEIGHBOURLY.contains(&i.name.as_str()));
        let constant_light = constant_light(&program);
        let uniform_surface = uniform_surface(&program);
        let mut shader = Shader {
            reads_light_params,
            reads_neighbours,
            constant_light,
            uniform_surface,
            global_keys,
            param_keys,
            standard,
            init_next: continue_points(&program.init),
            code_next: continue_points(&program.code),
            layouts,
            strings: Arc::new(strings),
            constants,
            calls,
            emission,
            program,
            written_first,
            unseen,
            constant,
            param_names,
            pool: Mutex::new(Vec::new()),
            outputs: LightOutputs::default(),
            defaults,
        };
        let named = |s: &Shader, name: &str| s.global(name).or_else(|| s.param(name));
        shader.outputs = LightOutputs {
            l: shader.global("L"),
            cl: shader.global("Cl"),
            ol: shader.global("Ol"),
            category: named(&shader, "__category"),
            nondiffuse: named(&shader, "__nondiffuse"),
            nonspecular: named(&shader, "__nonspecular"),
        };
        Ok(shader)
    }

    pub fn name(&self) -> &str {
        &self.program.name
    }

    pub fn kind(&self) -> ShaderType {
        self.program.kind
    }

    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Whether a point's results can depend on the other points of its grid (through
    /// derivatives, or a filtered lookup): where not, a grid of one point gives each point
    /// the answer it has on any grid.
    pub fn reads_neighbours(&self) -> bool {
        self.reads_neighbours
    }

    /// Whether, as a light, it leaves the same `L`, `Cl` and `Ol` at every point of every
    /// grid of a frame (`constant_light`), so that one run answers for all of them: the
    /// standard `ambientlight` and `distantlight` (without shadows) do.
    pub fn constant_light(&self) -> bool {
        self.constant_light
    }

    /// Whether, as a surface, it leaves the same `Ci` and `Oi` at every point of a
    /// primitive whose `Cs` and `Os` are its attributes (`uniform_surface`), so that one
    /// run answers for every ray that meets it: the standard `constant` does, a backdrop's
    /// usual shader.
    pub fn uniform_surface(&self) -> bool {
        self.uniform_surface
    }

    /// How a light shader emits; surface and other shaders read as `Ambient`.
    pub fn emission(&self) -> Emission {
        self.emission
    }

    /// The register and layout of a parameter.
    pub fn param(&self, name: &str) -> Option<(Reg, Layout)> {
        let params = &self.program.params;
        let i = find_key(&self.param_keys, name, |i| params[i].name == name)?;
        let r = params[i].reg;
        Some((r, self.layouts[r.0 as usize]))
    }

    /// The register and layout of a global the shader uses.
    #[inline]
    pub fn global(&self, name: &str) -> Option<(Reg, Layout)> {
        let globals = &self.program.globals;
        let i = match standard_slot(name) {
            Some(s) => self.standard[s]? as usize,
            None => find_key(&self.global_keys, name, |i| globals[i].name == name)?,
        };
        let r = globals[i].reg;
        Some((r, self.layouts[r.0 as usize]))
    }

    /// A register file for `n` points with the constants set (and the run's other
    /// buffers, empty), and whether it is a finished run's, holding what that run left
    /// (`zero_stale` clears what this run could read of it). A fresh one is all zeros but
    /// the constants.
    pub(crate) fn registers(&self, n: usize) -> (RunBuffers, bool) {
        let reused = self.pool.lock().ok().and_then(|mut p| p.pop());
        let stale = reused.is_some();
        let mut buffers = reused.unwrap_or_else(|| RunBuffers {
            regs: vec![Vec::new(); self.layouts.len()],
            ..RunBuffers::default()
        });
        buffers.given.clear();
        // A reused file's registers are stale at any length: they are only made the
        // length of this run, and `zero_stale` clears what it reads. Zeroing them whole
        // when the length changed (each batch of ray hits has its own) was 2% of the
        // instructions of `rays_hd`.
        let regs = &mut buffers.regs;
        for (r, l) in regs.iter_mut().zip(&self.layouts) {
            r.resize(l.floats(n), 0.0);
        }
        for (r, v) in &self.constants {
            let l = &self.layouts[*r];
            let plane = l.plane(n);
            for (k, x) in v.iter().enumerate() {
                regs[*r][k * plane..(k + 1) * plane].fill(*x);
            }
        }
        (buffers, stale)
    }

    /// Zeros what a reused register file holds from its last run where this run could
    /// read it, but for the constants and those in `given`, which the caller set whole:
    /// every register when `masked` (points left off keep what a register holds), else
    /// the uniform ones and those read before they are written. A varying register written
    /// first is left to that write, which zeros it only where its mask leaves points off
    /// (most run over every point): those are flagged in `fresh`. Zeroing them all, and
    /// the globals a caller sets anyway, was a twentieth of a lit grid's shading.
    pub(crate) fn zero_stale(
        &self,
        regs: &mut [Vec<f32>],
        given: &[Reg],
        masked: bool,
        fresh: &mut Vec<bool>,
    ) {
        // Marks the given registers first (and clears each mark as it passes it): looking
        // each register up among the given ones was a pass over them per register.
        fresh.clear();
        fresh.resize(regs.len(), false);
        for g in given {
            if let Some(f) = fresh.get_mut(g.0 as usize) {
                *f = true;
            }
        }
        for (i, r) in regs.iter_mut().enumerate() {
            if std::mem::take(&mut fresh[i]) || self.constant[i] || self.unseen[i] {
                continue;
            }
            if !masked && self.written_first[i].is_some() && self.layouts[i].varying {
                fresh[i] = true;
            } else {
                r.fill(0.0);
            }
        }
    }

    /// Takes back a run's buffers for the next run.
    pub(crate) fn recycle(&self, buffers: RunBuffers) {
        if let Ok(mut p) = self.pool.lock() {
            if p.len() < 64 {
                p.push(buffers);
            }
        }
    }

    pub(crate) fn layout(&self, r: Reg) -> Layout {
        self.layouts[r.0 as usize]
    }
}

/// Whether a light's program leaves the same at every point of every grid: it reads no
/// global but its outputs and `P` (its own origin, one point, where no area shape gives it
/// points), its light loop is `solar` or none (the `L` of `illuminate` runs to each point),
/// and it calls only built-ins that answer from their arguments alone (`of_its_own`).
fn constant_light(program: &Program) -> bool {
    program.kind == ShaderType::Light
        && of_its_own(program, &["Cl", "Ol", "L", "P"])
        && !program.code.iter().any(|i| {
            matches!(
                i,
                Inst::Light {
                    kind: LightLoop::Illuminate | LightLoop::Illuminance,
                    ..
                }
            )
        })
}

/// A surface shader whose `Ci` and `Oi` are the same wherever it runs on one primitive
/// (without primitive variables): it reads no global but `Cs`, `Os` and its outputs, has
/// no light loop, and calls only built-ins that answer from their arguments alone
/// (`of_its_own`). What it leaves then depends on its parameters and the primitive's
/// attributes alone.
fn uniform_surface(program: &Program) -> bool {
    program.kind == ShaderType::Surface
        && of_its_own(program, &["Cs", "Os", "Ci", "Oi"])
        && !program
            .code
            .iter()
            .chain(&program.init)
            .any(|i| matches!(i, Inst::Light { .. }))
}

/// Whether a program reads no global but `globals` and calls only built-ins that answer
/// from their arguments alone (`builtins::FROM_ARGUMENTS`: not `printf`, which prints at
/// every run, nor `random`, nor the renderer's lookups and queries, whose answers depend
/// on the point or the ray).
fn of_its_own(program: &Program, globals: &[&str]) -> bool {
    program
        .globals
        .iter()
        .all(|g| globals.contains(&g.name.as_str()))
        && program
            .imports
            .iter()
            .all(|i| builtins::FROM_ARGUMENTS.contains(&i.name.as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_found_by_key_and_long_ones_by_their_text_too() {
        let names = ["P", "dPdtime", "longname", "longnamf", "P\0"];
        let keys: Vec<u64> = names.iter().map(|n| name_key(n)).collect();
        let find = |name: &str| find_key(&keys, name, |i| names[i] == name);
        assert_eq!(find("P"), Some(0));
        assert_eq!(find("dPdtime"), Some(1));
        assert_eq!(find("longname"), Some(2));
        assert_eq!(
            find("longnamf"),
            Some(3),
            "same first seven bytes and length"
        );
        assert_eq!(find("P\0"), Some(4), "a zero byte is part of the name");
        assert_eq!(find("N"), None);
        assert_eq!(find("longnam"), None);
        assert_eq!(find(""), None);
    }

    #[test]
    fn every_standard_global_has_its_own_slot() {
        let names = [
            "P", "N", "Ng", "I", "E", "dPdu", "dPdv", "u", "v", "du", "dv", "s", "t", "Cs", "Os",
            "Ci", "Oi", "L", "Cl", "Ol", "Ps", "time", "dtime", "dPdtime", "alpha", "ncomps",
        ];
        let slots: Vec<usize> = names.iter().filter_map(|n| standard_slot(n)).collect();
        assert_eq!(slots, (0..STANDARD_GLOBALS).collect::<Vec<_>>());
        assert_eq!(standard_slot("__category"), None);
    }
}
