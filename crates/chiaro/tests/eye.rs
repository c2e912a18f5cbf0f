//! Primitives at and around the eye (issue 10: scenes mutated so that a primitive's bound
//! holds the eye split for ever). A piece still crossing the eye plane after
//! `Option "limits" "eyesplits"` splits is culled, with one warning for its primitive; the
//! scenes of `testsuite/eye/` and a sweep of every primitive, displaced and not, across
//! the eye plane must render to the end, quickly, and be right where that can be worked
//! out.

mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{read_float_tiff, Picture};

/// Longer than any of these renders takes even in a debug build, short enough that a hang
/// fails the test rather than the whole run.
const DEADLINE: Duration = Duration::from_secs(120);

fn suite(scene: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testsuite/eye")
        .join(scene)
}

/// Renders `rib` (with the shaders of `testsuite/eye/torus_displaced`) into a fresh folder
/// named `folder`, killing it past the deadline; returns the folder and its one-line
/// diagnostics.
fn render(rib: &Path, folder: &str) -> (PathBuf, String) {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("eye")
        .join(folder);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let shaders = format!("{}:&", suite("torus_displaced").join("shaders").display());
    let log = out.join("stderr.txt");
    let mut child = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args([
            "render",
            "--diagnostics",
            "short",
            "--shaders",
            &shaders,
            "-o",
        ])
        .arg(&out)
        .arg(rib)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .expect("chiaro runs");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{} did not end in {DEADLINE:?}", rib.display());
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let stderr = std::fs::read_to_string(&log).unwrap();
    assert!(status.success(), "{}: {stderr}", rib.display());
    (out, stderr)
}

/// The warnings of a scene of `testsuite/eye`, with the path before `scene.rib` taken
/// off.
fn lines(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .map(|l| l[l.find("scene.rib").unwrap_or(0)..].to_owned())
        .collect()
}

impl Picture {
    /// The sum of the pixels' coverage: the area covered, in pixels.
    fn area(&self) -> f32 {
        self.px.iter().map(|p| p[3]).sum()
    }

    /// Whether every pixel is wholly covered.
    fn is_full(&self) -> bool {
        self.area() == (self.w * self.h) as f32
    }
}

/// The warning of a primitive drawn at `line` of `scene.rib`, culled at the eye-split
/// limit.
fn culled(line: usize, what: &str, pieces: usize, splits: u32) -> String {
    format!(
        "scene.rib:{line}:1: warning[REN0050]: `{what}` crosses the eye plane where it can be seen: {pieces} pieces of it still crossing after {splits} splits are not drawn (`Option \"limits\" \"eyesplits\"`)"
    )
}

#[test]
fn a_disk_through_the_eye_ends_and_one_just_in_front_fills_the_view() {
    let (out, stderr) = render(&suite("disk_through").join("scene.rib"), "disk_through");
    assert_eq!(lines(&stderr), [culled(24, "Disk", 16, 10)]);
    let frame = |n: usize| read_float_tiff(&out.join(format!("disk_through{n:04}.tif")));
    assert!(frame(3).is_full());
    let areas: Vec<f32> = (1..=5).map(|n| frame(n).area()).collect();
    assert_eq!([areas[0], areas[1], areas[3]], [0.0; 3], "{areas:?}");
    // π 9.6², to the 16 samples of a pixel along the rim.
    let disk = std::f32::consts::PI * 9.6 * 9.6;
    assert!((areas[4] - disk).abs() < 2.0, "{areas:?}, not {disk}");
}

#[test]
fn a_patch_with_a_control_point_far_out_ends_and_is_drawn_where_it_is_in_front() {
    let (out, stderr) = render(
        &suite("patch_far_point").join("scene.rib"),
        "patch_far_point",
    );
    assert_eq!(lines(&stderr), [culled(25, "Patch", 4, 10)]);
    let frame = |n: usize| read_float_tiff(&out.join(format!("patch_far_point{n:04}.tif")));
    // The sheet the far point pulls across the view covers all of it but a corner.
    let first = frame(1).area();
    assert!(first > 0.95 * 1024.0, "frame 1 covers {first} pixels");
    assert_eq!(frame(2).area(), 0.0);
}

#[test]
fn a_displaced_torus_around_the_eye_ends_in_little_memory() {
    let (out, stderr) = render(
        &suite("torus_displaced").join("scene.rib"),
        "torus_displaced",
    );
    assert_eq!(lines(&stderr), [culled(13, "Torus", 400, 10)]);
    assert_eq!(
        read_float_tiff(&out.join("torus_displaced.tif")).area(),
        0.0
    );
}

/// Writes `rib` as `scene.rib` of a scratch folder and renders it there.
fn render_text(folder: &str, rib: &str) -> (PathBuf, String) {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("eye-scenes")
        .join(folder);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.rib"), rib).unwrap();
    render(&dir.join("scene.rib"), folder)
}

#[test]
fn the_eye_split_limit_is_the_scenes_within_reach() {
    let disk = "Format 32 32 1\nProjection \"perspective\" \"fov\" [90]\n\
                Display \"disk.tif\" \"file\" \"rgba\"\nWorldBegin\nRotate 30 1 0 0\n\
                Disk 0 0.6 360\nWorldEnd\n";
    let (_, stderr) = render_text(
        "eyesplits_2",
        &format!("Option \"limits\" \"eyesplits\" [2]\n{disk}"),
    );
    assert_eq!(lines(&stderr), [culled(7, "Disk", 4, 2)]);
    let (_, stderr) = render_text(
        "eyesplits_40",
        &format!("Option \"limits\" \"eyesplits\" [40]\n{disk}"),
    );
    let found = lines(&stderr);
    assert_eq!(
        found[0],
        "scene.rib:1:1: warning[REN0051]: `Option \"limits\" \"eyesplits\" [40]` is outside 0 to 16 (each eye split can double the pieces to plan): 16 are taken"
    );
    assert!(
        found[1].contains("after 16 splits are not drawn") && found.len() == 2,
        "{found:?}"
    );
}

/// Every primitive the renderer draws, with the depths its object space spans.
const PRIMITIVES: &[(&str, &str, f32, f32)] = &[
    ("sphere", "Sphere 1 -1 1 360", -1.0, 1.0),
    ("cone", "Cone 1 1 360", 0.0, 1.0),
    ("cylinder", "Cylinder 1 -1 1 360", -1.0, 1.0),
    ("hyperboloid", "Hyperboloid 1 0 -1 0 1 1 360", -1.0, 1.0),
    ("paraboloid", "Paraboloid 1 0 1 360", 0.0, 1.0),
    ("disk", "Disk 0 1 360", 0.0, 0.0),
    ("torus", "Torus 1 0.5 0 360 360", -0.5, 0.5),
    (
        "bilinear",
        "Patch \"bilinear\" \"P\" [-1 -1 -0.5  1 -1 0.5  -1 1 -0.5  1 1 0.5]",
        -0.5,
        0.5,
    ),
    (
        "bicubic",
        "Patch \"bicubic\" \"P\" [-1 -1 -0.5  -0.3 -1 0  0.3 -1 0  1 -1 0.5  -1 -0.3 0  -0.3 -0.3 0.5  0.3 -0.3 -0.5  1 -0.3 0  -1 0.3 0  -0.3 0.3 -0.5  0.3 0.3 0.5  1 0.3 0  -1 1 0.5  -0.3 1 0  0.3 1 0  1 1 -0.5]",
        -0.5,
        0.5,
    ),
    (
        "patchmesh",
        "PatchMesh \"bilinear\" 3 \"nonperiodic\" 3 \"nonperiodic\" \"P\" [-1 -1 -0.5  0 -1 0  1 -1 0.5  -1 0 -0.5  0 0 0  1 0 0.5  -1 1 -0.5  0 1 0  1 1 0.5]",
        -0.5,
        0.5,
    ),
    (
        "bicubic patchmesh",
        "Basis \"catmull-rom\" 1 \"catmull-rom\" 1 PatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [-1 -1 0  -0.5 -1 0.3  0 -1 -0.3  0.5 -1 0.3  1 -1 0  -1 -0.3 0.3  -0.5 -0.3 -0.3  0 -0.3 0.3  0.5 -0.3 -0.3  1 -0.3 0.3  -1 0.3 -0.3  -0.5 0.3 0.3  0 0.3 -0.3  0.5 0.3 0.3  1 0.3 -0.3  -1 1 0  -0.5 1 0.3  0 1 -0.3  0.5 1 0.3  1 1 0]",
        -0.5,
        0.5,
    ),
    (
        "polygon",
        "Polygon \"P\" [-1 -1 -0.5  1 -1 0.5  1 1 0.5  -1 1 -0.5]",
        -0.5,
        0.5,
    ),
    (
        "general polygon",
        "GeneralPolygon [4 4] \"P\" [-1 -1 -0.5  1 -1 0.5  1 1 0.5  -1 1 -0.5  -0.5 -0.5 -0.25  -0.5 0.5 -0.25  0.5 0.5 0.25  0.5 -0.5 0.25]",
        -0.5,
        0.5,
    ),
    (
        "points polygons",
        "PointsPolygons [3 3] [0 1 2  0 2 3] \"P\" [-1 -1 -0.5  1 -1 0.5  1 1 0.5  -1 1 -0.5]",
        -0.5,
        0.5,
    ),
    (
        "points general polygons",
        "PointsGeneralPolygons [2] [4 4] [0 1 2 3  4 5 6 7] \"P\" [-1 -1 -0.5  1 -1 0.5  1 1 0.5  -1 1 -0.5  -0.5 -0.5 -0.25  -0.5 0.5 -0.25  0.5 0.5 0.25  0.5 -0.5 0.25]",
        -0.5,
        0.5,
    ),
    ("instance", "ObjectInstance \"ball\"", -1.0, 1.0),
];

/// Where a primitive is put along the view: wholly behind the eye, with the eye halfway
/// through its depths, its nearest depth 0.0001 in front of the eye, and 2 in front.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Depth {
    Behind,
    Through,
    Touching,
    Front,
}

impl Depth {
    /// How far along z to move a primitive spanning the depths `lo` to `hi`.
    fn shift(self, lo: f32, hi: f32) -> f32 {
        match self {
            Depth::Behind => -1.0 - hi,
            Depth::Through => -0.5 * (lo + hi),
            Depth::Touching => 1e-4 - lo,
            Depth::Front => 2.0 - lo,
        }
    }
}

/// One frame of the sweep.
struct Case {
    name: &'static str,
    displaced: bool,
    depth: Depth,
    /// The line of its primitive in the scene.
    line: usize,
}

/// The sweep as one scene of a frame per case, and its cases.
fn sweep(projection: &str) -> (String, Vec<Case>) {
    let mut rib = format!(
        "Format 32 32 1\nPixelSamples 2 2\nQuantize \"rgba\" 0 0 0 0\n{projection}\n\
         ObjectBegin \"ball\"\nSphere 1 -1 1 360\nObjectEnd\n"
    );
    let mut cases = Vec::new();
    for &(name, request, lo, hi) in PRIMITIVES {
        for displaced in [false, true] {
            for depth in [Depth::Behind, Depth::Through, Depth::Touching, Depth::Front] {
                let n = cases.len() + 1;
                let _ = write!(
                    rib,
                    "FrameBegin {n}\nDisplay \"case#.tif\" \"file\" \"rgba\"\nWorldBegin\n"
                );
                if displaced {
                    rib.push_str(
                        "Attribute \"displacementbound\" \"sphere\" [0.5]\n\
                         Displacement \"myDisplacement\"\n",
                    );
                }
                let _ = writeln!(rib, "Translate 0 0 {}", depth.shift(lo, hi));
                cases.push(Case {
                    name,
                    displaced,
                    depth,
                    line: rib.lines().count() + 1,
                });
                let _ = write!(rib, "{request}\nWorldEnd\nFrameEnd\n");
            }
        }
    }
    (rib, cases)
}

/// Renders the sweep under a projection; returns its cases, each with its picture and
/// whether pieces of it were culled at the eye-split limit.
fn render_sweep(folder: &str, projection: &str) -> Vec<(Case, Picture, bool)> {
    let (rib, cases) = sweep(projection);
    let (out, stderr) = render_text(folder, &rib);
    let warned: Vec<usize> = lines(&stderr)
        .iter()
        .map(|l| {
            assert!(l.contains(": warning[REN0050]: "), "{l}");
            let line = l.split(':').nth(1).and_then(|n| n.parse().ok());
            line.unwrap_or_else(|| panic!("no line in {l}"))
        })
        .collect();
    cases
        .into_iter()
        .enumerate()
        .map(|(k, case)| {
            let picture = read_float_tiff(&out.join(format!("case{:04}.tif", k + 1)));
            let culled = warned.contains(&case.line);
            (case, picture, culled)
        })
        .collect()
}

#[test]
fn every_primitive_across_the_eye_plane_renders_to_the_end() {
    let projection = "Projection \"perspective\" \"fov\" [90]";
    let begun = Instant::now();
    let rendered = render_sweep("sweep_perspective", projection);
    for (case, picture, culled) in &rendered {
        let what = format!(
            "{} {}{:?}",
            case.name,
            if case.displaced { "displaced " } else { "" },
            case.depth
        );
        let area = picture.area();
        match case.depth {
            // Nothing behind the eye is seen, nor split at it.
            Depth::Behind => assert!(area == 0.0 && !culled, "{what}: {area} pixels"),
            // Wholly in front: drawn (the catmull-rom mesh spans only its inner points),
            // and no piece reaches the eye plane.
            Depth::Front => assert!(area > 20.0 && !culled, "{what}: {area} pixels"),
            Depth::Through | Depth::Touching => {}
        }
    }
    let picture = |name: &str, displaced: bool, depth: Depth| {
        rendered
            .iter()
            .find(|(c, ..)| c.name == name && c.displaced == displaced && c.depth == depth)
            .map(|(_, p, _)| p)
            .unwrap()
    };
    // A sphere of radius 1 at 3 in front: the cone of its silhouette has the half-angle
    // asin(1/3), so it is a disk of radius tan(asin(1/3)) = 1/√8 at depth 1, 16/√8
    // pixels: 32π/8 · 8 = 100.5 pixels (to the 4 samples of a pixel along the rim).
    let sphere = 32.0 * std::f32::consts::PI;
    for name in ["sphere", "instance"] {
        let a = picture(name, false, Depth::Front).area();
        assert!((a - sphere).abs() < 4.0, "{name}: {a}, not {sphere}");
    }
    // Seen from its centre or from just in front of it, a sphere fills the view: pieces
    // crossing the eye plane out of view are culled without splitting.
    for depth in [Depth::Through, Depth::Touching] {
        assert!(picture("sphere", false, depth).is_full(), "{depth:?}");
    }
    assert!(picture("sphere", true, Depth::Through).is_full());
    // A disk facing the eye 0.0001 in front of it fills the view too.
    assert!(picture("disk", false, Depth::Touching).is_full());
    // Each frame takes milliseconds; a minute would be a hang cut short.
    let took = begun.elapsed();
    assert!(took < Duration::from_secs(60), "the sweep took {took:?}");
}

#[test]
fn every_primitive_across_the_eye_plane_renders_in_orthographic_without_eye_splits() {
    for (case, picture, culled) in render_sweep("sweep_orthographic", "") {
        let area = picture.area();
        let what = format!("{} {:?}", case.name, case.depth);
        assert!(
            !culled,
            "{what}: culled at the eye plane without a perspective"
        );
        if case.depth == Depth::Behind {
            assert_eq!(area, 0.0, "{what}");
        }
        // Seen along its axis without perspective, a cylinder is a circle of no area.
        if case.depth == Depth::Front && case.name != "cylinder" {
            assert!(area > 20.0, "{what}: {area} pixels");
        }
    }
}
