//! `shared/bench/embree/embree_limit.c` in Chiaro's BVH: one thread, one build of its height
//! field, 4 M coherent and 4 M incoherent closest-hit rays, printed as the C program prints
//! them, so the two can be run by turns and their ratios taken pair by pair. On a shared
//! machine whose speed moves by a third from one minute to the next, that is the only
//! ratio that means anything (criterion's runs of `benches/rays.rs` are minutes apart from
//! the C program's).
//!
//! ```sh
//! cargo build --release -p chiaro-bvh --example embree_twin
//! for i in 1 2 3 4 5; do target/release/examples/embree_twin; ./embree_limit; done
//! ```
//!
//! `embree_twin grid` measures the same quads given as a grid (`Geometry::Grids`).

#[path = "../benches/shared/height_field.rs"]
mod height_field;

use std::time::Instant;

use height_field::{coherent, commit_as, incoherent, Lcg};

/// Rays of each kind, as the C program casts.
const RAYS: usize = 4_000_000;

fn main() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool of one");
    // `grid`: the height field as one grid of quads (`Geometry::Grids`), as the renderer
    // gives its own; the C program gives Embree triangles.
    let grid = std::env::args().nth(1).as_deref() == Some("grid");
    let begun = Instant::now();
    let accel = one.install(|| commit_as(grid));
    let build = begun.elapsed().as_secs_f64();
    let mut g = Lcg(1);
    for kind in ["coherent", "incoherent"] {
        let begun = Instant::now();
        let hits = (0..RAYS)
            .filter(|&r| {
                let ray = if kind == "coherent" {
                    coherent(r)
                } else {
                    incoherent(&mut g)
                };
                accel.intersect(&ray).is_some()
            })
            .count();
        let seconds = begun.elapsed().as_secs_f64();
        println!(
            "{kind}: {:.1} Mrays/s (hit {:.2})",
            RAYS as f64 / seconds / 1e6,
            hits as f64 / RAYS as f64
        );
    }
    println!("build 1M triangles: {build:.3} s");
}
