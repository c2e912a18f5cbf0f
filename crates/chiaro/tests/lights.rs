//! Scenes of area lights and ray-traced shadows (`testsuite/lights/`), rendered by the
//! `chiaro` binary as a user would and checked against the closed forms and integrals
//! their scenes' comments give: area lights are sampled, so each test states the noise it
//! allows, and how far the sampled picture may stray from the integral on average and
//! pixel by pixel.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{read_float_tiff, Picture};

/// Renders a scene of `testsuite/lights/` with its shaders (where it has its own) into a fresh folder with the
/// given arguments; returns the picture named and what the renderer reported.
fn render_with(name: &str, picture: &str, folder: &str, args: &[&str]) -> (Picture, String) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testsuite/lights")
        .join(name);
    let out: PathBuf = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("lights")
        .join(folder);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_chiaro"));
    command.arg("render");
    if dir.join("shaders").is_dir() {
        command
            .arg("--shaders")
            .arg(format!("{}:&", dir.join("shaders").display()));
    }
    let o = command
        .args(args)
        .arg("-o")
        .arg(&out)
        .arg(dir.join("scene.rib"))
        .output()
        .expect("chiaro runs");
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{name}: {stderr}");
    (read_float_tiff(&out.join(picture)), stderr)
}

/// Renders a scene that must report nothing.
fn render(name: &str, picture: &str) -> Picture {
    let (p, stderr) = render_with(name, picture, name, &[]);
    assert!(stderr.is_empty(), "{name} reported: {stderr}");
    p
}

/// The irradiance over pi a unit Lambertian disk light of radius `r` at height `h`
/// facing down gives a point of the floor `x` from its axis, averaged over its area.
fn under_disk(r: f32, h: f32, x: f32) -> f32 {
    let (r2, h2, x2) = (r * r, h * h, x * x);
    let root = ((h2 + x2 + r2).powi(2) - 4.0 * r2 * x2).sqrt();
    (1.0 - (h2 + x2 - r2) / root) / (2.0 * r2)
}

/// Where pixel (i, j)'s centre is on the floor of a picture `w × h` seeing `width ×
/// height` units centred on the origin from straight above.
fn floor(i: usize, j: usize, (w, h): (usize, usize), (width, height): (f32, f32)) -> [f32; 2] {
    [
        (i as f32 + 0.5) / w as f32 * width - width / 2.0,
        height / 2.0 - (j as f32 + 0.5) / h as f32 * height,
    ]
}

#[test]
fn a_disk_light_gives_the_floor_the_irradiance_of_the_closed_form() {
    let p = render("area", "area.tif");
    assert_eq!((p.w, p.h), (64, 64));
    let errors: Vec<f32> =
        p.px.iter()
            .enumerate()
            .map(|(k, px)| {
                let [x, y] = floor(k % p.w, k / p.w, (p.w, p.h), (4.0, 4.0));
                let want = under_disk(1.0, 1.0, (x * x + y * y).sqrt());
                (px[0] - want) / want
            })
            .collect();
    let n = errors.len() as f32;
    let mean = errors.iter().sum::<f32>() / n;
    let sd = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f32>() / n).sqrt();
    // Sixteen stratified samples a point lit leave 2.5% of noise a pixel (measured); the
    // noise averages away over 4096 pixels, a bias (a shape sampled unevenly, facets short
    // of the disk's area) would not.
    assert!(mean.abs() < 0.005, "the mean relative error is {mean}");
    assert!(sd < 0.05, "the relative errors spread {sd}");
    assert!(
        sd > 0.0,
        "an area light sampled without noise is not sampled"
    );
    let worst = errors.iter().fold(0.0f32, |w, e| w.max(e.abs()));
    assert!(worst < 0.25, "a pixel is {worst} off");
}

/// The irradiance over pi of the disk light of `testsuite/lights/penumbra` (radius 1,
/// height 2) at floor point (x, y), seen past the half-plane x < 0 at height 1: the disk's
/// points (X, Y) with X > -x, integrated numerically in polar steps.
fn past_the_edge(x: f32, y: f32) -> f32 {
    let (rings, spokes) = (120, 240);
    let mut sum = 0.0f64;
    for i in 0..rings {
        let r = (i as f32 + 0.5) / rings as f32;
        for j in 0..spokes {
            let a = (j as f32 + 0.5) / spokes as f32 * std::f32::consts::TAU;
            let (px, py) = (r * a.cos(), r * a.sin());
            if px > -x {
                let d2 = (px - x).powi(2) + (py - y).powi(2) + 4.0;
                sum += f64::from(4.0 / (d2 * d2) * r);
            }
        }
    }
    let da = (1.0 / rings as f64) * (std::f64::consts::TAU / spokes as f64);
    (sum * da / std::f64::consts::PI) as f32
}

#[test]
fn a_disk_lights_shadow_has_the_penumbra_its_size_gives() {
    let p = render("penumbra", "penumbra.tif");
    assert_eq!((p.w, p.h), (96, 32));
    let (mut umbra, mut lit, mut penumbra) = (0, 0, Vec::new());
    for (k, px) in p.px.iter().enumerate() {
        let [x, y] = floor(k % p.w, k / p.w, (p.w, p.h), (6.0, 2.0));
        // A pixel's samples take colours from micropolygons a pixel across: a margin of
        // two pixels (1/8 of a unit) keeps each class clear of its edges.
        if x < -1.125 {
            assert!(px[0] == 0.0, "({x}, {y}) in the umbra is lit: {}", px[0]);
            umbra += 1;
        } else if x > 1.125 {
            let want = under_disk(1.0, 2.0, (x * x + y * y).sqrt());
            let off = (px[0] - want).abs() / want;
            assert!(
                off < 0.05,
                "({x}, {y}) beyond the penumbra: {} for {want}",
                px[0]
            );
            lit += 1;
        } else if (-0.875..0.875).contains(&x) && y.abs() < 0.25 {
            penumbra.push((px[0], past_the_edge(x, y)));
        }
    }
    assert!(umbra > 900 && lit > 900, "{umbra} in the umbra, {lit} lit");
    // Across the penumbra the light seen grows as the integral does; where it is dim the
    // noise is relative to the light of the whole disk (0.18 at the edge).
    let whole = under_disk(1.0, 2.0, 0.0);
    let n = penumbra.len() as f32;
    let mean = penumbra.iter().map(|(got, want)| got - want).sum::<f32>() / n;
    assert!(
        mean.abs() < 0.01 * whole,
        "the penumbra is {mean} off on average"
    );
    for (got, want) in &penumbra {
        assert!(
            (got - want).abs() < 0.1 * whole,
            "{got} in the penumbra where the integral gives {want}"
        );
    }
    assert!(
        penumbra.len() > 200,
        "{} pixels in the penumbra",
        penumbra.len()
    );
}

#[test]
fn area_lights_give_the_same_bits_with_one_thread_and_two() {
    let [one, two] = ["1", "2"].map(|t| {
        let folder = format!("penumbra-threads{t}");
        render_with("penumbra", "penumbra.tif", &folder, &["-t", t])
            .0
            .px
    });
    assert!(one == two, "the pictures differ");
}

/// Where pixel (x, y)'s centre sees the wall of `testsuite/lights/raytraced` (64 × 48,
/// fov 40 across the shorter side, the wall at z = 10).
fn on_wall(x: f32, y: f32) -> [f32; 2] {
    let tan = (20.0f32).to_radians().tan();
    let sx = ((x + 0.5) / 64.0 * 2.0 - 1.0) * 64.0 / 48.0;
    let sy = 1.0 - (y + 0.5) / 48.0 * 2.0;
    [10.0 * sx * tan, 10.0 * sy * tan]
}

#[test]
fn the_standard_shadow_lights_trace_their_shadows_by_name_and_by_attribute() {
    let p = render("raytraced", "raytraced.tif");
    assert_eq!((p.w, p.h), (64, 48));
    let mut seen = [0; 3];
    for (k, px) in p.px.iter().enumerate() {
        let (x, y) = ((k % p.w) as f32, (k / p.w) as f32);
        // Whether the points 1.5 pixels around this one are all inside the square of
        // half-side `half` (or all outside): a pixel's samples blend micropolygons a pixel
        // across.
        let within = |half: f32| {
            let corners = [(-1.5, -1.5), (1.5, -1.5), (-1.5, 1.5), (1.5, 1.5)].map(|(a, b)| {
                let w = on_wall(x + a, y + b);
                w[0].abs() < half && w[1].abs() < half
            });
            match corners.iter().filter(|c| **c).count() {
                4 => Some(true),
                0 => Some(false),
                _ => None,
            }
        };
        let [wx, wy] = on_wall(x, y);
        let r = (wx * wx + wy * wy + 4.5 * 4.5).sqrt();
        let spot = 40.0 * (4.5 / r).powi(3) / (r * r);
        let (want, class) = match (within(0.5), within(1.5)) {
            (Some(true), _) => (0.0, 0),
            (Some(false), Some(true)) => (0.25, 1),
            (_, Some(false)) => (spot + 0.25, 2),
            _ => continue,
        };
        // Lit, the light falls as the fifth power of the distance: a pixel's colour,
        // blended across its micropolygons, is within 2% of its centre's. In both shadows
        // no light at all arrives.
        assert!(
            (px[0] - want).abs() <= 0.02 * want && (want > 0.0 || px[0] == 0.0),
            "({x}, {y}) gets {} where {want} was expected",
            px[0]
        );
        seen[class] += 1;
    }
    assert!(
        seen[0] > 4 && seen[1] > 20 && seen[2] > 1000,
        "pixels in both shadows, the spot's only, neither: {seen:?}"
    );
}

/// Shadow rays pass through what a trim cuts away. The wall is shaded at its grid's points
/// (a pixel apart) and blended between, so a shadow's edge is soft over about a pixel:
/// away from the edges the values are exact, and the light through the hole is its
/// area within 5 %.
#[test]
fn a_trimmed_patch_casts_a_shadow_with_its_hole_in_it() {
    holed_shadow("trimmed_shadow", |r, square| {
        if r < 6.0 || square > 18.0 {
            Some(1.0)
        } else if r > 10.0 && square < 14.0 {
            Some(0.0)
        } else {
            None
        }
    });
}

/// `solid_shadow`: a sphere bored through along the light casts a ring of a shadow, its
/// hole's disc lit within 5 %.
#[test]
fn a_bored_solid_casts_a_shadow_with_its_hole_in_it() {
    holed_shadow("solid_shadow", |r, _| {
        if !(6.0..=26.0).contains(&r) {
            Some(1.0)
        } else if (10.0..22.0).contains(&r) {
            Some(0.0)
        } else {
            None
        }
    });
}

/// Renders a scene of a shadow with a hole of radius 8 pixels in its middle: each pixel
/// where `want` (of its distance from the middle, and from it along either axis) gives
/// its light, and the light let through within 16 pixels of the middle the hole's area.
fn holed_shadow(name: &str, want: impl Fn(f32, f32) -> Option<f32>) {
    let p = render(name, &format!("{name}.tif"));
    let red = |x: usize, y: usize| p.px[y * p.w + x][0];
    let from_centre = |x: usize, y: usize| {
        let (dx, dy) = (x as f32 + 0.5 - 32.0, y as f32 + 0.5 - 32.0);
        (dx.hypot(dy), dx.abs().max(dy.abs()))
    };
    let mut through = 0.0;
    for y in 0..64 {
        for x in 0..64 {
            let (r, square) = from_centre(x, y);
            if let Some(want) = want(r, square) {
                assert!((red(x, y) - want).abs() < 1e-3, "({x}, {y}): {}", red(x, y));
            }
            if square < 16.0 {
                through += red(x, y);
            }
        }
    }
    let hole = std::f32::consts::PI * 64.0;
    assert!(
        (through - hole).abs() < 0.05 * hole,
        "{through} through, not {hole}"
    );
}

/// Where the ray through pixel `(x, y)` of a 48-pixel square picture with a 30° field of
/// view meets the unit sphere 5 units ahead (`testsuite/lights/furnace`): the normal
/// there, if it meets it.
fn furnace_normal(x: f32, y: f32) -> Option<[f32; 3]> {
    let tan = (15.0f32).to_radians().tan();
    let d = [(x / 24.0 - 1.0) * tan, (1.0 - y / 24.0) * tan, 1.0];
    let (dd, dc) = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 5.0 * d[2]);
    let disc = dc * dc - dd * 24.0;
    (disc > 0.0).then(|| {
        let t = (dc - disc.sqrt()) / dd;
        [t * d[0], t * d[1], t * d[2] - 5.0]
    })
}

/// The furnace test: `envlight` in a white environment (a map made by
/// `MakeLatLongEnvironment`, or its white sky) lights a white matte sphere to 1 at every
/// pixel wholly on it; on a floor, each point sees the share of its sky above the
/// horizon, (1 + n_y) / 2.
#[test]
fn envlight_passes_the_furnace_test() {
    let mapped = render("furnace", "mapped.tif");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("lights/furnace");
    let sky = read_float_tiff(&out.join("sky.tif"));
    let floor = read_float_tiff(&out.join("floor.tif"));
    let inside = |i: usize| {
        let (x, y) = ((i % 48) as f32, (i / 48) as f32);
        let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];
        corners
            .iter()
            .all(|(a, b)| furnace_normal(x + a, y + b).is_some())
            .then(|| furnace_normal(x + 0.5, y + 0.5))
            .flatten()
    };
    let mut counted = 0;
    for i in 0..48 * 48 {
        let Some(n) = inside(i) else { continue };
        counted += 1;
        for (picture, name) in [(&mapped, "the map"), (&sky, "the white sky")] {
            let v = picture.px[i][0];
            assert!((v - 1.0).abs() < 0.03, "pixel {i} lit by {name}: {v}");
        }
        let want = (1.0 + n[1]) / 2.0;
        let v = floor.px[i][0];
        assert!(
            (v - want).abs() < 0.06,
            "pixel {i} on the floor (normal {n:?}): {v}, not {want}"
        );
    }
    assert!(counted > 900, "{counted} pixels on the sphere");
}

/// `examples/tower/tower.rib` renders without a word, lit by its probe alone: the faces
/// turned to the low sun are the warm, bright ones (the front block's right face, the
/// shaft's), the others take the blue sky, and the ground darkens where a block stands on
/// it (pixels looked at in the picture).
#[test]
fn the_tower_example_is_lit_by_its_probe_with_occlusion() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/tower");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("example_tower");
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(["render", "-o"])
        .arg(&out)
        .arg(example.join("tower.rib"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && stderr.is_empty(), "{stderr}");
    let p = read_float_tiff(&out.join("tower.tif"));
    let at = |x: usize, y: usize| p.px[y * p.w + x];
    for (lit, shade) in [((215, 450), (120, 450)), ((265, 200), (240, 200))] {
        let (l, s) = (at(lit.0, lit.1), at(shade.0, shade.1));
        assert!(l[0] > s[0] + 0.1, "sunlit {l:?} against shaded {s:?}");
        assert!(
            l[0] > l[2] + 0.05 && s[2] > s[0],
            "sun warm, sky cool: {l:?} {s:?}"
        );
    }
    let (base, open) = (at(150, 533), at(400, 600));
    assert!(
        base[1] < open[1] - 0.02,
        "the ground by a block {base:?}, open {open:?}"
    );
}
