//! Chiaro's shading VM: runs compiled shaders (`chiaro-bytecode` programs) over whole grids
//! of shading points, one instruction over every active point before the next, as REYES
//! renderers run RSL, with the Shading Language's built-in functions.
//!
//! Load a program once ([`Shader::load`]), then for each grid start a [`Run`], give it its
//! parameters and globals, [`Run::execute`] it with a [`RendererServices`] that answers
//! lights, options and textures, and read the globals it wrote. Runtime problems (division
//! by zero, NaN in an output) are counted in a [`Report`], never panicked over.
//!
//! `regex-lite` backs `match()`. The VM does no I/O and starts no threads (ARCHITECTURE.md).

/// Runs `$body` with `$x` bound to a `Read` view of `$src` (`Planes` when it varies,
/// `Fixed` when not), so the loop inside is compiled once for each.
macro_rules! reading {
    ($src:expr, $c:expr, $n:expr, |$x:ident| $body:expr) => {
        if $src.varying() {
            let $x = $src.planes::<$c>($n);
            $body
        } else {
            let $x = $src.fixed::<$c>();
            $body
        }
    };
}

mod builtins;
mod data;
mod exec;
mod grid;
mod lanes;
mod light;
mod load;
mod math;
pub mod noise;
#[cfg(target_arch = "x86_64")]
mod noise_avx2;
mod ops;
mod report;
mod run;
mod services;
pub mod simd;
mod spline;
pub mod synthetic;

pub use data::Layout;
pub use data::{Plane, Src};
pub use grid::Grid;
pub use lanes::Lanes;
pub use load::Shader;
pub use report::{Problem, Report, Site};
pub use run::{Input, Instance, Run};
pub use services::{
    Answer, Emission, GatherOutput, Gathered, LightParam, LightQuery, LightSample, Peer,
    RendererCall, RendererServices,
};
