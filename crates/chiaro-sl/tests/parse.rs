//! The parser on real shaders (the tutorial's, when `../shared` is beside the checkout, and
//! shaders of our own), operator precedence, and the messages for syntax errors.

use std::path::Path;

use chiaro_diag::Diagnostics;
use chiaro_sl::ast::*;
use chiaro_sl::parse::parse;
use chiaro_sl::preprocess::{preprocess, Loader, Options};

struct NoFiles;

impl Loader for NoFiles {
    fn load(&mut self, _: &str) -> Option<String> {
        None
    }
}

fn parse_text(name: &str, text: &str) -> (File, Vec<String>) {
    let mut diag = Diagnostics::collecting();
    let tokens = preprocess(name, text, &Options::default(), &mut NoFiles, &mut diag);
    let file = parse(&tokens, &mut diag);
    (file, diag.short_lines())
}

/// An expression as an S-expression, to test structure.
fn sexpr(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number(v) => v.to_string(),
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Name(n) => n.name.to_string(),
        ExprKind::Tuple(items) => format!("(tuple {})", list(items)),
        ExprKind::Array(items) => format!("(array {})", list(items)),
        ExprKind::Unary(op, a) => format!("({op:?} {})", sexpr(a)),
        ExprKind::Binary(op, a, b) => format!("({op:?} {} {})", sexpr(a), sexpr(b)),
        ExprKind::Assign(op, a, b) => format!("(assign-{op:?} {} {})", sexpr(a), sexpr(b)),
        ExprKind::Cond(c, a, b) => format!("(? {} {} {})", sexpr(c), sexpr(a), sexpr(b)),
        ExprKind::Call(f, args) => format!("(call {} {})", f.name, list(args)),
        ExprKind::Index(a, i) => format!("(index {} {})", sexpr(a), sexpr(i)),
        ExprKind::Cast { ty, space, expr } => format!("(cast {ty:?} {space:?} {})", sexpr(expr)),
    }
}

fn list(items: &[Expr]) -> String {
    items.iter().map(sexpr).collect::<Vec<_>>().join(" ")
}

/// The expression of `surface s() { x = <src>; }`.
fn expr(src: &str) -> String {
    let (file, diags) = parse_text("e.sl", &format!("surface s() {{ x = {src}; }}"));
    assert!(diags.is_empty(), "{diags:?}");
    let Item::Shader(s) = &file.items[0] else {
        panic!()
    };
    let StmtKind::Expr(e) = &s.body.stmts[0].kind else {
        panic!()
    };
    let ExprKind::Assign(_, _, value) = &e.kind else {
        panic!()
    };
    sexpr(value)
}

#[test]
fn precedence_follows_rsl_compilers() {
    assert_eq!(expr("a + b * c"), "(Add a (Mul b c))");
    assert_eq!(expr("a * b . c"), "(Mul a (Dot b c))");
    assert_eq!(expr("a + b ^ c * d"), "(Add a (Cross b (Mul c d)))");
    assert_eq!(expr("-a . b"), "(Dot (Neg a) b)");
    assert_eq!(
        expr("a < b && c == d || !e"),
        "(Or (And (Lt a b) (Eq c d)) (Not e))"
    );
    assert_eq!(expr("c ? a : b ? d : e"), "(? c a (? b d e))");
    assert_eq!(expr("y = z += 2"), "(assign-Set y (assign-Add z 2))");
}

#[test]
fn constructors_casts_tuples_and_channels() {
    assert_eq!(
        expr("point \"shader\" (0, 0, 1)"),
        "(cast Point Some(\"shader\") (tuple 0 0 1))"
    );
    assert_eq!(
        expr("color \"hsv\" (h, 1, .5) * 2"),
        "(Mul (cast Color Some(\"hsv\") (tuple h 1 0.5)) 2)"
    );
    assert_eq!(expr("vector N"), "(cast Vector None N)");
    assert_eq!(
        expr("texture(\"map\"[1], s, t)"),
        "(call texture (index \"map\" 1) s t)"
    );
    assert_eq!(expr("a[i + 1]"), "(index a (Add i 1))");
    assert_eq!(
        expr("matrix \"world\" 1"),
        "(cast Matrix Some(\"world\") 1)"
    );
}

const SHADER: &str = r#"
float helper(float x; output float y) {
    y = x * 2;
    return x + 1;
}
light myLight(float intensity = 1; color lightcolor = 1; point from = point "shader" (0,0,0);
              float arr[3] = {1, 2, 3}; output varying float __nonspecular = 0)
{
    illuminate(from) {
        Cl = intensity * lightcolor / (L . L);
    }
}
surface everything(float Ka = 1, Kd = .5; uniform string texname = "";)
{
    normal Nf = faceforward(normalize(N), I);
    color total = 0;
    float i, j[2];
    void nested(output color c) { c += 1; }
    for (i = 0; i < 4; i += 1) {
        if (i == 2) continue; else if (i > 10) break 1;
        while (i < 2) { i += 1; break; }
    }
    illuminance("specular", P, Nf, PI / 2) {
        total += Cl * (normalize(L) . Nf);
    }
    illuminance(P) { }
    nested(total);
    Ci = Ka * ambient() + total;
    Oi = Os;
    ;
}
"#;

#[test]
fn every_construct_parses() {
    let (file, diags) = parse_text("everything.sl", SHADER);
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(file.items.len(), 3);
    let Item::Shader(light) = &file.items[1] else {
        panic!()
    };
    assert_eq!(light.kind, ShaderKind::Light);
    assert_eq!(light.params.len(), 5);
    assert!(light.params[4].spec.output);
    assert_eq!(light.params[4].spec.detail, Some(Detail::Varying));
    let Item::Shader(surface) = &file.items[2] else {
        panic!()
    };
    assert_eq!(
        surface.params[0].names.len(),
        2,
        "`float Ka = 1, Kd = .5` is one group"
    );
    assert!(matches!(surface.body.stmts[3].kind, StmtKind::Function(_)));
    let kinds: Vec<&str> = surface
        .body
        .stmts
        .iter()
        .map(|s| match s.kind {
            StmtKind::Decl(_) => "decl",
            StmtKind::Function(_) => "function",
            StmtKind::For { .. } => "for",
            StmtKind::Light { .. } => "light",
            StmtKind::Expr(_) => "expr",
            StmtKind::Empty => "empty",
            _ => "other",
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "decl", "decl", "decl", "function", "for", "light", "light", "expr", "expr", "expr",
            "empty"
        ]
    );
}

#[test]
fn tutorial_shaders_parse() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/scenes/tutorial");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "skipped: {} is not beside this checkout",
            dir.display()
        );
        return;
    };
    let mut count = 0;
    for path in entries.flatten().map(|e| e.path()) {
        if path.extension().is_some_and(|e| e == "sl") {
            let text = std::fs::read_to_string(&path).unwrap();
            let (file, diags) = parse_text(&path.display().to_string(), &text);
            assert!(diags.is_empty(), "{}: {diags:?}", path.display());
            assert!(!file.items.is_empty());
            count += 1;
        }
    }
    assert!(count >= 10, "{count} shaders");
}

/// The standard shader library (`shaders/`, compiled into the binary later) parses.
#[test]
fn standard_shaders_parse() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    let mut names = Vec::new();
    for path in std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()) {
        let text = std::fs::read_to_string(&path).unwrap();
        let (file, diags) = parse_text(&path.display().to_string(), &text);
        assert!(diags.is_empty(), "{}: {diags:?}", path.display());
        let [Item::Shader(shader)] = file.items.as_slice() else {
            panic!("{} should hold one shader", path.display());
        };
        assert_eq!(
            format!("{}.sl", shader.name.name),
            path.file_name().unwrap().to_str().unwrap(),
            "a shader's file is named after it"
        );
        names.push(shader.name.name.to_string());
    }
    names.sort();
    assert_eq!(
        names,
        [
            "ambientlight",
            "arealight",
            "background",
            "bumpy",
            "caustic",
            "causticlight",
            "clamptoalpha",
            "constant",
            "defaultsurface",
            "depthcue",
            "distantlight",
            "envlight",
            "fog",
            "matte",
            "metal",
            "null",
            "paintedplastic",
            "plastic",
            "pointlight",
            "shadowdistant",
            "shadowpoint",
            "shadowspot",
            "shinymetal",
            "spotlight"
        ]
    );
}

#[test]
fn syntax_errors_are_reported_once_and_parsing_goes_on() {
    let src = "\
surface s(float Ka = 1)
{
    float a = 1;
    float b = (1, 2);
    a = ;
    else a = 2;
    break 0;
    b = a +* 2;
    Ci = Cs
}
surface t() { Ci = 1; }
";
    let (file, diags) = parse_text("bad.sl", src);
    assert_eq!(
        diags,
        [
            "bad.sl:4:15: error[SL0310]: a tuple has 3 components (a colour or point) or 16 (a matrix), not 2",
            "bad.sl:5:9: error[SL0308]: expected an expression, found `;`",
            "bad.sl:6:5: error[SL0306]: `else` without `if`",
            "bad.sl:7:11: error[SL0307]: `break` takes a whole number of loops, 1 or more",
            "bad.sl:8:12: error[SL0308]: expected an expression, found `*`",
            "bad.sl:10:1: error[SL0301]: expected `;` after the expression, found `}`",
        ]
    );
    assert_eq!(file.items.len(), 2, "the second shader is still read");
}

#[test]
fn structure_errors() {
    let (_, diags) = parse_text(
        "bad.sl",
        "surface (float x) {}\nfloat 3;\nsurface u() { Ci = 1;\n",
    );
    assert_eq!(
        diags,
        [
            "bad.sl:1:9: error[SL0302]: expected the shader's name, found `(`",
            "bad.sl:2:7: error[SL0302]: expected a function name, found `3`",
            "bad.sl:3:13: error[SL0305]: this `{` is never closed",
        ]
    );
    let (_, diags) = parse_text("bad.sl", "Ci = 1;\n");
    assert_eq!(
        diags,
        ["bad.sl:1:1: error[SL0303]: expected a shader or function definition, found `Ci`"]
    );
}

#[test]
fn message_functions_named_like_shader_types_are_calls() {
    assert_eq!(
        expr("surface(\"Kd\", kd) + displacement(\"Km\", km)"),
        "(Add (call surface \"Kd\" kd) (call displacement \"Km\" km))"
    );
    let (_, diags) = parse_text("m.sl", "surface s() { float kd; surface(\"Kd\", kd); }");
    assert!(diags.is_empty(), "{diags:?}");
}
