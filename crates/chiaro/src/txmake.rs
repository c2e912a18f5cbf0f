//! `chiaro txmake`: a picture made into a texture, an environment map or a shadow map, with
//! PRMan's `txmake` flags, so the Makefiles shader writers keep for PRMan run unchanged
//! (`txmake -mode periodic -resize up- wood.tif wood.tx`). Its flags are single-dash words
//! followed by their values, as PRMan's are, so they are read here rather than by `clap`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use chiaro_texture::{read, resize_scaled, resized, Depth, Resample, Wrap};

#[derive(clap::Args)]
pub struct Args {
    /// PRMan's flags, then the picture and the file to write: `-mode`/`-smode`/`-tmode`
    /// black|clamp|periodic, `-resize` up|down|round|none (and the `-` forms; up by
    /// default), `-filter` box|triangle|gaussian|catmull-rom|mitchell|sinc (of the resize
    /// and the MIP levels; `-sfilterwidth`/`-tfilterwidth`/`-filterwidth` its widths),
    /// `-byte`/`-short`/`-float`, `-envlatl` (a lat-long environment map), `-envcube` (a
    /// cube-face one: six pictures `px nx py ny pz nz` then the file, seen with `-fov`
    /// degrees, 90 by default), `-shadow` (a shadow map of a depth picture Chiaro
    /// rendered), `-bake N` (a texture of N × N texels of the samples of a file that
    /// shaders wrote with `bake()`), `-newer` (only where the pictures are newer than the
    /// file), `-verbose`.
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, required = true)]
    words: Vec<String>,
}

/// What a run makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Texture,
    LatLong,
    Cube,
    Shadow,
    /// A bake file's samples over this many texels a side.
    Bake(usize),
}

/// The flags read.
#[derive(Debug)]
struct Request {
    kind: Kind,
    wrap: [Wrap; 2],
    resize: String,
    filter: Resample,
    depth: Option<Depth>,
    /// The filter's widths across and down (its own where not given).
    widths: [Option<f32>; 2],
    fov: f32,
    newer: bool,
    verbose: bool,
    files: Vec<PathBuf>,
}

/// PRMan flags that take a value and that Chiaro reads but does not heed: said, then
/// passed over with their value.
const UNHEEDED: &[&str] = &["-compression", "-pattern", "-format"];

/// Reads the words of a command line; what is passed over is said in `notes`.
fn parse(words: &[String], notes: &mut Vec<String>) -> Result<Request, String> {
    let mut r = Request {
        kind: Kind::Texture,
        wrap: [Wrap::Black; 2],
        resize: "up".to_owned(),
        filter: Resample::Box,
        depth: None,
        widths: [None; 2],
        fov: 90.0,
        newer: false,
        verbose: false,
        files: Vec::new(),
    };
    let mut words = words.iter();
    while let Some(word) = words.next() {
        let mut value = |flag: &str| {
            words
                .next()
                .cloned()
                .ok_or_else(|| format!("{flag} needs a value"))
        };
        let mode = |flag: &str, name: String| {
            Wrap::named(&name)
                .ok_or_else(|| format!("{flag} takes black, clamp or periodic, not \"{name}\""))
        };
        match word.as_str() {
            "-mode" => r.wrap = [mode("-mode", value("-mode")?)?; 2],
            "-smode" => r.wrap[0] = mode("-smode", value("-smode")?)?,
            "-tmode" => r.wrap[1] = mode("-tmode", value("-tmode")?)?,
            "-resize" => {
                let v = value("-resize")?;
                if resized(&v, 1).is_none() {
                    return Err(format!(
                        "-resize takes up, down, round or none (or up-, down-, round-), not \"{v}\""
                    ));
                }
                r.resize = v;
            }
            "-filter" => {
                let v = value("-filter")?;
                r.filter = Resample::named(&v).ok_or_else(|| {
                    format!("-filter takes box, triangle, gaussian, catmull-rom, mitchell or sinc, not \"{v}\"")
                })?;
            }
            "-byte" => r.depth = Some(Depth::Byte),
            "-short" => r.depth = Some(Depth::Word),
            "-float" | "-half" => r.depth = Some(Depth::Float),
            "-envlatl" => r.kind = Kind::LatLong,
            "-shadow" => r.kind = Kind::Shadow,
            "-newer" => r.newer = true,
            "-verbose" => r.verbose = true,
            "-envcube" => r.kind = Kind::Cube,
            "-bake" => {
                let v = value("-bake")?;
                let size = v
                    .parse()
                    .ok()
                    .filter(|n: &usize| (1..=16384).contains(n))
                    .ok_or_else(|| {
                        format!("-bake takes the texels of a side (1 to 16384), not \"{v}\"")
                    })?;
                r.kind = Kind::Bake(size);
            }
            "-sfilterwidth" | "-tfilterwidth" | "-filterwidth" => {
                let flag = word.as_str();
                let v = value(flag)?;
                let width: f32 = v
                    .parse()
                    .ok()
                    .filter(|w: &f32| *w > 0.0)
                    .ok_or_else(|| format!("{flag} takes a width above 0, not \"{v}\""))?;
                match flag {
                    "-sfilterwidth" => r.widths[0] = Some(width),
                    "-tfilterwidth" => r.widths[1] = Some(width),
                    _ => r.widths = [Some(width); 2],
                }
            }
            "-fov" => {
                let v = value("-fov")?;
                r.fov = v
                    .parse()
                    .map_err(|_| format!("-fov takes a number of degrees, not \"{v}\""))?;
            }
            flag if UNHEEDED.contains(&flag) => {
                let v = value(flag)?;
                notes.push(format!("{flag} {v} is not heeded by Chiaro: passed over"));
            }
            flag if flag.starts_with('-') && flag.len() > 1 => {
                return Err(format!("{flag} is not a txmake flag Chiaro knows"))
            }
            file => r.files.push(PathBuf::from(file)),
        }
    }
    let (wanted, what) = match r.kind {
        Kind::Cube => (7, "six pictures (px nx py ny pz nz) and the file to write"),
        _ => (2, "a picture and the file to write"),
    };
    if r.files.len() != wanted {
        return Err(format!("txmake takes {what}, not {} names", r.files.len()));
    }
    Ok(r)
}

/// Whether `made` is newer than every one of `from` (so `-newer` leaves it).
fn up_to_date(from: &[PathBuf], made: &Path) -> bool {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let Some(made) = modified(made) else {
        return false;
    };
    from.iter().all(|f| modified(f).is_some_and(|m| made >= m))
}

/// Makes what the request asks for.
fn make(r: &Request) -> Result<(), String> {
    let (pictures, to) = r.files.split_at(r.files.len() - 1);
    let to = &to[0];
    let read =
        |from: &PathBuf| read(from).map_err(|e| format!("cannot read {}: {e}", from.display()));
    if r.kind == Kind::Cube {
        let faces: Vec<_> = pictures.iter().map(read).collect::<Result<_, _>>()?;
        let faces: [_; 6] = faces.try_into().map_err(|_| "six faces are needed")?;
        return chiaro_texture::cube::make_cube(&faces, r.fov, to)
            .map_err(|e| format!("cannot make {}: {e}", to.display()));
    }
    let from = &pictures[0];
    if let Kind::Bake(size) = r.kind {
        let baked = chiaro_render::bakefile::read(from)
            .map_err(|e| format!("cannot read the bake file {}: {e}", from.display()))?;
        let texels = chiaro_render::bakefile::texels(&baked, size);
        let image = chiaro_texture::Image::new(size, size, baked.comps, texels);
        let widths = r.widths.map(|w| w.unwrap_or(r.filter.natural_width()));
        return chiaro_texture::make_texture(&image, r.wrap, (r.filter, widths), to)
            .map_err(|e| format!("cannot make {} of {}: {e}", to.display(), from.display()));
    }
    let mut image = read(from)?;
    let wrap = match r.kind {
        Kind::LatLong => [Wrap::Periodic, Wrap::Clamp],
        Kind::Texture | Kind::Cube | Kind::Shadow | Kind::Bake(_) => r.wrap,
    };
    let widths = r.widths.map(|w| w.unwrap_or(r.filter.natural_width()));
    let scale = widths.map(|w| w / r.filter.natural_width());
    if r.kind != Kind::Shadow {
        let size = (
            resized(&r.resize, image.width).unwrap_or(image.width),
            resized(&r.resize, image.height).unwrap_or(image.height),
        );
        if size != (image.width, image.height) {
            if r.verbose {
                eprintln!(
                    "txmake: {} resized from {} × {} to {} × {}",
                    from.display(),
                    image.width,
                    image.height,
                    size.0,
                    size.1
                );
            }
            image = resize_scaled(&image, size, (r.filter, scale), wrap);
        }
        if let Some(depth) = r.depth {
            image.depth = depth;
        }
    }
    let written = match r.kind {
        Kind::Texture | Kind::Cube | Kind::Bake(_) => {
            chiaro_texture::make_texture(&image, wrap, (r.filter, widths), to)
        }
        Kind::LatLong => chiaro_texture::make_latlong(&image, (r.filter, widths), to),
        Kind::Shadow => chiaro_texture::make_shadow(&image, to),
    };
    written.map_err(|e| format!("cannot make {} of {}: {e}", to.display(), from.display()))
}

pub fn run(args: Args) -> ExitCode {
    let mut notes = Vec::new();
    let request = parse(&args.words, &mut notes);
    for note in &notes {
        eprintln!("txmake: warning: {note}");
    }
    let r = match request {
        Ok(r) => r,
        Err(e) => {
            eprintln!("txmake: error: {e}");
            return ExitCode::from(2);
        }
    };
    let (pictures, made) = r.files.split_at(r.files.len() - 1);
    if r.newer && up_to_date(pictures, &made[0]) {
        if r.verbose {
            eprintln!("txmake: {} is up to date", made[0].display());
        }
        return ExitCode::SUCCESS;
    }
    match make(&r) {
        Ok(()) => {
            if r.verbose {
                eprintln!("txmake: wrote {}", made[0].display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("txmake: error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(line: &str) -> Vec<String> {
        line.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn prman_flags_are_read_as_prman_reads_them() {
        let mut notes = Vec::new();
        let r = parse(
            &words("-smode periodic -tmode clamp -resize round- -filter catmull-rom -short -compression lzw a.tif a.tx"),
            &mut notes,
        )
        .unwrap();
        assert_eq!(r.wrap, [Wrap::Periodic, Wrap::Clamp]);
        assert_eq!(
            (r.resize.as_str(), r.filter, r.depth),
            ("round-", Resample::CatmullRom, Some(Depth::Word))
        );
        assert_eq!(r.files, [PathBuf::from("a.tif"), PathBuf::from("a.tx")]);
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert_eq!(
            parse(&words("-envlatl sky.exr sky.tx"), &mut notes)
                .unwrap()
                .kind,
            Kind::LatLong
        );
    }

    #[test]
    fn a_wrong_flag_or_value_says_which() {
        let mut notes = Vec::new();
        let err = |line: &str| parse(&words(line), &mut Vec::new()).unwrap_err();
        assert!(err("-mode wobbly a b").contains("\"wobbly\""));
        assert!(err("-resize sideways a b").contains("\"sideways\""));
        assert!(err("-frobnicate a b").contains("-frobnicate"));
        assert!(err("-mode").contains("needs a value"));
        assert!(err("a.tif").contains("not 1 names"));
        assert!(err("-envcube a b c").contains("six pictures"));
        assert!(err("-fov wide a b").contains("\"wide\""));
        let cube = parse(&words("-envcube -fov 95 a b c d e f g"), &mut notes).unwrap();
        assert_eq!(
            (cube.kind, cube.fov, cube.files.len()),
            (Kind::Cube, 95.0, 7)
        );
        assert!(parse(&words("a b"), &mut notes).is_ok());
    }
}
