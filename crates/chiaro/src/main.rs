//! The `chiaro` command line: one subcommand per tool, each a thin layer over the crates.
//! `clap` parses the arguments: it is the de-facto standard, and gives every subcommand a
//! `--help` generated from the same definitions that parse it.

mod catrib;
mod check;
mod input;
mod ptviewer;
mod render;
mod shade;
mod shader;
mod sloinfo;
mod txmake;

use std::process::ExitCode;

// Linked for the C binding it exports to `DynamicLoad` procedurals (build.rs): nothing here
// calls it.
use chiaro_capi as _;

use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "chiaro",
    version,
    about = "Chiaro, a RenderMan-compatible renderer for shader writers"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Read RIB (ASCII, binary or gzip) and write it as canonical RIB, like PRMan's catrib.
    Catrib(catrib::Args),
    /// Read RIB and report every problem found, without rendering.
    Check(check::Args),
    /// Compile shading-language files (`.sl`) to `.slo`.
    Shader(shader::Args),
    /// Render RIB scenes with the REYES hider.
    Render(render::Args),
    /// Run a shader on a synthetic grid and print its variables, like OSL's testshade.
    Shade(shade::Args),
    /// Show what a photon map holds, and write it as a PLY point cloud.
    Ptviewer(ptviewer::Args),
    /// Show a compiled shader's parameters and defaults.
    Sloinfo(sloinfo::Args),
    /// Make a picture a texture, environment map or shadow map, with PRMan's txmake flags.
    Txmake(txmake::Args),
}

/// How diagnostics are printed.
#[derive(Clone, Copy, Debug, Default, ValueEnum)]
pub enum DiagFormat {
    /// Compiler style, quoting the source line.
    #[default]
    Human,
    /// One line each: `file:line:col: severity[CODE]: message`.
    Short,
    /// One JSON object per line.
    Json,
}

impl From<DiagFormat> for chiaro_diag::Format {
    fn from(f: DiagFormat) -> Self {
        match f {
            DiagFormat::Human => chiaro_diag::Format::Human,
            DiagFormat::Short => chiaro_diag::Format::Short,
            DiagFormat::Json => chiaro_diag::Format::Json,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Catrib(args) => catrib::run(args),
        Command::Check(args) => check::run(args),
        Command::Shader(args) => shader::run(args),
        Command::Render(args) => render::run(args),
        Command::Shade(args) => shade::run(args),
        Command::Ptviewer(args) => ptviewer::run(args),
        Command::Sloinfo(args) => sloinfo::run(args),
        Command::Txmake(args) => txmake::run(args),
    }
}
