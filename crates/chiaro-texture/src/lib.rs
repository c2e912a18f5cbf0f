//! Textures for `texture()`: an image file read once a frame (`Textures`), made into a
//! MIP pyramid in memory (`MipMap`), and looked up filtered over the footprint a shading
//! point covers in the texture (`MipMap::filtered`): trilinear probes spread along the
//! footprint's longer axis, so a surface seen at a grazing angle is blurred along the
//! direction it recedes in and kept sharp across it.
//!
//! The crate knows nothing of shading, grids or files' places: the renderer finds the file,
//! works out the footprint from the grid's derivatives of `s` and `t`, and hands both here.
//! What it does not do yet: tiles and a cache bounded in memory (a texture is held whole,
//! every level, for the frame), and files' own MIP levels (a `.tx` file's finest level is
//! read and the others built again).

mod cache;
mod decode;
pub mod latlong;
mod lookup;
mod make;
mod mip;
mod shadow;

pub use cache::{Files, Textures};
pub use decode::{read, Depth, Image};
pub use lookup::{Filter, Footprint, Lookup};
pub use make::{make_latlong, make_shadow, make_texture, WORLD_TO_CAMERA, WORLD_TO_SCREEN};
pub use mip::{MipMap, Wrap};
pub use shadow::{Matrix, ShadowMap};
