//! Display drivers: the film written as TIFF (8-bit, 16-bit or float as `Quantize` says,
//! alpha marked associated), PNG (straight alpha, as PNG defines it) or OpenEXR. Files are
//! written to a temporary name and renamed when complete, so an interrupted render never
//! leaves a half-written picture under the real name. Viewer drivers (`framebuffer`,
//! `it`...) write a PNG named after the display, since Chiaro has no viewer yet.
//!
//! OpenEXR is the compositor's format, so it gets the film as it is: linear, premultiplied,
//! never quantized or dithered whatever `Quantize` says. Half floats by default, as other
//! renderers write; `"string type" "float"` asks for 32-bit. The `exr` crate writes it: pure
//! Rust (no C++ OpenEXR library to build) and the maintained one, used by the `image` crate.

use std::fs::File;
use std::io::BufWriter;
use std::ops::Range;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::aov::{self, width, Mode};
use crate::film::{Film, Quantizer};
use crate::options::{Display, Quantize};

/// What a display wrote, or why it could not.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Written {
    pub path: PathBuf,
    /// Said to the user: a substituted driver or mode.
    pub notes: Vec<String>,
}

/// The file formats Chiaro writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Tiff,
    Png,
    Exr,
    /// A float TIFF of depth carrying the camera's matrices.
    Shadow,
}

/// Whether a display driver writes a deep shadow map: PRMan's `"deepshad"` and
/// 3Delight's `"dsm"`, whatever their mode (`"deepopacity"`, `"rgbaz"`...).
pub fn is_deep(driver: &str) -> bool {
    matches!(driver.to_ascii_lowercase().as_str(), "deepshad" | "dsm")
}

/// The drivers that show a picture on screen in other renderers.
const VIEWERS: &[&str] = &[
    "framebuffer",
    "it",
    "piqsl",
    "zframebuffer",
    "x11",
    "windows",
];

/// The film channels (see `Film::value`) a mode asks for, and whether they are
/// colour (quantized as the frame's `Quantize "rgba"` says) rather than depth or a
/// variable (floats unless the display says).
fn channels(mode: &str, film: &Film) -> (Vec<usize>, bool) {
    match aov::mode(mode) {
        Mode::Color(colour, depth) => {
            let mut c = colour.to_vec();
            if depth {
                c.push(4);
            }
            (c, !colour.is_empty())
        }
        Mode::Variable(name, comps) => match film.channels.iter().find(|c| c.name == name) {
            Some(c) => ((5 + c.offset..5 + c.offset + c.comps).collect(), false),
            None => (vec![5 + width(&film.channels); comps.unwrap_or(3)], false),
        },
    }
}

/// Floats, unquantized.
const FLOATS: Quantize = Quantize {
    one: 0,
    min: 0,
    max: 0,
    dither: 0.0,
};

/// Writes one display of `film`, quantizing colour by `q` and depth by `depth` unless the
/// display says otherwise; paths are relative to `dir`. TIFF and PNG hold colour or one
/// variable, so a mode of colour and depth writes the depth beside it, as `NAME.z.tif`.
pub fn write(
    display: &Display,
    film: &Film,
    (q, depth): (&Quantize, &Quantize),
    dir: &Path,
    views: Option<&[chiaro_texture::Matrix; 2]>,
) -> Result<Vec<Written>, String> {
    if is_deep(&display.driver) {
        return write_deep(display, film, dir, views).map(|w| vec![w]);
    }
    let (chans, colour) = channels(&display.mode, film);
    let q = display
        .quantize
        .unwrap_or(match (colour, chans.as_slice()) {
            (true, _) => *q,
            (false, [4]) => *depth,
            (false, _) => FLOATS,
        });
    let exr = matches!(
        display.driver.to_ascii_lowercase().as_str(),
        "openexr" | "exr"
    );
    if !exr && colour && chans.contains(&4) {
        let colour_only: Vec<usize> = chans.iter().copied().filter(|c| *c != 4).collect();
        let z = Path::new(&display.name).with_extension("z.tif");
        let beside = Display {
            name: z.to_string_lossy().into_owned(),
            driver: "file".into(),
            mode: "z".into(),
            quantize: None,
            ..display.clone()
        };
        let mut written = vec![write_channels(display, film, &q, &colour_only, dir, views)?];
        written.push(write_channels(&beside, film, depth, &[4], dir, views)?);
        return Ok(written);
    }
    Ok(vec![write_channels(display, film, &q, &chans, dir, views)?])
}

/// Where a display named `name` is written in the output folder `dir`, its folder made
/// where missing; what was done about the name is said in `notes`.
fn output_path(name: &str, dir: &Path, notes: &mut Vec<String>) -> Result<PathBuf, String> {
    // Folders are made only inside `dir`: an absolute name whose folder is not on this
    // machine (a scene exported elsewhere: `Display "//F/book/images/a.tif"`) is written
    // in `dir` by its file name, rather than a folder being made at the root.
    let named = Path::new(name);
    let path = match (named.parent(), named.file_name()) {
        (Some(folder), Some(file)) if named.is_absolute() && !folder.exists() => {
            notes.push(format!(
                "the folder of {name} is not on this machine: {} was written in the output folder",
                file.to_string_lossy()
            ));
            dir.join(file)
        }
        _ => dir.join(name),
    };
    // A display named into a folder that is not there yet (`Display "renders/0001.tif"`)
    // gets it, rather than the frame being lost; it is said.
    if let Some(folder) = path
        .parent()
        .filter(|f| !f.as_os_str().is_empty() && !f.exists())
    {
        if let Err(e) = std::fs::create_dir_all(folder) {
            return Err(format!(
                "cannot make {} for {}: {e}",
                folder.display(),
                path.display()
            ));
        }
        notes.push(format!("made the folder {}", folder.display()));
    }
    Ok(path)
}

/// Writes the film's deep texels as a deep shadow map (`chiaro_texture::deep`) with the
/// camera's `views`, where the display's name says, as any display is placed.
fn write_deep(
    display: &Display,
    film: &Film,
    dir: &Path,
    views: Option<&[chiaro_texture::Matrix; 2]>,
) -> Result<Written, String> {
    let mut notes = Vec::new();
    let path = output_path(&display.name, dir, &mut notes)?;
    let views = views.ok_or_else(|| {
        format!(
            "cannot write {}: a deep shadow map needs the frame's camera",
            path.display()
        )
    })?;
    let empty = vec![Vec::new(); film.width * film.height];
    let texels = film.deep.as_ref().unwrap_or(&empty);
    let texels = chiaro_texture::deep::DeepTexels::new(film.width, film.height, texels);
    let temporary = path.with_extension("chiaro-partial");
    let result = chiaro_texture::deep::write_deep(&temporary, &texels, views);
    finish(result, &temporary, path, notes)
}

/// A display written to `temporary` renamed to its `path` once whole; where writing or
/// renaming failed, the partial file is removed and the failure said.
fn finish(
    result: Result<(), String>,
    temporary: &Path,
    path: PathBuf,
    notes: Vec<String>,
) -> Result<Written, String> {
    match result.and_then(|()| std::fs::rename(temporary, &path).map_err(|e| e.to_string())) {
        Ok(()) => Ok(Written { path, notes }),
        Err(e) => {
            let _ = std::fs::remove_file(temporary);
            Err(format!("cannot write {}: {e}", path.display()))
        }
    }
}

/// Writes the film channels `chans` of `film` as the display says; a `"shadow"` display
/// writes its depth, as floats, with the camera's `views` (`Camera::shadow_views`), a
/// shadow map for `shadow()`.
fn write_channels(
    display: &Display,
    film: &Film,
    q: &Quantize,
    chans: &[usize],
    dir: &Path,
    views: Option<&[chiaro_texture::Matrix; 2]>,
) -> Result<Written, String> {
    let mut notes = Vec::new();
    let driver = display.driver.to_ascii_lowercase();
    let (format, name) = match driver.as_str() {
        "file" | "tiff" | "tif" | "zfile" => (Format::Tiff, display.name.clone()),
        "shadow" => (Format::Shadow, display.name.clone()),
        "png" => (Format::Png, display.name.clone()),
        "openexr" | "exr" => (Format::Exr, display.name.clone()),
        d if VIEWERS.contains(&d) => {
            let png = Path::new(&display.name).with_extension("png");
            let name = png.to_string_lossy().into_owned();
            notes.push(format!(
                "Chiaro has no viewer yet: the \"{}\" display was written to {name}",
                display.driver
            ));
            (Format::Png, name)
        }
        other => {
            let tif = Path::new(&display.name).with_extension("tif");
            let name = tif.to_string_lossy().into_owned();
            notes.push(format!(
                "the \"{other}\" display driver is not supported yet: {name} was written as TIFF"
            ));
            (Format::Tiff, name)
        }
    };
    if let Mode::Variable(name, _) = aov::mode(&display.mode) {
        if !film.channels.iter().any(|c| c.name == name) {
            notes.push(format!(
                "no shading global or surface shader output is called \"{name}\": {} holds zeros",
                display.name
            ));
        }
    }
    let path = output_path(&name, dir, &mut notes)?;
    let temporary = path.with_extension("chiaro-partial");
    let result = match format {
        // A depth picture carries its camera's matrices, so `MakeShadow` can make a
        // shadow map of it.
        Format::Tiff if chans == [4] => write_tiff(&temporary, film, q, chans, views),
        Format::Tiff => write_tiff(&temporary, film, q, chans, None),
        Format::Shadow => write_tiff(&temporary, film, &FLOATS, &[4], views),
        Format::Png => {
            if q.one == 0 {
                notes.push("PNG holds no floats: 16-bit values were written".into());
            }
            write_png(&temporary, film, q, chans)
        }
        Format::Exr => {
            let half = match display.sample_type.as_deref() {
                None | Some("half") => true,
                Some("float") => false,
                Some(other) => {
                    notes.push(format!(
                        "OpenEXR has no sample type \"{other}\" (\"half\" or \"float\"): half was written"
                    ));
                    true
                }
            };
            write_exr(&temporary, film, chans, half)
        }
    };
    finish(result.map(|_| ()), &temporary, path, notes)
}

/// The film's values in `chans`, quantized, row by row.
/// Rows are quantized in parallel: dither makes it a hash per value.
fn samples<T: Copy + Default + Send>(
    film: &Film,
    q: &Quantize,
    chans: &[usize],
    straight: bool,
    store: impl Fn(f32) -> T + Sync,
) -> Vec<T> {
    rows(film, q, chans, (straight, &store), 0..film.height)
}

/// `samples` of the film's rows `ys` only. `store` is a type parameter, not a `dyn Fn`:
/// called through a pointer once per value, it was a thirteenth of a 1920 × 1440 render.
fn rows<T: Copy + Default + Send, S: Fn(f32) -> T + Sync>(
    film: &Film,
    q: &Quantize,
    chans: &[usize],
    (straight, store): (bool, &S),
    ys: Range<usize>,
) -> Vec<T> {
    let (w, n) = (film.width, chans.len());
    let mut out = vec![T::default(); ys.len() * w * n];
    if w == 0 || n == 0 {
        return out;
    }
    let quantizer = Quantizer::new(q);
    let (ox, oy) = film.origin;
    let rgba = !straight && chans == [0, 1, 2, 3];
    out.par_chunks_mut(w * n).enumerate().for_each(|(r, row)| {
        let y = ys.start + r;
        if rgba {
            let pixels = &film.pixels[y * w..(y + 1) * w];
            rgba_row(pixels.as_flattened(), &quantizer, (ox, oy + y), row, store);
            return;
        }
        for (x, values) in row.chunks_exact_mut(n).enumerate() {
            let i = y * w + x;
            let px = film.pixels[i];
            let unpremultiply = straight && px[3] > 0.0 && px[3] < 1.0;
            for (value, &c) in values.iter_mut().zip(chans) {
                let mut v = if c < 4 { px[c] } else { film.value(i, c) };
                if unpremultiply && c < 3 {
                    v /= px[3];
                }
                *value = store(quantizer.apply(v, ox + x, oy + y, c));
            }
        }
    });
    out
}

/// A row's colour and alpha quantized as the film holds them, four values a pixel: most
/// displays' case, one flat loop, which the AVX2 copy runs eight values at a time. An HD
/// frame's 3.7 M values took 40 ms of the frame's end (the two threads on 1280 × 720
/// `rgba`), a twentieth of `rays_hd`; now 10 ms.
fn rgba_row<T, S: Fn(f32) -> T>(
    values: &[f32],
    q: &Quantizer,
    at: (usize, usize),
    out: &mut [T],
    store: &S,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::avx2() {
        // SAFETY: the processor has the features `rgba_row_avx2` is compiled for.
        return unsafe { rgba_row_avx2(values, q, at, out, store) };
    }
    rgba_row_here(values, q, at, out, store, crate::film::round);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn rgba_row_avx2<T, S: Fn(f32) -> T>(
    values: &[f32],
    q: &Quantizer,
    at: (usize, usize),
    out: &mut [T],
    store: &S,
) {
    rgba_row_here(values, q, at, out, store, f32::round);
}

/// The body of `rgba_row`, compiled once per instruction set.
#[inline(always)]
fn rgba_row_here<T, S: Fn(f32) -> T>(
    values: &[f32],
    q: &Quantizer,
    (x0, y): (usize, usize),
    out: &mut [T],
    store: &S,
    round: impl Fn(f32) -> f32 + Copy,
) {
    for (k, (o, &v)) in out.iter_mut().zip(values).enumerate() {
        *o = store(q.apply_rounding(v, (x0 + k / 4, y, k % 4), round));
    }
}

/// Writes the film as TIFF strips, each quantized straight into the file's type as it
/// is written: a float copy of an HD frame would be 44 MB, and an 8-bit one 11 MB.
/// A TIFF of the film's channels `chans`; with `shadow`, the Pixar tags of a shadow map
/// (its kind and the views' matrices), as PRMan's `txmake -shadow` writes them.
fn write_tiff(
    path: &Path,
    film: &Film,
    q: &Quantize,
    chans: &[usize],
    shadow: Option<&[chiaro_texture::Matrix; 2]>,
) -> Result<(), String> {
    use tiff::encoder::{colortype, TiffEncoder};
    use tiff::tags::Tag;
    let file = File::create(path).map_err(|e| e.to_string())?;
    let mut enc = TiffEncoder::new(BufWriter::new(file)).map_err(|e| e.to_string())?;
    let (w, h) = (film.width as u32, film.height as u32);
    let alpha = chans == [0, 1, 2, 3];
    let row = film.width * chans.len();
    macro_rules! image {
        ($ty:ty, $store:expr) => {{
            let mut image = enc.new_image::<$ty>(w, h).map_err(|e| e.to_string())?;
            if alpha {
                // Associated (premultiplied) alpha, as RenderMan's pixels are.
                image
                    .encoder()
                    .write_tag(Tag::ExtraSamples, &[1u16][..])
                    .map_err(|e| e.to_string())?;
            }
            if let Some([camera, screen]) = shadow {
                let tags = [
                    (chiaro_texture::WORLD_TO_CAMERA, camera),
                    (chiaro_texture::WORLD_TO_SCREEN, screen),
                ];
                for (tag, m) in tags {
                    let values: Vec<f32> = m.iter().flatten().copied().collect();
                    image
                        .encoder()
                        .write_tag(Tag::Unknown(tag), &values[..])
                        .map_err(|e| e.to_string())?;
                }
            }
            let mut y = 0;
            while let count @ 1.. = image.next_strip_sample_count() as usize {
                let strip = rows(film, q, chans, (false, &$store), y..y + count / row);
                image.write_strip(&strip).map_err(|e| e.to_string())?;
                y += count / row;
            }
            image.finish().map_err(|e| e.to_string())
        }};
    }
    let (floats, bytes, words) = (|v: f32| v, byte, word);
    match (q.one, chans.len()) {
        (0, 4) => image!(colortype::RGBA32Float, floats),
        (0, 3) => image!(colortype::RGB32Float, floats),
        (0, _) => image!(colortype::Gray32Float, floats),
        (one, 4) if one <= 255 => image!(colortype::RGBA8, bytes),
        (one, 3) if one <= 255 => image!(colortype::RGB8, bytes),
        (one, _) if one <= 255 => image!(colortype::Gray8, bytes),
        (_, 4) => image!(colortype::RGBA16, words),
        (_, 3) => image!(colortype::RGB16, words),
        _ => image!(colortype::Gray16, words),
    }
}

/// `v as u8`, in a form that converts a vector at a time: the saturating `as` stayed one
/// lane at a time.
#[inline(always)]
#[expect(
    clippy::manual_clamp,
    reason = "`clamp` keeps NaN, which the conversion must not see"
)]
fn byte(v: f32) -> u8 {
    // SAFETY: `max` takes NaN to 0, and with `min` the value is within `i32`'s range.
    unsafe { v.max(0.0).min(255.0).to_int_unchecked::<i32>() as u8 }
}

/// `v as u16`, as `byte` is `v as u8`.
#[inline(always)]
#[expect(clippy::manual_clamp, reason = "as in `byte`")]
fn word(v: f32) -> u16 {
    // SAFETY: as in `byte`.
    unsafe { v.max(0.0).min(65535.0).to_int_unchecked::<i32>() as u16 }
}

/// EXR's names for colour, alpha and depth, and for the floats of a variable.
const EXR_CHANNELS: [&str; 5] = ["R", "G", "B", "A", "Z"];

fn write_exr(path: &Path, film: &Film, chans: &[usize], half: bool) -> Result<(), String> {
    use exr::prelude::*;
    let n = film.pixels.len();
    let plane = |c: usize| (0..n).map(move |i| film.value(i, c));
    let channels: Vec<AnyChannel<FlatSamples>> = chans
        .iter()
        .enumerate()
        .map(|(k, &c)| {
            let samples = if half {
                FlatSamples::F16(plane(c).map(f16::from_f32).collect())
            } else {
                FlatSamples::F32(plane(c).collect())
            };
            let name = match (c, chans.len()) {
                (0..=4, _) => EXR_CHANNELS[c],
                (_, 1) => "Y",
                _ => EXR_CHANNELS[k.min(2)],
            };
            AnyChannel::new(name, samples)
        })
        .collect();
    let layer = Layer::new(
        (film.width, film.height),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .map_err(|e| e.to_string())
}

fn write_png(path: &Path, film: &Film, q: &Quantize, chans: &[usize]) -> Result<(), String> {
    let file = File::create(path).map_err(|e| e.to_string())?;
    let mut enc = png::Encoder::new(BufWriter::new(file), film.width as u32, film.height as u32);
    enc.set_color(match chans.len() {
        4 => png::ColorType::Rgba,
        3 => png::ColorType::Rgb,
        _ => png::ColorType::Grayscale,
    });
    let deep = q.one == 0 || q.one > 255;
    let q = if q.one == 0 {
        Quantize {
            one: 65535,
            min: 0,
            max: 65535,
            ..*q
        }
    } else {
        *q
    };
    enc.set_depth(if deep {
        png::BitDepth::Sixteen
    } else {
        png::BitDepth::Eight
    });
    let data: Vec<u8> = if deep {
        samples(film, &q, chans, true, |v| v as u16)
            .iter()
            .flat_map(|v| v.to_be_bytes())
            .collect()
    } else {
        samples(film, &q, chans, true, |v| v as u8)
    };
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&data).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::FrameOptions;
    use exr::prelude::{read_all_flat_layers_from_file, FlatSamples};

    /// A 3×2 film with values past 1, below 0 and partial coverage: what EXR must keep.
    fn film() -> Film {
        let pixels = (0..6)
            .map(|i| {
                let i = i as f32;
                [
                    0.1 + i * 0.37,
                    2.5 * i,
                    -0.25 + i * 0.01,
                    (i / 5.0).min(1.0),
                ]
            })
            .collect();
        Film {
            pixels,
            ..Film::empty(3, 2)
        }
    }

    #[test]
    fn a_row_of_rgba_is_quantized_as_value_by_value() {
        let mut values: Vec<f32> = (0..4 * 301)
            .map(|i| (i as f32 * 0.731).sin() * 1.3 + 0.2)
            .collect();
        values[5] = f32::NAN;
        values[6] = f32::INFINITY;
        values[7] = -1e30;
        values[8] = 0.5 / 255.0;
        for q in [
            Quantize {
                one: 255,
                min: 0,
                max: 255,
                dither: 0.5,
            },
            Quantize {
                one: 65535,
                min: 100,
                max: 60000,
                dither: 0.0,
            },
            Quantize {
                one: 255,
                min: -10,
                max: 300,
                dither: 2.0,
            },
        ] {
            let quantizer = Quantizer::new(&q);
            let (x0, y) = (17, 9);
            let apply = |k: usize| quantizer.apply(values[k], x0 + k / 4, y, k % 4);
            let mut bytes = vec![0u8; values.len()];
            rgba_row(&values, &quantizer, (x0, y), &mut bytes, &byte);
            let mut words = vec![0u16; values.len()];
            rgba_row(&values, &quantizer, (x0, y), &mut words, &word);
            // The baseline's copy, whatever this processor runs.
            let mut plain = vec![0u8; values.len()];
            let round = crate::film::round;
            rgba_row_here(&values, &quantizer, (x0, y), &mut plain, &byte, round);
            for k in 0..values.len() {
                assert_eq!(plain[k], apply(k) as u8, "{k}: {}", values[k]);
                assert_eq!(bytes[k], apply(k) as u8, "{k}: {}", values[k]);
                assert_eq!(words[k], apply(k) as u16, "{k}: {}", values[k]);
            }
        }
    }

    /// A folder of this test's own (so parallel runs do not share files), removed when
    /// the test is done with it.
    struct Scratch(PathBuf);

    impl std::ops::Deref for Scratch {
        type Target = Path;
        fn deref(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn scratch(name: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("chiaro-display-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    /// The first file `write` makes of `film` for `d` in `dir`, quantized as by default.
    fn write_one(d: &Display, film: &Film, dir: &Path) -> Written {
        let q = FrameOptions::default().color;
        write(d, film, (&q, &q), dir, None).unwrap().remove(0)
    }

    fn display(name: &str, driver: &str, mode: &str, sample_type: Option<&str>) -> Display {
        Display {
            name: name.into(),
            driver: driver.into(),
            mode: mode.into(),
            sample_type: sample_type.map(str::to_owned),
            quantize: None,
        }
    }

    /// Each channel of the file's one layer by name, as f32, and whether it held halves.
    fn read_exr(path: &Path) -> Vec<(String, bool, Vec<f32>)> {
        let image = read_all_flat_layers_from_file(path).unwrap();
        assert_eq!(image.layer_data.len(), 1);
        let layer = &image.layer_data[0];
        assert_eq!((layer.size.0, layer.size.1), (3, 2));
        layer
            .channel_data
            .list
            .iter()
            .map(|c| {
                let (half, values) = match &c.sample_data {
                    FlatSamples::F16(v) => (true, v.iter().map(|h| h.to_f32()).collect()),
                    FlatSamples::F32(v) => (false, v.clone()),
                    FlatSamples::U32(_) => panic!("a u32 channel"),
                };
                (c.name.to_string(), half, values)
            })
            .collect()
    }

    fn plane(film: &Film, c: usize) -> Vec<f32> {
        film.pixels.iter().map(|px| px[c]).collect()
    }

    #[test]
    fn an_absolute_name_in_a_folder_not_on_this_machine_is_written_in_the_output_folder() {
        let (film, dir) = (film(), scratch("absolute"));
        let name = "//chiaro-no-such-drive/images/a.tif";
        let written = write_one(&display(name, "file", "rgba", None), &film, &dir);
        assert_eq!(written.path, dir.join("a.tif"));
        assert_eq!(
            written.notes,
            ["the folder of //chiaro-no-such-drive/images/a.tif is not on this machine: a.tif was written in the output folder"]
        );
        assert!(!Path::new("/chiaro-no-such-drive").exists());
    }

    #[test]
    fn exr_float_keeps_the_film_exactly_whatever_quantize_says() {
        let (film, dir) = (film(), scratch("float"));
        let d = display("f.exr", "openexr", "rgba", Some("float"));
        let written = write_one(&d, &film, &dir);
        assert_eq!(written.path, dir.join("f.exr"));
        assert!(written.notes.is_empty(), "{:?}", written.notes);
        assert!(!dir.join("f.chiaro-partial").exists());
        let channels = read_exr(&written.path);
        let names: Vec<&str> = channels.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(names, ["A", "B", "G", "R"]);
        for (name, half, values) in &channels {
            let c = EXR_CHANNELS.iter().position(|n| n == name).unwrap();
            assert!(!half);
            assert_eq!(values, &plane(&film, c), "{name}");
        }
    }

    #[test]
    fn exr_is_half_by_default_within_half_precision() {
        let (film, dir) = (film(), scratch("half"));
        let written = write_one(&display("h.exr", "exr", "rgb", None), &film, &dir);
        let channels = read_exr(&written.path);
        let names: Vec<&str> = channels.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(names, ["B", "G", "R"]);
        for (name, half, values) in &channels {
            let c = EXR_CHANNELS.iter().position(|n| n == name).unwrap();
            assert!(half);
            for (got, want) in values.iter().zip(plane(&film, c)) {
                // Half keeps 11 significant bits.
                assert!(
                    (got - want).abs() <= want.abs() / 1024.0,
                    "{name}: {got} {want}"
                );
            }
        }
    }

    #[test]
    fn exr_alpha_alone_and_an_unknown_sample_type_is_named() {
        let (film, dir) = (film(), scratch("alpha"));
        let d = display("a.exr", "openexr", "a", Some("double"));
        let written = write_one(&d, &film, &dir);
        assert_eq!(written.notes.len(), 1);
        assert!(
            written.notes[0].contains("\"double\""),
            "{:?}",
            written.notes
        );
        let channels = read_exr(&written.path);
        assert_eq!(channels.len(), 1);
        assert_eq!((channels[0].0.as_str(), channels[0].1), ("A", true));
    }

    #[test]
    fn the_display_requests_type_reaches_the_driver() {
        let dir = scratch("rib");
        let mut renderer = crate::scene::Renderer::new(crate::library::Library::new(&[]), &dir);
        let mut diag = chiaro_diag::Diagnostics::collecting();
        let rib = "Display \"rib.exr\" \"openexr\" \"rgba\" \"string type\" \"float\"\n\
                   Format 4 2 1\nWorldBegin\nWorldEnd\n";
        chiaro_rib::Reader::new(chiaro_rib::ReaderOptions {
            expand_archives: true,
        })
        .read_bytes(
            "scene.rib",
            rib.as_bytes().to_vec(),
            &mut renderer,
            &mut diag,
        );
        assert!(diag.short_lines().is_empty(), "{:?}", diag.short_lines());
        let image = read_all_flat_layers_from_file(dir.join("rib.exr")).unwrap();
        let channels = &image.layer_data[0].channel_data.list;
        assert_eq!(channels.len(), 4);
        assert!(channels
            .iter()
            .all(|c| matches!(&c.sample_data, FlatSamples::F32(v) if v.iter().all(|x| *x == 0.0))));
    }
}
