//! One primitive's result: a premultiplied RGBA8 image the size of the
//! filter region, the part of it that holds data (its subregion), and the
//! colour space its colours are in.

use std::sync::Arc;

use usvg::filter::ColorInterpolation;

use crate::color;
use crate::rect::IntRect;

/// A filter-region-sized image.
#[derive(Clone, Debug)]
pub(crate) struct Image {
    /// `width * height * 4` bytes, premultiplied; shared between the
    /// results that read it, copied on write.
    pub data: Arc<Vec<u8>>,
    /// The subregion that holds data, in region pixels; outside it the
    /// image is transparent. feTile repeats this part, and feOffset passes
    /// its input's on.
    pub region: IntRect,
    /// The colour space of the colour channels.
    pub space: ColorInterpolation,
}

impl Image {
    pub fn new(data: Vec<u8>, region: IntRect, space: ColorInterpolation) -> Image {
        Image {
            data: Arc::new(data),
            region,
            space,
        }
    }

    /// The pixels, owned (a copy when another result shares them).
    pub fn into_data(self) -> Vec<u8> {
        Arc::try_unwrap(self.data).unwrap_or_else(|shared| (*shared).clone())
    }

    /// The same image with its colours in `space`.
    pub fn into_space(self, space: ColorInterpolation) -> Image {
        if self.space == space {
            return self;
        }
        let region = self.region;
        let mut data = self.into_data();
        match space {
            ColorInterpolation::SRGB => color::into_srgb(&mut data),
            ColorInterpolation::LinearRGB => color::into_linear(&mut data),
        }
        Image::new(data, region, space)
    }
}
