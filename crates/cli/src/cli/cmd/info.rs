//! `strokex info IN.svg`: what the scene holds and which pipeline stages it
//! needs, from `strokex_encode::SceneStats` and `SceneStats::stages()`.
//!
//! Counts are of the encoding (what the pipeline will process), not of the
//! SVG source: e.g. a closed fill subpath whose last point differs from its
//! first gains a closing line, and each stroked subpath has a cap marker
//! (counted apart from segments). Paths inside offscreen scenes (filtered
//! groups' layers, pattern tiles) are counted apart, as `offscreen paths`.
//! `runs:` lists where each stage would run under `--backend` and why
//! (`strokex::placement`; the device is looked for as a render would).
//! `--json` prints the same as JSON.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use anyhow::Result;
use serde_json::json;
use strokex_encode::{SceneStats, Stages};

use std::path::Path;

use anyhow::Context as _;
use strokex::placement::Placement;
use strokex::Scene;

use crate::cli::args::InfoArgs;
use crate::cli::context::Context;
use crate::cli::pipeline::read_input;

pub fn run(args: &InfoArgs, ctx: &Context) -> Result<()> {
    let shown = crate::cli::pipeline::shown(&args.input);
    let options = args
        .svg
        .options_for(&args.input)
        .with_context(|| shown.clone())?;
    let data = read_input(&args.input).with_context(|| shown.clone())?;
    let renderer = strokex::Renderer::new();
    let scene = renderer
        .encode_svg(&data, &options)
        .with_context(|| shown.clone())?;
    if scene.fonts_loaded > 0 {
        ctx.note(format_args!(
            "loaded {} system font faces in {:.0?}",
            scene.fonts_loaded, scene.font_load
        ));
    }
    let stats = SceneStats::from_encoding(&scene.encoding);
    let placement = renderer
        .placement(&scene.encoding, args.backend.into())
        .with_context(|| shown.clone())?;
    let text = if args.json {
        let mut s =
            serde_json::to_string_pretty(&to_json(&args.input, &scene, &stats, &placement))?;
        s.push('\n');
        s
    } else {
        to_text(&args.input, &scene, &stats, &placement)
    };
    crate::cli::output::print(&text)
}

/// One stage: needed or skipped, and why.
struct StageLine {
    name: &'static str,
    needed: bool,
    why: String,
}

fn stage_lines(st: &SceneStats, stages: Stages) -> Vec<StageLine> {
    let curves = st.quads + st.cubics;
    let line = |name, needed, yes: String, no: &str| StageLine {
        name,
        needed,
        why: if needed { yes } else { no.to_string() },
    };
    vec![
        line(
            "flatten",
            stages.flatten,
            format!("paths: {}", st.paths),
            "no paths",
        ),
        line(
            "fill",
            stages.fill,
            format!("fills: {}", st.fill_paths),
            "no fills",
        ),
        line(
            "stroke",
            stages.stroke,
            format!("strokes: {}", st.stroke_paths),
            "no strokes",
        ),
        line(
            "euler",
            stages.euler,
            format!("curves: {curves}"),
            "no curves",
        ),
        line(
            "dash",
            stages.dash,
            format!("dashed strokes: {}", st.dashed),
            "no dashed strokes",
        ),
    ]
}

fn counts(m: &BTreeMap<&'static str, usize>) -> String {
    if m.is_empty() {
        return "none".into();
    }
    m.iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn backend_name(b: strokex::Backend) -> &'static str {
    match b {
        strokex::Backend::Auto => "auto",
        strokex::Backend::Gpu => "gpu",
        strokex::Backend::Cpu => "cpu",
    }
}

fn features(st: &SceneStats) -> String {
    if st.features.is_empty() {
        "none".into()
    } else {
        st.features.iter().copied().collect::<Vec<_>>().join(", ")
    }
}

pub fn to_text(path: &Path, scene: &Scene, st: &SceneStats, placement: &Placement) -> String {
    let mut s = String::new();
    let (sw, sh) = scene.svg_size;
    let z = &scene.size;
    // Writing to a String cannot fail.
    let _ = writeln!(s, "file: {}", path.display());
    let _ = writeln!(s, "svg size: {sw} x {sh}");
    let _ = writeln!(
        s,
        "output size: {} x {} px (scale {} x {})",
        z.width, z.height, z.scale_x, z.scale_y
    );
    let _ = writeln!(
        s,
        "paths: {} (fill {}, stroke {}; clip paths {})",
        st.paths, st.fill_paths, st.stroke_paths, st.clip_paths
    );
    if st.aliased_paths > 0 {
        let _ = writeln!(
            s,
            "aliased paths: {} (shape-rendering crispEdges or optimizeSpeed)",
            st.aliased_paths
        );
    }
    if st.sampled_paths > 0 {
        let _ = writeln!(
            s,
            "sampled paths: {} (--anti-alias resvg: tiny-skia's 4 x 4 samples per pixel)",
            st.sampled_paths
        );
    }
    let _ = writeln!(s, "subpaths: {}", st.subpaths);
    let _ = writeln!(
        s,
        "segments: {} (line {}, quad {}, cubic {})",
        st.lines + st.quads + st.cubics,
        st.lines,
        st.quads,
        st.cubics
    );
    let _ = writeln!(s, "stroke cap markers: {}", st.cap_markers);
    let _ = writeln!(s, "joins: {}", counts(&st.joins));
    let _ = writeln!(s, "caps: {}", counts(&st.caps));
    let _ = writeln!(s, "dashed strokes: {}", st.dashed);
    if scene.encoding.transforms.is_empty() {
        let _ = writeln!(s, "largest transform scale: none (no transforms)");
    } else {
        let _ = writeln!(s, "largest transform scale: {}", st.max_transform_scale);
    }
    let unsupported = if st.unsupported.is_empty() {
        "none".to_string()
    } else {
        st.unsupported.join(", ")
    };
    let _ = writeln!(s, "unsupported: {unsupported}");
    if st.filter_layers + st.pattern_tiles > 0 {
        let _ = writeln!(
            s,
            "offscreen: {} filtered group layer(s), {} pattern tile(s) (drawn, and filtered, \
             on the CPU twins for either backend)",
            st.filter_layers, st.pattern_tiles
        );
        let _ = writeln!(
            s,
            "offscreen paths: {} (inside those layers and tiles; not in the counts above)",
            st.offscreen_paths
        );
    }
    let _ = writeln!(s, "features: {}", features(st));
    let _ = writeln!(
        s,
        "skipped paint: {} culled (outside the output), {} invisible (opacity 0 or zero width)",
        st.skipped.culled, st.skipped.invisible
    );
    let _ = writeln!(s, "stages:");
    for l in stage_lines(st, st.stages()) {
        let verdict = if l.needed { "needed" } else { "skipped" };
        let _ = writeln!(s, "  {}: {verdict} ({})", l.name, l.why);
    }
    let _ = writeln!(s, "gpu pipelines: {}", gpu_pipelines(scene));
    let _ = writeln!(s, "runs (--backend {}):", backend_name(placement.backend));
    for p in &placement.stages {
        if p.on == "-" {
            let _ = writeln!(s, "  {}: skipped ({})", p.stage, p.why);
        } else if p.why.is_empty() {
            let _ = writeln!(s, "  {}: {}", p.stage, p.on);
        } else {
            let _ = writeln!(s, "  {}: {} ({})", p.stage, p.on, p.why);
        }
    }
    s
}

/// The GPU pipelines `--backend gpu` builds for this scene: the flatten
/// kernel's variant is chosen by the same function the stroker uses, so a
/// fill-only scene names no stroke code and a lines-only scene no Euler
/// spiral conversion; the rasterizer's `bin` and `fine` follow.
fn gpu_pipelines(scene: &Scene) -> String {
    let enc = &scene.encoding;
    if enc.path_tags.is_empty() {
        return "bin, fine (nothing to expand)".into();
    }
    let (strokes, curves) = strokex_stroke::gpu::streams::scene_features(enc);
    format!(
        "pathtag_scan, flatten (strokes: {}, euler: {}), bin, fine",
        if strokes { "built" } else { "skipped" },
        if curves { "built" } else { "skipped" }
    )
}

pub fn to_json(
    path: &Path,
    scene: &Scene,
    st: &SceneStats,
    placement: &Placement,
) -> serde_json::Value {
    let runs: serde_json::Map<String, serde_json::Value> = placement
        .stages
        .iter()
        .map(|p| (p.stage.to_string(), json!({ "on": p.on, "why": p.why })))
        .collect();
    let stages: serde_json::Map<String, serde_json::Value> = stage_lines(st, st.stages())
        .into_iter()
        .map(|l| {
            (
                l.name.to_string(),
                json!({ "needed": l.needed, "why": l.why }),
            )
        })
        .collect();
    json!({
        "file": path.display().to_string(),
        "svg_size": [scene.svg_size.0, scene.svg_size.1],
        "output_size": [scene.size.width, scene.size.height],
        "scale": [scene.size.scale_x, scene.size.scale_y],
        "paths": st.paths,
        "clip_paths": st.clip_paths,
        "fill_paths": st.fill_paths,
        "stroke_paths": st.stroke_paths,
        "subpaths": st.subpaths,
        "segments": { "line": st.lines, "quad": st.quads, "cubic": st.cubics },
        "cap_markers": st.cap_markers,
        "joins": st.joins,
        "caps": st.caps,
        "dashed": st.dashed,
        "max_transform_scale": if scene.encoding.transforms.is_empty() {
            serde_json::Value::Null
        } else {
            json!(st.max_transform_scale)
        },
        "unsupported": st.unsupported,
        "offscreen": {
            "filter_layers": st.filter_layers,
            "pattern_tiles": st.pattern_tiles,
            "paths": st.offscreen_paths,
            "backend": "cpu",
        },
        "aliased_paths": st.aliased_paths,
        "sampled_paths": st.sampled_paths,
        "features": st.features,
        "runs": { "backend": backend_name(placement.backend), "stages": runs },
        "skipped": { "culled": st.skipped.culled, "invisible": st.skipped.invisible },
        "stages": stages,
        "gpu_pipelines": gpu_pipelines(scene),
    })
}
