//! The `Declare` dictionary: what type a bare parameter name has. Starts with the names the
//! RI spec predeclares (§3.1 and Appendix F) and the option and attribute names real RIB files
//! use without declaring them, as every RenderMan renderer predeclares them.

use std::collections::HashMap;

use crate::decl::{parse_decl, parse_token, Decl, DeclError, StorageClass, Type};

/// Names every RIB may use without a `Declare`, with their declarations.
const PREDECLARED: &[(&str, &str)] = &[
    // RI spec 3.2 Table 3.1 and shader parameters of the standard shaders.
    ("Ka", "uniform float"),
    ("Kd", "uniform float"),
    ("Ks", "uniform float"),
    ("Kr", "uniform float"),
    ("Kt", "uniform float"),
    ("roughness", "uniform float"),
    ("texturename", "uniform string"),
    ("specularcolor", "uniform color"),
    ("intensity", "uniform float"),
    ("lightcolor", "uniform color"),
    ("from", "uniform point"),
    ("to", "uniform point"),
    ("coneangle", "uniform float"),
    ("conedeltaangle", "uniform float"),
    ("beamdistribution", "uniform float"),
    ("mindistance", "uniform float"),
    ("maxdistance", "uniform float"),
    ("distance", "uniform float"),
    ("background", "uniform color"),
    ("fov", "uniform float"),
    ("shadowname", "uniform string"),
    ("amplitude", "uniform float"),
    // Primitive variables (RI spec §5.2).
    ("P", "vertex point"),
    ("Pz", "vertex float"),
    ("Pw", "vertex hpoint"),
    ("N", "varying normal"),
    ("Np", "uniform normal"),
    ("Cs", "varying color"),
    ("Os", "varying color"),
    ("s", "varying float"),
    ("t", "varying float"),
    ("st", "varying float[2]"),
    ("width", "varying float"),
    ("constantwidth", "constant float"),
    // Options (RI spec §4.1.4 and the renderers' documented ones).
    ("bucketsize", "uniform integer[2]"),
    ("gridsize", "uniform integer"),
    ("texturememory", "uniform integer"),
    ("eyesplits", "uniform integer"),
    ("othreshold", "uniform color"),
    ("zthreshold", "uniform color"),
    ("shader", "uniform string"),
    ("archive", "uniform string"),
    ("texture", "uniform string"),
    ("display", "uniform string"),
    ("procedural", "uniform string"),
    ("resource", "uniform string"),
    ("endofframe", "uniform integer"),
    ("filename", "uniform string"),
    ("jitter", "uniform integer"),
    ("depthfilter", "uniform string"),
    ("origin", "uniform integer[2]"),
    ("compression", "uniform string"),
    ("quantize", "uniform float[4]"),
    ("dither", "uniform float"),
    ("exposure", "uniform float[2]"),
    ("filter", "uniform string"),
    ("filterwidth", "uniform float[2]"),
    ("bias", "uniform float"),
    ("bias0", "uniform float"),
    ("bias1", "uniform float"),
    ("samplemotion", "uniform integer"),
    ("extrememotiondof", "uniform integer"),
    ("maxdepth", "uniform integer"),
    ("maxerror", "uniform float"),
    ("maxpixeldist", "uniform float"),
    ("handle", "uniform string"),
    ("filemode", "uniform string"),
    ("emit", "uniform integer"),
    // Attributes.
    ("sphere", "uniform float"),
    ("coordinatesystem", "uniform string"),
    ("name", "uniform string"),
    ("shadinggroup", "uniform string"),
    ("sense", "uniform string"),
    ("shadows", "uniform string"),
    ("truedisplacement", "uniform integer"),
    ("camera", "uniform integer"),
    ("trace", "uniform integer"),
    ("photon", "uniform integer"),
    ("transmission", "uniform string"),
    ("diffuse", "uniform integer"),
    ("specular", "uniform integer"),
    ("backfacing", "uniform integer"),
    ("hidden", "uniform integer"),
    ("binary", "uniform integer"),
    ("rasterorient", "uniform integer"),
    ("displacement", "uniform integer"),
    ("samples", "uniform integer"),
    ("transmissionhitmode", "uniform string"),
    ("diffusehitmode", "uniform string"),
    ("specularhitmode", "uniform string"),
    ("camerahitmode", "uniform string"),
    ("estimator", "uniform integer"),
    ("globalmap", "uniform string"),
    ("causticmap", "uniform string"),
    ("shadingmodel", "uniform string"),
    ("refractionindex", "uniform float"),
    ("refractionstrength", "uniform float"),
    ("maxdiffusedepth", "uniform integer"),
    ("displacements", "uniform integer"),
    ("maxspeculardepth", "uniform integer"),
    ("nsamples", "uniform integer"),
    ("indirect", "uniform integer"),
    ("nphotons", "uniform integer"),
    ("ngather", "uniform integer"),
    ("specularcolor", "uniform color"),
    ("refractioncolor", "uniform color"),
    ("ior", "uniform float"),
    ("max_raylevel", "uniform integer"),
    // Scoped by their category (`Dictionary::resolve_in`): BakeAIR's dicing.
    ("divide:u", "uniform integer"),
    ("divide:v", "uniform integer"),
];

/// Token name → declaration, scoped like the RI spec's `Declare`: declarations persist until
/// redeclared (they are not part of the attribute stack).
#[derive(Clone, Debug)]
pub struct Dictionary {
    map: HashMap<String, Decl>,
}

impl Default for Dictionary {
    fn default() -> Self {
        let map = PREDECLARED
            .iter()
            .map(|(name, decl)| {
                let decl =
                    parse_decl(decl).unwrap_or(Decl::new(StorageClass::Uniform, Type::Float, 1));
                ((*name).to_owned(), decl)
            })
            .collect();
        Dictionary { map }
    }
}

/// A token resolved to a name and a declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Resolved<'a> {
    pub name: &'a str,
    pub decl: Decl,
    /// True when the token carried its own declaration.
    pub inline: bool,
}

/// Why a token did not resolve.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ResolveError {
    /// The inline declaration is malformed.
    Malformed(DeclError),
    /// A bare name with no declaration; carries the closest known name.
    Undeclared { suggestion: Option<String> },
}

impl Dictionary {
    /// `Declare name declaration`.
    pub fn declare(&mut self, name: &str, declaration: &str) -> Result<Decl, DeclError> {
        let decl = parse_decl(declaration)?;
        let name = name.trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(DeclError(format!("`{name}` is not a valid parameter name")));
        }
        self.map.insert(name.to_owned(), decl);
        Ok(decl)
    }

    pub fn get(&self, name: &str) -> Option<Decl> {
        self.map.get(name).copied()
    }

    /// Resolves a parameter-list token: inline declarations win, then `Declare`d names.
    /// `resolve`, a name undeclared on its own looked for as declared for the category
    /// `scope` of the `Attribute` or `Option` it is given to (`"divide:u"`).
    pub fn resolve_in<'a>(
        &self,
        scope: Option<&str>,
        token: &'a str,
    ) -> Result<Resolved<'a>, ResolveError> {
        let found = self.resolve(token);
        match (found, scope) {
            (Err(ResolveError::Undeclared { suggestion }), Some(scope)) => {
                let name = token.trim();
                match self.map.get(&format!("{scope}:{name}")) {
                    Some(&decl) => Ok(Resolved {
                        name,
                        decl,
                        inline: false,
                    }),
                    None => Err(ResolveError::Undeclared { suggestion }),
                }
            }
            (found, _) => found,
        }
    }

    pub fn resolve<'a>(&self, token: &'a str) -> Result<Resolved<'a>, ResolveError> {
        let parsed = parse_token(token).map_err(ResolveError::Malformed)?;
        if let Some(decl) = parsed.decl {
            return Ok(Resolved {
                name: parsed.name,
                decl,
                inline: true,
            });
        }
        match self.map.get(parsed.name) {
            Some(&decl) => Ok(Resolved {
                name: parsed.name,
                decl,
                inline: false,
            }),
            None => Err(ResolveError::Undeclared {
                suggestion: chiaro_diag::closest(parsed.name, self.map.keys().map(String::as_str))
                    .map(str::to_owned),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn predeclared_declared_and_inline() {
        let mut d = Dictionary::default();
        assert_eq!(d.get("Ka").unwrap().ty, Type::Float);
        assert_eq!(d.get("P").unwrap().class, StorageClass::Vertex);
        assert_eq!(d.get("st").unwrap().array, 2);
        d.declare("nearColor", "uniform color").unwrap();
        let r = d.resolve("nearColor").unwrap();
        assert_eq!((r.decl.ty, r.inline), (Type::Color, false));
        let r = d.resolve("varying float foo").unwrap();
        assert_eq!(
            (r.name, r.decl.class, r.inline),
            ("foo", StorageClass::Varying, true)
        );
        assert!(d.declare("x", "uniform bogus").is_err());
    }

    #[test]
    fn undeclared_names_suggest() {
        let d = Dictionary::default();
        assert_eq!(
            d.resolve("intensty"),
            Err(ResolveError::Undeclared {
                suggestion: Some("intensity".into())
            })
        );
    }
}
