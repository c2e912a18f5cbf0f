//! Finding the shaders a scene names: compiled (`NAME.slo`) or as source (`NAME.sl`,
//! compiled on the fly) in the shader search path, else the standard library built into the
//! binary, so `Surface "plastic"` needs no setup. `&` in the search path stands for the
//! standard library's place, as in PRMan's shader path.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use chiaro_bytecode::read_slo;
use chiaro_diag::{Diagnostic, Diagnostics, Span};
use chiaro_sl::preprocess::{Loader, Options};
use chiaro_vm::Shader;

/// The standard shaders, compiled from these sources when first used.
const STANDARD: &[(&str, &str)] = &[
    (
        "ambientlight",
        include_str!("../../../shaders/ambientlight.sl"),
    ),
    ("arealight", include_str!("../../../shaders/arealight.sl")),
    ("background", include_str!("../../../shaders/background.sl")),
    ("bumpy", include_str!("../../../shaders/bumpy.sl")),
    ("caustic", include_str!("../../../shaders/caustic.sl")),
    (
        "causticlight",
        include_str!("../../../shaders/causticlight.sl"),
    ),
    (
        "clamptoalpha",
        include_str!("../../../shaders/clamptoalpha.sl"),
    ),
    ("constant", include_str!("../../../shaders/constant.sl")),
    (
        "defaultsurface",
        include_str!("../../../shaders/defaultsurface.sl"),
    ),
    ("depthcue", include_str!("../../../shaders/depthcue.sl")),
    (
        "distantlight",
        include_str!("../../../shaders/distantlight.sl"),
    ),
    ("envlight", include_str!("../../../shaders/envlight.sl")),
    ("fog", include_str!("../../../shaders/fog.sl")),
    ("matte", include_str!("../../../shaders/matte.sl")),
    ("metal", include_str!("../../../shaders/metal.sl")),
    ("null", include_str!("../../../shaders/null.sl")),
    (
        "paintedplastic",
        include_str!("../../../shaders/paintedplastic.sl"),
    ),
    ("plastic", include_str!("../../../shaders/plastic.sl")),
    ("pointlight", include_str!("../../../shaders/pointlight.sl")),
    (
        "shadowdistant",
        include_str!("../../../shaders/shadowdistant.sl"),
    ),
    (
        "shadowpoint",
        include_str!("../../../shaders/shadowpoint.sl"),
    ),
    ("shadowspot", include_str!("../../../shaders/shadowspot.sl")),
    ("shinymetal", include_str!("../../../shaders/shinymetal.sl")),
    ("spotlight", include_str!("../../../shaders/spotlight.sl")),
];

/// Reads `#include` files of shaders compiled on the fly.
struct Files;

impl Loader for Files {
    fn load(&mut self, path: &str) -> Option<String> {
        std::fs::read(path).ok().map(chiaro_sl::source::decode)
    }
}

/// One place shaders are looked for.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Place {
    Folder(PathBuf),
    Standard,
}

/// The places a search path names: folders, and `&` for the standard library (last when
/// the path does not place it).
fn places(path: &[String]) -> Vec<Place> {
    let mut places: Vec<Place> = path
        .iter()
        .map(|p| {
            if p == "&" {
                Place::Standard
            } else {
                Place::Folder(PathBuf::from(p))
            }
        })
        .collect();
    if !places.contains(&Place::Standard) {
        places.push(Place::Standard);
    }
    places
}

/// A shader search path saved by `Library::path`.
pub(crate) struct SearchPath(Vec<Place>);

/// The shader search path and the shaders found so far.
pub struct Library {
    /// The scenes' own folders, searched first.
    scenes: Vec<PathBuf>,
    places: Vec<Place>,
    found: HashMap<String, Option<Arc<Shader>>>,
}

impl Library {
    /// The shader search path a renderer takes where the scene does not give one:
    /// `CHIARO_SHADERS` (colon-separated, `&` for the standard library) after the current
    /// folder.
    pub fn search_path() -> Vec<String> {
        let mut path: Vec<String> = std::env::var("CHIARO_SHADERS")
            .map(|p| {
                p.split(':')
                    .filter(|s| !s.is_empty())
                    .map(str::to_owned)
                    .collect()
            })
            .unwrap_or_default();
        path.insert(0, ".".into());
        path
    }

    /// A library searching `path` (folders; `&` is the standard library, which comes last
    /// when `path` does not place it).
    pub fn new(path: &[String]) -> Library {
        Library {
            scenes: Vec::new(),
            places: places(path),
            found: HashMap::new(),
        }
    }

    /// Replaces the search path (`Option "searchpath" "shader"`); `&` is the old one.
    pub fn set_path(&mut self, path: &[String]) {
        let mut new = Vec::new();
        for p in path {
            if p == "&" {
                new.extend(self.places.iter().cloned());
            } else {
                new.push(Place::Folder(PathBuf::from(p)));
            }
        }
        if !new.contains(&Place::Standard) {
            new.push(Place::Standard);
        }
        self.places = new;
        self.found.clear();
    }

    /// The search path as it stands, for `restore_path`.
    pub(crate) fn path(&self) -> SearchPath {
        SearchPath(self.places.clone())
    }

    /// Puts back a search path `path` saved: `FrameEnd` undoes a frame's
    /// `Option "searchpath"`, as it does the frame's other options.
    pub(crate) fn restore_path(&mut self, path: SearchPath) {
        if self.places != path.0 {
            self.places = path.0;
            self.found.clear();
        }
    }

    /// Adds a folder to search before the others (a scene's own folder).
    pub fn prepend(&mut self, folder: &Path) {
        if !self.scenes.iter().any(|s| s == folder) {
            self.scenes.insert(0, folder.to_owned());
            self.found.clear();
        }
    }

    /// The shader `name` (a name, or a path to a `.sl`/`.slo` file); what goes wrong is
    /// reported to `diag` once per name.
    pub fn find(&mut self, name: &str, diag: &mut Diagnostics) -> Option<Arc<Shader>> {
        self.find_for(name, None, diag)
    }

    /// The shader `name`, named by the request at `used_at` (a missing shader is reported
    /// there, with the RIB line that asked for it).
    pub fn find_for(
        &mut self,
        name: &str,
        used_at: Option<Span>,
        diag: &mut Diagnostics,
    ) -> Option<Arc<Shader>> {
        if let Some(s) = self.found.get(name) {
            return s.clone();
        }
        let shader = self.search(name, used_at, diag).map(Arc::new);
        self.found.insert(name.to_owned(), shader.clone());
        shader
    }

    fn search(&self, name: &str, used_at: Option<Span>, diag: &mut Diagnostics) -> Option<Shader> {
        let missing = |code: &'static str, message: String| {
            let d = Diagnostic::error(code, message);
            match used_at {
                Some(span) => d.at(span, "named here"),
                None => d,
            }
        };
        let direct = Path::new(name);
        if matches!(
            direct.extension().and_then(|e| e.to_str()),
            Some("sl" | "slo")
        ) {
            return if direct.is_file() {
                load_file(direct, diag)
            } else {
                diag.emit(missing(
                    "REN0001",
                    format!("cannot find the shader file `{name}`"),
                ));
                None
            };
        }
        let scenes = self.scenes.iter().cloned().map(Place::Folder);
        for place in scenes.chain(self.places.iter().cloned()) {
            match &place {
                Place::Folder(dir) => {
                    for ext in ["slo", "sl"] {
                        let path = dir.join(format!("{name}.{ext}"));
                        if path.is_file() {
                            return load_file(&path, diag);
                        }
                    }
                }
                Place::Standard => {
                    if let Some((_, text)) = STANDARD.iter().find(|(n, _)| *n == name) {
                        return compile(&format!("<standard>/{name}.sl"), text, diag);
                    }
                }
            }
        }
        diag.emit(missing(
            "REN0002",
            format!(
                "cannot find the shader `{name}` (looked for {name}.slo and {name}.sl in {} and the standard library)",
                self.folders()
            ),
        ));
        None
    }

    fn folders(&self) -> String {
        let dirs: Vec<String> = self
            .places
            .iter()
            .filter_map(|p| match p {
                Place::Folder(d) => Some(d.display().to_string()),
                Place::Standard => None,
            })
            .collect();
        if dirs.is_empty() {
            "no folder".into()
        } else {
            dirs.join(", ")
        }
    }
}

fn load_file(path: &Path, diag: &mut Diagnostics) -> Option<Shader> {
    let text = match std::fs::read(path).map(chiaro_sl::source::decode) {
        Ok(t) => t,
        Err(e) => {
            diag.emit(Diagnostic::error(
                "REN0003",
                format!("cannot read `{}`: {e}", path.display()),
            ));
            return None;
        }
    };
    if path.extension().and_then(|e| e.to_str()) == Some("sl") {
        return compile(&path.display().to_string(), &text, diag);
    }
    match read_slo(&text) {
        Ok(p) => load(p, &path.display().to_string(), diag),
        Err(e) => {
            diag.emit(Diagnostic::error(
                "REN0004",
                format!("`{}` is not a compiled shader: {e}", path.display()),
            ));
            None
        }
    }
}

/// Compiles the first shader of a source file.
fn compile(name: &str, text: &str, diag: &mut Diagnostics) -> Option<Shader> {
    let errors = diag.error_count();
    let mut programs = chiaro_sl::compile(name, text, &Options::default(), &mut Files, diag);
    if diag.error_count() > errors || programs.is_empty() {
        if programs.is_empty() && diag.error_count() == errors {
            diag.emit(Diagnostic::error(
                "REN0005",
                format!("`{name}` defines no shader"),
            ));
        }
        return None;
    }
    load(programs.remove(0), name, diag)
}

fn load(program: chiaro_bytecode::Program, name: &str, diag: &mut Diagnostics) -> Option<Shader> {
    match Shader::load(program) {
        Ok(s) => Some(s),
        Err(errors) => {
            let list: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
            diag.emit(Diagnostic::error(
                "REN0006",
                format!("`{name}` cannot be loaded: {}", list.join("; ")),
            ));
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_standard_shader_compiles_and_loads() {
        let mut lib = Library::new(&[]);
        let mut diag = Diagnostics::collecting();
        for (name, _) in STANDARD {
            assert!(
                lib.find(name, &mut diag).is_some(),
                "{name}: {:?}",
                diag.short_lines()
            );
        }
        assert_eq!(diag.error_count(), 0);
    }

    #[test]
    fn a_missing_shader_is_reported_once() {
        let mut lib = Library::new(&["/nonexistent".into()]);
        let mut diag = Diagnostics::collecting();
        assert!(lib.find("nosuch", &mut diag).is_none());
        assert!(lib.find("nosuch", &mut diag).is_none());
        let lines = diag.short_lines();
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(
            lines[0].contains("cannot find the shader `nosuch`"),
            "{lines:?}"
        );
    }
}
