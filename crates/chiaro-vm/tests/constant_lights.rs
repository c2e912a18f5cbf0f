//! A light that leaves the same at every point (`Shader::constant_light`) runs once and is
//! copied for every later grid: the copies are what a run would have left.

mod common;

use std::sync::Arc;

use chiaro_vm::synthetic::Stage;
use chiaro_vm::{Answer, Instance};
use common::{batched, shader, standard, Globals};

#[test]
fn only_lights_that_read_nothing_of_the_point_count_as_constant() {
    for (name, constant) in [
        ("ambientlight", true),
        ("distantlight", true),
        ("pointlight", false),
        ("spotlight", false),
        ("shadowdistant", false),
    ] {
        assert_eq!(standard(name).constant_light(), constant, "{name}");
    }
    for (src, why) in [
        (
            r#"light l() { solar(vector(0, 0, 1), 0) Cl = noise(Ps); }"#,
            "reads the point",
        ),
        (
            r#"light l() { solar(vector(0, 0, 1), 0) { printf("lit\n"); Cl = 1; } }"#,
            "prints at every run",
        ),
        (
            r#"light l() { solar(vector(0, 0, 1), 0) Cl = random(); }"#,
            "differs at every call",
        ),
        (r#"surface s() { Ci = 1; }"#, "is no light"),
    ] {
        assert!(!shader(src).constant_light(), "a light that {why}");
    }
    let tinted = shader(
        r#"light tinted(float k = 2; color c = color(1, 0.5, 0.25)) {
               solar(vector(1, 2, 3), 0) Cl = k * mix(c, color(1), pow(0.5, 2));
           }"#,
    );
    assert!(tinted.constant_light());
}

/// A surface lit by the standard distant and ambient lights on a grid of `n` points that
/// face different ways: its `Ci`, with the lights of `stage`.
fn lit(n: usize, stage: &mut Stage) -> Vec<f32> {
    let surface = shader(
        r#"surface s() {
               normal Nf = normalize(N);
               Ci = diffuse(Nf) + ambient();
           }"#,
    );
    let normal: Vec<f32> = (0..3 * n).map(|i| ((i * 7) % 5) as f32 - 2.0).collect();
    let globals: Globals = vec![("P", vec![1.0; 3 * n]), ("N", normal)];
    let (out, report) = batched(&surface, n, &globals, None, stage);
    assert!(report.is_empty(), "{:?}", report.lines());
    out.into_iter().find(|(k, _)| k == "Ci").unwrap().1
}

fn stage() -> Stage {
    let mut distant = Instance::new(Arc::new(standard("distantlight")));
    distant
        .params
        .push(("intensity".into(), Answer::Floats(vec![0.75])));
    let ambient = Instance::new(Arc::new(standard("ambientlight")));
    Stage {
        lights: vec![distant, ambient],
        ..Stage::default()
    }
}

#[test]
fn a_constant_lights_later_runs_are_copies_of_what_a_run_leaves() {
    let mut once = stage();
    let first = lit(4, &mut once);
    // The same lights, having run on 4 points, now copied to 7.
    let copied = lit(7, &mut once);
    assert_eq!(first, lit(4, &mut stage()));
    assert_eq!(copied, lit(7, &mut stage()));
    assert!(copied.iter().any(|c| *c != copied[0]), "the points differ");
}
