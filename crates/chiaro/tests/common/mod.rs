//! What the scene tests share: reading back the float TIFFs their scenes write.

use std::path::Path;

/// A picture read back: its size and its pixels, rows from the top.
pub struct Picture {
    pub w: usize,
    pub h: usize,
    pub px: Vec<[f32; 4]>,
}

/// A float RGBA TIFF.
pub fn read_float_tiff(path: &Path) -> Picture {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut d = tiff::decoder::Decoder::new(file).expect("a TIFF");
    let (w, h) = d.dimensions().unwrap();
    let tiff::decoder::DecodingResult::F32(data) = d.read_image().unwrap() else {
        panic!("{} is not float", path.display());
    };
    let px = data.chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
    Picture {
        w: w as usize,
        h: h as usize,
        px,
    }
}
