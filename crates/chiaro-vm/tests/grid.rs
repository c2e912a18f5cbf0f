//! Built-ins that need a whole grid or the renderer: derivatives on synthetic grids against
//! their analytic values, noise against its defining properties, message passing and
//! spaces through the stand-in renderer, `printf` per point, and runtime problems reported.

mod common;

use chiaro_math::Matrix4;
use chiaro_vm::synthetic::{Stage, Surface, Synthetic};
use chiaro_vm::{Answer, Report, Run, Shader};
use common::shader;

/// Runs `sh` on a synthetic grid and returns the run (for its outputs) and its report.
fn on_grid<'s>(sh: &'s Shader, grid: &'s Synthetic, stage: &mut Stage) -> (Run<'s>, Report) {
    given(sh, grid, stage, &[])
}

/// `on_grid` with uniform parameter values from the scene.
fn given<'s>(
    sh: &'s Shader,
    grid: &'s Synthetic,
    stage: &mut Stage,
    params: &[(&str, &[f32])],
) -> (Run<'s>, Report) {
    let mut run = Run::new(sh, grid.grid.len());
    grid.apply(&mut run);
    for (name, v) in params {
        run.set_param(name, chiaro_vm::Input::Uniform(v)).unwrap();
    }
    let mut report = Report::new();
    run.execute(&grid.grid, stage, &mut report, None);
    (run, report)
}

fn values(run: &Run<'_>, name: &str) -> Vec<f32> {
    run.get(name).expect("the output exists").1.to_vec()
}

/// A global a synthetic grid gives its runs.
fn global(grid: &Synthetic, name: &str) -> Vec<f32> {
    let (_, v) = grid
        .globals
        .iter()
        .find(|(n, _)| *n == name)
        .expect("a global of the grid");
    v.clone()
}

#[test]
fn derivatives_on_a_square_are_the_analytic_ones() {
    let sh = shader(
        "surface d(output varying float dss = 0, dvs = 0, ar = 0, fs = 0, dr = 0;
                   output varying vector dp = 0, cn = 0) {
            dss = Du(s * s);
            dvs = Dv(s * s);
            ar = area(P);
            dp = Du(P) + 10 * Dv(P);
            cn = calculatenormal(P);
            fs = filterstep(0.5, s);
            dr = Deriv(s * s, s);
        }",
    );
    let g = Synthetic::new(Surface::Square, 5, 3);
    let (run, report) = on_grid(&sh, &g, &mut Stage::default());
    assert!(report.is_empty(), "{:?}", report.lines());
    let n = g.grid.len();
    let (du, dv) = (0.25f32, 0.5f32);
    let (dss, dvs, ar, fs, dr) = (
        values(&run, "dss"),
        values(&run, "dvs"),
        values(&run, "ar"),
        values(&run, "fs"),
        values(&run, "dr"),
    );
    let (dp, cn) = (values(&run, "dp"), values(&run, "cn"));
    for i in 0..n {
        let (iu, u) = (i % 5, (i % 5) as f32 * du);
        // Forward differences, backward on the last column: (u ± du)² - u² over du.
        let want = if iu < 4 { 2.0 * u + du } else { 2.0 * u - du };
        assert!(
            (dss[i] - want).abs() < 1e-5,
            "Du(s²) at {i}: {} vs {want}",
            dss[i]
        );
        assert!((dr[i] - want).abs() < 1e-5, "Deriv at {i}");
        assert_eq!(dvs[i], 0.0);
        assert!((ar[i] - du * dv).abs() < 1e-6);
        assert!(
            ([dp[i], dp[n + i], dp[2 * n + i]] == [1.0, 10.0, 0.0]),
            "Du(P) + 10 Dv(P) at {i}"
        );
        assert_eq!([cn[i], cn[n + i], cn[2 * n + i]], [0.0, 0.0, 1.0]);
        // The box filter over s ± du/2 across the edge at 0.5.
        let box_ = ((u + du / 2.0 - 0.5) / du).clamp(0.0, 1.0);
        assert!(
            (fs[i] - box_).abs() < 1e-6,
            "filterstep at u = {u}: {} vs {box_}",
            fs[i]
        );
    }
}

#[test]
fn noise_has_the_properties_rsl_defines() {
    let sh = shader(
        "surface n(output varying float f = 0, lattice = 0, cell = 0, periodic = 0, shifted = 0;
                   output varying color c = 0) {
            point q = P * 7.3;
            f = noise(q);
            c = noise(q);
            lattice = noise(point(floor(xcomp(q)), floor(ycomp(q)), 3));
            cell = cellnoise(q);
            periodic = pnoise(q, point(4, 4, 4));
            shifted = pnoise(q + point(8, -4, 12), point(4, 4, 4));
        }",
    );
    let g = Synthetic::new(Surface::Sphere, 16, 16);
    let (run, _) = on_grid(&sh, &g, &mut Stage::default());
    let (f, c) = (values(&run, "f"), values(&run, "c"));
    let n = g.grid.len();
    assert!(f.iter().all(|x| (0.0..=1.0).contains(x)));
    let mean = f.iter().sum::<f32>() / n as f32;
    assert!((mean - 0.5).abs() < 0.1, "mean {mean}");
    assert!(values(&run, "lattice").iter().all(|x| *x == 0.5));
    assert!(values(&run, "cell").iter().all(|x| (0.0..1.0).contains(x)));
    // Shifting by whole periods changes only rounding.
    for (a, b) in values(&run, "periodic").iter().zip(values(&run, "shifted")) {
        assert!((a - b).abs() < 1e-4, "{a} vs {b}");
    }
    // A colour's channels are different noises; its first is the float noise.
    assert_eq!(&c[..n], &f[..]);
    assert!((0..n).any(|i| (c[n + i] - c[i]).abs() > 0.05));
}

#[test]
fn messages_and_spaces_come_from_the_renderer() {
    let sh = shader(
        "surface m(output varying float w = 0, h = 0, found = 0, missing = 1, named = 0;
                   output varying point sp = 0, wp = 0, back = 0) {
            float f[3];
            found = option(\"Format\", f);
            w = f[0]; h = f[1];
            float x = 7;
            missing = attribute(\"user:nothing\", x);
            string r = \"\";
            rendererinfo(\"renderer\", r);
            named = r == \"Chiaro\" ? 1 : 0;
            sp = transform(\"shader\", P);
            wp = transform(\"world\", P);
            back = transform(\"world\", \"current\", wp);
        }",
    );
    let mut stage = Stage {
        options: vec![("Format".into(), Answer::Floats(vec![640.0, 480.0, 1.0]))],
        spaces: vec![("world".into(), Matrix4::translate(0.0, 0.0, 5.0))],
        ..Stage::default()
    };
    let g = Synthetic::new(Surface::Square, 2, 2);
    let mut run = Run::new(&sh, 4);
    g.apply(&mut run);
    run.set_space("shader", Matrix4::scale(2.0, 2.0, 2.0));
    let mut report = Report::new();
    run.execute(&g.grid, &mut stage, &mut report, None);
    assert!(report.is_empty(), "{:?}", report.lines());
    assert_eq!(values(&run, "found"), vec![1.0; 4]);
    assert_eq!((values(&run, "w")[0], values(&run, "h")[0]), (640.0, 480.0));
    assert_eq!(values(&run, "missing"), vec![0.0; 4]);
    assert_eq!(values(&run, "named"), vec![1.0; 4]);
    let (p, sp, wp, back) = (
        values(&run, "P"),
        values(&run, "sp"),
        values(&run, "wp"),
        values(&run, "back"),
    );
    for k in 0..12 {
        // Shader space is twice as large as current, so points there are halved.
        assert!((sp[k] - p[k] / 2.0).abs() < 1e-6);
        // World is current moved 5 along z: current points are 5 less there.
        let shift = if k >= 8 { 5.0 } else { 0.0 };
        assert!((wp[k] - (p[k] - shift)).abs() < 1e-6);
        assert!((back[k] - p[k]).abs() < 1e-6);
    }
}

#[test]
fn printf_prints_once_per_point_in_grid_order() {
    let sh = shader("surface mySurface() { printf(\"mySurface\\n\"); }");
    let g = Synthetic::new(Surface::Square, 5, 4);
    let mut stage = Stage::default();
    on_grid(&sh, &g, &mut stage);
    assert_eq!(stage.printed, vec!["mySurface\n"; 20]);
    let sh = shader("surface p() { if (u > 0.5) printf(\"%.2f %d\\n\", u, v * 3); }");
    let mut stage = Stage::default();
    on_grid(&sh, &Synthetic::new(Surface::Square, 3, 2), &mut stage);
    assert_eq!(stage.printed, vec!["1.00 0\n", "1.00 3\n"]);
}

#[test]
fn runtime_problems_are_counted_and_named_by_line() {
    let sh = shader(
        "surface bad(output varying float q = 0, r = 0) {
            q = 1 / (u - u);
            r = sqrt(-1 - v);
            Ci = color(log(u - 2));
        }",
    );
    let g = Synthetic::new(Surface::Square, 4, 4);
    let (run, report) = on_grid(&sh, &g, &mut Stage::default());
    assert_eq!(values(&run, "q"), vec![0.0; 16]);
    assert_eq!(values(&run, "r"), vec![0.0; 16]);
    let lines = report.lines();
    assert!(lines.iter().any(|l| l == "test.sl:2: warning: division by zero (the result is 0) in shader `bad` (16 points)"), "{lines:#?}");
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("test.sl:3: warning: sqrt of a negative number")),
        "{lines:#?}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("test.sl:4: warning: log of a number not above 0")),
        "{lines:#?}"
    );
}

#[test]
fn the_debug_mode_flags_reads_before_writes() {
    let sh = shader(
        "surface u(output varying float q = 0) {
            float x;
            if (s > 2) x = 1;
            q = x + 1;
        }",
    );
    let g = Synthetic::new(Surface::Square, 2, 2);
    let mut run = Run::new(&sh, 4);
    g.apply(&mut run);
    run.set_debug(true);
    let mut report = Report::new();
    run.execute(&g.grid, &mut Stage::default(), &mut report, None);
    let lines = report.lines();
    assert!(
        lines
            .iter()
            .any(|l| l.contains("`x` is read before it is set")),
        "{lines:#?}"
    );
}

#[test]
fn renderer_functions_warn_once_and_give_zero() {
    let sh = shader(
        "surface tex(output varying float q = 1) {
            q = texture(\"map.tex\", s, t);
            q += texture(\"map.tex\", s, t);
        }",
    );
    let g = Synthetic::new(Surface::Square, 2, 2);
    let (run, report) = on_grid(&sh, &g, &mut Stage::default());
    assert_eq!(values(&run, "q"), vec![0.0; 4]);
    let lines = report.lines();
    assert_eq!(lines.len(), 1, "{lines:#?}");
    assert!(
        lines[0].starts_with("test.sl:2: warning: texture() needs the renderer"),
        "{lines:#?}"
    );
}

#[test]
fn plastic_under_a_pointlight_follows_the_formulas() {
    let mut light = chiaro_vm::Instance::new(std::sync::Arc::new(common::standard("pointlight")));
    light.spaces.push(("shader".into(), Matrix4::IDENTITY));
    let mut stage = Stage {
        lights: vec![light],
        ..Stage::default()
    };
    let sh = common::standard("plastic");
    let g = Synthetic::new(Surface::Square, 4, 4);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    assert!(
        report.is_empty() && stage.light_report.is_empty(),
        "{:?}",
        report.lines()
    );
    let ci = values(&run, "Ci");
    let p = &g.globals.iter().find(|(k, _)| *k == "P").unwrap().1;
    let n = g.grid.len();
    for i in 0..n {
        // The light sits at the eye: Cl = 1/|P|², the cosine to the light is 1/|P|, and the
        // half vector is the direction to the eye, so N·H = 1/|P| too (RI spec §15.6 with
        // Ka = 1 and no ambient light, Kd = Ks = 0.5, roughness 0.1: exponent 8/0.1).
        let d = (p[i] * p[i] + p[n + i] * p[n + i] + p[2 * n + i] * p[2 * n + i]).sqrt();
        let want = 0.5 / d.powi(3) + 0.5 / (d * d) * (1.0 / d).powf(80.0);
        for k in 0..3 {
            assert!(
                (ci[k * n + i] - want).abs() < 1e-5,
                "point {i}: {} vs {want}",
                ci[k * n + i]
            );
        }
    }
}

fn light_instance(src: &str, params: &[(&str, Answer)]) -> chiaro_vm::Instance {
    let mut l = chiaro_vm::Instance::new(std::sync::Arc::new(shader(src)));
    l.params = params
        .iter()
        .map(|(k, v)| ((*k).to_owned(), v.clone()))
        .collect();
    l.spaces.push(("shader".into(), Matrix4::IDENTITY));
    l
}

#[test]
fn illuminate_cones_solar_lights_and_the_non_flags() {
    // A spot at the eye pointing along +z with a cone of 20°: on the square at z = 1 it
    // lights the points within tan(20°) of the axis. A solar light adds its colour from
    // straight ahead. `__nondiffuse` keeps a light out of diffuse(), `__nonspecular` out of
    // specular().
    let spot = light_instance(
        "light spot(float __nonspecular = 1) {
             illuminate(point(0, 0, 0), vector(0, 0, 1), radians(20)) Cl = 1;
         }",
        &[],
    );
    let sun = light_instance(
        "light sun(float __nondiffuse = 0) { solar(vector(0, 0, 1), 0) Cl = color(0, 2, 0); }",
        &[("__nondiffuse", Answer::Floats(vec![1.0]))],
    );
    let mut stage = Stage {
        lights: vec![spot, sun],
        ..Stage::default()
    };
    let sh = shader(
        "surface s(output varying color d = 0, sp = 0, count = 0) {
            normal Nf = normalize(N);
            d = diffuse(Nf);
            sp = specular(Nf, -normalize(I), 0.5);
            illuminance(P) count += 1;
        }",
    );
    let g = Synthetic::new(Surface::Square, 5, 5);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    assert!(report.is_empty(), "{:?}", report.lines());
    let (d, sp, count) = (values(&run, "d"), values(&run, "sp"), values(&run, "count"));
    let p = &g.globals.iter().find(|(k, _)| *k == "P").unwrap().1;
    let n = g.grid.len();
    for i in 0..n {
        let r = (p[i] * p[i] + p[n + i] * p[n + i]).sqrt();
        let inside = r <= 20f32.to_radians().tan() + 1e-6;
        let cos = 1.0 / (r * r + 1.0).sqrt();
        // Diffuse: the spot alone (the sun is non-diffuse), with the cosine to it.
        let want_d = if inside { cos } else { 0.0 };
        assert!(
            (d[i] - want_d).abs() < 1e-5 && d[n + i] == d[i],
            "diffuse at {i}: {}",
            d[i]
        );
        // Specular: the sun alone (green), from straight ahead: N·H = cos of half the angle
        // between the view and the axis.
        let v = [-p[i], -p[n + i], -p[2 * n + i]];
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let h = [v[0] / len, v[1] / len, v[2] / len - 1.0];
        let hl = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        let want_s = 2.0 * (-h[2] / hl).max(0.0).powf(16.0);
        assert!(
            sp[i] == 0.0 && (sp[n + i] - want_s).abs() < 1e-4,
            "specular at {i}: {} vs {want_s}",
            sp[n + i]
        );
        // The spot's body runs only inside its cone, so its points alone count it.
        assert_eq!(
            count[i],
            if inside { 2.0 } else { 1.0 },
            "lights counted at {i}"
        );
    }
}

#[test]
fn peers_shadername_depth_and_version() {
    let sh = shader(
        "surface m(output varying float kd = 0, got = 0, dep = 0, major = -1, own = 0) {
            got = displacement(\"Km\", kd);
            string name = shadername();
            own = name == \"m\" ? 1 : 0;
            dep = depth(P);
            float v[4];
            if (rendererinfo(\"version\", v) != 0) major = v[0];
        }",
    );
    let mut stage = Stage {
        messages: vec![(
            chiaro_vm::Peer::Displacement,
            "Km".into(),
            Answer::Floats(vec![0.25]),
        )],
        options: vec![("Clipping".into(), Answer::Floats(vec![0.5, 2.5]))],
        spaces: vec![("camera".into(), Matrix4::IDENTITY)],
        ..Stage::default()
    };
    let g = Synthetic::new(Surface::Square, 2, 2);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    assert!(report.is_empty(), "{:?}", report.lines());
    assert_eq!(values(&run, "got"), vec![1.0; 4]);
    assert_eq!(values(&run, "kd"), vec![0.25; 4]);
    assert_eq!(values(&run, "own"), vec![1.0; 4]);
    // z = 1 between the planes at 0.5 and 2.5.
    assert_eq!(values(&run, "dep"), vec![0.25; 4]);
    assert_eq!(values(&run, "major"), vec![0.0; 4]);
}

#[test]
fn a_loop_that_never_ends_is_stopped_and_reported() {
    let sh = shader(
        "surface forever(output varying float k = 0) {
            while (1) k += 1;
        }",
    );
    let g = Synthetic::new(Surface::Square, 2, 2);
    let mut run = Run::new(&sh, 4);
    g.apply(&mut run);
    run.set_loop_limit(500);
    let mut report = Report::new();
    run.execute(&g.grid, &mut Stage::default(), &mut report, None);
    assert_eq!(values(&run, "k"), vec![500.0; 4]);
    let lines = report.lines();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("test.sl:2: warning: a loop was stopped after 500 turns")),
        "{lines:#?}"
    );
}

#[test]
fn clearlighting_runs_the_lights_again_and_resizable_arrays_are_reported() {
    let mut light = chiaro_vm::Instance::new(std::sync::Arc::new(common::standard("pointlight")));
    light.spaces.push(("shader".into(), Matrix4::IDENTITY));
    let mut stage = Stage {
        lights: vec![light],
        ..Stage::default()
    };
    let sh = shader(
        "surface c(output varying color a = 0, b = 0, c = 0) {
            normal Nf = normalize(N);
            a = diffuse(Nf);
            P += point(0, 0, 1);
            b = diffuse(Nf);
            clearlighting();
            c = diffuse(Nf);
            float k[2] = {1, 2};
            push(k, 3);
        }",
    );
    let g = Synthetic::new(Surface::Square, 3, 3);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    let (a, b, c) = (values(&run, "a"), values(&run, "b"), values(&run, "c"));
    assert_eq!(a, b, "the lights are cached");
    assert!(a.iter().zip(&c).all(|(x, y)| y < x), "{a:?} {c:?}");
    let lines = report.lines();
    assert!(
        lines
            .iter()
            .any(|l| l.contains("push() needs a resizable array")),
        "{lines:#?}"
    );
}

#[test]
fn ambient_and_phong_follow_the_spec() {
    // An ambient light of 0.25 and a distant light shining along +z onto the square that
    // faces the eye: phong(N, V, 8) = Cl · max(0, R·L)^8 with R the view mirrored in N.
    let ambient = light_instance("light amb(float intensity = 0.25) { Cl = intensity; }", &[]);
    let sun = light_instance("light sun() { solar(vector(0, 0, 1), 0) Cl = 1; }", &[]);
    let mut stage = Stage {
        lights: vec![ambient, sun],
        ..Stage::default()
    };
    let sh = shader(
        "surface s(output varying color a = 0, ph = 0) {
            a = ambient();
            ph = phong(normalize(N), -normalize(I), 8);
        }",
    );
    let g = Synthetic::new(Surface::Square, 4, 4);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    assert!(report.is_empty(), "{:?}", report.lines());
    let (a, ph) = (values(&run, "a"), values(&run, "ph"));
    let p = &g.globals.iter().find(|(k, _)| *k == "P").unwrap().1;
    let n = g.grid.len();
    assert!(a.iter().all(|x| *x == 0.25));
    for i in 0..n {
        let d = (p[i] * p[i] + p[n + i] * p[n + i] + 1.0).sqrt();
        let v = [-p[i] / d, -p[n + i] / d, -1.0 / d];
        // N = (0, 0, -1); R = 2 (N·V) N - V; the direction to the light is (0, 0, -1).
        let nv = -v[2];
        let r = [-v[0], -v[1], -(2.0 * nv) - v[2]];
        let want = (-r[2]).max(0.0).powf(8.0);
        assert!(
            (ph[i] - want).abs() < 1e-4,
            "point {i}: {} vs {want}",
            ph[i]
        );
    }
}

#[test]
fn derivatives_of_colours_and_every_peer_message() {
    let sh = shader(
        "surface d(output varying color dc = 0, dr = 0; output varying float peers = 0;
                   output varying float un = 0) {
            color c = color(s * s, 2 * t, 1);
            dc = Du(c) + Dv(c);
            dr = Deriv(c, s);
            float x = 0;
            peers += surface(\"x\", x) * x + atmosphere(\"x\", x) * x * 10;
            peers += incident(\"x\", x) * x * 100 + opposite(\"x\", x) * x * 1000;
            un = urandom();
        }",
    );
    use chiaro_vm::Peer;
    let mut stage = Stage {
        messages: vec![
            (Peer::Surface, "x".into(), Answer::Floats(vec![1.0])),
            (Peer::Atmosphere, "x".into(), Answer::Floats(vec![2.0])),
            (Peer::Incident, "x".into(), Answer::Floats(vec![3.0])),
            (Peer::Opposite, "x".into(), Answer::Floats(vec![4.0])),
        ],
        ..Stage::default()
    };
    let g = Synthetic::new(Surface::Square, 5, 3);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    assert!(report.is_empty(), "{:?}", report.lines());
    let (dc, dr) = (values(&run, "dc"), values(&run, "dr"));
    let n = g.grid.len();
    for i in 0..n {
        let (iu, u) = (i % 5, (i % 5) as f32 * 0.25);
        let ds = if iu < 4 {
            2.0 * u + 0.25
        } else {
            2.0 * u - 0.25
        };
        // Du(s²) + Dv(s²) = ds; Du(2t) + Dv(2t) = 2; the blue channel is constant.
        assert!(
            (dc[i] - ds).abs() < 1e-5 && (dc[n + i] - 2.0).abs() < 1e-5 && dc[2 * n + i] == 0.0
        );
        assert!((dr[i] - ds).abs() < 1e-5 && dr[n + i] == 0.0);
    }
    assert_eq!(values(&run, "peers"), vec![1.0 + 20.0 + 300.0 + 4000.0; n]);
    assert!(values(&run, "un").iter().all(|x| (0.0..1.0).contains(x)));
}

#[test]
fn a_light_sees_the_surfaces_i_and_ps() {
    // `I` in a light runs from the eye (the origin of current space) to `Ps`, as Aqsis and
    // Pixie give it: on the square at z = 1 an ambient light whose colour is the length of
    // `I - Ps` lights nothing, and one whose colour is `I.z` gives 1 everywhere.
    let light = light_instance(
        "light eye() { Cl = color(length(I - vector Ps), zcomp(I), 0); }",
        &[],
    );
    let mut stage = Stage {
        lights: vec![light],
        ..Stage::default()
    };
    let sh = shader("surface s(output varying color a = 0) { a = ambient(); }");
    let g = Synthetic::new(Surface::Square, 3, 3);
    let (run, report) = on_grid(&sh, &g, &mut stage);
    assert!(report.is_empty(), "{:?}", report.lines());
    let a = values(&run, "a");
    let n = g.grid.len();
    for i in 0..n {
        assert!(a[i].abs() < 1e-6 && (a[n + i] - 1.0).abs() < 1e-6, "at {i}");
    }
}

/// A register file is reused from grid to grid; one written before it is read is only
/// zeroed when its first write leaves points off or is skipped, so neither may show what
/// the last grid left in it.
#[test]
fn what_a_grid_leaves_in_a_block_written_register_never_shows_on_the_next() {
    let sh = shader(
        "surface t(float cut = -1, value = 2, skip = 0) {
            color c;
            if (skip == 0) { if (s > cut) c = value; }
            Ci = c;
        }",
    );
    let grid = Synthetic::new(Surface::Sphere, 4, 4);
    let shade = |params: &[(&str, &[f32])]| {
        values(&given(&sh, &grid, &mut Stage::default(), params).0, "Ci")
    };
    let s = global(&grid, "s");
    assert!(shade(&[]).iter().all(|c| *c == 2.0));
    let part = shade(&[("cut", &[0.5]), ("value", &[1.0])]);
    let n = s.len();
    for (k, c) in part.iter().enumerate() {
        let want = if s[k % n] > 0.5 { 1.0 } else { 0.0 };
        assert_eq!(*c, want, "point {}", k % n);
    }
    assert!(shade(&[]).iter().all(|c| *c == 2.0));
    assert!(shade(&[("skip", &[1.0])]).iter().all(|c| *c == 0.0));

    // Points that left a loop early are off for what follows in it, or all of it is skipped.
    let sh = shader(
        "surface t(float cut = 2) {
            color c;
            float i;
            for (i = 0; i < 1; i += 1) {
                if (s > cut) break;
                c = 2;
            }
            Ci = c;
        }",
    );
    let shade = |cut: f32| {
        values(
            &given(&sh, &grid, &mut Stage::default(), &[("cut", &[cut])]).0,
            "Ci",
        )
    };
    assert!(shade(2.0).iter().all(|c| *c == 2.0));
    for (k, c) in shade(0.5).iter().enumerate() {
        assert_eq!(
            *c,
            if s[k % n] > 0.5 { 0.0 } else { 2.0 },
            "point {}",
            k % n
        );
    }
    assert!(shade(2.0).iter().all(|c| *c == 2.0));
    assert!(shade(-1.0).iter().all(|c| *c == 0.0));
}

/// Uniform floats and triples are worked out without the grid's buffers; the values and
/// the report of a zero divisor are those of the general path.
#[test]
fn uniform_triples_compute_as_varying_ones_do() {
    let sh = shader(
        "surface t(uniform color c = color(1, 2, 3); uniform float k = 2, z = 0;
                   output uniform color a = 0, d = 0; output uniform point p = 0;
                   output varying color v = 0) {
            a = c * k - color(0.5);
            p = point(k) / point(4, 8, 16);
            d = c / z;
            v = c * (s + k);
            Ci = v;
        }",
    );
    let g = Synthetic::new(Surface::Square, 2, 2);
    let (run, report) = on_grid(&sh, &g, &mut Stage::default());
    assert_eq!(values(&run, "a"), vec![1.5, 3.5, 5.5]);
    assert_eq!(values(&run, "p"), vec![0.5, 0.25, 0.125]);
    assert_eq!(values(&run, "d"), vec![0.0; 3]);
    let s = global(&g, "s");
    let (v, n) = (values(&run, "v"), s.len());
    for (k, c) in [1.0f32, 2.0, 3.0].iter().enumerate() {
        for (i, s) in s.iter().enumerate() {
            assert_eq!(v[k * n + i], c * (s + 2.0));
        }
    }
    let lines = report.lines();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("test.sl:6: warning: division by zero")),
        "{lines:#?}"
    );
}

/// A default the scene's value replaces is not worked out: a light's `from` default is a
/// transform per grid. One another default reads still is.
#[test]
fn a_default_the_scene_replaces_is_not_computed() {
    let sh = shader(
        "surface t(point p = point \"nowhere\" (0, 0, 0); float a = 1; float b = a * 2) {
            Ci = color(xcomp(p), a, b);
        }",
    );
    let g = Synthetic::new(Surface::Square, 1, 1);
    let shade = |params: &[(&str, &[f32])]| {
        let (run, report) = given(&sh, &g, &mut Stage::default(), params);
        (values(&run, "Ci"), report.lines())
    };
    let (ci, lines) = shade(&[]);
    assert_eq!((ci[0], ci[1], ci[2]), (0.0, 1.0, 2.0));
    assert!(
        lines
            .iter()
            .any(|l| l.contains("unknown coordinate system \"nowhere\"")),
        "{lines:#?}"
    );
    let (ci, lines) = shade(&[("p", &[5.0, 0.0, 0.0]), ("a", &[3.0])]);
    assert_eq!((ci[0], ci[1], ci[2]), (5.0, 3.0, 2.0));
    assert!(lines.is_empty(), "{lines:#?}");
}
