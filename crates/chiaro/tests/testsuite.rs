//! The project's scene tests (`testsuite/`): each scene is rendered by the `chiaro` binary
//! as a user would (`chiaro render --shaders <scene>/shaders:& -o <out> scene.rib`) and its
//! pictures are checked against what the scene's shaders compute, pixel by pixel.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{read_float_tiff, Picture};

fn suite(scene: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testsuite")
        .join(scene)
}

/// Renders a scene into a fresh folder and returns the folder.
fn render(scene: &str) -> PathBuf {
    render_printing(scene).0
}

/// Renders a scene into a fresh folder; returns the folder and what the shaders printed.
fn render_printing(scene: &str) -> (PathBuf, String) {
    render_into(scene, scene)
}

/// Renders a scene into a fresh folder of the given name (tests running at once that
/// render the same scene each take their own).
fn render_into(scene: &str, folder: &str) -> (PathBuf, String) {
    let (out, stdout, stderr) = run(scene, folder);
    assert!(stderr.is_empty(), "{scene} reported: {stderr}");
    (out, stdout)
}

/// Runs `chiaro render` on a scene, with its shaders, into a fresh folder; returns the
/// folder and what it wrote on standard output and standard error.
fn run(scene: &str, folder: &str) -> (PathBuf, String, String) {
    run_with(scene, folder, &[], &[])
}

/// `run` with more arguments and environment variables.
fn run_with(
    scene: &str,
    folder: &str,
    args: &[&str],
    env: &[(&str, &str)],
) -> (PathBuf, String, String) {
    let dir = suite(scene);
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("testsuite")
        .join(folder);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let shaders = format!("{}:&", dir.join("shaders").display());
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(["render", "--shaders", &shaders])
        .args(args)
        .arg("-o")
        .arg(&out)
        .arg(dir.join("scene.rib"))
        .envs(env.iter().copied())
        .output()
        .expect("chiaro runs");
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{scene}: {stderr}");
    (out, String::from_utf8_lossy(&o.stdout).into_owned(), stderr)
}

/// An 8-bit RGBA TIFF's size and pixels.
fn read_tiff(path: &Path) -> (usize, usize, Vec<[f32; 4]>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut d = tiff::decoder::Decoder::new(file).expect("a TIFF");
    let (w, h) = d.dimensions().unwrap();
    let tiff::decoder::DecodingResult::U8(data) = d.read_image().unwrap() else {
        panic!("{} is not 8-bit", path.display());
    };
    let px = data
        .chunks(4)
        .map(|c| std::array::from_fn(|k| f32::from(c[k]) / 255.0))
        .collect();
    (w as usize, h as usize, px)
}

/// A 16-bit RGBA PNG's size and pixels.
fn read_png16(path: &Path) -> (usize, usize, Vec<[f32; 4]>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(file).read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.bit_depth, info.color_type),
        (png::BitDepth::Sixteen, png::ColorType::Rgba)
    );
    let px = buf[..info.buffer_size()]
        .chunks(8)
        .map(|c| {
            std::array::from_fn(|k| {
                f32::from(u16::from_be_bytes([c[2 * k], c[2 * k + 1]])) / 65535.0
            })
        })
        .collect();
    (info.width as usize, info.height as usize, px)
}

/// The tutorial's disk pattern at pixel (x, y) of a w × h image: how far inside the soft
/// disk of radius 0.4 (fuzz 0.1) about the centre the pixel's centre lies, in coordinates
/// scaled to [0, 1] along each axis.
fn in_disk(x: usize, y: usize, w: usize, h: usize) -> f32 {
    let (px, py) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
    let d = ((px - 0.5).powi(2) + (py - 0.5).powi(2)).sqrt();
    let t = ((d - 0.3) / 0.2).clamp(0.0, 1.0);
    1.0 - t * t * (3.0 - 2.0 * t)
}

/// Every pixel within `tolerance` of `want(x, y)`.
fn check(pixels: &[[f32; 4]], w: usize, tolerance: f32, want: impl Fn(usize, usize) -> [f32; 4]) {
    for (i, p) in pixels.iter().enumerate() {
        let (x, y) = (i % w, i / w);
        let e = want(x, y);
        for k in 0..4 {
            assert!(
                (p[k] - e[k]).abs() <= tolerance,
                "pixel ({x}, {y}) channel {k}: {} where {} was expected",
                p[k],
                e[k]
            );
        }
    }
}

/// 8-bit quantization with the default dither moves a value by at most one step.
const EIGHT_BIT: f32 = 1.0 / 255.0 + 1e-6;

#[test]
fn the_disk_imager_draws_its_formula() {
    let out = render("imager/disks");
    let (w, h, px) = read_tiff(&out.join("disks.tif"));
    assert_eq!((w, h), (160, 120));
    check(&px, w, EIGHT_BIT, |x, y| {
        [1.0, in_disk(x, y, w, h), 0.0, 1.0]
    });
}

#[test]
fn the_background_imager_fills_an_empty_world_with_red() {
    let out = render("imager/background");
    let (w, h, px) = read_tiff(&out.join("background.tif"));
    assert_eq!((w, h), (127, 95));
    // Gamma 2.2 leaves 1 and 0 where they are.
    check(&px, w, 0.0, |_, _| [1.0, 0.0, 0.0, 1.0]);
}

#[test]
fn an_imagers_s_and_t_are_the_pixel_centres_raster_coordinates() {
    let out = render("imager/st");
    let Picture { w, h, px } = read_float_tiff(&out.join("st.tif"));
    assert_eq!((w, h), (40, 20));
    check(&px, w, 1e-6, |x, y| {
        [(x as f32 + 0.5) / 40.0, (y as f32 + 0.5) / 20.0, 0.0, 1.0]
    });
}

#[test]
fn the_contour_imager_marks_uncovered_pixels_green() {
    let out = render("imager/contour");
    let (w, _, px) = read_tiff(&out.join("contour.tif"));
    check(&px, w, 0.0, |_, _| [0.0, 1.0, 0.0, 1.0]);
}

#[test]
fn the_imager_behind_shows_the_whole_pattern_in_sixteen_bits() {
    let out = render("imager/behind");
    let (w, h, px) = read_png16(&out.join("behind.png"));
    assert_eq!((w, h), (96, 96));
    check(&px, w, 1.0 / 65535.0 + 1e-6, |x, y| {
        [1.0, in_disk(x, y, w, h), 0.0, 1.0]
    });
}

#[test]
fn a_matte_sphere_under_a_distant_light_follows_lambert() {
    let out = render("reyes/lambert");
    let Picture { w, h, px } = read_float_tiff(&out.join("lambert.tif"));
    assert_eq!((w, h), (64, 64));
    let size = 2.5 / 64.0;
    let mut checked = 0;
    for (i, p) in px.iter().enumerate() {
        let (x, y) = ((i % w) as f32, (i / w) as f32);
        let (sx, sy) = (-1.25 + (x + 0.5) * size, 1.25 - (y + 0.5) * size);
        let r = (sx * sx + sy * sy).sqrt();
        let margin = size * 0.75;
        if r + margin < 0.9 {
            let want = (1.0 - r * r).sqrt();
            assert!(
                (p[0] - want).abs() < 0.01,
                "pixel ({x}, {y}): {} where {want}",
                p[0]
            );
            assert!((p[3] - 1.0).abs() < 1e-6 && p[1] == p[0] && p[2] == p[0]);
            checked += 1;
        } else if r - margin > 1.0 {
            assert_eq!(*p, [0.0; 4], "pixel ({x}, {y}) is off the sphere");
        }
    }
    assert!(checked > 1400, "{checked}");
}

#[test]
fn a_constant_disk_covers_its_area() {
    let out = render("reyes/disk");
    let Picture { px, .. } = read_float_tiff(&out.join("disk.tif"));
    let covered: f32 = px.iter().map(|p| p[3]).sum();
    let area = std::f32::consts::PI * 30.0 * 30.0;
    assert!(
        (covered - area).abs() < 0.005 * area,
        "alpha sums to {covered}, the disk's area is {area}"
    );
    // Colour is premultiplied: where the disk covers a pixel wholly, it is the colour.
    let centre = px[50 * 100 + 50];
    assert!((centre[0] - 0.2).abs() < 1e-6 && (centre[2] - 0.8).abs() < 1e-6 && centre[3] == 1.0);
}

/// The mean alpha of each column of a picture.
fn column_alpha(w: usize, h: usize, px: &[[f32; 4]]) -> Vec<f32> {
    (0..w)
        .map(|x| (0..h).map(|y| px[y * w + x][3]).sum::<f32>() / h as f32)
        .collect()
}

/// A vertical edge at raster x = 32.3: a pixel's alpha is the part of its filter's weight
/// the plane covers. With a 1 × 1 box and 4 × 4 samples, pixel 32 has its first column of
/// samples covered and each of the second's covered with chance 0.2: alpha is between 4/16
/// and 8/16, and the mean down its 64 rows within 0.025 (four standard deviations) of 0.3.
/// Under the 2 × 2 gaussian the mean of a column is the gaussian's integral over the
/// covered part of its support (worked out here by the midpoint rule) within the same
/// tolerance; columns the support does not reach the edge from are exactly 1 or 0. A plane
/// that ends at the image's edges leaves its edge pixels the part of the filter inside the
/// image (samples are taken beyond it, as PRMan and Aqsis take them).
#[test]
fn alpha_on_an_edge_is_the_part_of_the_filter_the_surface_covers() {
    let out = render("reyes/edge");
    let Picture { w, h, px } = read_float_tiff(&out.join("edge_box.tif"));
    let mean = column_alpha(w, h, &px);
    for (x, m) in mean.iter().enumerate() {
        let want = match x {
            0..=31 => 1.0,
            32 => 0.3,
            _ => 0.0,
        };
        let tolerance = if x == 32 { 0.025 } else { 0.0 };
        assert!(
            (m - want).abs() <= tolerance,
            "box: column {x} has alpha {m}, not {want}"
        );
    }
    for y in 0..h {
        let a = px[y * w + 32][3];
        assert!(
            (0.25..=0.5).contains(&a),
            "box: pixel (32, {y}) has alpha {a}"
        );
    }
    let Picture { w, h, px } = read_float_tiff(&out.join("edge_gaussian.tif"));
    let g = |t: f64| (-2.0 * t * t).exp();
    let integral = |a: f64, b: f64| {
        let n = 10_000;
        (0..n)
            .map(|i| g(a + (b - a) * (i as f64 + 0.5) / n as f64))
            .sum::<f64>()
            * (b - a)
            / n as f64
    };
    for (x, m) in column_alpha(w, h, &px).iter().enumerate() {
        // The edge from the pixel's centre, in pixels.
        let edge = 32.3 - (x as f64 + 0.5);
        let want = (integral(-1.0, edge.clamp(-1.0, 1.0)) / integral(-1.0, 1.0)) as f32;
        let tolerance = if edge.abs() < 1.0 { 0.025 } else { 1e-5 };
        assert!(
            (m - want).abs() <= tolerance,
            "gaussian: column {x} has alpha {m}, not {want}"
        );
    }
    let Picture { w, h, px } = read_float_tiff(&out.join("edge_border.tif"));
    let inside = (integral(-0.5, 1.0) / integral(-1.0, 1.0)) as f32;
    let mean = |pixels: &mut dyn Iterator<Item = (usize, usize)>| {
        let alphas: Vec<f32> = pixels.map(|(x, y)| px[y * w + x][3]).collect();
        alphas.iter().sum::<f32>() / alphas.len() as f32
    };
    for (side, m) in [
        ("left", mean(&mut (1..h - 1).map(|y| (0, y)))),
        ("right", mean(&mut (1..h - 1).map(|y| (w - 1, y)))),
        ("top", mean(&mut (1..w - 1).map(|x| (x, 0)))),
        ("bottom", mean(&mut (1..w - 1).map(|x| (x, h - 1)))),
    ] {
        assert!(
            (m - inside).abs() <= 0.025,
            "border: the {side} edge has alpha {m}, not {inside}"
        );
    }
    assert!(
        (mean(&mut (1..h - 1).flat_map(|y| (1..w - 1).map(move |x| (x, y)))) - 1.0).abs() < 1e-5
    );
}

/// Writes 8-bit RGBA pixels as a PNG (the form references are kept in), holding the TIFF's
/// premultiplied values as they are, so a viewer shows partly covered pixels darker.
fn write_png(path: &Path, w: usize, h: usize, px: &[[f32; 4]]) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w as u32, h as u32);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let data: Vec<u8> = px
        .iter()
        .flat_map(|p| p.map(|c| (c * 255.0).round() as u8))
        .collect();
    enc.write_header().unwrap().write_image_data(&data).unwrap();
}

fn read_png8(path: &Path) -> (usize, usize, Vec<[f32; 4]>) {
    let file = std::fs::File::open(path)
        .unwrap_or_else(|e| panic!("{}: {e} (CHIARO_BLESS=1 writes it)", path.display()));
    let mut reader = png::Decoder::new(file).read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = buf[..info.buffer_size()]
        .chunks(4)
        .map(|c| std::array::from_fn(|k| f32::from(c[k]) / 255.0))
        .collect();
    (info.width as usize, info.height as usize, px)
}

/// The tutorial's scenes (sections 3.1-3.2.3), each against the reference picture kept
/// beside it (`ref/picture.png`, made by `CHIARO_BLESS=1 cargo test -p chiaro --test
/// testsuite` from Chiaro's own render after it was looked at and compared with the Aqsis
/// and Pixie renders in `../shared/reference`: mean differences of 0.0003 to 0.001). A
/// pixel fails when a channel differs by more than 0.004 (one 8-bit step); a scene fails
/// when more than 2% of its pixels do, OSL's rule for deterministic images.
#[test]
fn the_tutorial_scenes_match_their_references() {
    let bless = std::env::var_os("CHIARO_BLESS").is_some();
    for (scene, picture) in [
        ("test", "test.tiff"),
        ("shadertest", "shadertest.tiff"),
        ("shadertest_background", "shadertest_background.tiff"),
        ("constant", "constant.tiff"),
        ("defaultsurface", "defaultsurface.tiff"),
        ("passes", "passes.tiff"),
        ("stairs.shader", "stairs.shader.tiff"),
        ("shadertest_full", "shadertest_full.tiff"),
        ("shadertest_bump", "shadertest_bump.tiff"),
    ] {
        let name = format!("tutorial/{scene}");
        let out = render(&name);
        matches_reference(&name, &out.join(picture), bless);
    }
}

/// Compares a scene's 8-bit picture with its `ref/picture.png` by the rule above (or,
/// with `bless`, writes the reference).
fn matches_reference(scene: &str, picture: &Path, bless: bool) {
    let (w, h, px) = read_tiff(picture);
    let reference = suite(scene).join("ref/picture.png");
    if bless {
        std::fs::create_dir_all(reference.parent().unwrap()).unwrap();
        write_png(&reference, w, h, &px);
        return;
    }
    let (rw, rh, want) = read_png8(&reference);
    assert_eq!((w, h), (rw, rh), "{scene}: size");
    let failing = px
        .iter()
        .zip(&want)
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| (x - y).abs() > 0.004))
        .count();
    assert!(
        failing * 50 <= px.len(),
        "{scene}: {failing} of {} pixels differ from the reference by more than 0.004",
        px.len()
    );
}

/// The tutorial's mirror box (§4.4) reflects the floor under its spotlight, where the
/// peers leave it black. Its reference is Chiaro's own render, looked at: the sides show
/// the lit floor, the top (whose normal faces away from the camera, so the shader keeps
/// `Cs`) is yellow. Everything the scene asks for is heeded: it renders without a word.
#[test]
fn the_mirror_box_reflects_the_floor() {
    let out = render("tutorial/mirror");
    let bless = std::env::var_os("CHIARO_BLESS").is_some();
    matches_reference("tutorial/mirror", &out.join("mirror.tiff"), bless);
}

/// The tutorial's simple room (§4.3), written for Chiaro from the text: a glass sphere
/// that reflects and refracts the room, the window, the sky and the light bulb (an area
/// light the camera does not see), a blue box, soft shadows from the bulb and the sun's
/// patch of light through the window. Its reference is Chiaro's own render, looked at (it
/// is in the note of the ray-tracing issue); the bulb's light is sampled, with the same
/// samples in every run.
#[test]
fn the_simple_room_shows_the_bulb_and_the_window_in_its_glass_sphere() {
    let out = render("tutorial/room");
    let bless = std::env::var_os("CHIARO_BLESS").is_some();
    matches_reference("tutorial/room", &out.join("room.tiff"), bless);
}

#[test]
fn the_printf_scene_prints_from_the_surface_and_from_the_light_ambient_asks_for() {
    let (_, printed) = render_printing("tutorial/printf_test");
    let surface = printed.lines().filter(|l| *l == "mySurface").count();
    let light = printed.lines().filter(|l| *l == "myLight").count();
    // Every shaded point prints once from each: the light runs because ambient() asks.
    assert!(surface >= 20, "{printed}");
    assert_eq!(light, surface, "{printed}");
}

/// The picture a scene of the suite renders to in a folder of its own, with the given
/// arguments and environment.
fn picture_with(
    scene: &str,
    picture: &str,
    folder: &str,
    args: &[&str],
    env: &[(&str, &str)],
) -> Vec<u8> {
    let (out, _, _) = run_with(scene, folder, args, env);
    std::fs::read(out.join(picture)).unwrap()
}

/// Renders a scene's picture with one thread and with two, in folders named by `folder`.
fn same_bits_with_one_thread_and_two(scene: &str, picture: &str, folder: &str) {
    let [one, two] = ["1", "2"].map(|threads| {
        let folder = format!("{folder}{threads}");
        picture_with(scene, picture, &folder, &["-t", threads], &[])
    });
    assert!(one == two, "{scene}: the pictures differ");
}

#[test]
fn one_thread_and_two_give_the_same_bits() {
    same_bits_with_one_thread_and_two("tutorial/shadertest", "shadertest.tiff", "threads");
}

/// Where the processor has AVX2, the hider's loops and the VM's noise run code compiled
/// for it; `CHIARO_NO_AVX2` runs the baseline code, which must give the same bits (here
/// with a displacement, a light, a surface and an imager shader of the tutorial's own,
/// and a noise displacement).
#[test]
fn the_baseline_code_and_the_avx2_code_give_the_same_bits() {
    for (scene, picture) in [
        ("tutorial/shadertest_full", "shadertest_full.tiff"),
        ("reyes/floor_displaced", "floor_displaced.tif"),
    ] {
        let folder = |kind: &str| format!("{}-{kind}", scene.replace('/', "-"));
        let wide = picture_with(scene, picture, &folder("wide"), &[], &[]);
        let baseline = picture_with(
            scene,
            picture,
            &folder("baseline"),
            &[],
            &[("CHIARO_NO_AVX2", "1")],
        );
        assert!(wide == baseline, "{scene}: the pictures differ");
    }
}

#[test]
fn primitive_variables_reach_the_globals_and_the_shader_parameters() {
    let out = render("reyes/primvars");
    let Picture { w, h, px } = read_float_tiff(&out.join("primvars.tif"));
    assert_eq!((w, h), (64, 32));
    let lerp = |a: [f32; 3], b: [f32; 3], t: f32| -> [f32; 3] {
        std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
    };
    for y in 2..30 {
        for x in 2..62 {
            if (30..34).contains(&x) {
                continue;
            }
            let p = px[y * w + x];
            // Pixel centres in the screen window: x from -2 to 2, y from 1 down to -1.
            let (sx, sy) = (
                -2.0 + (x as f32 + 0.5) / 16.0,
                1.0 - (y as f32 + 0.5) / 16.0,
            );
            let v = (sy + 1.0) / 2.0;
            let want = if sx < 0.0 {
                let u = (sx + 2.0) / 2.0;
                let bottom = lerp([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], u);
                let top = lerp([1.0, 1.0, 1.0], [0.0, 0.0, 1.0], u);
                lerp(bottom, top, v)
            } else {
                [sx / 2.0; 3]
            };
            for k in 0..3 {
                assert!(
                    (p[k] - want[k]).abs() < 0.02,
                    "pixel ({x}, {y}): {p:?} where {want:?}"
                );
            }
        }
    }
}

#[test]
fn true_displacement_changes_the_silhouette_and_bump_mapping_does_not() {
    let out = render("reyes/displacement");
    let alpha = |frame: &str| -> Vec<f32> {
        let Picture { px, .. } = read_float_tiff(&out.join(format!("silhouette{frame}.tif")));
        px.iter().map(|p| p[3]).collect()
    };
    let (plain, bump, displaced) = (alpha("0001"), alpha("0002"), alpha("0003"));
    let differ = |a: &[f32], b: &[f32]| {
        a.iter()
            .zip(b)
            .filter(|(x, y)| (*x - *y).abs() > 0.01)
            .count()
    };
    assert_eq!(
        differ(&plain, &bump),
        0,
        "bump mapping moved the silhouette"
    );
    assert!(
        differ(&plain, &displaced) > plain.len() / 100,
        "true displacement left the silhouette alone"
    );
}

/// A float TIFF's size, floats per pixel and values.
fn read_floats(path: &Path) -> (usize, usize, usize, Vec<f32>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut d = tiff::decoder::Decoder::new(file).expect("a TIFF");
    let (w, h) = d.dimensions().unwrap();
    let tiff::decoder::DecodingResult::F32(data) = d.read_image().unwrap() else {
        panic!("{} is not float", path.display());
    };
    let (w, h) = (w as usize, h as usize);
    (w, h, data.len() / (w * h), data)
}

#[test]
fn displays_write_globals_shader_outputs_and_depth() {
    let out = render("reyes/aov");
    let (w, h, _) = read_tiff(&out.join("rgba.tif"));
    let (_, _, three, p) = read_floats(&out.join("P.tif"));
    let (_, _, one, s) = read_floats(&out.join("s.tif"));
    let (_, _, _, z) = read_floats(&out.join("depth.tif"));
    let exr = exr::prelude::read_first_flat_layer_from_file(out.join("glow.exr")).unwrap();
    let exr::prelude::FlatSamples::F32(glow) = &exr.layer_data.channel_data.list[0].sample_data
    else {
        panic!("glow.exr is not float");
    };
    assert_eq!((three, one, glow.len()), (3, 1, w * h));
    // The orthographic screen window is [-4/3, 4/3] × [-1, 1]; the patch covers
    // [-1, 1]² at depth 5 with s = (x + 1) / 2 and t = (y + 1) / 2.
    let (sx, sy) = (8.0 / 3.0 / w as f32, 2.0 / h as f32);
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let (cx, cy) = (
                -4.0 / 3.0 + (x as f32 + 0.5) * sx,
                1.0 - (y as f32 + 0.5) * sy,
            );
            let inside = cx.abs() < 1.0 - sx && cy.abs() < 1.0 - sy;
            let outside = cx.abs() > 1.0 + sx || cy.abs() > 1.0 + sy;
            if inside {
                let near = |a: f32, b: f32, what: &str| {
                    assert!((a - b).abs() < 0.6 * sx, "{what} at {x},{y}: {a} {b}")
                };
                near(p[3 * i], cx, "P.x");
                near(p[3 * i + 1], cy, "P.y");
                near(p[3 * i + 2], 5.0, "P.z");
                near(s[i], (cx + 1.0) / 2.0, "s");
                near(glow[i], (cy + 1.0) / 2.0, "glow");
                assert!((z[i] - 5.0).abs() < 1e-5, "z at {x},{y}: {}", z[i]);
            } else if outside {
                assert_eq!((p[3 * i], s[i], glow[i]), (0.0, 0.0, 0.0), "at {x},{y}");
                assert_eq!(z[i], f32::MAX, "z at {x},{y}");
            }
        }
    }
}

#[test]
fn a_crop_window_renders_its_pixels_of_the_whole_picture_and_a_plane_clips() {
    let whole = render_into("reyes/disk", "reyes/crop_whole").0;
    let Picture { px: whole, .. } = read_float_tiff(&whole.join("disk.tif"));
    let Picture { w, h, px: crop } = read_float_tiff(&render("reyes/crop").join("crop.tif"));
    assert_eq!((w, h), (50, 50));
    for y in 0..h {
        for x in 0..w {
            let (got, full) = (crop[y * w + x], whole[y * 100 + 50 + x]);
            // Pixel centres right of x = 0.3 (raster 65) are clipped away; those left of
            // it, a pixel from the plane, are the whole picture's.
            let cx = (50 + x) as f32 + 0.5;
            if cx > 66.0 {
                assert_eq!(got[3], 0.0, "{x},{y} is beyond the clipping plane");
            } else if cx < 64.0 {
                assert_eq!(got, full, "{x},{y}");
            }
        }
    }
}

#[test]
fn a_matte_object_cuts_a_hole_of_colour_and_alpha() {
    let Picture { w, h, px } = read_float_tiff(&render("reyes/matte").join("matte.tif"));
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (x as f32 + 0.5 - 20.0, y as f32 + 0.5 - 20.0);
            let r = (cx * cx + cy * cy).sqrt();
            let p = px[y * w + x];
            if r < 9.0 {
                assert_eq!(p, [0.0; 4], "{x},{y} is in the hole");
            } else if r > 11.0 {
                assert_eq!(p, [1.0, 0.0, 0.0, 1.0], "{x},{y} is red");
            }
        }
    }
}

/// Where the half-transparent matte disk is, half of the red comes through and the disk
/// adds nothing; the half-transparent green over the left half composites over both.
#[test]
fn a_half_transparent_matte_object_lets_half_through_and_adds_nothing() {
    let Picture { w, h, px } = read_float_tiff(&render("reyes/matte_half").join("matte_half.tif"));
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (x as f32 + 0.5 - 20.0, y as f32 + 0.5 - 20.0);
            let r = (cx * cx + cy * cy).sqrt();
            let left = x < 20;
            let want = match (r < 9.0, r > 11.0, left) {
                (true, _, false) => [0.5, 0.0, 0.0, 0.5],
                (true, _, true) => [0.25, 0.5, 0.0, 0.75],
                (_, true, false) => [1.0, 0.0, 0.0, 1.0],
                (_, true, true) => [0.5, 0.5, 0.0, 1.0],
                _ => continue,
            };
            let p = px[y * w + x];
            assert!(
                p.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-5),
                "{x},{y}: {p:?}, not {want:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 1200, "{checked}");
}

/// The count a line of the statistics gives, `name` first.
fn statistic(stderr: &str, name: &str) -> u64 {
    stderr
        .lines()
        .find_map(|l| l.trim().strip_prefix(name))
        .and_then(|rest| rest.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no \"{name}\" in the statistics: {stderr}"))
}

/// Renders a scene that asks for its statistics; returns the folder and the statistics.
fn render_with_statistics(scene: &str) -> (PathBuf, String) {
    let (out, _, stderr) = run(scene, scene);
    assert!(
        !stderr.contains("warning") && !stderr.contains("error"),
        "{scene}: {stderr}"
    );
    (out, stderr)
}

/// Renders a scene that asks for its statistics; returns the folder and how many
/// micropolygons the statistics count.
fn render_counting(scene: &str) -> (PathBuf, u64) {
    let (out, stderr) = render_with_statistics(scene);
    (out, statistic(&stderr, "micropolygons"))
}

/// A sky sphere round the camera, its pole in view: pieces reaching the pole are
/// measured for themselves while they are large, not split at a share of the rate of the
/// sphere's waist into slivers there (9 325 grids did before, for the same micropolygons);
/// every pixel is wholly covered.
#[test]
fn a_sphere_seen_from_inside_is_diced_into_grids_of_its_own_rate_at_its_pole() {
    let (out, stderr) = render_with_statistics("reyes/sky_pole");
    let grids = statistic(&stderr, "grids");
    let micropolygons = statistic(&stderr, "micropolygons");
    assert!(grids < 3_000, "{grids} grids");
    let Picture { w, h, px } = read_float_tiff(&out.join("sky_pole.tif"));
    assert!(
        micropolygons < 2 * (w * h) as u64,
        "{micropolygons} micropolygons"
    );
    assert!(px.iter().all(|p| p[3] == 1.0), "a crack");
}

/// The same floor rippled by a displacement shader: its pieces spreading far beyond the
/// image are measured for themselves (with a lattice shared from the whole floor it made
/// 274 million micropolygons and took a minute and a half), and the edges where pieces of
/// different rates meet are stitched: before they were, 28 pixels below the horizon had
/// samples falling through.
#[test]
fn a_displaced_floor_is_diced_where_it_is_seen_and_stitched_without_cracks() {
    let (out, micropolygons) = render_counting("reyes/floor_displaced");
    // About 40 thousand, 20 for each pixel the floor covers: its grids span great depths
    // at this size.
    assert!(micropolygons < 80_000, "{micropolygons} micropolygons");
    let Picture { w, h, px } = read_float_tiff(&out.join("floor_displaced.tif"));
    for y in 36..h {
        for x in 0..w {
            assert_eq!(px[y * w + x][3], 1.0, "a crack at ({x}, {y})");
        }
    }
}

/// A piece reaching a corner far beyond the screen measures as huge however small it is
/// split; splitting still ends (it went on for ever when flat pieces were first measured
/// for themselves), binning its rectangle does not overflow, and the part in view is
/// drawn.
#[test]
fn a_polygon_reaching_far_beyond_the_screen_is_split_a_bounded_number_of_times() {
    let (out, micropolygons) = render_counting("reyes/far_corner");
    assert!(micropolygons < 100_000, "{micropolygons} micropolygons");
    // Its near corners are far beyond the screen's left: it covers at least the left half
    // (its micropolygons are slivers thousands of pixels long, so not every sample).
    let Picture { w, h, px } = read_float_tiff(&out.join("far_corner.tif"));
    let left: f32 = (0..h)
        .flat_map(|y| (0..w / 2).map(move |x| (x, y)))
        .map(|(x, y)| px[y * w + x][3])
        .sum();
    assert!(
        left > 0.8 * (w * h / 2) as f32,
        "the left half's alpha sums to {left}"
    );
}

/// A flat piece is measured for itself when it is split, not diced at a share of its
/// parent's rate: the floor (its nearest part 0.2 units from the camera, hundreds of
/// pixels below the image) comes out at under 10 micropolygons for each of the 2,000 or
/// so pixels it covers, where a rate shared from the whole floor made 270 million. Its
/// pieces' edges are straight, so they meet without cracks: every pixel below the
/// horizon is wholly covered, and none above it.
#[test]
fn a_floor_is_diced_where_it_is_seen_and_shows_no_cracks() {
    let (out, micropolygons) = render_counting("reyes/floor");
    assert!(micropolygons < 20_000, "{micropolygons} micropolygons");
    let Picture { w, h, px } = read_float_tiff(&out.join("floor.tif"));
    for y in 0..h {
        for x in 0..w {
            let a = px[y * w + x][3];
            if y >= 34 {
                assert_eq!(a, 1.0, "a crack at ({x}, {y})");
            } else if y <= 31 {
                assert_eq!(a, 0.0, "({x}, {y}) is above the horizon");
            }
        }
    }
}

#[test]
fn a_displacement_beyond_its_bound_is_reported_once() {
    let dir = suite("reyes/bound_exceeded");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("testsuite/reyes/bound_exceeded");
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(["render", "--shaders"])
        .arg(format!("{}:&", dir.join("shaders").display()))
        .arg("-o")
        .arg(&out)
        .arg(dir.join("scene.rib"))
        .output()
        .expect("chiaro runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("beyond Attribute \"displacementbound\""))
        .collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(warnings[0].contains("myDisplacement"), "{stderr}");
}

#[test]
fn a_patch_mesh_is_parametrised_over_all_of_it() {
    let out = render("reyes/mesh_st");
    let (w, h, _, s) = read_floats(&out.join("s.tif"));
    let (_, _, _, t) = read_floats(&out.join("t.tif"));
    let (sx, sy) = (8.0 / 3.0 / w as f32, 2.0 / h as f32);
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (
                -4.0 / 3.0 + (x as f32 + 0.5) * sx,
                1.0 - (y as f32 + 0.5) * sy,
            );
            if cx.abs() < 1.0 - sx && cy.abs() < 1.0 - sy {
                let i = y * w + x;
                assert!(
                    (s[i] - (cx + 1.0) / 2.0).abs() < 0.6 * sx,
                    "s at {x},{y}: {}",
                    s[i]
                );
                assert!(
                    (t[i] - (cy + 1.0) / 2.0).abs() < 0.6 * sy,
                    "t at {x},{y}: {}",
                    t[i]
                );
            }
        }
    }
}

#[test]
fn each_frame_sees_through_its_own_camera_with_the_options_outside_the_frames() {
    let (out, _, stderr) = run("frames/two_passes", "frames/two_passes");
    // Frame 1 is a depth pass: its "zfile" display is written as a depth file.
    assert!(out.join("shadow.z").is_file(), "{stderr}");
    let p = read_float_tiff(&out.join("two_passes0002.tif"));
    assert_eq!((p.w, p.h), (32, 32));
    let inside = |v: usize| (8..24).contains(&v);
    check(&p.px, p.w, 1e-6, |x, y| {
        if inside(x) && inside(y) {
            [0.0, 1.0, 0.0, 1.0]
        } else {
            [0.0; 4]
        }
    });
}

/// The colour `testsuite/rays/reflection` puts at pixel (x, y) of its 64 × 48 picture:
/// the camera ray `d = (dx, dy, 1)` meets the mirror `z = y + 5` at `M = 5 d / (1 - dy)`,
/// leaves along `(dx, 1, dy)` and meets the plane `y = 6` at `W = M + (6 - My) (dx, 1, dy)`,
/// whose `where` shader colours it `((Wx + 10) / 20, (Wz + 10) / 30, 0.25)`.
fn reflected(x: usize, y: usize) -> [f32; 4] {
    reflected_to(x, y, 6.0)
}

/// The camera ray `(dx, dy, 1)` through the centre of pixel (x, y) of a 64 × 48 picture
/// with a field of view of 40 degrees.
fn camera_ray(x: usize, y: usize) -> (f32, f32) {
    let tan = 20f32.to_radians().tan();
    let sx = ((x as f32 + 0.5) / 64.0 * 2.0 - 1.0) * (64.0 / 48.0);
    let sy = 1.0 - (y as f32 + 0.5) / 48.0 * 2.0;
    (sx * tan, sy * tan)
}

/// `reflected`, with the plane the reflected ray meets at `y = height`.
fn reflected_to(x: usize, y: usize, height: f32) -> [f32; 4] {
    let (dx, dy) = camera_ray(x, y);
    let t = 5.0 / (1.0 - dy);
    let m = [t * dx, t * dy, t];
    let s = height - m[1];
    let w = [m[0] + s * dx, m[2] + s * dy];
    [(w[0] + 10.0) / 20.0, (w[1] + 10.0) / 30.0, 0.25, 1.0]
}

/// The same with the camera's rays finding the mirror (`Hider "raytrace"`, frame 2).
#[test]
fn a_mirror_shows_the_point_the_law_of_reflection_finds() {
    let out = render("rays/reflection");
    for picture in ["reflection.tif", "reflection_raytraced.tif"] {
        let p = read_float_tiff(&out.join(picture));
        assert_eq!((p.w, p.h), (64, 48));
        // A pixel's samples spread over it: the colour varies across it by at most the
        // step between neighbouring pixels, about 0.003 here.
        check(&p.px, p.w, 0.004, reflected);
    }
}

/// `Attribute "trace" "displacements"`: rays meet the plane displaced one unit down
/// (`testsuite/rays/displacements`, frame 1) or as modelled (frame 2), where the shading of
/// the hit still moves it down, keeping the x and z `where` colours it by.
#[test]
fn rays_meet_the_displaced_surface_or_the_modelled_one_as_the_attribute_says() {
    let out = render("rays/displacements");
    for (picture, height) in [("displaced.tif", 5.0), ("modelled.tif", 6.0)] {
        let p = read_float_tiff(&out.join(picture));
        assert_eq!((p.w, p.h), (64, 48));
        check(&p.px, p.w, 0.004, |x, y| reflected_to(x, y, height));
    }
}

/// Where a ray's hit is shaded with its neighbours (`testsuite/rays/derivatives`: its
/// shader takes `Du`, `Dv` and `calculatenormal`), derivatives are what they are on the
/// camera's grids: every reflected pixel is (1, 1, 0), by REYES and by camera rays. The
/// hits of shaders that need no neighbours are shaded alone (`rays/reflection`).
#[test]
fn derivatives_at_ray_hits_are_taken_across_the_hits_neighbours() {
    let out = render("rays/derivatives");
    for picture in ["derivatives.tif", "derivatives_raytraced.tif"] {
        let p = read_float_tiff(&out.join(picture));
        assert_eq!((p.w, p.h), (64, 48));
        check(&p.px, p.w, 1e-3, |_, _| [1.0, 1.0, 0.0, 1.0]);
    }
}

/// `Interior` and `Exterior` along traced rays (`testsuite/rays/volumes`): a ray meeting
/// the plane's front has crossed its outside, dimmed by the Exterior's `exp(-0.1 L)`, one
/// meeting its back its inside, by the Interior's `exp(-0.3 L)`, `L` the distance from the
/// mirror `(1 + dx² + dy²)^½ (6 - My)` in `reflected_to`'s terms.
#[test]
fn traced_rays_cross_the_volume_of_the_side_of_the_surface_they_meet() {
    let out = render("rays/volumes");
    for (picture, density) in [("front.tif", 0.1), ("back.tif", 0.3)] {
        let p = read_float_tiff(&out.join(picture));
        assert_eq!((p.w, p.h), (64, 48));
        check(&p.px, p.w, 0.004, |x, y| {
            let (dx, dy) = camera_ray(x, y);
            let my = 5.0 * dy / (1.0 - dy);
            let length = (1.0 + dx * dx + dy * dy).sqrt() * (6.0 - my);
            let dim = (-density * length).exp();
            let [r, g, b, a] = reflected(x, y);
            [r * dim, g * dim, b * dim, a]
        });
    }
}

/// A backdrop whose every point shades alike (`testsuite/rays/uniform`, the standard
/// `constant`) is shaded once for all the rays that meet it: its reflection is the same
/// bits as that of a shader reading the point it shades (and so shaded at every hit), and
/// a colour varying across it (a primitive variable `Cs`) still shows hit by hit.
#[test]
fn a_backdrop_shaded_once_for_its_rays_gives_what_shading_each_hit_gives() {
    let out = render("rays/uniform");
    let read = |name: &str| std::fs::read(out.join(name)).unwrap();
    assert!(read("constant.tif") == read("painted.tif"));
    let p = read_float_tiff(&out.join("constant.tif"));
    check(&p.px, p.w, 1e-6, |_, _| [0.15, 0.375, 0.675, 1.0]);
    let p = read_float_tiff(&out.join("varying.tif"));
    check(&p.px, p.w, 0.004, |x, y| {
        [reflected(x, y)[0], 0.0, 0.0, 1.0]
    });
}

#[test]
fn rays_give_the_same_bits_with_one_thread_and_two() {
    same_bits_with_one_thread_and_two("rays/reflection", "reflection.tif", "rays-threads");
    same_bits_with_one_thread_and_two(
        "rays/reflection",
        "reflection_raytraced.tif",
        "raytraced-threads",
    );
}

/// The colour `testsuite/rays/refraction` puts at pixel (x, y) of its 64 × 48 picture:
/// the camera ray along `d = (dx, dy, 1)` enters the slab at `z = 2`, runs inside it
/// along `d` with its sideways part divided by 1.5 (Snell's law), leaves at `z = 6` along
/// `d` again and meets the backdrop at `z = 10`, coloured `((x + 5) / 10, (y + 5) / 10,
/// 0.25)` there.
fn refracted(x: usize, y: usize) -> [f32; 4] {
    let tan = 15f32.to_radians().tan();
    let sx = ((x as f32 + 0.5) / 64.0 * 2.0 - 1.0) * (64.0 / 48.0);
    let sy = 1.0 - (y as f32 + 0.5) / 48.0 * 2.0;
    let (dx, dy) = (sx * tan, sy * tan);
    let length = (dx * dx + dy * dy + 1.0).sqrt();
    let (ix, iy) = (dx / length / 1.5, dy / length / 1.5);
    let iz = (1.0 - ix * ix - iy * iy).sqrt();
    let inside = 4.0 / iz;
    let at = |d: f32, i: f32| 2.0 * d + inside * i + 4.0 * d;
    let (wx, wy) = (at(dx, ix), at(dy, iy));
    [(wx + 5.0) / 10.0, (wy + 5.0) / 10.0, 0.25, 1.0]
}

#[test]
fn a_glass_slab_shifts_what_is_behind_it_as_snells_law_says() {
    let out = render("rays/refraction");
    let p = read_float_tiff(&out.join("refraction.tif"));
    assert_eq!((p.w, p.h), (64, 48));
    check(&p.px, p.w, 0.004, refracted);
    // Without the slab the corner pixel would show the backdrop this far from where it
    // does: the shift is well beyond the tolerance.
    let tan = 15f32.to_radians().tan();
    let straight = (10.0 * (-63.0 / 64.0) * (64.0 / 48.0) * tan + 5.0) / 10.0;
    assert!((refracted(0, 24)[0] - straight).abs() > 0.02);
}

/// PRMan's hit modes (`testsuite/rays/hitmode`): a reflection of a red surface under a
/// green shader is red where the surface or the call says "primitive" (its `Cs`, no shader
/// run) and green where the call says "shader"; what the camera sees is shaded.
#[test]
fn a_hit_gives_its_primitives_colour_or_its_shaders_as_the_hit_mode_says() {
    let (out, _, stderr) = run("rays/hitmode", "rays/hitmode");
    assert!(!stderr.contains("warning"), "{stderr}");
    let (red, green) = ([1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]);
    for (picture, mirrored) in [
        ("surface_says.tif", red),
        ("call_says_shader.tif", green),
        ("call_says_primitive.tif", red),
    ] {
        in_the_mirror(&out.join(picture), mirrored, Some(green));
    }
}

/// Checks a 64 × 48 picture of the mirror of `rays/reflection` (its top edge at the
/// middle row; a row either side holds both): every pixel below is `mirrored`, every
/// pixel above `direct` where it is given.
fn in_the_mirror(path: &Path, mirrored: [f32; 4], direct: Option<[f32; 4]>) {
    let p = read_float_tiff(path);
    assert_eq!((p.w, p.h), (64, 48));
    let picture = path.display();
    for (i, px) in p.px.iter().enumerate() {
        match (i / p.w, direct) {
            (y, _) if y >= 26 => assert_eq!(*px, mirrored, "{picture}: pixel {i} in the mirror"),
            (y, Some(direct)) if y <= 21 => {
                assert_eq!(*px, direct, "{picture}: pixel {i} seen directly")
            }
            _ => {}
        }
    }
}

/// PRMan's trace sets (`testsuite/rays/subset`): a mirror's rays cast into a subset of
/// groups meet only their members, passing the others by; a subset no primitive is in
/// meets nothing; a membership starting with "+" adds to the groups of the block around.
#[test]
fn rays_cast_into_a_subset_meet_only_its_groups_members() {
    let (out, _, stderr) = run("rays/subset", "rays/subset");
    assert!(!stderr.contains("warning"), "{stderr}");
    let (red, green) = ([1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]);
    for (picture, mirrored) in [
        ("none.tif", green),
        ("far.tif", red),
        ("both.tif", green),
        ("nobody.tif", [0.0, 0.0, 0.0, 1.0]),
        ("all.tif", red),
    ] {
        in_the_mirror(&out.join(picture), mirrored, None);
    }
}

/// Where pixel (x, y)'s centre sees the wall of `testsuite/rays/shadow` (64 × 48, fov 40,
/// the wall at z = 10).
fn on_wall(x: f32, y: f32) -> [f32; 2] {
    let tan = 20f32.to_radians().tan();
    let sx = ((x + 0.5) / 64.0 * 2.0 - 1.0) * (64.0 / 48.0);
    let sy = 1.0 - (y + 0.5) / 48.0 * 2.0;
    [10.0 * sx * tan, 10.0 * sy * tan]
}

/// `testsuite/rays/rayinfo`: a hit knows its ray's depth and the label of the call that
/// cast it; a camera ray's label is empty.
#[test]
fn a_ray_hit_knows_its_depth_and_label_and_environment_traces_when_named_raytrace() {
    let (out, _, stderr) = run("rays/rayinfo", "rays/rayinfo");
    assert!(!stderr.contains("warning"), "{stderr}");
    let p = read_float_tiff(&out.join("rayinfo.tif"));
    let (mut mirrored, mut direct) = (0, 0);
    for (i, px) in p.px.iter().enumerate() {
        let y = i / p.w;
        // The mirror's top edge (z = 5, y = 0) is at the middle row; a row either side
        // holds both.
        if y >= 26 {
            assert_eq!(px[..3], [1.0, 1.0, 0.5], "pixel {i} in the mirror");
            mirrored += 1;
        } else if y <= 21 {
            assert_eq!(px[..3], [0.0, 0.0, 0.0], "pixel {i} seen directly");
            direct += 1;
        }
    }
    assert!(mirrored > 1000 && direct > 1000, "{mirrored} {direct}");
}

#[test]
fn a_shadow_ray_finds_the_square_between_the_light_and_the_wall() {
    let out = render("rays/shadow");
    let p = read_float_tiff(&out.join("shadow.tif"));
    assert_eq!((p.w, p.h), (64, 48));
    let (mut shadowed, mut lit) = (0, 0);
    for (i, px) in p.px.iter().enumerate() {
        let (x, y) = ((i % p.w) as f32, (i / p.w) as f32);
        let inside = |[wx, wy]: [f32; 2]| wx.abs() < 1.0 && wy.abs() < 1.0;
        let region = around_pixel(x, y, inside);
        if region == Some(true) {
            assert!(px[0] == 0.0, "({x}, {y}) in the shadow is lit: {:?}", px);
            shadowed += 1;
        } else if region == Some(false) {
            let want = unshadowed(x, y);
            assert!(
                (px[0] - want).abs() <= 0.01 * want,
                "({x}, {y}) outside the shadow: {} where {want} was expected",
                px[0]
            );
            lit += 1;
        }
    }
    assert!(
        shadowed > 50 && lit > 1000,
        "{shadowed} pixels in shadow, {lit} lit"
    );
}

/// What `f` says of the points of the wall a pixel and a half around pixel (x, y)'s
/// centre, where it says the same of all four. A pixel is wholly in or out of a shadow
/// when those points all are: its samples take colours interpolated across micropolygons
/// of about a pixel, whose corners are shaded where they lie.
fn around_pixel<T: PartialEq>(x: f32, y: f32, f: impl Fn([f32; 2]) -> T) -> Option<T> {
    let [first, rest @ ..] =
        [(-1.5, -1.5), (1.5, -1.5), (-1.5, 1.5), (1.5, 1.5)].map(|(a, b)| f(on_wall(x + a, y + b)));
    rest.iter().all(|r| *r == first).then_some(first)
}

/// The light of `testsuite/rays/shadow`'s point light on the wall where pixel (x, y)'s
/// centre sees it, unshadowed: `40 cos / r^2`.
fn unshadowed(x: f32, y: f32) -> f32 {
    let [wx, wy] = on_wall(x, y);
    let r2 = wx * wx + wy * wy + 36.0;
    40.0 * (6.0 / r2.sqrt()) / r2
}

/// The form factor from a point of the plane `z = 0` at distance `x` from the axis of the
/// disk of radius 1 at height 1 above it (`testsuite/rays/gather`): the share of rays
/// spread as the cosine that meet the disk.
fn disk_form_factor(x: f32) -> f32 {
    let (h2, r2, x2) = (1.0f32, 1.0f32, x * x);
    0.5 * (1.0 - (h2 + x2 - r2) / ((h2 + x2 + r2).powi(2) - 4.0 * r2 * x2).sqrt())
}

/// `gather()` casts its rays over the cosine, its body sees what they met (`"surface:Ci"`,
/// `"ray:length"`, `"primitive:P"`) and its `else` branch counts the rest. A pixel's 1024
/// rays (256 from each of its 4 samples) estimate a share F with a spread of
/// sqrt(F (1 - F) / 1024), at most 0.016; the disk, which only rays see, is diced into
/// facets a quarter of a pixel from its circle, which take 0.4% of its area.
#[test]
fn gather_finds_the_form_factor_of_a_disk() {
    let out = render("rays/gather");
    let p = read_float_tiff(&out.join("gather.tif"));
    assert_eq!((p.w, p.h), (64, 64));
    let (mut total, mut worst) = (0.0f32, 0.0f32);
    for (i, px) in p.px.iter().enumerate() {
        let (x, y) = ((i % p.w) as f32 + 0.5, (i / p.w) as f32 + 0.5);
        let want = disk_form_factor(((x / 16.0 - 2.0).powi(2) + (2.0 - y / 16.0).powi(2)).sqrt());
        let error = (px[0] - want).abs();
        (total, worst) = (total + error, worst.max(error));
        assert!(
            (px[0] + px[1] - 1.0).abs() < 1e-5,
            "({x}, {y}): the rays that met the disk and those that missed make {}",
            px[0] + px[1]
        );
        assert!(px[2] < 0.005, "({x}, {y}): ray:length strays by {}", px[2]);
    }
    let mean = total / p.px.len() as f32;
    assert!(
        mean < 0.006 && worst < 0.05,
        "mean error {mean}, worst {worst}"
    );
}

/// `occlusion()` under the disk of `gather_finds_the_form_factor_of_a_disk` is its form
/// factor, worked out at every point (brute force, 256 rays each, the same spread as
/// `gather`'s: mean error under 0.006) and through the irradiance cache at `maxerror`
/// 0.3, which stays within that of the brute-force answer (mean 0.01) with a seventeenth
/// of the rays; `indirectdiffuse()` is the form factor times the disk's colour, its hits
/// shaded by "constant". On the plane beside a wall, half of every hemisphere is hidden
/// (the wall's being finite takes 0.003 from it). A cache written to its `"handle"` file
/// answers a later frame without a ray. `"hitsides"` passes through the sides not asked
/// for.
#[test]
fn occlusion_finds_form_factors_and_the_cache_keeps_within_its_error() {
    let (out, _, stats) = run_with("rays/occlusion", "rays-occlusion", &["--stats"], &[]);
    assert!(
        !stats.contains("warning") && !stats.contains("error"),
        "the scene reported: {stats}"
    );
    let brute = read_float_tiff(&out.join("brute.tif"));
    let cached = read_float_tiff(&out.join("cached.tif"));
    let indirect = read_float_tiff(&out.join("indirect.tif"));
    let want = |i: usize| {
        let (x, y) = ((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5);
        disk_form_factor(((x / 16.0 - 2.0).powi(2) + (2.0 - y / 16.0).powi(2)).sqrt())
    };
    let errors = |p: &Picture, k: usize, scale: f32| {
        let e: Vec<f32> = (0..p.px.len())
            .map(|i| (p.px[i][k] - scale * want(i)).abs())
            .collect();
        (
            e.iter().sum::<f32>() / e.len() as f32,
            e.iter().copied().fold(0.0, f32::max),
        )
    };
    let (mean, worst) = errors(&brute, 0, 1.0);
    assert!(
        mean < 0.006 && worst < 0.05,
        "brute force: mean {mean}, worst {worst}"
    );
    for px in &brute.px {
        assert!(
            (px[0] + px[1] - 1.0).abs() < 1e-5,
            "hidden and open make {px:?}"
        );
    }
    let (mean, worst) = errors(&cached, 0, 1.0);
    assert!(
        mean < 0.01 && worst < 0.06,
        "cached: mean {mean}, worst {worst}"
    );
    let apart = brute
        .px
        .iter()
        .zip(&cached.px)
        .map(|(a, b)| (a[0] - b[0]).abs() / a[0].max(0.05))
        .fold(0.0f32, f32::max);
    assert!(
        apart < 0.3,
        "the cache strays {apart} of the brute-force answer"
    );
    for (k, colour) in [1.0, 0.5, 0.25].into_iter().enumerate() {
        let (mean, worst) = errors(&indirect, k, colour);
        assert!(
            mean < 0.01 * colour && worst < 0.06 * colour,
            "indirect channel {k}: mean {mean}, worst {worst}"
        );
    }
    let rays = |frame| counted(&stats, frame, "rays");
    assert!(
        rays(2) < rays(1) / 10.0,
        "{} rays through the cache, {} without",
        rays(2),
        rays(1)
    );
    // The wall's plane holds the normal, crossing a ring of strata whose rays fall
    // either side of it (18 of 261): each point's answer strays by some 0.008.
    let wall = read_float_tiff(&out.join("wall.tif"));
    let mut total = 0.0;
    for (i, px) in wall.px.iter().enumerate() {
        assert!(
            (px[0] - 0.5).abs() < 0.03,
            "pixel {i} beside the wall: {px:?}"
        );
        total += px[0];
    }
    let mean = total / wall.px.len() as f32;
    assert!((mean - 0.5).abs() < 0.004, "beside the wall, {mean} hidden");
    // A cache written to a file and read back answers the next frame alone, each point
    // now blending every record near it where the frame that wrote them had only those
    // made before it (0.008 apart at most).
    assert!(out.join("disk.irr").is_file(), "the cache file is written");
    let (written, read) = (
        read_float_tiff(&out.join("written.tif")),
        read_float_tiff(&out.join("read.tif")),
    );
    let apart = written
        .px
        .iter()
        .zip(&read.px)
        .map(|(a, b)| (a[0] - b[0]).abs())
        .fold(0.0f32, f32::max);
    assert!(apart < 0.02, "the cache read back strays {apart}");
    let reading = stats
        .split("frame ")
        .find(|f| f.starts_with("6:"))
        .expect("frame 6's figures");
    assert!(
        rays(5) > 1000.0 && !reading.contains("  rays "),
        "{} rays writing the cache; reading it: {reading}",
        rays(5)
    );
    // `"hitsides"`: the plane's rays meet the disk's back.
    let (back, front) = (
        read_float_tiff(&out.join("back.tif")),
        read_float_tiff(&out.join("front.tif")),
    );
    let (mean, _) = errors(&back, 0, 1.0);
    assert!(mean < 0.01, "the disk's back: mean error {mean}");
    assert!(
        front.px.iter().all(|p| p[0] == 0.0),
        "its front is passed through"
    );
}

#[test]
fn gather_gives_the_same_bits_with_one_thread_and_two() {
    same_bits_with_one_thread_and_two("rays/gather", "gather.tif", "gather-threads");
}

/// A frame's count of a `--stats` line's first number (`"shaded points"`, `"rays"`).
fn counted(stats: &str, frame: usize, line: &str) -> f64 {
    let frame = stats
        .split("frame ")
        .find(|f| f.starts_with(&format!("{frame}:")))
        .unwrap_or_else(|| panic!("no frame {frame} in {stats}"));
    let at = frame
        .lines()
        .find_map(|l| l.trim().strip_prefix(line))
        .unwrap_or_else(|| panic!("no {line} in {frame}"));
    at.split_whitespace().next().unwrap().parse().unwrap()
}

/// Rays are cast only from points something may see (`testsuite/rays/hidden`): a mirror
/// sphere's far half is shaded, as REYES shades whole grids, but its rays are not cast.
/// In one bucket, the part the eye sees (0.4 of the sphere) casts rays, under half the
/// points; in buckets of 16 pixels (where a grid is shaded by the first bucket asking,
/// knowing only its own part) hardly more, the opaque closed sphere hiding its own far side
/// from every bucket; a hundredth transparent, it casts rays from nearly every point; with
/// a shader that reads neighbours (`calculatenormal`), the ring beside what is seen casts
/// its rays too. The hider's knowing so changes no pixel: the picture is the same in
/// buckets of 16 pixels, and at the sphere's centre it is the sky straight behind the
/// camera.
#[test]
fn rays_are_cast_only_from_points_something_may_see() {
    let (out, _, stats) = run_with("rays/hidden", "rays-hidden", &["--stats"], &[]);
    let (points, rays) = (
        counted(&stats, 1, "shaded points"),
        counted(&stats, 1, "rays"),
    );
    assert!(
        rays > 0.4 * points && rays < 0.5 * points,
        "{rays} rays from {points} points"
    );
    let buckets = counted(&stats, 2, "rays");
    assert!(buckets < 0.6 * points, "{buckets} rays in buckets");
    let clear = counted(&stats, 3, "rays");
    assert!(
        clear > 0.9 * points,
        "{clear} rays through a transparent mirror"
    );
    let ring = counted(&stats, 4, "rays");
    assert!(
        ring > rays && ring < 0.5 * points,
        "{ring} rays where the shader reads neighbours, {rays} where it does not"
    );
    let one = read_float_tiff(&out.join("hidden.tif"));
    let many = read_float_tiff(&out.join("buckets.tif"));
    assert!(one.px == many.px, "the bucket size changed the picture");
    // The ray from the sphere's nearest point goes back along the view, to the sky at
    // (0, 0, -20): "where" colours it (0.5, 0, 0.25).
    let centre = one.px[24 * 64 + 32];
    for (k, want) in [0.5, 0.0, 0.25].into_iter().enumerate() {
        assert!((centre[k] - want).abs() < 0.03, "centre {centre:?}");
    }
}

#[test]
fn rays_from_hidden_points_leave_the_same_bits_with_one_thread_and_two() {
    same_bits_with_one_thread_and_two("rays/hidden", "buckets.tif", "hidden-threads");
}

/// Surfaces whose shadows take their opacity (`"transmission" "Os"`) let one less their
/// `Opacity` of the light through, colour by colour and surface after surface
/// (`testsuite/rays/filtered`): a pixel wholly inside a shadow gets the unshadowed light
/// times what its surfaces let through, within 1%.
#[test]
fn shadows_of_surfaces_taking_their_opacity_let_part_of_the_light_through() {
    let out = render("rays/filtered");
    let p = read_float_tiff(&out.join("filtered.tif"));
    assert_eq!((p.w, p.h), (64, 48));
    let mut seen = [0; 3];
    for (i, px) in p.px.iter().enumerate() {
        let (x, y) = ((i % p.w) as f32, (i / p.w) as f32);
        // Which shadows the pixel is in: 0 none, 1 the second square's alone, 2 both.
        let depth = |[wx, wy]: [f32; 2]| {
            let within = |half: f32| wx.abs() < half && wy.abs() < half;
            usize::from(within(1.6)) + usize::from(within(1.0))
        };
        let Some(depth) = around_pixel(x, y, depth) else {
            continue;
        };
        let through = [[1.0; 3], [0.5; 3], [0.25, 0.125, 0.0]][depth];
        let unshadowed = unshadowed(x, y);
        for k in 0..3 {
            let want = unshadowed * through[k];
            assert!(
                (px[k] - want).abs() <= 0.01 * unshadowed,
                "({x}, {y}) channel {k}: {} where {want} was expected",
                px[k]
            );
        }
        seen[depth] += 1;
    }
    assert!(
        seen.iter().all(|n| *n > 30),
        "pixels checked by shadows: {seen:?}"
    );
}

/// What `testsuite/rays/hider` shows along the camera ray through raster point `(x, y)` of
/// its 64 × 48 picture (`world.rib`): the backdrop or the sphere, seen through the
/// half-transparent green left half (its colour `0.5 × green` over half of what lies
/// behind), or the matte square's hole; in frame 3 (`clipped`) without the green plane
/// (nearer than the clipping range) and nothing in the lower half.
fn hider_sees(x: f32, y: f32, clipped: bool) -> [f32; 4] {
    let tan = 20f32.to_radians().tan();
    let d = [
        (x / 64.0 * 2.0 - 1.0) * (64.0 / 48.0) * tan,
        (1.0 - y / 48.0 * 2.0) * tan,
        1.0,
    ];
    if clipped && d[1] < 0.0 {
        return [0.0; 4];
    }
    let (mx, my) = (5.0 * d[0], 5.0 * d[1]);
    if (0.5..=1.5).contains(&mx) && (-1.5..=-0.5).contains(&my) {
        return [0.0; 4];
    }
    // |t d - (0, 0, 6)|² = 1 has a root where 36 - 35 (d · d) ≥ 0.
    let dd = d[0] * d[0] + d[1] * d[1] + 1.0;
    let behind = if 36.0 - 35.0 * dd >= 0.0 {
        [1.0, 0.0, 0.0]
    } else {
        [0.2, 0.2, 0.8]
    };
    if !clipped && d[0] < 0.0 {
        [0.5 * behind[0], 0.5 + 0.5 * behind[1], 0.5 * behind[2], 1.0]
    } else {
        [behind[0], behind[1], behind[2], 1.0]
    }
}

/// What `hider_sees` at pixel `i` of the 64 × 48 picture, where the pixel lies wholly
/// inside one region (its corners and middle seeing the same).
fn hider_inside(i: usize, clipped: bool) -> Option<[f32; 4]> {
    let (x, y) = ((i % 64) as f32, (i / 64) as f32);
    let seen = hider_sees(x + 0.5, y + 0.5, clipped);
    let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];
    let whole = corners
        .iter()
        .all(|(a, b)| hider_sees(x + a, y + b, clipped) == seen);
    whole.then_some(seen)
}

/// Checks the pixels of a `testsuite/rays/hider` picture wholly inside one region of
/// `hider_sees` against it; returns how many.
fn check_hider(p: &Picture, clipped: bool) -> usize {
    let mut checked = 0;
    for (i, px) in p.px.iter().enumerate() {
        let (x, y) = (i % p.w, i / p.w);
        let Some(want) = hider_inside(i, clipped) else {
            continue;
        };
        for k in 0..4 {
            assert!(
                (px[k] - want[k]).abs() <= 1e-5,
                "pixel ({x}, {y}) channel {k}: {} where {} was expected",
                px[k],
                want[k]
            );
        }
        checked += 1;
    }
    checked
}

/// `Hider "raytrace"` (`testsuite/rays/hider`): camera rays see what REYES sees at the
/// same samples: through a half-transparent surface, a matte object's hole, not the back
/// of a one-sided surface, only between the clipping depths and on the kept side of a
/// `ClippingPlane`. Inside each region the traced pixels are what the colours composite
/// to; along the outlines, where the sphere's facets for rays lie within a quarter pixel
/// of its micropolygons, the traced picture and REYES's differ by under a thousandth on
/// average.
/// The hider's parameters that change nothing are said once each.
#[test]
fn camera_rays_see_what_the_reyes_hider_sees() {
    let (out, _, stderr) = run("rays/hider", "rays/hider");
    for name in ["minsamples", "maxsamples"] {
        let said = format!("`Hider \"raytrace\" \"{name}\"` is not heeded yet");
        assert_eq!(stderr.matches(&said).count(), 1, "{stderr}");
    }
    assert_eq!(stderr.matches("warning").count(), 2, "{stderr}");
    let traced = read_float_tiff(&out.join("traced.tif"));
    let reyes = read_float_tiff(&out.join("reyes.tif"));
    assert_eq!((traced.w, traced.h), (64, 48));
    for p in [&traced, &reyes] {
        assert!(check_hider(p, false) > 2500);
    }
    assert!(check_hider(&read_float_tiff(&out.join("clipped.tif")), true) > 2500);
    // `P` where the samples keep it: none in the matte square's hole, the nearest surface's
    // elsewhere (in front of the backdrop at z = 10).
    let (_, _, comps, p) = read_floats(&out.join("traced_P.tif"));
    assert_eq!(comps, 3);
    for (i, point) in p.chunks(3).enumerate() {
        let Some(seen) = hider_inside(i, false) else {
            continue;
        };
        if seen[3] == 0.0 {
            assert_eq!(point, [0.0; 3], "pixel {i} in the hole");
        } else {
            assert!(point[2] > 3.9 && point[2] < 10.01, "pixel {i}: {point:?}");
        }
    }
    let apart: f32 = traced
        .px
        .iter()
        .zip(&reyes.px)
        .map(|(a, b)| (0..4).map(|k| (a[k] - b[k]).abs()).sum::<f32>() / 4.0)
        .sum::<f32>()
        / traced.px.len() as f32;
    assert!(apart < 0.002, "the traced picture is {apart} from REYES's");
}

/// `"samples"` and `"samplecone"` of `trace()` and `transmission()` (`testsuite/rays/blur`):
/// 256 rays from one point over a cone of half-angle 0.8 meet a disk that fills the cone
/// up to `atan(0.5)`: the share of the cone's solid angle it covers comes back as white
/// from `trace()` and is taken from the light `transmission()` lets through; a cone
/// inside the disk's is all white. Within 0.015: the rays are stratified (a few of 256
/// either way) and the disk is met as some twenty facets, its area 1.6% short.
#[test]
fn sampled_rays_spread_evenly_over_their_cone() {
    let out = render("rays/blur");
    let share = (1.0 - 0.5f32.atan().cos()) / (1.0 - 0.8f32.cos());
    for (picture, want) in [
        ("traced.tif", share),
        ("shadowed.tif", 1.0 - share),
        ("narrow.tif", 1.0),
    ] {
        let p = read_float_tiff(&out.join(picture));
        assert_eq!((p.w, p.h), (8, 8));
        check(&p.px, p.w, 0.015, |_, _| [want, want, want, 1.0]);
    }
}

/// `trace()` goes on past a surface that lets light through (`testsuite/rays/continuation`):
/// through the half-transparent green it brings back the green over half the red wall
/// behind, beside it the red alone (the colours shaded at a window's points, so a
/// micropolygon either side of the green's edge at x = 16 blends them).
#[test]
fn traced_rays_go_on_through_what_lets_light_through() {
    let out = render("rays/continuation");
    let p = read_float_tiff(&out.join("continuation.tif"));
    assert_eq!((p.w, p.h), (32, 24));
    for (i, px) in p.px.iter().enumerate() {
        let want = match i % p.w {
            0..=14 => [0.5, 0.5, 0.0, 1.0],
            18.. => [1.0, 0.0, 0.0, 1.0],
            _ => continue,
        };
        for k in 0..4 {
            assert!(
                (px[k] - want[k]).abs() < 1e-5,
                "pixel {i} channel {k}: {} where {} was expected",
                px[k],
                want[k]
            );
        }
    }
}

/// `shadow("raytrace", ...)` with a `"blur"` (`testsuite/rays/shadowblur`): the wall is
/// dark where the whole cone of rays back to the light meets the half-plane, lit where none
/// does, and as lit either side of the edge as the other is dark, the penumbra between
/// `x = ±tan 0.5`.
#[test]
fn a_blurred_raytraced_shadow_has_a_penumbra_as_wide_as_its_cone() {
    let out = render("rays/shadowblur");
    let p = read_float_tiff(&out.join("shadowblur.tif"));
    assert_eq!((p.w, p.h), (64, 48));
    // The wall's x at a pixel's centre (z = 10, fov 40).
    let wall_x = |x: usize| {
        ((x as f32 + 0.5) / 32.0 - 1.0) * (64.0 / 48.0) * 20f32.to_radians().tan() * 10.0
    };
    let (edge, half_pixel) = (0.5f32.tan(), wall_x(1) - wall_x(0));
    for (i, px) in p.px.iter().enumerate() {
        let x = wall_x(i % p.w);
        if x < -edge - half_pixel {
            assert_eq!(px[0], 0.0, "pixel {i} in the shadow");
        } else if x > edge + half_pixel {
            assert!((px[0] - 1.0).abs() < 1e-5, "pixel {i} lit: {}", px[0]);
        }
    }
    // Either side of the edge, at `x = ±half_pixel`, the cone's symmetry lets through
    // what the other side loses: the two columns' means sum to 1, within the noise of 64
    // rays a point over 48 rows (a pixel strays by up to 0.17).
    let mean = |x: usize| p.px.chunks(p.w).map(|row| row[x][0]).sum::<f32>() / p.h as f32;
    let sum = mean(31) + mean(32);
    assert!((sum - 1.0).abs() < 0.05, "the edge's columns sum to {sum}");
    // A pixel and a half either side (x = ±0.23, within the penumbra), partly lit.
    let (dim, bright) = (mean(30), mean(33));
    assert!(0.05 < dim && dim < 0.45, "left of the edge {dim}");
    assert!(0.55 < bright && bright < 0.95, "right of the edge {bright}");
}
