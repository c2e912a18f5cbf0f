//! `chiaro ptviewer`: what a photon map or a point cloud holds, as PRMan's ptviewer shows
//! one: how many points, a photon map's power summed or a cloud's channels, and the box
//! they lie in; the points themselves as a PLY point cloud (`--ply`) for any point-cloud
//! viewer (MeshLab, CloudCompare, Blender), and a cloud as a picture (`--picture`). The
//! photon pass's own `Display` shows its photons from its camera.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use chiaro_render::cloud::file::Cloud;
use chiaro_render::cloud::picture::{picture, View};
use chiaro_render::photons::map::PhotonMap;

#[derive(clap::Args)]
pub struct Args {
    /// Photon maps written by a frame with `Hider "photon"`, or point clouds written by
    /// `bake3d()`.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Write the (one) input's points to this PLY file: a photon's position, direction
    /// as the normal and power as float colours; a cloud point's position, normal, radius
    /// and channels.
    #[arg(long)]
    ply: Option<PathBuf>,
    /// Write the (one) point cloud as a picture (TIFF, PNG or EXR by the name's ending):
    /// its points as discs seen along an axis, coloured by its first colour channel.
    #[arg(long)]
    picture: Option<PathBuf>,
    /// The side the picture looks from: x, -x, y, -y, z or -z.
    #[arg(long, default_value = "z", allow_hyphen_values = true)]
    view: String,
    /// The picture's longer side, in pixels.
    #[arg(long, default_value_t = 512)]
    size: usize,
}

/// What an input is.
enum Points {
    Photons(PhotonMap),
    Cloud(Cloud),
}

/// The summary line of a map.
fn describe_map(map: &PhotonMap) -> String {
    let [r, g, b] = map.power();
    let (lo, hi) = chiaro_render::kdtree::extent(map.photons());
    format!(
        "{} photons, power [{r} {g} {b}]{}",
        map.len(),
        bounds(map.is_empty(), lo, hi)
    )
}

/// The summary line of a cloud.
fn describe_cloud(cloud: &Cloud) -> String {
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for f in cloud.points() {
        for k in 0..3 {
            lo[k] = lo[k].min(f[k]);
            hi[k] = hi[k].max(f[k]);
        }
    }
    let channels: Vec<String> = cloud
        .channels
        .iter()
        .map(|c| format!("{} {}", c.kind.name(), c.name))
        .collect();
    let channels = if channels.is_empty() {
        "no channels".to_owned()
    } else {
        format!("channels {}", channels.join(", "))
    };
    format!(
        "{} points, {channels}{}",
        cloud.len(),
        bounds(cloud.is_empty(), lo, hi)
    )
}

fn bounds(empty: bool, lo: [f32; 3], hi: [f32; 3]) -> String {
    if empty {
        return String::new();
    }
    format!(
        ", within [{} {} {}] to [{} {} {}]",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    )
}

/// The input at `path`: a point cloud where its first line says so, else a photon map.
fn read(path: &Path) -> Result<Points, String> {
    let head = std::fs::read(path)
        .map_err(|e| e.to_string())?
        .into_iter()
        .take(20)
        .collect::<Vec<u8>>();
    if head.starts_with(b"chiaro point cloud") {
        Cloud::read(path).map(Points::Cloud)
    } else {
        PhotonMap::read(path).map(Points::Photons)
    }
}

/// Writes `cloud` as a picture at `to`.
fn write_picture(cloud: &Cloud, view: View, size: usize, to: &Path) -> Result<(), String> {
    let film = picture(cloud, view, size);
    let ending = to
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let driver = match ending.as_deref() {
        Some("png") => "png",
        Some("exr") => "exr",
        _ => "tiff",
    };
    let display = chiaro_render::options::Display {
        name: to.display().to_string(),
        driver: driver.into(),
        mode: "rgba".into(),
        sample_type: None,
        quantize: None,
    };
    let q = chiaro_render::options::FrameOptions::default();
    chiaro_render::display::write(&display, &film, (&q.color, &q.depth), Path::new("."), None)
        .map(|_| ())
}

pub fn run(args: Args) -> ExitCode {
    if (args.ply.is_some() || args.picture.is_some()) && args.inputs.len() > 1 {
        eprintln!("error[CLI0014]: --ply and --picture write one input's points: name one input");
        return ExitCode::FAILURE;
    }
    let Some(view) = View::named(&args.view) else {
        eprintln!(
            "error[CLI0017]: --view is x, -x, y, -y, z or -z, not \"{}\"",
            args.view
        );
        return ExitCode::FAILURE;
    };
    let mut ok = true;
    for input in &args.inputs {
        let points = match read(input) {
            Ok(points) => points,
            Err(e) => {
                eprintln!(
                    "{}: error[CLI0015]: cannot read the photon map or point cloud: {e}",
                    input.display()
                );
                ok = false;
                continue;
            }
        };
        let (line, ply) = match &points {
            Points::Photons(map) => (describe_map(map), map.ply()),
            Points::Cloud(cloud) => (describe_cloud(cloud), cloud.ply()),
        };
        println!("{}: {line}", input.display());
        if let Some(to) = &args.ply {
            if let Err(e) = std::fs::write(to, ply) {
                eprintln!("{}: error[CLI0016]: cannot write it: {e}", to.display());
                ok = false;
            }
        }
        if let Some(to) = &args.picture {
            let written = match &points {
                Points::Cloud(cloud) => write_picture(cloud, view, args.size, to),
                Points::Photons(_) => Err("a photon map's picture is its photon pass's Display; --picture draws point clouds".into()),
            };
            if let Err(e) = written {
                eprintln!("{}: error[CLI0018]: cannot draw it: {e}", to.display());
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
