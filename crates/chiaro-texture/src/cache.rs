//! The textures of a frame, each file read and made into a pyramid once, by whichever
//! thread first asks for it, while the others wait for that one file only.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use crate::decode::read;
use crate::mip::{MipMap, Wrap};

/// A file's texture, or why there is none.
pub type Loaded = Arc<Result<MipMap, String>>;

/// The textures read so far, by file.
#[derive(Default)]
pub struct Textures {
    files: Mutex<HashMap<PathBuf, Arc<OnceLock<Loaded>>>>,
}

impl Textures {
    pub fn new() -> Textures {
        Textures::default()
    }

    /// The texture of the file at `path` (read the first time), wrapping as the file says
    /// or, where it says nothing, as `wrap`.
    pub fn get(&self, path: &Path, wrap: [Wrap; 2]) -> Loaded {
        let slot = {
            let mut files = self.files.lock().unwrap_or_else(PoisonError::into_inner);
            Arc::clone(files.entry(path.to_path_buf()).or_default())
        };
        Arc::clone(slot.get_or_init(|| {
            Arc::new(read(path).map(|image| {
                let wrap = image.wrap.unwrap_or(wrap);
                MipMap::new(image, wrap)
            }))
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_read_once_and_a_missing_one_says_why() {
        let dir = std::env::temp_dir().join(format!("chiaro-cache-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("one.png");
        let mut encoder = png::Encoder::new(std::fs::File::create(&path).unwrap(), 1, 1);
        encoder.set_color(png::ColorType::Grayscale);
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(&[255]).unwrap();
        drop(writer);
        let textures = Textures::new();
        let first = textures.get(&path, [Wrap::Black; 2]);
        let again = textures.get(&path, [Wrap::Black; 2]);
        assert!(Arc::ptr_eq(&first, &again));
        assert_eq!(first.as_ref().as_ref().map(MipMap::channels), Ok(1));
        assert!(textures
            .get(&dir.join("none.tif"), [Wrap::Black; 2])
            .is_err());
    }
}
