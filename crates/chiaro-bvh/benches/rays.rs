//! The measurements of `shared/bench/embree/embree_limit.c`, for a ratio against Embree
//! taken in the same minute: one thread, its height field and rays
//! (`shared/height_field.rs`); the build time and closest-hit rays a second, coherent and
//! incoherent; then the same for its quads given as a grid (`Geometry::Grids`), as the
//! renderer gives its diced grids. `examples/embree_twin.rs` measures as the C program
//! does, one run of each, to alternate with it.

#[path = "shared/height_field.rs"]
mod height_field;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use height_field::{coherent, commit_as, incoherent, Lcg};

/// Rays per measured batch.
const BATCH: usize = 100_000;

fn rays(c: &mut Criterion) {
    let mut group = c.benchmark_group("bvh");
    group.sample_size(10);
    // One thread, as the Embree program measures; then all of them, as the renderer builds.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    // The C program's triangles, then the same quads as a grid, as the renderer gives them.
    let forms = [("triangles", false), ("grid", true)];
    for (form, grid) in forms {
        group.bench_function(format!("build_1m_{form}"), |b| {
            b.iter(|| one.install(|| commit_as(grid)))
        });
        group.bench_function(format!("build_1m_{form}_all_threads"), |b| {
            b.iter(|| commit_as(grid))
        });
    }
    group.throughput(Throughput::Elements(BATCH as u64));
    for (form, grid) in forms {
        let accel = commit_as(grid);
        let mut next = 0;
        group.bench_function(format!("coherent_closest_hit_{form}"), |b| {
            b.iter(|| {
                let mut hits = 0;
                for _ in 0..BATCH {
                    hits += usize::from(accel.intersect(&coherent(next)).is_some());
                    next = (next + 1) % 4_000_000;
                }
                hits
            })
        });
        let mut g = Lcg(1);
        group.bench_function(format!("incoherent_closest_hit_{form}"), |b| {
            b.iter(|| {
                (0..BATCH)
                    .filter(|_| accel.intersect(&incoherent(&mut g)).is_some())
                    .count()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, rays);
criterion_main!(benches);
