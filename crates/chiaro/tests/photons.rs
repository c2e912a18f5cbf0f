//! Photon maps (`testsuite/photons/`), rendered by the `chiaro` binary as a user would: the
//! power photons carry after a mirror, the irradiance a map gives back against the closed
//! form, and the tutorial's mirror box in AIR's one pass and PRMan's two. Photons are
//! drawn from stratified sets, so the sums are within a fraction of a percent; each test
//! states what it allows.

mod common;
mod rendered;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{read_float_tiff, Picture};

/// Renders `testsuite/photons/<name>/scene.rib` with its shaders into a fresh folder of
/// that name; the folder. The scene must report nothing.
fn render(name: &str, folder: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testsuite/photons")
        .join(name);
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("photons")
        .join(folder);
    let stderr = rendered::render(&dir.join("scene.rib"), &dir.join("shaders"), &out);
    assert!(
        !stderr.contains("warning") && !stderr.contains("error"),
        "{name} reported: {stderr}"
    );
    out
}

/// The count and summed power (its red) `chiaro ptviewer` says a map holds.
fn viewed(map: &Path) -> (usize, f32) {
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .arg("ptviewer")
        .arg(map)
        .output()
        .expect("chiaro runs");
    let said = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}: {said}", map.display());
    let count = said
        .split(": ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in {said}"));
    let power = said
        .split("power [")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no power in {said}"));
    (count, power)
}

/// The power of a light of radiant intensity 10 within a cone of half-angle 0.3.
fn cone_power() -> f32 {
    10.0 * std::f32::consts::TAU * (1.0 - 0.3f32.cos())
}

#[test]
fn photons_after_a_mirror_carry_the_lights_power_times_its_reflectance() {
    let out = render("power", "power");
    for (map, reflectance) in [("chrome.cpm", 0.5), ("air.cpm", 0.3), ("shader.cpm", 0.5)] {
        let (count, power) = viewed(&out.join(map));
        let want = cone_power() * reflectance;
        assert!(count > 20_000, "{map}: {count} photons");
        assert!(
            (power / want - 1.0).abs() < 0.01,
            "{map}: {power} of the {want} the mirror throws"
        );
    }
    // Every photon of a point light reaching the plane: the light's power over the solid
    // angle the 6 by 6 square spans from height 1, 4 asin(9 / 10).
    let (_, power) = viewed(&out.join("floor.gpm"));
    let want = 4.0 * 0.9f32.asin();
    assert!((power / want - 1.0).abs() < 0.002, "{power} of {want}");
}

#[test]
fn a_global_map_gives_back_the_irradiance_of_a_point_light() {
    let out = render("power", "gathered");
    let picture = read_float_tiff(&out.join("gathered.tif"));
    assert_eq!((picture.w, picture.h), (32, 32));
    let errors: Vec<f32> = (0..picture.px.len())
        .map(|i| {
            let x = (i % 32) as f32 / 8.0 + 1.0 / 16.0 - 2.0;
            let y = 2.0 - (i / 32) as f32 / 8.0 - 1.0 / 16.0;
            let e = 1.0 / (1.0 + x * x + y * y).powf(1.5);
            picture.px[i][0] / e - 1.0
        })
        .collect();
    let n = errors.len() as f32;
    let bias = errors.iter().sum::<f32>() / n;
    let spread = errors.iter().map(|e| e.abs()).sum::<f32>() / n;
    let worst = errors.iter().fold(0.0f32, |a, e| a.max(e.abs()));
    // 200 photons gathered: about 7 % noise a pixel.
    assert!(
        bias.abs() < 0.03 && spread < 0.08 && worst < 0.3,
        "relative error: mean {bias}, mean size {spread}, worst {worst}"
    );
}

/// The red of pixel `(x, y)` of `a` less that of `b`.
fn more(a: &Picture, b: &Picture, x: usize, y: usize) -> f32 {
    a.px[y * a.w + x][0] - b.px[y * b.w + x][0]
}

/// The mean of `f` over the pixels of the box `xs` by `ys`.
fn mean(
    xs: std::ops::Range<usize>,
    ys: std::ops::Range<usize>,
    f: impl Fn(usize, usize) -> f32,
) -> f32 {
    let n = xs.len() * ys.len();
    ys.flat_map(|y| xs.clone().map(move |x| (x, y)))
        .map(|(x, y)| f(x, y))
        .sum::<f32>()
        / n as f32
}

#[test]
fn the_mirror_box_throws_its_caustic_in_both_syntaxes_alike() {
    let out = render("mirrorbox", "mirrorbox");
    let air = read_float_tiff(&out.join("air.tif"));
    let prman = read_float_tiff(&out.join("prman.tif"));
    let direct = read_float_tiff(&out.join("direct.tif"));
    // The two sides turned to the spotlight throw it back onto the floor in front of the
    // box: a patch to its left and one to its right (looked at), nothing below them.
    let left = mean(30..80, 90..102, |x, y| more(&air, &direct, x, y));
    let right = mean(150..185, 64..72, |x, y| more(&air, &direct, x, y));
    assert!(left > 0.1 && right > 0.07, "caustics {left} and {right}");
    let below = mean(0..200, 125..150, |x, y| more(&air, &direct, x, y).abs());
    assert!(below < 1e-3, "{below} of caustic below the patches");
    let apart: Vec<f32> = air
        .px
        .iter()
        .zip(&prman.px)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .collect();
    let mean_apart = apart.iter().sum::<f32>() / apart.len() as f32;
    let worst = apart.iter().fold(0.0f32, |a, x| a.max(*x));
    assert!(
        mean_apart < 0.002 && worst < 0.03,
        "one pass and two apart by {mean_apart} on average, {worst} at worst"
    );
    let (count, _) = viewed(&out.join("box.cpm"));
    assert!(count > 10_000, "{count} caustic photons");
}

/// Renders `examples/caustics/cylinder.rib`, as written or without its caustic light,
/// into `folder`; the picture.
fn cylinder(folder: &str, caustics: bool) -> Picture {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/caustics");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(folder);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let mut scene = std::fs::read_to_string(example.join("cylinder.rib")).unwrap();
    if !caustics {
        scene = scene.replace("LightSource \"caustic\" 1\n", "");
    }
    let rib = out.join("cylinder.rib");
    std::fs::write(&rib, scene).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .arg("render")
        .arg("--shaders")
        .arg(format!("{}:&", example.display()))
        .arg("-o")
        .arg(&out)
        .arg(&rib)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && stderr.is_empty(), "{stderr}");
    read_float_tiff(&out.join("cylinder.tif"))
}

#[test]
fn the_rippled_ring_of_the_example_throws_its_caustic_on_the_floor() {
    let (lit, direct) = (
        cylinder("example_cylinder", true),
        cylinder("example_cylinder_direct", false),
    );
    // Inside the ring, mostly in its wall's shadow, the far wall's light focused back
    // (looked at: lines where the ripples fold it); in the ring's shadow outside, none.
    let inside = mean(180..300, 140..210, |x, y| more(&lit, &direct, x, y));
    let outside = mean(380..460, 280..340, |x, y| more(&lit, &direct, x, y));
    assert!(inside > 0.1, "{inside} of caustic inside the ring");
    assert!(outside.abs() < 0.005, "{outside} of caustic in its shadow");
}
