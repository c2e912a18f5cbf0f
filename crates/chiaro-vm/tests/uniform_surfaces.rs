//! A surface that leaves the same at every point (`Shader::uniform_surface`) is shaded once
//! for all the rays that meet its primitive: only shaders that read nothing of the point
//! may count.

mod common;

use common::{shader, standard};

#[test]
fn only_surfaces_that_read_nothing_of_the_point_count_as_uniform() {
    for (name, uniform) in [
        ("constant", true),
        ("matte", false),
        ("plastic", false),
        ("metal", false),
        ("defaultsurface", false),
    ] {
        assert_eq!(standard(name).uniform_surface(), uniform, "{name}");
    }
    for (src, why) in [
        (r#"surface s() { Ci = noise(P); }"#, "reads the point"),
        (
            r#"surface s() { Ci = s; }"#,
            "reads its texture coordinates",
        ),
        (
            r#"surface s() { Ci = Cs; printf("shaded\n"); }"#,
            "prints at every run",
        ),
        (r#"surface s() { Ci = random(); }"#, "differs at every call"),
        (r#"surface s() { Ci = ambient(); }"#, "is lit"),
        (
            r#"surface s() { illuminance(point(0, 0, 0)) { Ci += Cl; } }"#,
            "has a light loop",
        ),
        (r#"surface s() { Ci = raylevel(); }"#, "asks about the ray"),
        (
            r#"light l() { solar(vector(0, 0, 1), 0) Cl = 1; }"#,
            "is no surface",
        ),
    ] {
        assert!(!shader(src).uniform_surface(), "a surface that {why}");
    }
    let tinted = shader(
        r#"surface tinted(float k = 2; color c = color(1, 0.5, 0.25)) {
               Oi = Os;
               Ci = Oi * Cs * k * mix(c, color(1), pow(0.5, 2));
           }"#,
    );
    assert!(tinted.uniform_surface());
}
