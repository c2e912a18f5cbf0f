//! Scenes of retained geometry (`testsuite/instancing/`): objects defined with
//! `ObjectBegin`, read from archives and instanced with the attributes and transformation
//! of the instance, rendered by the `chiaro` binary as a user would and checked against
//! the pixels their scenes' comments work out.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{read_float_tiff, Picture};

/// Renders a scene into a fresh folder; returns the folder and how the renderer ended.
fn render(name: &str) -> (PathBuf, Output) {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testsuite/instancing")
        .join(name);
    let out: PathBuf = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("instancing")
        .join(name);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(["render", "-o"])
        .arg(&out)
        .arg(scene.join("scene.rib"))
        .output()
        .expect("chiaro runs");
    (out, o)
}

/// Renders a scene that must report nothing; returns its one picture, named after it.
fn render_quietly(name: &str) -> Picture {
    let (out, o) = render(name);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && stderr.is_empty(), "{name}: {stderr}");
    read_float_tiff(&out.join(format!("{name}.tif")))
}

impl Picture {
    fn at(&self, x: usize, y: usize) -> [f32; 4] {
        self.px[y * self.w + x]
    }

    /// Every pixel is `colour(x, y)` with coverage 1, or empty where that is `None`.
    fn is(&self, name: &str, colour: impl Fn(usize, usize) -> Option<[f32; 3]>) {
        for y in 0..self.h {
            for x in 0..self.w {
                let want = colour(x, y).map_or([0.0; 4], |[r, g, b]| [r, g, b, 1.0]);
                let got = self.at(x, y);
                assert!(
                    got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-5),
                    "{name}: pixel ({x}, {y}) is {got:?}, not {want:?}"
                );
            }
        }
    }
}

/// Whether a pixel lies in the pixel rectangle `x0..x1 × y0..y1`.
fn within(x: usize, y: usize, (x0, x1): (usize, usize), (y0, y1): (usize, usize)) -> bool {
    (x0..x1).contains(&x) && (y0..y1).contains(&y)
}

#[test]
fn an_object_of_two_squares_instanced_three_times_takes_each_instances_place_and_colour() {
    let p = render_quietly("three_squares");
    let pair = |x, y, (ax, bx): (usize, usize), rows| {
        within(x, y, (ax, ax + 8), rows) || within(x, y, (bx, bx + 8), rows)
    };
    p.is("three_squares", |x, y| {
        if pair(x, y, (8, 24), (8, 16)) {
            Some([1.0, 0.0, 0.0])
        } else if pair(x, y, (8, 24), (32, 40)) {
            Some([0.0, 1.0, 0.0])
        } else if pair(x, y, (24, 40), (48, 56)) {
            Some([0.0, 0.0, 1.0])
        } else {
            None
        }
    });
}

#[test]
fn an_instance_in_its_own_attribute_block_uses_its_own_surface_and_a_string_handle() {
    let p = render_quietly("own_surface");
    p.is("own_surface", |x, y| {
        if within(x, y, (24, 40), (24, 40)) {
            Some([1.0, 0.5, 0.0])
        } else if within(x, y, (8, 56), (24, 40)) {
            Some([0.0; 3])
        } else {
            None
        }
    });
}

#[test]
fn an_unknown_handle_is_reported_where_it_is_named_and_draws_nothing() {
    let (out, o) = render("unknown_handle");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("warning[REN0040]: no object has the handle `tiles`: nothing is drawn")
            && stderr.contains("unknown_handle/scene.rib:13:1"),
        "{stderr}"
    );
    let p = read_float_tiff(&out.join("unknown_handle.tif"));
    p.is("unknown_handle", |_, _| None);
}

#[test]
fn an_attribute_inside_a_definition_is_reported_and_the_instances_is_used() {
    let (out, o) = render("misplaced_color");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success()
            && stderr.contains("warning[REN0041]: `Color` inside an object definition is ignored")
            && stderr.contains("misplaced_color/scene.rib:12:5"),
        "{stderr}"
    );
    let p = read_float_tiff(&out.join("misplaced_color.tif"));
    p.is("misplaced_color", |_, _| Some([0.0, 0.0, 1.0]));
}

#[test]
fn an_object_defined_outside_the_frames_outlives_them_and_one_in_a_world_ends_with_it() {
    let (out, o) = render("lifetimes");
    let stderr = String::from_utf8_lossy(&o.stderr);
    let reports: Vec<&str> = stderr.lines().filter(|l| l.contains("[REN")).collect();
    assert_eq!(
        reports,
        ["warning[REN0040]: no object has the handle `world`: nothing is drawn"],
        "{stderr}"
    );
    assert!(
        o.status.success() && stderr.contains("lifetimes/scene.rib:34:1"),
        "{stderr}"
    );
    let first = read_float_tiff(&out.join("lifetimes0001.tif"));
    first.is("frame 1", |_, _| Some([1.0; 3]));
    let second = read_float_tiff(&out.join("lifetimes0002.tif"));
    second.is("frame 2", |x, _| (x < 16).then_some([1.0; 3]));
}

#[test]
fn an_object_read_from_an_archive_is_instanced_by_another_object() {
    let p = render_quietly("archive");
    let columns = |x| [8, 24, 40].iter().any(|c| (*c..c + 8).contains(&x));
    p.is("archive", |x, y| {
        (columns(x) && ((40..48).contains(&y) || (24..32).contains(&y))).then_some([0.0, 1.0, 0.0])
    });
}
