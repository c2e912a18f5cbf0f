//! Rendering a test scene as a user would: the `chiaro` binary, the scene's own shaders
//! first on the search path, into a fresh output folder.

use std::path::Path;
use std::process::Command;

/// Renders `rib` with the shaders of `shaders` into `out` (emptied first); what it
/// reported. It must have succeeded.
pub fn render(rib: &Path, shaders: &Path, out: &Path) -> String {
    let _ = std::fs::remove_dir_all(out);
    std::fs::create_dir_all(out).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .arg("render")
        .arg("--shaders")
        .arg(format!("{}:&", shaders.display()))
        .arg("-o")
        .arg(out)
        .arg(rib)
        .output()
        .expect("chiaro runs");
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{}: {stderr}", rib.display());
    stderr
}
