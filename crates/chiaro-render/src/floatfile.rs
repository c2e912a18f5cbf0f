//! The framing of Chiaro's own binary files of fixed-size records of floats (irradiance
//! caches, photon maps, point clouds): a header naming the kind and version (a line, or
//! more where the records' layout is the file's own), the number of records as a 64-bit
//! little-endian integer, then each record's floats, 32-bit little-endian.

use std::path::Path;

/// What a file of records is: its header line, what it is called and what its records
/// are called (for messages), and the floats of a record.
pub(crate) struct Kind {
    pub header: &'static [u8],
    pub name: &'static str,
    pub records: &'static str,
    pub floats: usize,
}

impl Kind {
    /// Writes `count` records, their floats one after another in `floats`.
    pub fn write(
        &self,
        path: &Path,
        count: usize,
        floats: impl Iterator<Item = f32>,
    ) -> std::io::Result<()> {
        std::fs::write(path, framed(self.header, count, self.floats, floats))
    }

    /// The floats of every record of the file at `path`, one after another; why not where
    /// it is not a file of this kind.
    pub fn read(&self, path: &Path) -> Result<Vec<f32>, String> {
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let body = bytes
            .strip_prefix(self.header)
            .ok_or_else(|| format!("it is not a Chiaro {}", self.name))?;
        records(body, self.floats, self.records)
    }
}

/// A file's bytes: `header`, then `count` records of `per` floats each.
pub(crate) fn framed(
    header: &[u8],
    count: usize,
    per: usize,
    floats: impl Iterator<Item = f32>,
) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(header.len() + 8 + count * per * 4);
    bytes.extend_from_slice(header);
    bytes.extend_from_slice(&(count as u64).to_le_bytes());
    for f in floats {
        bytes.extend_from_slice(&f.to_le_bytes());
    }
    bytes
}

/// The floats of what follows a file's header: its count, then that many records of `per`
/// floats (`what` they are called, for messages).
pub(crate) fn records(body: &[u8], per: usize, what: &str) -> Result<Vec<f32>, String> {
    let (count, body) = body.split_at_checked(8).ok_or("it ends before its count")?;
    let count = u64::from_le_bytes(count.try_into().unwrap_or_default()) as usize;
    if body.len() != count.saturating_mul(per * 4) {
        return Err(format!(
            "it says {count} {what} but holds {} bytes of them",
            body.len()
        ));
    }
    Ok(body
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect())
}
