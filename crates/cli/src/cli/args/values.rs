//! Parsers of option values: numbers in range, colours, rendering hints,
//! language lists and shards. Each returns a message naming what is wrong,
//! which clap prints after the option's name (exit 2).

use std::str::FromStr as _;

/// `--max-diff-share`: a number in 0..=1.
pub fn parse_share(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("share must be a number, got {s:?}"))?;
    if !(0.0..=1.0).contains(&v) {
        return Err(format!("share must be between 0 and 1, got {s}"));
    }
    Ok(v)
}

/// `--tolerance`: a finite number > 0.
pub fn parse_tolerance(s: &str) -> Result<f32, String> {
    positive_finite(s, "tolerance")
}

/// `--zoom`: a finite number > 0.
pub fn parse_zoom(s: &str) -> Result<f32, String> {
    positive_finite(s, "zoom")
}

/// `--font-size`: a finite number > 0 (resvg takes whole numbers 1..=192;
/// strokex takes any positive size).
pub fn parse_font_size(s: &str) -> Result<f32, String> {
    positive_finite(s, "font size")
}

/// `--dpi`: a number in 10..=4000, resvg's range.
pub fn parse_dpi(s: &str) -> Result<f32, String> {
    let v = positive_finite(s, "dpi")?;
    if !(10.0..=4000.0).contains(&v) {
        return Err(format!("dpi must be between 10 and 4000, got {s}"));
    }
    Ok(v)
}

/// `--background`: any CSS colour (`cornflowerblue`, `#rgba`, `rgb(255 0 0
/// / 50%)`, `hsl(…)`, `transparent`), parsed by svgtypes, the parser usvg
/// reads SVG colours with; straight RGBA8. svgtypes 0.16 reads the alpha
/// of `rgb()`/`rgba()` only as a number, so a percentage alpha (CSS Color
/// 4) is turned into one first ([`alpha_percent_to_number`]).
pub fn parse_color(s: &str) -> Result<[u8; 4], String> {
    let text = alpha_percent_to_number(s.trim());
    let c = svgtypes::Color::from_str(&text).map_err(|e| {
        format!(
            "not a CSS colour ({e}), got {s:?}: try a name (white, cornflowerblue, transparent), \
             #rgb, #rrggbbaa or rgb(255 0 0 / 50%)"
        )
    })?;
    Ok([c.red, c.green, c.blue, c.alpha])
}

/// `rgb(… / 50%)` or `rgba(…, 50%)` as `rgb(… / 0.5)`, `rgba(…, 0.5)`;
/// anything else unchanged.
pub fn alpha_percent_to_number(s: &str) -> String {
    let lower = s.to_ascii_lowercase();
    if !(lower.starts_with("rgb") && s.ends_with(')')) {
        return s.to_string();
    }
    let inner_start = match s.find('(') {
        Some(i) => i + 1,
        None => return s.to_string(),
    };
    let inner = &s[inner_start..s.len() - 1];
    // The alpha follows a slash, or is the fourth comma-separated value.
    let split = inner.rfind('/').or_else(|| {
        (inner.matches(',').count() == 3)
            .then(|| inner.rfind(','))
            .flatten()
    });
    let Some(at) = split else {
        return s.to_string();
    };
    let alpha = inner[at + 1..].trim();
    let Some(pct) = alpha.strip_suffix('%') else {
        return s.to_string();
    };
    match pct.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => format!(
            "{}{}{} {})",
            &s[..inner_start],
            &inner[..at],
            &inner[at..=at],
            v / 100.0
        ),
        _ => s.to_string(),
    }
}

/// `--languages`, as one value (clap would take a bare `Vec` for a
/// repeated option).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Languages(pub Vec<String>);

/// `--languages`: a comma-separated list (`en-US, ru-RU`), as resvg takes
/// it; empty entries are an error.
pub fn parse_languages(s: &str) -> Result<Languages, String> {
    let langs: Vec<String> = s.split(',').map(|l| l.trim().to_string()).collect();
    if langs.iter().any(String::is_empty) {
        return Err(format!(
            "languages must be a comma-separated list such as 'en-US, ru', got {s:?}"
        ));
    }
    Ok(Languages(langs))
}

/// `--anti-alias`: `exact` or `resvg`.
pub fn parse_anti_alias(s: &str) -> Result<strokex::AntiAlias, String> {
    match s {
        "exact" => Ok(strokex::AntiAlias::Exact),
        "resvg" => Ok(strokex::AntiAlias::Resvg),
        _ => Err(format!("expected exact or resvg, got {s:?}")),
    }
}

/// `--shape-rendering`: SVG's names.
pub fn parse_shape_rendering(s: &str) -> Result<usvg::ShapeRendering, String> {
    match s {
        "optimizeSpeed" => Ok(usvg::ShapeRendering::OptimizeSpeed),
        "crispEdges" => Ok(usvg::ShapeRendering::CrispEdges),
        "geometricPrecision" => Ok(usvg::ShapeRendering::GeometricPrecision),
        _ => Err(format!(
            "expected optimizeSpeed, crispEdges or geometricPrecision, got {s:?}"
        )),
    }
}

/// `--text-rendering`: SVG's names.
pub fn parse_text_rendering(s: &str) -> Result<usvg::TextRendering, String> {
    match s {
        "optimizeSpeed" => Ok(usvg::TextRendering::OptimizeSpeed),
        "optimizeLegibility" => Ok(usvg::TextRendering::OptimizeLegibility),
        "geometricPrecision" => Ok(usvg::TextRendering::GeometricPrecision),
        _ => Err(format!(
            "expected optimizeSpeed, optimizeLegibility or geometricPrecision, got {s:?}"
        )),
    }
}

/// `--image-rendering`: SVG's and CSS's names.
pub fn parse_image_rendering(s: &str) -> Result<usvg::ImageRendering, String> {
    match s {
        "optimizeQuality" => Ok(usvg::ImageRendering::OptimizeQuality),
        "optimizeSpeed" => Ok(usvg::ImageRendering::OptimizeSpeed),
        "smooth" => Ok(usvg::ImageRendering::Smooth),
        "high-quality" => Ok(usvg::ImageRendering::HighQuality),
        "crisp-edges" => Ok(usvg::ImageRendering::CrispEdges),
        "pixelated" => Ok(usvg::ImageRendering::Pixelated),
        _ => Err(format!(
            "expected optimizeQuality, optimizeSpeed, smooth, high-quality, crisp-edges or \
             pixelated, got {s:?}"
        )),
    }
}

/// `--shard K/N`: shard K (1-based) of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: u32,
    pub n: u32,
}

pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let bad = || format!("shard must be K/N with 1 <= K <= N (e.g. 2/8), got {s:?}");
    let (k, n) = s.trim().split_once('/').ok_or_else(bad)?;
    let k: u32 = k.trim().parse().map_err(|_| bad())?;
    let n: u32 = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok(Shard { k, n })
}

fn positive_finite(s: &str, what: &str) -> Result<f32, String> {
    let v: f32 = s
        .trim()
        .parse()
        .map_err(|_| format!("{what} must be a number, got {s:?}"))?;
    if !v.is_finite() {
        return Err(format!("{what} must be finite, got {s}"));
    }
    if v <= 0.0 {
        return Err(format!("{what} must be greater than 0, got {s}"));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_parsing() {
        assert_eq!(parse_tolerance("0.5"), Ok(0.5));
        assert_eq!(parse_tolerance(" 2 "), Ok(2.0));
        for bad in ["0", "-1", "nan", "NaN", "inf", "-inf", "1e39", "abc", ""] {
            assert!(parse_tolerance(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn css_colours() {
        assert_eq!(parse_color("#fff"), Ok([255, 255, 255, 255]));
        assert_eq!(parse_color("#1a28"), Ok([0x11, 0xaa, 0x22, 0x88]));
        assert_eq!(parse_color("#10203040"), Ok([0x10, 0x20, 0x30, 0x40]));
        assert_eq!(parse_color("transparent"), Ok([0, 0, 0, 0]));
        assert_eq!(parse_color("cornflowerblue"), Ok([100, 149, 237, 255]));
        assert_eq!(parse_color("CornflowerBlue"), Ok([100, 149, 237, 255]));
        assert_eq!(parse_color("rgb(255 0 0 / 50%)"), Ok([255, 0, 0, 128]));
        assert_eq!(parse_color("rgb(255 0 0 / 0.5)"), Ok([255, 0, 0, 128]));
        assert_eq!(parse_color("rgba(255, 0, 0, 25%)"), Ok([255, 0, 0, 64]));
        assert_eq!(parse_color("rgb(100%, 0%, 0%)"), Ok([255, 0, 0, 255]));
        assert_eq!(parse_color("rgba(0, 0, 255, 0.25)"), Ok([0, 0, 255, 64]));
        assert_eq!(parse_color("hsl(120, 100%, 25%)"), Ok([0, 128, 0, 255]));
        for bad in ["", "#", "#12", "#ggg", "whit", "0xffffff", "red blue"] {
            assert!(parse_color(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn dpi_languages_and_hints() {
        assert_eq!(parse_dpi("300"), Ok(300.0));
        for bad in ["9", "4001", "0", "x"] {
            assert!(parse_dpi(bad).is_err(), "{bad:?} accepted");
        }
        assert_eq!(
            parse_languages("en-US, ru"),
            Ok(super::Languages(vec![
                "en-US".to_string(),
                "ru".to_string()
            ]))
        );
        assert!(parse_languages("en,,ru").is_err());
        assert_eq!(
            parse_shape_rendering("crispEdges"),
            Ok(usvg::ShapeRendering::CrispEdges)
        );
        assert!(parse_shape_rendering("crisp").is_err());
        assert_eq!(parse_anti_alias("resvg"), Ok(strokex::AntiAlias::Resvg));
        assert_eq!(parse_anti_alias("exact"), Ok(strokex::AntiAlias::Exact));
        assert!(parse_anti_alias("Resvg").is_err());
        assert_eq!(
            parse_text_rendering("geometricPrecision"),
            Ok(usvg::TextRendering::GeometricPrecision)
        );
        assert_eq!(
            parse_image_rendering("pixelated"),
            Ok(usvg::ImageRendering::Pixelated)
        );
    }

    #[test]
    fn shards() {
        assert_eq!(parse_shard("1/1"), Ok(Shard { k: 1, n: 1 }));
        assert_eq!(parse_shard("3/8"), Ok(Shard { k: 3, n: 8 }));
        for bad in ["0/4", "5/4", "1", "a/b", "1/0", "-1/4", ""] {
            assert!(parse_shard(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn share_parsing() {
        assert_eq!(parse_share("0"), Ok(0.0));
        assert_eq!(parse_share("1"), Ok(1.0));
        for bad in ["-0.1", "1.5", "nan", "inf", "x", ""] {
            assert!(parse_share(bad).is_err(), "{bad:?} accepted");
        }
    }
}
