//! usvg's log records as [`Warning`]s: the messages strokex users most need
//! (text with no font, an image not loaded) get variants of their own,
//! anything else is kept in usvg's words; each warning once per file.
//!
//! The patterns are usvg 0.50's message texts (`text/mod.rs`: "No match for
//! '…' font-family."; `parser/image.rs`: "Failed to load '…'. Skipped.",
//! "'…' is not a PNG, JPEG, GIF, WebP or SVG(Z) image.", "'…' is not a path
//! to an image."). A usvg upgrade that rewords them turns them into
//! [`Warning::Parser`], which the tests of this module notice.

use crate::log_capture::Record;
use crate::Warning;

/// One record as a warning.
fn classify(r: &Record) -> Warning {
    let m = r.message.trim();
    if let Some(rest) = m.strip_prefix("No match for ") {
        if let Some(families) = rest.strip_suffix(" font-family.") {
            return Warning::NoFont {
                families: families.to_string(),
            };
        }
    }
    if let Some(rest) = m.strip_prefix("Failed to load '") {
        if let Some(href) = rest.strip_suffix("'. Skipped.") {
            return Warning::Image {
                href: href.to_string(),
                problem: "the file cannot be read".into(),
            };
        }
    }
    if let Some(rest) = m.strip_prefix('\'') {
        if let Some(href) = rest.strip_suffix("' is not a path to an image.") {
            return Warning::Image {
                href: href.to_string(),
                problem: "no such file (relative paths resolve against the SVG's folder, \
                          or the resources folder)"
                    .into(),
            };
        }
        if let Some(href) = rest.strip_suffix("' is not a PNG, JPEG, GIF, WebP or SVG(Z) image.") {
            return Warning::Image {
                href: href.to_string(),
                problem: "not a PNG, JPEG, GIF, WebP or SVG(Z) image".into(),
            };
        }
    }
    Warning::Parser(m.to_string())
}

/// The warnings of one parse: the unknown elements first (in document
/// order), then the log records in the order they came, each warning once.
pub(crate) fn collect(unknown: Vec<String>, records: &[Record]) -> Vec<Warning> {
    let mut out: Vec<Warning> = unknown.into_iter().map(Warning::UnknownElement).collect();
    for r in records {
        let w = classify(r);
        if !out.contains(&w) {
            out.push(w);
        }
    }
    out
}

/// The warnings of a parse and of a render merged: the parse's first. A
/// text left undrawn for want of a font is already named by
/// [`Warning::NoFont`], so "text" is dropped from the renderer's
/// [`Warning::NotDrawn`] then (strokex draws text once a font matches).
pub(crate) fn merge(parse: &[Warning], render: Vec<Warning>) -> Vec<Warning> {
    let no_font = parse.iter().any(|w| matches!(w, Warning::NoFont { .. }));
    let mut out = parse.to_vec();
    for w in render {
        match w {
            Warning::NotDrawn(what) if no_font => {
                let rest: Vec<&'static str> = what.into_iter().filter(|w| *w != "text").collect();
                if !rest.is_empty() {
                    out.push(Warning::NotDrawn(rest));
                }
            }
            w => out.push(w),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(m: &str) -> Record {
        Record {
            level: log::Level::Warn,
            target: "usvg".into(),
            message: m.into(),
        }
    }

    #[test]
    fn usvg_messages_are_classified() {
        let got = collect(
            vec!["rectt".into()],
            &[
                rec("No match for 'sans-serif' font-family."),
                rec("'cat.png' is not a path to an image."),
                rec("No match for 'sans-serif' font-family."),
                rec("'x.txt' is not a PNG, JPEG, GIF, WebP or SVG(Z) image."),
                rec("Failed to load 'locked.png'. Skipped."),
                rec("Invalid gradient child: 'Rect'."),
            ],
        );
        assert_eq!(got.len(), 6, "{got:?}");
        assert_eq!(got[0], Warning::UnknownElement("rectt".into()));
        assert_eq!(
            got[1],
            Warning::NoFont {
                families: "'sans-serif'".into()
            }
        );
        assert!(matches!(&got[2], Warning::Image { href, .. } if href == "cat.png"));
        assert!(
            matches!(&got[3], Warning::Image { href, problem } if href == "x.txt" && problem.contains("not a PNG"))
        );
        assert!(matches!(&got[4], Warning::Image { href, .. } if href == "locked.png"));
        assert_eq!(
            got[5],
            Warning::Parser("Invalid gradient child: 'Rect'.".into())
        );
    }

    /// The text of usvg's own messages, as it logs them: parse files that
    /// provoke each and check the class (catches a usvg rewording).
    #[test]
    fn usvg_0_50_messages_match_the_patterns() {
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="20" height="20">
            <text x="2" y="12" font-family="sans-serif">Hi</text>
            <image width="5" height="5" xlink:href="no-such-file-strokex.png"/>
        </svg>"#;
        let opts = crate::Options {
            fonts: crate::FontOptions {
                system_fonts: false,
                ..crate::FontOptions::default()
            },
            resources_dir: Some(std::env::temp_dir()),
            ..crate::Options::default()
        };
        let (_, warnings) = crate::parse::parse_svg_with_warnings(svg, &opts).unwrap();
        assert!(
            warnings.iter().any(|w| matches!(w, Warning::NoFont { .. })),
            "{warnings:?}"
        );
        assert!(
            warnings.iter().any(
                |w| matches!(w, Warning::Image { href, .. } if href == "no-such-file-strokex.png")
            ),
            "{warnings:?}"
        );
        assert!(
            !warnings.iter().any(|w| matches!(w, Warning::Parser(_))),
            "{warnings:?}"
        );
    }

    #[test]
    fn merge_drops_text_when_a_font_is_missing() {
        let parse = [Warning::NoFont {
            families: "'x'".into(),
        }];
        let got = merge(&parse, vec![Warning::NotDrawn(vec!["mask", "text"])]);
        assert_eq!(got[1], Warning::NotDrawn(vec!["mask"]));
        let got = merge(&parse, vec![Warning::NotDrawn(vec!["text"])]);
        assert_eq!(got.len(), 1);
        let got = merge(&[], vec![Warning::NotDrawn(vec!["text"])]);
        assert_eq!(got, [Warning::NotDrawn(vec!["text"])]);
    }
}
