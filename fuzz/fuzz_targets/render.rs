//! Fuzzes the renderer with arbitrary RIB: whatever the scene asks for, the render must end
//! without a panic, each message in every form. Frames are written into a folder of this
//! process's own. Run it in fork mode so slow or huge renders (a scene may ask for any
//! resolution or sampling the limits allow) are skipped rather than ending the run:
//! `cargo +nightly fuzz run render -- -fork=2 -ignore_timeouts=1 -ignore_ooms=1 -timeout=20`
#![no_main]

use std::path::PathBuf;

use chiaro_diag::Diagnostics;
use chiaro_render::library::Library;
use chiaro_render::scene::Renderer;
use chiaro_ri::Validator;
use chiaro_rib::{Reader, ReaderOptions};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let out = PathBuf::from(std::env::temp_dir()).join(format!("chiaro-fuzz-render-{}", std::process::id()));
    let mut diag = Diagnostics::collecting();
    let renderer = Renderer::new(Library::new(&["&".to_owned()]), &out);
    let mut ri = Validator::new(renderer);
    Reader::new(ReaderOptions { expand_archives: true }).read_bytes("fuzz.rib", data.to_vec(), &mut ri, &mut diag);
    ri.finish(&mut diag);
    for d in diag.messages() {
        let _ = (diag.render_human(d), diag.render_short(d), diag.render_json(d));
    }
    let _ = ri.into_inner().report.lines();
});
