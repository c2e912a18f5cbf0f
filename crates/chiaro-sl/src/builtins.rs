//! The one table of built-in function signatures of the Shading Language: what each
//! overload takes and returns, and what it needs of the renderer, so that resolving,
//! checking and lowering a call all read the same facts.

use std::collections::HashMap;
use std::sync::OnceLock;

use flags::{DERIV, IO, LIGHTING, MESSAGE, RENDERER};

use crate::types::Ty;

/// What a built-in needs beyond its arguments.
pub mod flags {
    /// Differentiates over the grid (Du, Dv, Deriv, area, calculatenormal, filterstep, texture filtering...).
    pub const DERIV: u32 = 1;
    /// Reads the lights of the current grid (ambient, diffuse, specular, specularbrdf, phong, illuminance-dependent functions).
    pub const LIGHTING: u32 = 2;
    /// Asks the renderer for textures, shadows, environments, rays, point clouds (texture, environment, shadow, bump, trace, occlusion, ...).
    pub const RENDERER: u32 = 4;
    /// Asks the renderer for state (option, attribute, rendererinfo, textureinfo, lightsource, surface, displacement, atmosphere, incident, opposite).
    pub const MESSAGE: u32 = 8;
    /// Prints or formats (printf, format).
    pub const IO: u32 = 16;
}

/// One overload of a built-in function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Builtin {
    pub name: &'static str,
    /// Return type code (see `args`), `o` for void.
    pub ret: &'static str,
    /// Argument codes, one per argument: `f` float, `c` color, `p` point, `v` vector, `n` normal,
    /// `m` matrix, `s` string. An upper-case code (`F`, `C`, `P`, `V`, `N`, `M`, `S`) is an `output`
    /// argument written by the function. `[]` after a code: an array of any length (`f[]`).
    /// `?` after a code: optional (may be left out, only at the end, before any `.`).
    /// `*` after a code: that argument may repeat (spline's control values, min/max's extra args).
    /// `.` as the last code: a list of "name", value pairs (texture and shadow options, filterstep's "width"...).
    /// Codes are separated by nothing: "pf" is (point, float); "f[]f" is (float[], float).
    pub args: &'static str,
    pub flags: u32,
    /// The RISpec section (`15.1`...) or, for extensions, the origin as the spec file names it (e.g. `prman`, `3delight`, `aqsis`, `pixie`).
    pub section: &'static str,
}

/// Keeps each row of [`BUILTINS`] to one line.
const fn b(
    name: &'static str,
    ret: &'static str,
    args: &'static str,
    flags: u32,
    section: &'static str,
) -> Builtin {
    Builtin {
        name,
        ret,
        args,
        flags,
        section,
    }
}

/// Every built-in, grouped by section in the spec's order.
pub static BUILTINS: &[Builtin] = &[
    b("radians", "f", "f", 0, "15.1"),
    b("degrees", "f", "f", 0, "15.1"),
    b("sin", "f", "f", 0, "15.1"),
    b("asin", "f", "f", 0, "15.1"),
    b("cos", "f", "f", 0, "15.1"),
    b("acos", "f", "f", 0, "15.1"),
    b("tan", "f", "f", 0, "15.1"),
    b("atan", "f", "f", 0, "15.1"),
    b("atan", "f", "ff", 0, "15.1"),
    b("pow", "f", "ff", 0, "15.1"),
    b("exp", "f", "f", 0, "15.1"),
    b("sqrt", "f", "f", 0, "15.1"),
    b("inversesqrt", "f", "f", 0, "15.1"),
    b("log", "f", "f", 0, "15.1"),
    b("log", "f", "ff", 0, "15.1"),
    b("mod", "f", "ff", 0, "15.1"),
    b("abs", "f", "f", 0, "15.1"),
    b("sign", "f", "f", 0, "15.1"),
    b("min", "f", "ff*", 0, "15.1"),
    b("min", "p", "pp*", 0, "15.1"),
    b("min", "v", "vv*", 0, "15.1"),
    b("min", "n", "nn*", 0, "15.1"),
    b("min", "c", "cc*", 0, "15.1"),
    b("max", "f", "ff*", 0, "15.1"),
    b("max", "p", "pp*", 0, "15.1"),
    b("max", "v", "vv*", 0, "15.1"),
    b("max", "n", "nn*", 0, "15.1"),
    b("max", "c", "cc*", 0, "15.1"),
    b("clamp", "f", "fff", 0, "15.1"),
    b("clamp", "p", "ppp", 0, "15.1"),
    b("clamp", "v", "vvv", 0, "15.1"),
    b("clamp", "n", "nnn", 0, "15.1"),
    b("clamp", "c", "ccc", 0, "15.1"),
    b("mix", "f", "fff", 0, "15.1"),
    b("mix", "p", "ppf", 0, "15.1"),
    b("mix", "v", "vvf", 0, "15.1"),
    b("mix", "n", "nnf", 0, "15.1"),
    b("mix", "c", "ccf", 0, "15.1"),
    b("floor", "f", "f", 0, "15.1"),
    b("ceil", "f", "f", 0, "15.1"),
    b("round", "f", "f", 0, "15.1"),
    b("step", "f", "ff", 0, "15.1"),
    b("smoothstep", "f", "fff", 0, "15.1"),
    b("filterstep", "f", "ff.", DERIV, "15.1"),
    b("filterstep", "f", "fff.", DERIV, "15.1"),
    b("spline", "f", "fffff*", 0, "15.1"),
    b("spline", "f", "sfffff*", 0, "15.1"),
    b("spline", "f", "ff[]", 0, "15.1"),
    b("spline", "f", "sff[]", 0, "15.1"),
    b("spline", "c", "fcccc*", 0, "15.1"),
    b("spline", "c", "sfcccc*", 0, "15.1"),
    b("spline", "c", "fc[]", 0, "15.1"),
    b("spline", "c", "sfc[]", 0, "15.1"),
    b("spline", "p", "fpppp*", 0, "15.1"),
    b("spline", "p", "sfpppp*", 0, "15.1"),
    b("spline", "p", "fp[]", 0, "15.1"),
    b("spline", "p", "sfp[]", 0, "15.1"),
    b("spline", "v", "fvvvv*", 0, "15.1"),
    b("spline", "v", "sfvvvv*", 0, "15.1"),
    b("spline", "v", "fv[]", 0, "15.1"),
    b("spline", "v", "sfv[]", 0, "15.1"),
    b("Du", "f", "f", DERIV, "15.1"),
    b("Dv", "f", "f", DERIV, "15.1"),
    b("Deriv", "f", "ff", DERIV, "15.1"),
    b("Du", "c", "c", DERIV, "15.1"),
    b("Dv", "c", "c", DERIV, "15.1"),
    b("Deriv", "c", "cf", DERIV, "15.1"),
    b("Du", "p", "p", DERIV, "15.1"),
    b("Dv", "p", "p", DERIV, "15.1"),
    b("Deriv", "p", "pf", DERIV, "15.1"),
    b("Du", "v", "v", DERIV, "15.1"),
    b("Dv", "v", "v", DERIV, "15.1"),
    b("Deriv", "v", "vf", DERIV, "15.1"),
    b("random", "f", "", 0, "15.1"),
    b("random", "c", "", 0, "15.1"),
    b("random", "p", "", 0, "15.1"),
    b("noise", "f", "f", 0, "15.1"),
    b("noise", "f", "ff", 0, "15.1"),
    b("noise", "f", "p", 0, "15.1"),
    b("noise", "f", "pf", 0, "15.1"),
    b("noise", "c", "f", 0, "15.1"),
    b("noise", "c", "ff", 0, "15.1"),
    b("noise", "c", "p", 0, "15.1"),
    b("noise", "c", "pf", 0, "15.1"),
    b("noise", "p", "f", 0, "15.1"),
    b("noise", "p", "ff", 0, "15.1"),
    b("noise", "p", "p", 0, "15.1"),
    b("noise", "p", "pf", 0, "15.1"),
    b("noise", "v", "f", 0, "15.1"),
    b("noise", "v", "ff", 0, "15.1"),
    b("noise", "v", "p", 0, "15.1"),
    b("noise", "v", "pf", 0, "15.1"),
    b("pnoise", "f", "ff", 0, "15.1"),
    b("pnoise", "f", "ffff", 0, "15.1"),
    b("pnoise", "f", "pp", 0, "15.1"),
    b("pnoise", "f", "pfpf", 0, "15.1"),
    b("pnoise", "c", "ff", 0, "15.1"),
    b("pnoise", "c", "ffff", 0, "15.1"),
    b("pnoise", "c", "pp", 0, "15.1"),
    b("pnoise", "c", "pfpf", 0, "15.1"),
    b("pnoise", "p", "ff", 0, "15.1"),
    b("pnoise", "p", "ffff", 0, "15.1"),
    b("pnoise", "p", "pp", 0, "15.1"),
    b("pnoise", "p", "pfpf", 0, "15.1"),
    b("pnoise", "v", "ff", 0, "15.1"),
    b("pnoise", "v", "ffff", 0, "15.1"),
    b("pnoise", "v", "pp", 0, "15.1"),
    b("pnoise", "v", "pfpf", 0, "15.1"),
    b("cellnoise", "f", "f", 0, "15.1"),
    b("cellnoise", "f", "ff", 0, "15.1"),
    b("cellnoise", "f", "p", 0, "15.1"),
    b("cellnoise", "f", "pf", 0, "15.1"),
    b("cellnoise", "c", "f", 0, "15.1"),
    b("cellnoise", "c", "ff", 0, "15.1"),
    b("cellnoise", "c", "p", 0, "15.1"),
    b("cellnoise", "c", "pf", 0, "15.1"),
    b("cellnoise", "p", "f", 0, "15.1"),
    b("cellnoise", "p", "ff", 0, "15.1"),
    b("cellnoise", "p", "p", 0, "15.1"),
    b("cellnoise", "p", "pf", 0, "15.1"),
    b("cellnoise", "v", "f", 0, "15.1"),
    b("cellnoise", "v", "ff", 0, "15.1"),
    b("cellnoise", "v", "p", 0, "15.1"),
    b("cellnoise", "v", "pf", 0, "15.1"),
    b("xcomp", "f", "p", 0, "15.2"),
    b("xcomp", "f", "v", 0, "15.2"),
    b("xcomp", "f", "n", 0, "15.2"),
    b("ycomp", "f", "p", 0, "15.2"),
    b("ycomp", "f", "v", 0, "15.2"),
    b("ycomp", "f", "n", 0, "15.2"),
    b("zcomp", "f", "p", 0, "15.2"),
    b("zcomp", "f", "v", 0, "15.2"),
    b("zcomp", "f", "n", 0, "15.2"),
    b("setxcomp", "o", "Pf", 0, "15.2"),
    b("setxcomp", "o", "Vf", 0, "15.2"),
    b("setxcomp", "o", "Nf", 0, "15.2"),
    b("setycomp", "o", "Pf", 0, "15.2"),
    b("setycomp", "o", "Vf", 0, "15.2"),
    b("setycomp", "o", "Nf", 0, "15.2"),
    b("setzcomp", "o", "Pf", 0, "15.2"),
    b("setzcomp", "o", "Vf", 0, "15.2"),
    b("setzcomp", "o", "Nf", 0, "15.2"),
    b("length", "f", "v", 0, "15.2"),
    b("normalize", "v", "v", 0, "15.2"),
    b("distance", "f", "pp", 0, "15.2"),
    b("ptlined", "f", "ppp", 0, "15.2"),
    b("rotate", "p", "pfpp", 0, "15.2"),
    b("area", "f", "p", DERIV, "15.2"),
    b("faceforward", "v", "vvv?", 0, "15.2"),
    b("reflect", "v", "vv", 0, "15.2"),
    b("refract", "v", "vvf", 0, "15.2"),
    b("fresnel", "o", "vvfFF", 0, "15.2"),
    b("fresnel", "o", "vvfFFVV", 0, "15.2"),
    b("transform", "p", "sp", 0, "15.2"),
    b("transform", "p", "ssp", 0, "15.2"),
    b("transform", "p", "mp", 0, "15.2"),
    b("transform", "p", "smp", 0, "15.2"),
    b("vtransform", "v", "sv", 0, "15.2"),
    b("vtransform", "v", "ssv", 0, "15.2"),
    b("vtransform", "v", "mv", 0, "15.2"),
    b("vtransform", "v", "smv", 0, "15.2"),
    b("ntransform", "n", "sn", 0, "15.2"),
    b("ntransform", "n", "ssn", 0, "15.2"),
    b("ntransform", "n", "mn", 0, "15.2"),
    b("ntransform", "n", "smn", 0, "15.2"),
    b("depth", "f", "p", 0, "15.2"),
    b("calculatenormal", "n", "p", DERIV, "15.2"),
    b("comp", "f", "cf", 0, "15.3"),
    b("setcomp", "o", "Cff", 0, "15.3"),
    // mix(color, color, float), listed again here, is the generic one of 15.1.
    b("ctransform", "c", "sc", 0, "15.3"),
    b("ctransform", "c", "ssc", 0, "15.3"),
    b("comp", "f", "mff", 0, "15.4"),
    b("setcomp", "o", "Mfff", 0, "15.4"),
    b("determinant", "f", "m", 0, "15.4"),
    b("translate", "m", "mv", 0, "15.4"),
    b("rotate", "m", "mfv", 0, "15.4"),
    b("scale", "m", "mp", 0, "15.4"),
    b("concat", "s", "ss*", 0, "15.5"),
    // The values after a pattern are of any type and need not pair up; `.` is the one code
    // that takes them.
    b("printf", "o", "s.", IO, "15.5"),
    b("format", "s", "s.", IO, "15.5"),
    b("match", "f", "ss", 0, "15.5"),
    b("ambient", "c", "", LIGHTING, "15.6"),
    b("diffuse", "c", "n", LIGHTING, "15.6"),
    b("specular", "c", "nvf", LIGHTING, "15.6"),
    b("specularbrdf", "c", "vnvf", LIGHTING, "15.6"),
    b("phong", "c", "nvf", LIGHTING, "15.6"),
    // PRMan 11 added the options ("bias", "maxdist"...) to RISpec's trace; one entry, so
    // that a call without options still matches only once.
    b("trace", "c", "pv.", RENDERER, "15.6"),
    // With one coordinate (or none: s, t) the filter's size comes from derivatives; four corners
    // give it.
    b("texture", "f", "s.", DERIV | RENDERER, "15.7.1"),
    b("texture", "f", "sff.", DERIV | RENDERER, "15.7.1"),
    b("texture", "f", "sffffffff.", RENDERER, "15.7.1"),
    b("texture", "c", "s.", DERIV | RENDERER, "15.7.1"),
    b("texture", "c", "sff.", DERIV | RENDERER, "15.7.1"),
    b("texture", "c", "sffffffff.", RENDERER, "15.7.1"),
    b("environment", "f", "sv.", DERIV | RENDERER, "15.7.2"),
    b("environment", "f", "svvvv.", RENDERER, "15.7.2"),
    b("environment", "c", "sv.", DERIV | RENDERER, "15.7.2"),
    b("environment", "c", "svvvv.", RENDERER, "15.7.2"),
    b("shadow", "f", "sp.", DERIV | RENDERER, "15.7.3"),
    b("shadow", "f", "spppp.", RENDERER, "15.7.3"),
    // Answers are of any type, arrays too ("resolution" is float[2]).
    b("textureinfo", "f", "ssF", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssC", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssP", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssV", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssN", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssM", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssS", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssF[]", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssC[]", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssP[]", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssV[]", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssN[]", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssM[]", MESSAGE, "15.7.4"),
    b("textureinfo", "f", "ssS[]", MESSAGE, "15.7.4"),
    b("atmosphere", "f", "sF", MESSAGE, "15.8"),
    b("atmosphere", "f", "sC", MESSAGE, "15.8"),
    b("atmosphere", "f", "sP", MESSAGE, "15.8"),
    b("atmosphere", "f", "sV", MESSAGE, "15.8"),
    b("atmosphere", "f", "sN", MESSAGE, "15.8"),
    b("atmosphere", "f", "sM", MESSAGE, "15.8"),
    b("atmosphere", "f", "sS", MESSAGE, "15.8"),
    b("atmosphere", "f", "sF[]", MESSAGE, "15.8"),
    b("atmosphere", "f", "sC[]", MESSAGE, "15.8"),
    b("atmosphere", "f", "sP[]", MESSAGE, "15.8"),
    b("atmosphere", "f", "sV[]", MESSAGE, "15.8"),
    b("atmosphere", "f", "sN[]", MESSAGE, "15.8"),
    b("atmosphere", "f", "sM[]", MESSAGE, "15.8"),
    b("atmosphere", "f", "sS[]", MESSAGE, "15.8"),
    b("displacement", "f", "sF", MESSAGE, "15.8"),
    b("displacement", "f", "sC", MESSAGE, "15.8"),
    b("displacement", "f", "sP", MESSAGE, "15.8"),
    b("displacement", "f", "sV", MESSAGE, "15.8"),
    b("displacement", "f", "sN", MESSAGE, "15.8"),
    b("displacement", "f", "sM", MESSAGE, "15.8"),
    b("displacement", "f", "sS", MESSAGE, "15.8"),
    b("displacement", "f", "sF[]", MESSAGE, "15.8"),
    b("displacement", "f", "sC[]", MESSAGE, "15.8"),
    b("displacement", "f", "sP[]", MESSAGE, "15.8"),
    b("displacement", "f", "sV[]", MESSAGE, "15.8"),
    b("displacement", "f", "sN[]", MESSAGE, "15.8"),
    b("displacement", "f", "sM[]", MESSAGE, "15.8"),
    b("displacement", "f", "sS[]", MESSAGE, "15.8"),
    // lightsource reads the light of the enclosing illuminance.
    b("lightsource", "f", "sF", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sC", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sP", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sV", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sN", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sM", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sS", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sF[]", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sC[]", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sP[]", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sV[]", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sN[]", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sM[]", LIGHTING | MESSAGE, "15.8"),
    b("lightsource", "f", "sS[]", LIGHTING | MESSAGE, "15.8"),
    b("surface", "f", "sF", MESSAGE, "15.8"),
    b("surface", "f", "sC", MESSAGE, "15.8"),
    b("surface", "f", "sP", MESSAGE, "15.8"),
    b("surface", "f", "sV", MESSAGE, "15.8"),
    b("surface", "f", "sN", MESSAGE, "15.8"),
    b("surface", "f", "sM", MESSAGE, "15.8"),
    b("surface", "f", "sS", MESSAGE, "15.8"),
    b("surface", "f", "sF[]", MESSAGE, "15.8"),
    b("surface", "f", "sC[]", MESSAGE, "15.8"),
    b("surface", "f", "sP[]", MESSAGE, "15.8"),
    b("surface", "f", "sV[]", MESSAGE, "15.8"),
    b("surface", "f", "sN[]", MESSAGE, "15.8"),
    b("surface", "f", "sM[]", MESSAGE, "15.8"),
    b("surface", "f", "sS[]", MESSAGE, "15.8"),
    b("incident", "f", "sF", MESSAGE, "15.8"),
    b("incident", "f", "sC", MESSAGE, "15.8"),
    b("incident", "f", "sP", MESSAGE, "15.8"),
    b("incident", "f", "sV", MESSAGE, "15.8"),
    b("incident", "f", "sN", MESSAGE, "15.8"),
    b("incident", "f", "sM", MESSAGE, "15.8"),
    b("incident", "f", "sS", MESSAGE, "15.8"),
    b("incident", "f", "sF[]", MESSAGE, "15.8"),
    b("incident", "f", "sC[]", MESSAGE, "15.8"),
    b("incident", "f", "sP[]", MESSAGE, "15.8"),
    b("incident", "f", "sV[]", MESSAGE, "15.8"),
    b("incident", "f", "sN[]", MESSAGE, "15.8"),
    b("incident", "f", "sM[]", MESSAGE, "15.8"),
    b("incident", "f", "sS[]", MESSAGE, "15.8"),
    b("opposite", "f", "sF", MESSAGE, "15.8"),
    b("opposite", "f", "sC", MESSAGE, "15.8"),
    b("opposite", "f", "sP", MESSAGE, "15.8"),
    b("opposite", "f", "sV", MESSAGE, "15.8"),
    b("opposite", "f", "sN", MESSAGE, "15.8"),
    b("opposite", "f", "sM", MESSAGE, "15.8"),
    b("opposite", "f", "sS", MESSAGE, "15.8"),
    b("opposite", "f", "sF[]", MESSAGE, "15.8"),
    b("opposite", "f", "sC[]", MESSAGE, "15.8"),
    b("opposite", "f", "sP[]", MESSAGE, "15.8"),
    b("opposite", "f", "sV[]", MESSAGE, "15.8"),
    b("opposite", "f", "sN[]", MESSAGE, "15.8"),
    b("opposite", "f", "sM[]", MESSAGE, "15.8"),
    b("opposite", "f", "sS[]", MESSAGE, "15.8"),
    b("attribute", "f", "sF", MESSAGE, "15.8"),
    b("attribute", "f", "sC", MESSAGE, "15.8"),
    b("attribute", "f", "sP", MESSAGE, "15.8"),
    b("attribute", "f", "sV", MESSAGE, "15.8"),
    b("attribute", "f", "sN", MESSAGE, "15.8"),
    b("attribute", "f", "sM", MESSAGE, "15.8"),
    b("attribute", "f", "sS", MESSAGE, "15.8"),
    b("attribute", "f", "sF[]", MESSAGE, "15.8"),
    b("attribute", "f", "sC[]", MESSAGE, "15.8"),
    b("attribute", "f", "sP[]", MESSAGE, "15.8"),
    b("attribute", "f", "sV[]", MESSAGE, "15.8"),
    b("attribute", "f", "sN[]", MESSAGE, "15.8"),
    b("attribute", "f", "sM[]", MESSAGE, "15.8"),
    b("attribute", "f", "sS[]", MESSAGE, "15.8"),
    b("option", "f", "sF", MESSAGE, "15.8"),
    b("option", "f", "sC", MESSAGE, "15.8"),
    b("option", "f", "sP", MESSAGE, "15.8"),
    b("option", "f", "sV", MESSAGE, "15.8"),
    b("option", "f", "sN", MESSAGE, "15.8"),
    b("option", "f", "sM", MESSAGE, "15.8"),
    b("option", "f", "sS", MESSAGE, "15.8"),
    b("option", "f", "sF[]", MESSAGE, "15.8"),
    b("option", "f", "sC[]", MESSAGE, "15.8"),
    b("option", "f", "sP[]", MESSAGE, "15.8"),
    b("option", "f", "sV[]", MESSAGE, "15.8"),
    b("option", "f", "sN[]", MESSAGE, "15.8"),
    b("option", "f", "sM[]", MESSAGE, "15.8"),
    b("option", "f", "sS[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sF", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sC", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sP", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sV", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sN", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sM", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sS", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sF[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sC[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sP[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sV[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sN[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sM[]", MESSAGE, "15.8"),
    b("rendererinfo", "f", "sS[]", MESSAGE, "15.8"),
    b("shadername", "s", "", MESSAGE, "15.8"),
    b("shadername", "s", "s", MESSAGE, "15.8"),
    // Extensions, in the spec file's order. gather is a statement, like illuminance.
    // A colour per channel: what coloured glass lets through in a deep shadow map.
    b("shadow", "c", "sp.", DERIV | RENDERER, "prman"),
    b("shadow", "c", "spppp.", RENDERER, "prman"),
    b("occlusion", "f", "pnf.", RENDERER, "prman"),
    // Aqsis looks occlusion up in shadow-map occlusion maps.
    b("occlusion", "f", "spnf.", RENDERER, "aqsis"),
    b("indirectdiffuse", "c", "pnf.", RENDERER, "prman"),
    b("photonmap", "c", "spn.", RENDERER, "prman"),
    b("caustic", "c", "pn", RENDERER, "prman"),
    b("transmission", "c", "pp.", RENDERER, "prman"),
    b("rayinfo", "f", "sF", MESSAGE, "prman"),
    b("rayinfo", "f", "sC", MESSAGE, "prman"),
    b("rayinfo", "f", "sP", MESSAGE, "prman"),
    b("rayinfo", "f", "sV", MESSAGE, "prman"),
    b("rayinfo", "f", "sN", MESSAGE, "prman"),
    b("rayinfo", "f", "sM", MESSAGE, "prman"),
    b("rayinfo", "f", "sS", MESSAGE, "prman"),
    b("rayinfo", "f", "sF[]", MESSAGE, "prman"),
    b("rayinfo", "f", "sC[]", MESSAGE, "prman"),
    b("rayinfo", "f", "sP[]", MESSAGE, "prman"),
    b("rayinfo", "f", "sV[]", MESSAGE, "prman"),
    b("rayinfo", "f", "sN[]", MESSAGE, "prman"),
    b("rayinfo", "f", "sM[]", MESSAGE, "prman"),
    b("rayinfo", "f", "sS[]", MESSAGE, "prman"),
    b("raydepth", "f", "", MESSAGE, "prman"),
    // 3Delight's and AIR's names for the depth of the ray being shaded and whether it is
    // a shadow ray.
    b("raylevel", "f", "", MESSAGE, "3delight"),
    b("isshadowray", "f", "", MESSAGE, "3delight"),
    b("visibility", "f", "pp", RENDERER, "prman"),
    b("bake3d", "f", "sspn.", RENDERER, "prman"),
    b("texture3d", "f", "spn.", RENDERER, "prman"),
    b("bake", "o", "sfff", RENDERER, "bmrt"),
    b("bake", "o", "sffc", RENDERER, "bmrt"),
    b("bake", "o", "sffp", RENDERER, "bmrt"),
    b("bake", "o", "sffv", RENDERER, "bmrt"),
    b("bake", "o", "sffn", RENDERER, "bmrt"),
    b("bump", "p", "svvv.", DERIV | RENDERER, "ri3.1"),
    // A statement with a body (`gather(...) stmt else stmt`): the call casts the rays and
    // gives how many a point casts; for each ray, `gather ray` (a name no shader can call)
    // writes the values named "surface:Ci", "ray:length"... and gives 1 where it met
    // something (`lower::gather`).
    b("gather", "f", "spvff.", RENDERER, "prman"),
    b("gather ray", "f", "f.", RENDERER, "chiaro"),
    // PRMan 13's measure ("dicing"...), which MOSAIC's shaders pass.
    b("area", "f", "ps", DERIV, "prman"),
    // Pixie takes comp and setcomp on points, vectors and normals too.
    b("comp", "f", "pf", 0, "pixie"),
    b("comp", "f", "vf", 0, "pixie"),
    b("comp", "f", "nf", 0, "pixie"),
    b("setcomp", "o", "Pff", 0, "pixie"),
    b("setcomp", "o", "Vff", 0, "pixie"),
    b("setcomp", "o", "Nff", 0, "pixie"),
    // BMRT's ray server, a DSO shadeop PRMan shaders called through `rayserver.h` (points
    // and directions in world space): trace, visibility, rayhittest, fulltrace, areashadow,
    // then indirect light and photon-map caustics.
    b("rayserver", "c", "pv", RENDERER, "bmrt"),
    b("rayserver", "c", "pp", RENDERER, "bmrt"),
    b("rayserver", "f", "pvPN", RENDERER, "bmrt"),
    b("rayserver", "f", "pvCFPNPV", RENDERER, "bmrt"),
    b("rayserver", "c", "pfs", RENDERER, "bmrt"),
    b("rayserver_indirect", "c", "pn", RENDERER, "bmrt"),
    b("rayserver_photon", "c", "pvnv", RENDERER, "bmrt"),
    b("bump", "p", "svvvff.", DERIV | RENDERER, "ri3.1"),
    b("bump", "p", "svvvffffffff.", RENDERER, "ri3.1"),
    b("mtransform", "m", "sm", 0, "prman"),
    b("mtransform", "m", "ssm", 0, "prman"),
    b("urandom", "f", "", 0, "pixie"),
    b("raylabel", "s", "", MESSAGE, "pixie"),
    b("clearlighting", "o", "", LIGHTING, "pixie"),
    b("arraylength", "f", "f[]", 0, "prman"),
    b("arraylength", "f", "c[]", 0, "prman"),
    b("arraylength", "f", "p[]", 0, "prman"),
    b("arraylength", "f", "v[]", 0, "prman"),
    b("arraylength", "f", "n[]", 0, "prman"),
    b("arraylength", "f", "m[]", 0, "prman"),
    b("arraylength", "f", "s[]", 0, "prman"),
    b("push", "o", "F[]f", 0, "prman"),
    b("push", "o", "C[]c", 0, "prman"),
    b("push", "o", "P[]p", 0, "prman"),
    b("push", "o", "V[]v", 0, "prman"),
    b("push", "o", "N[]n", 0, "prman"),
    b("push", "o", "M[]m", 0, "prman"),
    b("push", "o", "S[]s", 0, "prman"),
    b("pop", "f", "F[]", 0, "prman"),
    b("pop", "c", "C[]", 0, "prman"),
    b("pop", "p", "P[]", 0, "prman"),
    b("pop", "v", "V[]", 0, "prman"),
    b("pop", "n", "N[]", 0, "prman"),
    b("pop", "m", "M[]", 0, "prman"),
    b("pop", "s", "S[]", 0, "prman"),
    b("resize", "o", "F[]f", 0, "prman"),
    b("resize", "o", "C[]f", 0, "prman"),
    b("resize", "o", "P[]f", 0, "prman"),
    b("resize", "o", "V[]f", 0, "prman"),
    b("resize", "o", "N[]f", 0, "prman"),
    b("resize", "o", "M[]f", 0, "prman"),
    b("resize", "o", "S[]f", 0, "prman"),
    b("reserve", "o", "F[]f", 0, "prman"),
    b("reserve", "o", "C[]f", 0, "prman"),
    b("reserve", "o", "P[]f", 0, "prman"),
    b("reserve", "o", "V[]f", 0, "prman"),
    b("reserve", "o", "N[]f", 0, "prman"),
    b("reserve", "o", "M[]f", 0, "prman"),
    b("reserve", "o", "S[]f", 0, "prman"),
    // The channel is an argument here, not a `[channel]` suffix on the name.
    b("ptexture", "f", "sff.", DERIV | RENDERER, "prman"),
    b("ptexture", "c", "sff.", DERIV | RENDERER, "prman"),
    b("erf", "f", "f", 0, "prman"),
    b("erfc", "f", "f", 0, "prman"),
    // Overloads of RISpec functions that Aqsis and Pixie agree on, or that the spec file names,
    // here so that `overloads` gives the standard ones first.
    b("mix", "c", "ccc", 0, "aqsis"),
    b("Du", "n", "n", DERIV, "aqsis"),
    b("Dv", "n", "n", DERIV, "aqsis"),
    b("Deriv", "n", "nf", DERIV, "aqsis"),
    b("normalize", "p", "p", 0, "aqsis"),
    b("normalize", "n", "n", 0, "pixie"),
    // AIR's: what a procedure shader prints is RIB, read where its `Procedure` stands.
    b("ribprintf", "o", "s.", IO, "air"),
];

/// The overloads of `name`, in table order.
/// Old names of built-ins that shaders still use, each with its current name: a call of
/// one is a call of the other, with a warning.
pub const RENAMED: &[(&str, &str)] = &[
    // BMRT's and PRMan 3's name for transform on points.
    ("ptransform", "transform"),
];

/// The current name of `name` when it is an old one.
pub fn renamed(name: &str) -> Option<&'static str> {
    RENAMED
        .iter()
        .find(|(old, _)| *old == name)
        .map(|(_, new)| *new)
}

/// Whether the optional parameter `name` of `function` is one the renderer writes (PRMan's
/// `occlusion(..., "environmentcolor", c)`): the variable after it is written by the call.
pub fn writes_option(function: &str, name: &str) -> bool {
    matches!(
        (function, name),
        ("occlusion", "environmentcolor" | "environmentdir") | ("indirectdiffuse", "occlusion")
    )
}

pub fn overloads(name: &str) -> impl Iterator<Item = &'static Builtin> + '_ {
    by_name().get(name).into_iter().flatten().copied()
}

/// The table by name, built once: the checker asks for a name's overloads at every call and
/// at every uniform/varying test of one, so a hash lookup replaces a scan of the table.
fn by_name() -> &'static HashMap<&'static str, Vec<&'static Builtin>> {
    static INDEX: OnceLock<HashMap<&'static str, Vec<&'static Builtin>>> = OnceLock::new();
    INDEX.get_or_init(|| {
        let mut index: HashMap<&'static str, Vec<&'static Builtin>> = HashMap::new();
        for b in BUILTINS {
            index.entry(b.name).or_default().push(b);
        }
        index
    })
}

/// One parameter of a built-in, read from its codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Formal {
    pub ty: Ty,
    pub output: bool,
    pub optional: bool,
    pub repeat: bool,
}

/// A built-in's parameters, and whether a name/value list may follow them.
pub(crate) fn formals(codes: &str) -> (Vec<Formal>, bool) {
    let bytes = codes.as_bytes();
    let mut out: Vec<Formal> = Vec::new();
    let mut pairs = false;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'.' => pairs = true,
            b'[' => {
                if let Some(last) = out.last_mut() {
                    last.ty = last.ty.array(None).unwrap_or(last.ty);
                }
                i += 1;
            }
            b'?' => {
                if let Some(last) = out.last_mut() {
                    last.optional = true;
                }
            }
            b'*' => {
                if let Some(last) = out.last_mut() {
                    last.repeat = true;
                }
            }
            c => out.push(Formal {
                ty: Ty::from_code(c).unwrap_or(Ty::Float),
                output: c.is_ascii_uppercase(),
                optional: false,
                repeat: false,
            }),
        }
        i += 1;
    }
    (out, pairs)
}

#[cfg(test)]
mod tests {
    use std::collections::{BTreeSet, HashSet};

    use super::*;

    /// Checks codes against the grammar of [`Builtin::args`], so that a slip in the table fails
    /// here rather than in the checker that reads it. A repeated argument is the last one (before
    /// a `.`), and nothing required follows an optional one, so every code string has one reading.
    fn check_codes(codes: &str) -> Result<(), String> {
        let mut chars = codes.chars().peekable();
        let mut optional = false;
        let mut repeated = false;
        while let Some(c) = chars.next() {
            if c == '.' {
                return match chars.next() {
                    None => Ok(()),
                    Some(_) => Err(format!("{codes:?}: `.` before the end")),
                };
            }
            if !"fcpvnmsFCPVNMS".contains(c) {
                return Err(format!("{codes:?}: {c:?} is not a type code"));
            }
            if repeated {
                return Err(format!("{codes:?}: an argument after a repeated one"));
            }
            if chars.next_if_eq(&'[').is_some() && chars.next_if_eq(&']').is_none() {
                return Err(format!("{codes:?}: `[` without `]`"));
            }
            match chars.next_if(|&c| c == '?' || c == '*') {
                Some('?') => optional = true,
                Some(_) if optional => {
                    return Err(format!(
                        "{codes:?}: a repeated argument after an optional one"
                    ))
                }
                Some(_) => repeated = true,
                None if optional => {
                    return Err(format!(
                        "{codes:?}: a required argument after an optional one"
                    ))
                }
                None => {}
            }
        }
        Ok(())
    }

    #[test]
    fn check_codes_takes_the_grammar_and_nothing_else() {
        for good in [
            "", "f", "pf", "f[]f", "ssF[]", "vvv?", "f?f?", "ff*", "s.", "sff.", "f?.",
        ] {
            assert_eq!(check_codes(good), Ok(()), "{good:?}");
        }
        for bad in [
            "x", "o", "f?f", ".f", "..", "f*f", "f*?", "f?f*", "f[", "f]", "f[]]", "f**", "f??",
            "[]", "?", "*f",
        ] {
            assert!(check_codes(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn every_entry_is_well_formed() {
        let all = DERIV | LIGHTING | RENDERER | MESSAGE | IO;
        for e in BUILTINS {
            // Chiaro's own helpers of statements have two words, a name no shader can call.
            let words = e.name.split(' ').count();
            assert!(words == 1 || (words == 2 && e.section == "chiaro"), "{e:?}");
            assert!(
                e.name.starts_with(|c: char| c.is_ascii_alphabetic())
                    && e.name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == ' '),
                "{e:?}"
            );
            assert!(
                matches!(e.ret, "f" | "c" | "p" | "v" | "n" | "m" | "s" | "o"),
                "{e:?}"
            );
            assert_eq!(check_codes(e.args), Ok(()), "{e:?}");
            assert_eq!(e.flags & !all, 0, "{e:?}");
            assert!(!e.section.is_empty(), "{e:?}");
        }
    }

    #[test]
    fn no_entry_is_there_twice() {
        let mut seen = HashSet::new();
        let twice: Vec<&Builtin> = BUILTINS
            .iter()
            .filter(|e| !seen.insert((e.name, e.ret, e.args, e.flags, e.section)))
            .collect();
        assert_eq!(twice, Vec::<&Builtin>::new());
    }

    /// RISpec sections come first, in order; extensions after them.
    #[test]
    fn sections_follow_the_spec() {
        let number =
            |s: &str| -> Option<Vec<u32>> { s.split('.').map(|p| p.parse().ok()).collect() };
        for pair in BUILTINS.windows(2) {
            let ok = match (number(pair[0].section), number(pair[1].section)) {
                (Some(a), Some(b)) => a <= b,
                (None, Some(_)) => false,
                _ => true,
            };
            assert!(ok, "{:?} before {:?}", pair[0], pair[1]);
        }
    }

    /// Identifiers written right before a `(`: a line like `Du(float p), Dv(float p)` names
    /// two. `PI` (`float PI = ...`) has no parenthesis, so it is never taken for a function.
    fn called_names(text: &str) -> impl Iterator<Item = &str> {
        text.match_indices('(').filter_map(move |(at, _)| {
            let head = &text[..at];
            let len: usize = head
                .chars()
                .rev()
                .take_while(|&c| c.is_ascii_alphanumeric() || c == '_')
                .map(char::len_utf8)
                .sum();
            let name = &head[at - len..];
            name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                .then_some(name)
        })
    }

    /// Names the spec file calls like functions that this table cannot hold.
    const NOT_IN_THE_TABLE: &[&str] = &[
        // They take or return a `shader`, which has no code.
        "getshader",
        "getshaders",
        "getlights",
        "getvar",
        // `s->method(...)`: calling a shader's method, not a built-in.
        "method",
        // Written `name(...)`, with no signature to hold.
        "directlighting",
        "indirectspecular",
        "textureatlas",
        "rbug",
        "subsurface",
        // The C macro that declares a DSO shadeop.
        "SHADEOP",
    ];

    /// Every function of the RISpec lines (`15.x | ...`) and of the EXTENSIONS section has an
    /// overload. The lighting constructs are on their own lines (`12/13 constructs`), not read.
    #[test]
    fn covers_the_shared_shadeop_list() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/spec/rsl_shadeops.txt"
        );
        let Ok(spec) = std::fs::read_to_string(path) else {
            // Written directly: libtest captures `print!`, and a skip must be seen.
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "skipped: {path} is not beside this checkout"
            );
            return;
        };
        let mut names = BTreeSet::new();
        let mut in_extensions = false;
        for line in spec.lines() {
            if line.starts_with("# EXTENSIONS") {
                in_extensions = true;
            } else if line.starts_with("# RAW OVERLOAD TABLE") {
                in_extensions = false;
            }
            let mut fields = line.split(" | ");
            let (Some(origin), Some(signature)) = (fields.next(), fields.next()) else {
                continue;
            };
            if origin.starts_with("15.") || (in_extensions && !origin.starts_with('#')) {
                // Two spaces start a note, which may name other code (`Aqsis SO_ptlined(...)`).
                let note_at = signature.find("  ").unwrap_or(signature.len());
                names.extend(called_names(&signature[..note_at]));
            }
        }
        assert!(names.len() > 100, "{names:?}");
        let missing: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| overloads(n).next().is_none() && !NOT_IN_THE_TABLE.contains(n))
            .collect();
        assert_eq!(missing, Vec::<&str>::new());
        for n in NOT_IN_THE_TABLE {
            assert!(names.contains(n), "{n} is no longer in the spec file");
            assert_eq!(overloads(n).next(), None, "{n} is in the table after all");
        }
    }

    fn rets(name: &str) -> BTreeSet<&'static str> {
        overloads(name).map(|e| e.ret).collect()
    }

    #[test]
    fn spot_checks() {
        assert_eq!(rets("noise"), BTreeSet::from(["c", "f", "p", "v"]));
        assert_eq!(overloads("noise").count(), 16);
        assert!(overloads("texture").all(|e| e.args.ends_with('.')));
        assert_eq!(rets("texture"), BTreeSet::from(["c", "f"]));
        let fresnel: Vec<&str> = overloads("fresnel").map(|e| e.args).collect();
        assert_eq!(fresnel, ["vvfFF", "vvfFFVV"]);
        assert_eq!(overloads("min").count(), 5);
        assert!(overloads("min").any(|e| e.ret == "f" && e.args == "ff*"));
        assert_eq!(overloads("spline").count(), 16);
        assert_eq!(overloads("atan").next().map(|e| e.args), Some("f"));
        assert_eq!(
            overloads("faceforward").next().map(|e| e.args),
            Some("vvv?")
        );
        assert!(overloads("printf").all(|e| e.ret == "o" && e.flags == IO));
        assert!(overloads("ambient").all(|e| e.flags & LIGHTING != 0));
        assert!(overloads("lightsource").all(|e| e.flags & LIGHTING != 0));
        assert!(overloads("textureinfo").any(|e| e.args == "ssF[]" && e.flags == MESSAGE));
        assert!(overloads("Du").all(|e| e.flags == DERIV));
        assert_eq!(
            overloads("setcomp").map(|e| e.args).collect::<Vec<_>>(),
            ["Cff", "Mfff", "Pff", "Vff", "Nff"]
        );
        assert_eq!(renamed("ptransform"), Some("transform"));
        assert!(RENAMED
            .iter()
            .all(|(old, new)| overloads(old).count() == 0 && overloads(new).count() > 0));
        assert_eq!(
            overloads("mix").next(),
            Some(&b("mix", "f", "fff", 0, "15.1"))
        );
        assert_eq!(overloads("illuminance").count(), 0);
        assert_eq!(overloads("PI").count(), 0);
        assert_eq!(overloads("no_such_function").count(), 0);
    }
}
