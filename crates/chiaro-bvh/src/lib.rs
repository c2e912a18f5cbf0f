//! Chiaro's ray acceleration: a bounding volume hierarchy over triangles, grids of quads and
//! instances of other scenes, with closest-hit and any-hit queries. It knows nothing of shading: the
//! renderer attaches the grids it diced (so rays see what the camera sees, displacement
//! included), commits, and intersects, as Embree's API has it.
//!
//! The build is a binned surface-area-heuristic binary tree collapsed into eight-wide nodes
//! (`build`), the node test meets eight boxes at once (`node`), the triangle test is
//! watertight and meets a packet of eight at once (`triangle`), and a grid's quads are met
//! eight triangles at a time from their shared points (`grid`). The heart of the ray
//! tracer, and ours: its one dependency beyond `chiaro-math` is `rayon` (the renderer's own
//! thread pool), which builds the two halves of a large split side by side.

mod bounds;
mod build;
mod grid;
mod node;
mod scene;
mod triangle;

pub use bounds::Bounds;
pub use grid::Grid;
pub use scene::{Accel, Geometry, Hit, Ray, Scene};
