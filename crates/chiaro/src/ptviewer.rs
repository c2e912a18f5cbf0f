//! `chiaro ptviewer`: what a photon map holds, as PRMan's ptviewer shows one: how many
//! photons, their power summed and the box they lie in, and the photons themselves as a
//! PLY point cloud (`--ply`) for any point-cloud viewer (MeshLab, CloudCompare, Blender).
//! The photon pass's own `Display` shows them from its camera.

use std::path::PathBuf;
use std::process::ExitCode;

use chiaro_render::photons::map::PhotonMap;

#[derive(clap::Args)]
pub struct Args {
    /// Photon maps written by a frame with `Hider "photon"`.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Write the (one) map's photons to this PLY file: position, direction as the
    /// normal, power as float colours.
    #[arg(long)]
    ply: Option<PathBuf>,
}

/// The summary line of a map.
fn describe(map: &PhotonMap) -> String {
    let [r, g, b] = map.power();
    let (lo, hi) = chiaro_render::photons::map::extent(map.photons());
    let bounds = if map.is_empty() {
        String::new()
    } else {
        format!(
            ", within [{} {} {}] to [{} {} {}]",
            lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
        )
    };
    format!("{} photons, power [{r} {g} {b}]{bounds}", map.len())
}

pub fn run(args: Args) -> ExitCode {
    if args.ply.is_some() && args.inputs.len() > 1 {
        eprintln!("error[CLI0014]: --ply writes one map: name one input");
        return ExitCode::FAILURE;
    }
    let mut ok = true;
    for input in &args.inputs {
        let map = match PhotonMap::read(input) {
            Ok(map) => map,
            Err(e) => {
                eprintln!(
                    "{}: error[CLI0015]: cannot read the photon map: {e}",
                    input.display()
                );
                ok = false;
                continue;
            }
        };
        println!("{}: {}", input.display(), describe(&map));
        if let Some(ply) = &args.ply {
            if let Err(e) = std::fs::write(ply, map.ply()) {
                eprintln!("{}: error[CLI0016]: cannot write it: {e}", ply.display());
                ok = false;
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
