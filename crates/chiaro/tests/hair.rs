//! A head of hair: 100,000 cubic `Curves` of varying width in one request, grown over the
//! upper half of a sphere and bending down (the bench's `hair_100k` at a quarter of its
//! size), rendered by the `chiaro` binary. The RIB is written by the test (12 MB of
//! numbers are not kept in the repository), from a fixed sequence of pseudo-random
//! numbers, so every run draws the same hairs.

mod common;

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use common::read_float_tiff;

/// The scene: a matte sphere of radius 1 seen from 5 units away, 30 degrees wide, and
/// the hairs, rooted at `z` in [0, 1], 0.25 to 0.4 long, tapering from 0.006 to 0.001,
/// brown.
fn scene(hairs: usize) -> String {
    let mut state: u64 = 11;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut rib = String::from(
        "Display \"hair.tif\" \"file\" \"rgba\"\nQuantize \"rgba\" 0 0 0 0\nFormat 256 192 1\nPixelSamples 4 4\n\
         Projection \"perspective\" \"fov\" 30\nTranslate 0 -0.2 5\nRotate -110 1 0 0\nWorldBegin\n\
         LightSource \"distantlight\" 1 \"from\" [-1 2 -2] \"to\" [0 0 0]\nSurface \"matte\"\nColor [0.5 0.5 0.5]\n\
         Sphere 1 -1 1 360\nBasis \"bezier\" 3 \"bezier\" 3\nColor [0.45 0.3 0.15]\nCurves \"cubic\" [",
    );
    rib.push_str(&" 4".repeat(hairs));
    rib.push_str(" ] \"nonperiodic\"\n\"P\" [");
    for _ in 0..hairs {
        let (z, a) = (next(), next() * std::f32::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        let length = 0.25 + 0.15 * next();
        for k in 0..4 {
            let t = length * k as f32 / 3.0;
            let _ = write!(
                rib,
                " {:.4} {:.4} {:.4}",
                r * a.cos() * (1.0 + t),
                r * a.sin() * (1.0 + t),
                z * (1.0 + t) - 0.8 * t * t
            );
        }
    }
    rib.push_str(" ]\n\"varying float width\" [");
    rib.push_str(&" 0.006 0.001".repeat(hairs));
    rib.push_str(" ]\nWorldEnd\n");
    rib
}

#[test]
fn a_hundred_thousand_hairs_render_in_one_request() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("hair");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("hair.rib"), scene(100_000)).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(["render", "-o"])
        .arg(&dir)
        .arg(dir.join("hair.rib"))
        .output()
        .expect("chiaro runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && stderr.is_empty(), "{stderr}");
    let p = read_float_tiff(&dir.join("hair.tif"));
    assert_eq!((p.w, p.h), (256, 192));
    let at = |x: usize, y: usize| p.px[y * p.w + x];
    // The sphere is 95 pixels to the unit across (5 units away in a 30-degree view 256
    // pixels wide), its middle 19 pixels below the frame's: the hair, rooted on the half
    // tilted up towards the eye, is thick and brown over the top of the head and stops
    // a few pixels above it (the tips bend down); the bottom of the sphere, where none
    // grows, is bare grey; the frame's corners are empty.
    let band: f32 = (108..148).map(|x| at(x, 42)[3]).sum::<f32>() / 40.0;
    assert!(
        band > 0.99,
        "the hair over the head covers {band} of its band"
    );
    let (hair, bare) = (at(128, 42), at(128, 175));
    assert!(
        hair[0] > 1.4 * hair[1] && hair[1] > 1.4 * hair[2],
        "{hair:?}"
    );
    assert!(
        (bare[0] - bare[2]).abs() < 1e-3 && bare[0] > 0.2,
        "{bare:?}"
    );
    assert_eq!(at(128, 10)[3], 0.0);
    for (x, y) in [(2, 2), (253, 2), (2, 189), (253, 189)] {
        assert_eq!(at(x, y)[3], 0.0, "({x}, {y})");
    }
}

/// `examples/hairyhead`, the tutorial's §4.5: a NURBS scalp baked into maps of its
/// positions and normals over its (s, t) (`bake.rib`, BakeAIR's `bakemap_P` and
/// `bakemap_N`), then grown with
/// 14,400 hairs by the procedure shader `growhair` from those maps (`hair.rib`), each pass
/// rendered by the binary in a copy of the folder.
#[test]
fn the_hairy_head_example_bakes_its_scalp_and_grows_hair_from_the_maps() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/hairyhead");
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("hairyhead");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(&example).unwrap().flatten() {
        std::fs::copy(entry.path(), dir.join(entry.file_name())).unwrap();
    }
    for pass in ["bake.rib", "hair.rib"] {
        let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
            .arg("render")
            .arg(pass)
            .current_dir(&dir)
            .output()
            .expect("chiaro runs");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success() && stderr.is_empty(), "{pass}: {stderr}");
    }
    // The dome's top, its middle (u = v = ½): (0, 0.525, 0) of its Bézier points, facing up.
    let (positions, normals) = (
        read_float_tiff(&dir.join("headP.tif")),
        read_float_tiff(&dir.join("headN.tif")),
    );
    let (p, n) = (positions.px[64 * 128 + 64], normals.px[64 * 128 + 64]);
    assert!(
        p[0].abs() < 0.02 && (p[1] - 0.525).abs() < 0.01 && p[2].abs() < 0.02,
        "{p:?}"
    );
    assert!(n[1] > 0.99, "{n:?}");
    // Most of what the picture shows is hair (root to tip, dark brown to straw: red and
    // green alike, little blue), not the pink scalp under it.
    let picture = read_float_tiff(&dir.join("hairyhead.tif"));
    let seen: Vec<_> = picture.px.iter().filter(|c| c[3] > 0.99).collect();
    let hair = seen
        .iter()
        .filter(|c| (c[0] - c[1]).abs() < 0.2 * c[0] && c[2] < 0.6 * c[0])
        .count();
    assert!(
        seen.len() > 20_000 && hair * 10 > seen.len() * 8,
        "{hair} of {}",
        seen.len()
    );
}
