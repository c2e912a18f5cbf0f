//! Baking (`testsuite/bake/`), rendered by the `chiaro` binary as a user would: a sphere's
//! positions, normals and shaded colour baked over its (s, t) in BakeAIR's words, then read
//! back as textures by a second frame at each point it shows.

mod common;
mod rendered;

use std::path::Path;
use std::process::Command;

use common::read_float_tiff;

/// The value at fraction `q` of `values` sorted.
fn percentile(values: &[f32], q: f32) -> f32 {
    let mut v = values.to_vec();
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f32 * q) as usize]
}

#[test]
fn baked_maps_read_back_as_textures_give_the_values_where_the_primitive_is() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testsuite/bake");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bake");
    let stderr = rendered::render(&dir.join("scene.rib"), &dir.join("shaders"), &out);
    assert!(stderr.is_empty(), "{stderr}");
    // The map itself: the sphere's object space, s running round from +x, t from the
    // south pole; at s = 1/4 on the equator the point and its normal are (0, 1, 0).
    let p = read_float_tiff(&out.join("ballP.tif"));
    let n = read_float_tiff(&out.join("ballN.tif"));
    assert_eq!((p.w, p.h), (256, 256));
    let (at, normal) = (p.px[128 * 256 + 64], n.px[128 * 256 + 64]);
    assert!((at[1] - 1.0).abs() < 1e-3 && at[0].abs() < 0.02, "{at:?}");
    assert!((normal[1] - 1.0).abs() < 1e-3, "{normal:?}");
    // Read back where the sphere is seen: the seam and the poles, where a look-up's
    // footprint takes in far places of the map, are the few pixels left out.
    let back = read_float_tiff(&out.join("readback.tif"));
    let seen: Vec<[f32; 4]> = back.px.into_iter().filter(|c| c[3] > 0.99).collect();
    assert!(seen.len() > 900, "{} pixels on the sphere", seen.len());
    let channel = |k: usize| seen.iter().map(|c| c[k]).collect::<Vec<f32>>();
    let (distance, colour, cosine) = (channel(0), channel(1), channel(2));
    // Within the texture filter's blur of a 256-texel map seen 64 pixels across.
    assert!(
        percentile(&distance, 0.5) < 0.001 && percentile(&distance, 0.95) < 0.002,
        "positions baked {} / {} from the points",
        percentile(&distance, 0.5),
        percentile(&distance, 0.95)
    );
    assert!(
        percentile(&colour, 0.5) < 0.006 && percentile(&colour, 0.9) < 0.015,
        "colours baked {} / {} from the pattern",
        percentile(&colour, 0.5),
        percentile(&colour, 0.9)
    );
    assert!(
        percentile(&cosine, 0.02) > 0.9999,
        "normals {}",
        percentile(&cosine, 0.02)
    );
}

/// Runs the `chiaro` binary in `out` with `args`; what it reported, which must be nothing.
fn chiaro(out: &Path, args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(args)
        .current_dir(out)
        .output()
        .expect("chiaro runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success() && stderr.is_empty(),
        "{args:?}: {stderr}"
    );
}

#[test]
fn bake_and_txmake_bake_make_a_texture_of_what_the_shader_gave() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testsuite/bake");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bake-prman");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let shaders = format!("{}:&", dir.join("shaders").display());
    let scene = |name: &str| dir.join(name).display().to_string();
    let render = |rib: &str| {
        chiaro(
            &out,
            &["render", "--shaders", &shaders, "-o", ".", &scene(rib)],
        );
    };
    render("scene.rib");
    render("bake.rib");
    chiaro(
        &out,
        &["txmake", "-bake", "128", "ball.bake", "ballbake.tex"],
    );
    render("readbake.rib");
    let back = read_float_tiff(&out.join("readbake.tif"));
    let colour: Vec<f32> = back
        .px
        .iter()
        .filter(|c| c[3] > 0.99)
        .map(|c| c[1])
        .collect();
    assert!(colour.len() > 900, "{} pixels on the sphere", colour.len());
    // The camera's shading points are about a texel apart: within their spacing.
    assert!(
        percentile(&colour, 0.5) < 0.008 && percentile(&colour, 0.9) < 0.02,
        "colours baked {} / {} from the pattern",
        percentile(&colour, 0.5),
        percentile(&colour, 0.9)
    );
}
