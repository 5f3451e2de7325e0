//! Bounds on what one filtered group may cost, and the warnings that say
//! why a filter was not applied.
//!
//! Every primitive's cost is estimated *before* it runs ([`crate::cost`]):
//! pixels of the filter region times a per-pixel factor (a convolution
//! kernel's entries, turbulence octaves, ...). A filter whose running total
//! passes [`Limits::max_work`], an image larger than
//! [`Limits::max_image_pixels`], or more live intermediate images than
//! [`Limits::max_live_pixels`] stops there: the layer becomes transparent
//! (as resvg clears a layer whose filter fails) and a [`Warning`] says why.

use std::fmt;

/// Bounds on the time and memory one [`crate::apply`] call may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Most pixels one image (the filter region, a layer) may have.
    pub max_image_pixels: u64,
    /// Most pixels all intermediate images alive at once may have.
    pub max_live_pixels: u64,
    /// Most estimated work units (about a nanosecond of one core each) for
    /// all the filters of one group together.
    pub max_work: u64,
    /// Most entries of a feConvolveMatrix kernel (`orderX * orderY`).
    pub max_kernel_entries: u64,
}

impl Default for Limits {
    /// 2^25 pixels an image (128 MiB of RGBA8, a 5792 x 5792 region; a 4K
    /// canvas has 2^23), 2^28 live (1 GiB), 2^33 work units (about 8.6 s
    /// of one core where they were measured), 2^16
    /// kernel entries (a 256 x 256 kernel).
    fn default() -> Self {
        Limits {
            max_image_pixels: 1 << 25,
            max_live_pixels: 1 << 28,
            max_work: 1 << 33,
            max_kernel_entries: 1 << 16,
        }
    }
}

/// Why a filter, or one of its primitives, was not applied.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Problem {
    /// The filter region is empty, non-finite or outside the layer.
    InvalidRegion,
    /// The layer transform is not invertible or not finite.
    InvalidTransform,
    /// The filter region has more pixels than [`Limits::max_image_pixels`].
    ImageTooLarge { width: u32, height: u32, limit: u64 },
    /// The estimated work passed [`Limits::max_work`] at this primitive.
    WorkLimit {
        primitive: usize,
        kind: &'static str,
        limit: u64,
    },
    /// Too many intermediate images would be alive at once.
    MemoryLimit { primitive: usize, limit: u64 },
    /// A feConvolveMatrix kernel with more entries than allowed.
    KernelTooLarge {
        primitive: usize,
        entries: u64,
        limit: u64,
    },
    /// The allocator refused an image of this many bytes.
    AllocationFailed { bytes: u64 },
    /// The layer handed to [`crate::apply`] has the wrong byte length.
    BadSource,
}

/// A filter that was not applied, with the reason. Its `Display` names the
/// filter's id and the problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// The `id` of the usvg filter (usvg generates one for CSS functions).
    pub filter_id: String,
    /// What went wrong.
    pub problem: Problem,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "filter '{}': {}", self.filter_id, self.problem)
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::InvalidRegion => write!(
                f,
                "the filter region is empty or outside the layer; the element is not drawn"
            ),
            Problem::InvalidTransform => write!(
                f,
                "the transform is not invertible or not finite; the element is not drawn"
            ),
            Problem::ImageTooLarge {
                width,
                height,
                limit,
            } => write!(
                f,
                "the filter region is {width} x {height} px, more than the limit of {limit} px; \
                 the element is not drawn"
            ),
            Problem::WorkLimit {
                primitive,
                kind,
                limit,
            } => write!(
                f,
                "primitive #{primitive} ({kind}) would take the filter past the work limit \
                 ({limit} pixel operations); the element is not drawn"
            ),
            Problem::MemoryLimit { primitive, limit } => write!(
                f,
                "primitive #{primitive} would keep more than {limit} px of intermediate images \
                 alive; the element is not drawn"
            ),
            Problem::KernelTooLarge {
                primitive,
                entries,
                limit,
            } => write!(
                f,
                "primitive #{primitive} (feConvolveMatrix) has {entries} kernel entries, more \
                 than the limit of {limit}; the element is not drawn"
            ),
            Problem::AllocationFailed { bytes } => write!(
                f,
                "cannot allocate an image of {bytes} bytes; the element is not drawn"
            ),
            Problem::BadSource => write!(
                f,
                "the layer's byte length does not match its size; the element is not drawn"
            ),
        }
    }
}

impl std::error::Error for Warning {}

impl std::error::Error for Problem {}
