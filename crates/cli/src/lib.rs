//! strokex: a headless SVG-to-raster renderer whose core is GPU stroke
//! expansion, after "GPU-friendly Stroke Expansion" (Levien & Uguray 2024).
//!
//! ```
//! let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
//!     <rect x="5" y="5" width="30" height="10" fill="none" stroke="black" stroke-width="2"/>
//! </svg>"#;
//! let image = strokex::render_svg(svg, &strokex::Options::default())?;
//! assert_eq!((image.width(), image.height()), (40, 20));
//! // RGBA8, not premultiplied: the stroke is black and opaque, the inside
//! // of the rectangle transparent.
//! assert_eq!(image.pixel(5, 10), [0, 0, 0, 255]);
//! assert_eq!(image.pixel(20, 10), [0, 0, 0, 0]);
//! let png: Vec<u8> = image.to_png();
//! assert!(png.starts_with(b"\x89PNG"));
//! # Ok::<(), strokex::Error>(())
//! ```
//!
//! [`render_svg`] and [`render_tree`] render with a renderer the process
//! shares; a [`Renderer`] of one's own holds its GPU devices and compiled
//! pipelines for the renders made through it (a batch shares one).
//! [`Options`] say how large, which [`Area`], on what background, at what
//! tolerance and on which [`Backend`]; what was not drawn as the file asks
//! (features not drawn yet, images whose data does not decode, and usvg's
//! warnings: text with no matching font, images not loaded, unknown
//! elements) comes back as [`Image::warnings`],
//! never printed ([`log_capture`] says how usvg's log is caught, and what
//! happens when the application installed a logger of its own). [`expand_svg`] gives the outlines
//! `strokex expand` writes.
//!
//! # Stages
//!
//! * `strokex_encode`: the usvg tree becomes the paper's streams (§8.2):
//!   path tags, path data, transforms, styles, draws and the scene stream
//!   of groups and clips.
//! * `strokex_stroke`: the streams become a line soup (§4, §7, §8.1), on the
//!   GPU (WGSL kernels) or by their CPU twin.
//! * `strokex_raster`: the soup becomes pixels (binning, exact-area
//!   coverage, compositing), on the GPU or by its CPU twin.
//!
//! This crate wires them ([`renderer`]), chooses and keeps the devices
//! ([`backend`]), parses with the fonts asked for ([`parse`]) and computes
//! the output size as resvg does ([`size`]).

pub mod area;
pub mod backend;
mod error;
mod image;
pub mod images;
pub mod log_capture;
mod options;
pub mod outlines;
pub mod parse;
pub mod placement;
pub mod query;
pub mod renderer;
pub mod size;
pub mod sniff;
pub mod svg_elements;
mod warnings;

pub use usvg;

pub use area::Area;
pub use backend::AUTO_GPU_MIN_SEGMENTS;
pub use error::Error;
pub use image::{encode_png, Image, RenderStats, Warning};
pub use options::{
    AntiAlias, Backend, FontOptions, Options, DEFAULT_MAX_PIXELS, DEFAULT_PARSE_TIMEOUT,
    DEFAULT_TOLERANCE,
};
pub use outlines::{OutlinePath, Outlines};
pub use parse::{parse_svg, parse_svg_with_warnings};
pub use renderer::{expand_svg, render_svg, render_tree, Renderer, Scene};
pub use size::OutputSize;
