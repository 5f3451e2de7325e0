//! Where each stage of one scene runs under a [`Backend`], and why: what
//! `strokex info` lists ([`crate::Renderer::placement`]). The renderer
//! takes its own choice from the same function ([`scene_on_cpu`] and
//! `Devices::target`), so the list and the render cannot drift.
//!
//! The rules (module docs of [`crate::backend`] and [`crate::images`]):
//!
//! * parsing, encoding, decoding raster images, the dash pass and the
//!   filters always run on the CPU;
//! * offscreen scenes (filtered groups' layers, pattern tiles) are drawn on
//!   the CPU twins, and a scene that paints one is then drawn there whole,
//!   whatever the backend, so its bytes are the same on either;
//! * otherwise expansion and rasterizing go where [`Backend`] says
//!   (`Auto`: a hardware GPU for scenes of at least
//!   [`crate::AUTO_GPU_MIN_SEGMENTS`] segments), except that a scene whose
//!   groups, clips and masks nest deeper than the GPU rasterizer's layer
//!   stack is rasterized on the CPU twin. A scene too large for one of
//!   the device's storage bindings also falls back to the CPU twin, which
//!   only the render finds out (`-v` then says why).

use strokex_encode::{Encoding, ImageSource};

use crate::Backend;

/// Where one stage runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StagePlace {
    /// `parse`, `encode`, `images`, `offscreen`, `filters`, `dash`,
    /// `expand`, `raster`.
    pub stage: &'static str,
    /// `"cpu"`, `"gpu"`, or `"-"` when the scene does not need the stage.
    pub on: &'static str,
    pub why: String,
}

/// Every stage of one scene, in pipeline order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Placement {
    pub backend: Backend,
    pub stages: Vec<StagePlace>,
}

impl Placement {
    /// The stage named `stage`.
    pub fn stage(&self, stage: &str) -> Option<&StagePlace> {
        self.stages.iter().find(|s| s.stage == stage)
    }
}

/// Why a scene is drawn on the CPU twins whatever the backend, if it is:
/// it paints offscreen content (a filtered group's layer, a pattern tile).
pub(crate) fn scene_on_cpu(enc: &Encoding) -> Option<&'static str> {
    enc.images
        .iter()
        .any(|i| matches!(i, ImageSource::Scene(_)))
        .then_some(
            "the scene has filters or patterns (their offscreen images and the scene around \
             them are drawn on the CPU twins, the same bytes on either backend)",
        )
}

/// Counts over `enc` and its offscreen scenes: raster images to decode,
/// filter layers, pattern tiles.
fn offscreen_counts(enc: &Encoding) -> (usize, usize, usize) {
    let (mut images, mut layers, mut tiles) = (0, 0, 0);
    let mut stack = vec![enc];
    while let Some(e) = stack.pop() {
        for img in &e.images {
            match img {
                ImageSource::Encoded { .. } => images += 1,
                ImageSource::Scene(sub) => {
                    if sub.is_filter_layer() {
                        layers += 1;
                    } else {
                        tiles += 1;
                    }
                    stack.push(&sub.encoding);
                }
                _ => {}
            }
        }
    }
    (images, layers, tiles)
}

fn place(stage: &'static str, on: &'static str, why: impl Into<String>) -> StagePlace {
    StagePlace {
        stage,
        on,
        why: why.into(),
    }
}

/// The placement of `enc` once the device question is settled: `device`
/// is the adapter expansion and rasterizing would use (`None`: the CPU
/// twins, for `device_why`).
pub(crate) fn placement(
    enc: &Encoding,
    backend: Backend,
    device: Option<String>,
    device_why: String,
) -> Placement {
    let (images, layers, tiles) = offscreen_counts(enc);
    let dashed = enc
        .styles_per_path()
        .iter()
        .filter(|s| s.stroke().is_some_and(|st| !st.dash_array.is_empty()))
        .count();
    let mut stages = vec![
        place("parse", "cpu", "usvg"),
        place("encode", "cpu", "strokex-encode"),
    ];
    stages.push(if images > 0 {
        place("images", "cpu", format!("{images} raster image(s) decoded"))
    } else {
        place("images", "-", "no raster images")
    });
    stages.push(if layers + tiles > 0 {
        place(
            "offscreen",
            "cpu",
            format!(
                "{layers} filtered group layer(s), {tiles} pattern tile(s): always drawn on the \
                 CPU twins"
            ),
        )
    } else {
        place("offscreen", "-", "no filters or patterns")
    });
    stages.push(if layers > 0 {
        place("filters", "cpu", "strokex-filter runs on the CPU")
    } else {
        place("filters", "-", "no filters")
    });
    stages.push(if dashed > 0 {
        place(
            "dash",
            "cpu",
            format!("{dashed} dashed stroke(s): the dash pass runs on the CPU before expansion"),
        )
    } else {
        place("dash", "-", "no dashed strokes")
    });
    // Why the CPU twins: the backend's own choice first, then the
    // offscreen rule, which moves a scene off a device it would have had.
    let (on, why) = match (device, scene_on_cpu(enc)) {
        (None, _) => ("cpu", device_why),
        (Some(_), Some(why)) => ("cpu", why.to_string()),
        (Some(adapter), None) => ("gpu", adapter),
    };
    if enc.path_tags.is_empty() {
        stages.push(place("expand", "-", "no paths"));
    } else {
        stages.push(place("expand", on, why.clone()));
    }
    let raster = if on == "gpu" {
        match strokex_raster::flatten_scene(enc) {
            Ok(s) if s.max_depth > strokex_raster::gpu::MAX_LAYERS => place(
                "raster",
                "cpu",
                format!(
                    "groups and clips nest {} layers deep; the GPU rasterizer holds {}",
                    s.max_depth,
                    strokex_raster::gpu::MAX_LAYERS
                ),
            ),
            _ => place("raster", "gpu", why),
        }
    } else {
        place("raster", on, why)
    };
    stages.push(raster);
    Placement { backend, stages }
}
