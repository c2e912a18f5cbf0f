//! Texture files of Chiaro's making (`MakeTexture`, `MakeLatLongEnvironment`): the picture
//! as a TIFF of the same channels and sample depth, uncompressed (the fastest to write and
//! to read again), with the Pixar tags that `txmake` and `maketx` write, so other tools read
//! its kind and wrap modes too.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::{TiffEncoder, TiffValue};
use tiff::tags::Tag;

use crate::decode::{Depth, Image};
use crate::mip::Wrap;
use crate::shadow::Matrix;

/// The Pixar TIFF tags of a texture's kind and wrap modes.
pub(crate) const TEXTURE_FORMAT: u16 = 33302;
pub(crate) const WRAP_MODES: u16 = 33303;

/// The Pixar TIFF tags of a shadow map's matrices from world space to its screen and to
/// its camera.
pub const WORLD_TO_SCREEN: u16 = 33305;
pub const WORLD_TO_CAMERA: u16 = 33306;

/// Writes `image` to `to` as a texture that wraps as `wrap` says. Grey with alpha is
/// refused: the `tiff` crate reads no TIFF of two channels back.
pub fn make_texture(image: &Image, wrap: [Wrap; 2], to: &Path) -> Result<(), String> {
    make_kind(image, wrap, "Plain Texture", to)
}

/// Writes `image`, a latitude-longitude picture (`latlong`), to `to` as an environment
/// map: periodic across, clamped at the poles.
pub fn make_latlong(image: &Image, to: &Path) -> Result<(), String> {
    make_kind(
        image,
        [Wrap::Periodic, Wrap::Clamp],
        "LatLong Environment",
        to,
    )
}

/// Writes the depth `image` holds (its first channel), with the camera matrices it carries
/// (a depth picture of Chiaro's, `Display "z"`), to `to` as a shadow map (`MakeShadow`).
pub fn make_shadow(image: &Image, to: &Path) -> Result<(), String> {
    let Some(views) = &image.shadow else {
        return Err(
            "it carries no camera matrices (a depth picture Chiaro wrote has them)".to_owned(),
        );
    };
    let depth: Vec<f32> = image
        .data
        .iter()
        .step_by(image.channels.max(1))
        .copied()
        .collect();
    let (w, h) = (image.width as u32, image.height as u32);
    write::<colortype::Gray32Float>(to, w, h, ["Shadow", "clamp,clamp"], Some(views), &depth)
}

/// A texture file of the kind `format` names (the Pixar tag's words).
pub(crate) fn make_kind(
    image: &Image,
    wrap: [Wrap; 2],
    format: &str,
    to: &Path,
) -> Result<(), String> {
    let (w, h) = (image.width as u32, image.height as u32);
    let modes = format!("{},{}", wrap[0].name(), wrap[1].name());
    let tags = [format, &modes];
    let data = &image.data;
    let bytes = || -> Vec<u8> {
        data.iter()
            .map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
            .collect()
    };
    let words = || -> Vec<u16> {
        data.iter()
            .map(|v| (v.clamp(0.0, 1.0) * 65535.0).round() as u16)
            .collect()
    };
    match (image.channels, image.depth) {
        (1, Depth::Byte) => write::<colortype::Gray8>(to, w, h, tags, None, &bytes()),
        (3, Depth::Byte) => write::<colortype::RGB8>(to, w, h, tags, None, &bytes()),
        (4, Depth::Byte) => write::<colortype::RGBA8>(to, w, h, tags, None, &bytes()),
        (1, Depth::Word) => write::<colortype::Gray16>(to, w, h, tags, None, &words()),
        (3, Depth::Word) => write::<colortype::RGB16>(to, w, h, tags, None, &words()),
        (4, Depth::Word) => write::<colortype::RGBA16>(to, w, h, tags, None, &words()),
        (1, Depth::Float) => write::<colortype::Gray32Float>(to, w, h, tags, None, data),
        (3, Depth::Float) => write::<colortype::RGB32Float>(to, w, h, tags, None, data),
        (4, Depth::Float) => write::<colortype::RGBA32Float>(to, w, h, tags, None, data),
        (n, _) => Err(format!(
            "a picture of {n} channels is not made into a texture yet (1, 3 or 4)"
        )),
    }
}

/// A file at `to` of one image of colour type `C`, with the texture's tags: its kind, wrap
/// modes and, for a shadow map, its views' matrices.
fn write<C: ColorType>(
    to: &Path,
    w: u32,
    h: u32,
    [format, modes]: [&str; 2],
    views: Option<&[Matrix; 2]>,
    data: &[C::Inner],
) -> Result<(), String>
where
    [C::Inner]: TiffValue,
{
    let file = File::create(to).map_err(|e| e.to_string())?;
    let mut encoder = TiffEncoder::new(BufWriter::new(file)).map_err(|e| e.to_string())?;
    let written = (|| {
        let mut image = encoder.new_image::<C>(w, h)?;
        image
            .encoder()
            .write_tag(Tag::Unknown(TEXTURE_FORMAT), format)?;
        image.encoder().write_tag(Tag::Unknown(WRAP_MODES), modes)?;
        if let Some([camera, screen]) = views {
            for (tag, m) in [(WORLD_TO_CAMERA, camera), (WORLD_TO_SCREEN, screen)] {
                let values: Vec<f32> = m.iter().flatten().copied().collect();
                image.encoder().write_tag(Tag::Unknown(tag), &values[..])?;
            }
        }
        image.write_data(data)
    })();
    written.map_err(|e: tiff::TiffError| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decode::read;

    #[test]
    fn a_picture_of_two_channels_is_refused_with_why() {
        let image = Image::from_fn(2, 2, 2, |_, _| vec![0.5, 1.0]);
        let to = std::env::temp_dir().join(format!("chiaro-make2-{}.tex", std::process::id()));
        let error = make_texture(&image, [Wrap::Black; 2], &to).unwrap_err();
        assert!(error.contains("2 channels"), "{error}");
    }

    #[test]
    fn a_made_texture_reads_back_its_texels_and_wrap_modes() {
        let dir = std::env::temp_dir().join(format!("chiaro-make-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (channels, depth, step) in [
            (1, Depth::Byte, 1.0 / 255.0),
            (1, Depth::Word, 1.0 / 65535.0),
            (3, Depth::Float, 0.0),
            (4, Depth::Byte, 1.0 / 255.0),
        ] {
            let mut image = Image::from_fn(5, 3, channels, |x, y| {
                (0..channels)
                    .map(|c| (x + 5 * y + c) as f32 / 20.0)
                    .collect()
            });
            image.depth = depth;
            let path = dir.join(format!("made{channels}{depth:?}.tex"));
            make_texture(&image, [Wrap::Periodic, Wrap::Clamp], &path).unwrap();
            let back = read(&path).unwrap();
            assert_eq!((back.width, back.height, back.channels), (5, 3, channels));
            assert_eq!(
                (back.wrap, back.depth),
                (Some([Wrap::Periodic, Wrap::Clamp]), depth)
            );
            for (a, b) in back.data.iter().zip(&image.data) {
                assert!((a - b).abs() <= step * 0.5 + 1e-7, "{channels}: {a} {b}");
            }
        }
    }
}
