//! The framing of Chiaro's own binary files of fixed-size records of floats (irradiance
//! caches, photon maps): a header line naming the kind and version, the number of records
//! as a 64-bit little-endian integer, then each record's floats, 32-bit little-endian.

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
        let mut bytes = Vec::with_capacity(self.header.len() + 8 + count * self.floats * 4);
        bytes.extend_from_slice(self.header);
        bytes.extend_from_slice(&(count as u64).to_le_bytes());
        for f in floats {
            bytes.extend_from_slice(&f.to_le_bytes());
        }
        std::fs::write(path, bytes)
    }

    /// The floats of every record of the file at `path`, one after another; why not where
    /// it is not a file of this kind.
    pub fn read(&self, path: &Path) -> Result<Vec<f32>, String> {
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let body = bytes
            .strip_prefix(self.header)
            .ok_or_else(|| format!("it is not a Chiaro {}", self.name))?;
        let (count, body) = body.split_at_checked(8).ok_or("it ends before its count")?;
        let count = u64::from_le_bytes(count.try_into().unwrap_or_default()) as usize;
        if body.len() != count.saturating_mul(self.floats * 4) {
            return Err(format!(
                "it says {count} {} but holds {} bytes of them",
                self.records,
                body.len()
            ));
        }
        Ok(body
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect())
    }
}
