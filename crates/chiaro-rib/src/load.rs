//! Turning a file's bytes into RIB text: gzip is recognised by its magic number (RIB files
//! are often compressed without a `.gz` name), and a damaged stream still gives the text
//! decompressed before the damage.

use std::io::Read;

use flate2::read::MultiGzDecoder;

const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// The RIB bytes of a file, and the gzip error that cut them short, if any. Out of line:
/// the inflater's state takes some 50 KB of stack, which the reader (where this was
/// inlined) held once for each nested `ReadArchive`, overflowing a 2 MB thread 64 levels
/// down in a release build.
#[inline(never)]
pub(crate) fn decode(bytes: Vec<u8>) -> (Vec<u8>, Option<String>) {
    if !bytes.starts_with(&GZIP_MAGIC) {
        return (bytes, None);
    }
    let mut decoder = MultiGzDecoder::new(bytes.as_slice());
    let mut out = Vec::with_capacity(bytes.len() * 4);
    let mut chunk = vec![0u8; 1 << 16];
    loop {
        match decoder.read(&mut chunk) {
            Ok(0) => return (out, None),
            Ok(n) => out.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return (out, Some(e.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::write::GzEncoder;
    use std::io::Write;

    fn gzip(data: &[u8]) -> Vec<u8> {
        let mut enc = GzEncoder::new(Vec::new(), flate2::Compression::default());
        enc.write_all(data).unwrap();
        enc.finish().unwrap()
    }

    #[test]
    fn plain_text_passes_through() {
        assert_eq!(
            decode(b"Sphere 1 -1 1 360".to_vec()),
            (b"Sphere 1 -1 1 360".to_vec(), None)
        );
    }

    #[test]
    fn gzip_is_decompressed() {
        assert_eq!(
            decode(gzip(b"WorldBegin\nWorldEnd\n")).0,
            b"WorldBegin\nWorldEnd\n"
        );
    }

    #[test]
    fn damaged_gzip_reports_and_keeps_nothing_invented() {
        let (text, err) = decode(vec![0x1f, 0x8b, 8, 0, 1, 2, 3, 4, 5, 6, 7, 8]);
        assert!(err.is_some());
        assert!(text.is_empty());
    }
}
