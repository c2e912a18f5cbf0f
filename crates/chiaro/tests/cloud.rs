//! Point clouds (`testsuite/cloud/`), rendered by the `chiaro` binary as a user would:
//! `bake3d()` writes them, `texture3d()` reads them back, and point-based `occlusion()`
//! and `indirectdiffuse()` take them for the scene.

mod common;
mod rendered;

use std::path::{Path, PathBuf};

use chiaro_render::cloud::file::Cloud;
use common::read_float_tiff;

/// The value at fraction `q` of `values` sorted.
fn percentile(values: &[f32], q: f32) -> f32 {
    let mut v = values.to_vec();
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f32 * q) as usize]
}

/// Renders `rib` of `testsuite/cloud/` into a fresh folder named `out`, which is given
/// back; it must report nothing.
fn render(rib: &str, out: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testsuite/cloud");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(out);
    let stderr = rendered::render(&dir.join(rib), &dir.join("shaders"), &out);
    assert!(stderr.is_empty(), "{stderr}");
    out
}

#[test]
fn baked_clouds_cover_the_whole_surface_and_read_back_its_values() {
    let out = render("texture3d.rib", "cloud-texture3d");
    let middles = Cloud::read(&out.join("middles.ptc")).unwrap();
    let points = Cloud::read(&out.join("points.ptc")).unwrap();
    // The sphere's area, 4π: from the micropolygons' own areas, and from the discs of the
    // radii bake3d gives points of its own.
    let (area, _) = middles.channel("_area").unwrap();
    let baked: f32 = middles.points().map(|f| f[area]).sum();
    let discs: f32 = points
        .points()
        .map(|f| std::f32::consts::PI * f[6] * f[6])
        .sum();
    let sphere = 4.0 * std::f32::consts::PI;
    assert!((baked / sphere - 1.0).abs() < 0.02, "areas sum to {baked}");
    assert!((discs / sphere - 1.0).abs() < 0.03, "discs sum to {discs}");
    // Culling off: the far side (world z > 0, the sphere's middle at z = 0) is baked as
    // fully as the near.
    let far = middles.points().filter(|f| f[2] > 0.0).count() as f32;
    assert!(
        (far / middles.len() as f32 - 0.5).abs() < 0.05,
        "{far} of {} on the far side",
        middles.len()
    );
    assert_eq!(
        points.channels.len(),
        1,
        "only the channel displaychannels names"
    );
    // Read back from behind: where the first camera did not look.
    let back = read_float_tiff(&out.join("readback.tif"));
    let seen: Vec<[f32; 4]> = back.px.into_iter().filter(|c| c[3] > 0.99).collect();
    assert!(seen.len() > 900, "{} pixels on the sphere", seen.len());
    let error: Vec<f32> = seen.iter().map(|c| c[0]).collect();
    assert!(
        seen.iter().all(|c| c[1] == 1.0),
        "texture3d() found points everywhere"
    );
    assert!(
        percentile(&error, 0.5) < 0.003 && percentile(&error, 1.0) < 0.02,
        "values read back {} / {} from the pattern",
        percentile(&error, 0.5),
        percentile(&error, 1.0)
    );
}

#[test]
fn point_based_occlusion_beside_a_wall_is_its_form_factor_as_rays_find_it() {
    let out = render("wall.rib", "cloud-wall");
    let picture = read_float_tiff(&out.join("walloccluded.tif"));
    assert_eq!((picture.w, picture.h), (80, 8));
    // Along the middle row, x = d from the wall's foot: the strip's form factor.
    let mut worst: (f32, f32) = (0.0, 0.0);
    for i in 2..80 {
        let d = (i as f32 + 0.5) / 20.0;
        let want = 0.5 * (1.0 - d / (d * d + 1.0).sqrt());
        let [cloud, rays, ..] = picture.px[4 * 80 + i];
        worst.0 = worst.0.max((cloud - want).abs());
        worst.1 = worst.1.max((cloud - rays).abs());
    }
    // Rays take 256 samples: their noise is about 0.01.
    assert!(
        worst.0 < 0.015 && worst.1 < 0.04,
        "point-based occlusion off its form factor by {} at most, off the rays' by {}",
        worst.0,
        worst.1
    );
    // At the wall's foot (0.025 away), half the hemisphere within the discs' size.
    let foot = picture.px[4 * 80][0];
    assert!((foot - 0.5).abs() < 0.12, "{foot} at the foot");
}

#[test]
fn point_based_colour_bleeding_inside_a_glowing_sphere_is_its_glow() {
    let out = render("furnace.rib", "cloud-furnace");
    let picture = read_float_tiff(&out.join("furnace.tif"));
    for px in &picture.px {
        for (got, want) in px.iter().zip([1.0, 0.5, 0.25, 1.0]) {
            assert!((got - want).abs() < 0.03 * want, "{px:?}");
        }
    }
}
