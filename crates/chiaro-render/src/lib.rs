//! Chiaro's renderer: the shader library (search path, `.slo`/`.sl`, the built-in standard
//! shaders), the camera and its spaces, the graphics state (transformations, attributes,
//! coordinate systems, shader bindings, lights, retained objects), the REYES hider (plan,
//! dice and shade, buckets with occlusion culling, sampling, filtering), the film
//! (exposure, imager, quantize) and display drivers (TIFF, PNG, OpenEXR, with arbitrary
//! output variables and depth).
//!
//! `tiff` and `png` are the image-rs project's encoders: pure Rust, well kept, and the
//! standard crates for these formats.

#[macro_use]
mod forward;

pub mod aov;
mod area;
mod bake;
pub mod bakefile;
mod blobby;
pub mod buckets;
mod calls;
pub mod camera;
pub mod cloud;
mod cpu;
mod curves;
pub mod display;
mod draw;
pub mod film;
pub mod filter;
mod floatfile;
mod graphics;
mod hammersley;
mod irradiance;
pub mod jobs;
pub mod kdtree;
mod lanes;
pub mod library;
pub mod micropolygons;
mod nupatch;
mod objects;
pub mod options;
pub mod photons;
pub mod plan;
mod points;
mod procedure;
mod rays;
pub mod reyes;
pub mod samples;
pub mod scene;
mod shine;
pub mod solids;
pub mod state;
pub mod stats;
pub mod stitch;
mod subdiv;
pub mod textures;
mod trimmed;
pub mod unseen;
pub mod visibility;
mod world;
