//! The scene and rays of `shared/bench/embree/embree_limit.c`, shared by the criterion
//! bench (`benches/rays.rs`) and its twin of the C program (`examples/embree_twin.rs`): the
//! 1000 × 500-quad height field `z = 0.2 sin(3x) cos(4y)` over [-5, 5] × [-2.5, 2.5] (1 M
//! triangles), rays in raster order straight down over a 2000 × 2000 grid (coherent, every
//! one hits) and rays of random origin and direction from its linear congruential generator
//! (incoherent, about 70% miss).

use chiaro_bvh::{Accel, Geometry, Ray, Scene};

/// The height field's points, `u` (x) running fastest.
fn points((nu, nv): (u32, u32)) -> Vec<[f32; 3]> {
    let mut positions = Vec::with_capacity(((nu + 1) * (nv + 1)) as usize);
    for j in 0..=nv {
        for i in 0..=nu {
            let x = -5.0 + 10.0 * i as f32 / nu as f32;
            let y = -2.5 + 5.0 * j as f32 / nv as f32;
            positions.push([x, y, 0.2 * (x * 3.0).sin() * (y * 4.0).cos()]);
        }
    }
    positions
}

/// The quads across and down.
const SIZE: (u32, u32) = (1000, 500);

/// The height field as the C program gives it to Embree: triangles.
pub fn height_field() -> Geometry {
    let (nu, nv) = SIZE;
    let mut triangles = Vec::with_capacity((2 * nu * nv) as usize);
    for j in 0..nv {
        for i in 0..nu {
            let a = j * (nu + 1) + i;
            let (b, c, d) = (a + 1, a + nu + 2, a + nu + 1);
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    Geometry::Triangles {
        positions: points(SIZE),
        triangles,
    }
}

/// The same triangles as one grid of quads, as the renderer gives its diced grids.
pub fn height_grid() -> Geometry {
    let (nu, nv) = SIZE;
    Geometry::Grids {
        positions: points(SIZE),
        grids: vec![chiaro_bvh::Grid { first: 0, nu, nv }],
    }
}

/// The height field committed (on the calling thread pool), as triangles or as a grid.
pub fn commit_as(grid: bool) -> Accel {
    let mut scene = Scene::new();
    scene.attach(if grid { height_grid() } else { height_field() });
    scene.commit()
}

/// The C program's generator: `rng = rng * 1664525 + 1013904223`, 24 bits to [0, 1).
pub struct Lcg(pub u32);

impl Lcg {
    pub fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (self.0 >> 8) as f32 * (1.0 / 16_777_216.0)
    }
}

/// Ray `r` of the coherent set.
pub fn coherent(r: usize) -> Ray {
    let (px, py) = ((r % 2000) as f32, ((r / 2000) % 2000) as f32);
    Ray::new(
        [
            -5.0 + 10.0 * (px + 0.5) / 2000.0,
            -2.5 + 5.0 * (py + 0.5) / 2000.0,
            3.0,
        ],
        [0.0, 0.0, -1.0],
    )
}

/// The next ray of the incoherent set.
pub fn incoherent(g: &mut Lcg) -> Ray {
    let org = [-5.0 + 10.0 * g.next(), -2.5 + 5.0 * g.next(), 3.0];
    let (x, y, z) = (g.next() * 2.0 - 1.0, g.next() * 2.0 - 1.0, -g.next());
    let l = (x * x + y * y + z * z).sqrt() + 1e-6;
    Ray::new(org, [x / l, y / l, z / l])
}
