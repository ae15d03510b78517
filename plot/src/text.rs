//! Labels with subscripts, as the page writes its symbols (`F<sub>d</sub>`):
//! Unicode has no subscript `d` (nor most others), so a label is written
//! with `_` marking a subscript (`F_d`, `x*_r`, `k̂_e`; `_{..}` for more than
//! one character) and drawn as runs of text, the subscripts smaller and
//! lowered. Measured with the backend's own text measurement.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One run of a label: its text and whether it is a subscript.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run<'a> {
    pub text: &'a str,
    pub subscript: bool,
}

/// Splits `label` at its subscripts: `_x` makes the one character `x` (with
/// any combining marks after it) a subscript, `_{xy}` the group `xy`.
pub fn runs(label: &str) -> Vec<Run<'_>> {
    let mut runs = Vec::new();
    let mut rest = label;
    while let Some(at) = rest.find('_') {
        if at > 0 {
            runs.push(Run {
                text: &rest[..at],
                subscript: false,
            });
        }
        let after = &rest[at + 1..];
        let (sub, next) = if let Some(group) = after.strip_prefix('{') {
            match group.find('}') {
                Some(end) => (&group[..end], &group[end + 1..]),
                None => (group, ""),
            }
        } else {
            let mut chars = after.char_indices();
            chars.next();
            // The first character, with the combining marks (U+0300–U+036F) after it.
            let end = chars
                .find(|(_, c)| !('\u{300}'..='\u{36f}').contains(c))
                .map_or(after.len(), |(i, _)| i);
            (&after[..end], &after[end..])
        };
        if !sub.is_empty() {
            runs.push(Run {
                text: sub,
                subscript: true,
            });
        }
        rest = next;
    }
    if !rest.is_empty() {
        runs.push(Run {
            text: rest,
            subscript: false,
        });
    }
    runs
}

/// The text as a reader sees it, without the markup (`F_d` → `Fd`): for a
/// screen reader's label or a test.
pub fn plain(label: &str) -> String {
    runs(label).iter().map(|run| run.text).collect()
}

/// Subscripts' size relative to the text.
const SUBSCRIPT_SIZE: f64 = 0.72;
/// How far a subscript's centre sits below the text's, in text sizes.
const SUBSCRIPT_DROP: f64 = 0.28;

/// The width in device pixels of `label` at `font` (its size in device px).
pub fn width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
    font: &TextStyle<'_>,
) -> Result<i32, String> {
    let small = subscript_font(font);
    let mut total = 0;
    for run in runs(label) {
        let style = if run.subscript { &small } else { font };
        total += area
            .estimate_text_size(run.text, style)
            .map_err(|e| e.to_string())?
            .0 as i32;
    }
    Ok(total)
}

fn subscript_font<'a>(font: &TextStyle<'a>) -> TextStyle<'a> {
    TextStyle {
        font: font.font.resize(font.font.get_size() * SUBSCRIPT_SIZE),
        ..font.clone()
    }
}

/// Draws `label` with its left edge at `x` and its vertical centre at `y`
/// (device px, relative to `area`); returns the x after it.
///
/// `hand_marks`: place combining marks (k̂, ẋ) by hand, as spacing accents
/// centred over their letter. plotters' bitmap text (ab_glyph) drops a
/// glyph's left bearing, so a combining mark lands after its letter instead
/// of over it; canvases and SVG viewers shape the text and need no help.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
    (x, y): (i32, i32),
    font: &TextStyle<'_>,
    hand_marks: bool,
) -> Result<i32, String> {
    let small = subscript_font(font);
    let drop = (font.font.get_size() * SUBSCRIPT_DROP).round() as i32;
    let runs = runs(label);
    let style_of = |run: &Run<'_>| {
        let (style, y) = if run.subscript {
            (&small, y + drop)
        } else {
            (font, y)
        };
        (style.pos(Pos::new(HPos::Left, VPos::Center)), y)
    };
    if hand_marks {
        let mut x = x;
        for run in &runs {
            let (style, y) = style_of(run);
            x = draw_marked_by_hand(area, run.text, (x, y), &style)?;
        }
        return Ok(x);
    }
    // Where each run starts, then the text runs and the subscripts each in
    // one pass: a canvas parses its font at every change, so a label's
    // runs alternating between two sizes cost a change each.
    let mut starts = Vec::with_capacity(runs.len());
    let mut end = x;
    for run in &runs {
        starts.push(end);
        end += text_width(area, run.text, &style_of(run).0)?;
    }
    for subscripts in [false, true] {
        for (run, &x) in runs.iter().zip(&starts) {
            if run.subscript == subscripts {
                let (style, y) = style_of(run);
                area.draw(&Text::new(run.text, (x, y), style))
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    Ok(end)
}

fn text_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle<'_>,
) -> Result<i32, String> {
    Ok(area
        .estimate_text_size(text, style)
        .map_err(|e| e.to_string())?
        .0 as i32)
}

/// The spacing accent drawn for a combining mark (`None`: draw it as is).
#[cfg(feature = "native")]
fn spacing_accent(mark: char) -> Option<char> {
    match mark {
        '\u{302}' => Some('ˆ'),
        '\u{307}' => Some('˙'),
        _ => None,
    }
}

/// Draws `text` letter by letter, each combining mark with a spacing
/// accent as that accent centred over its letter (raised over a tall one).
#[cfg(feature = "native")]
fn draw_marked_by_hand<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (mut x, y): (i32, i32),
    style: &TextStyle<'_>,
) -> Result<i32, String> {
    let size = style.font.get_size();
    let mut plain = String::new();
    let mut chars = text.chars().peekable();
    while let Some(letter) = chars.next() {
        let accent = chars.peek().copied().and_then(spacing_accent);
        let Some(accent) = accent else {
            plain.push(letter);
            continue;
        };
        chars.next();
        if !plain.is_empty() {
            area.draw(&Text::new(plain.clone(), (x, y), style.clone()))
                .map_err(|e| e.to_string())?;
            x += text_width(area, &plain, style)?;
            plain.clear();
        }
        let letter = letter.to_string();
        let accent = accent.to_string();
        let (letter_width, accent_width) = (
            text_width(area, &letter, style)?,
            text_width(area, &accent, style)?,
        );
        let tall = letter
            .chars()
            .all(|c| c.is_uppercase() || "bdfhklt".contains(c));
        let raise = if tall { (0.3 * size).round() as i32 } else { 0 };
        area.draw(&Text::new(letter, (x, y), style.clone()))
            .map_err(|e| e.to_string())?;
        area.draw(&Text::new(
            accent,
            (x + (letter_width - accent_width) / 2, y - raise),
            style.clone(),
        ))
        .map_err(|e| e.to_string())?;
        x += letter_width;
    }
    if !plain.is_empty() {
        area.draw(&Text::new(plain.clone(), (x, y), style.clone()))
            .map_err(|e| e.to_string())?;
        x += text_width(area, &plain, style)?;
    }
    Ok(x)
}

/// Only bitmaps need marks placed by hand, and only `native` draws bitmaps:
/// elsewhere (the page's wasm) the text is drawn as it is.
#[cfg(not(feature = "native"))]
fn draw_marked_by_hand<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (x, y): (i32, i32),
    style: &TextStyle<'_>,
) -> Result<i32, String> {
    area.draw(&Text::new(text, (x, y), style.clone()))
        .map_err(|e| e.to_string())?;
    Ok(x + text_width(area, text, style)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(label: &str) -> Vec<(&str, bool)> {
        runs(label)
            .into_iter()
            .map(|run| (run.text, run.subscript))
            .collect()
    }

    #[test]
    fn subscripts_are_one_character_with_its_marks_or_a_group() {
        assert_eq!(
            texts("F_d  desired"),
            [("F", false), ("d", true), ("  desired", false)]
        );
        assert_eq!(texts("x*_r"), [("x*", false), ("r", true)]);
        assert_eq!(
            texts("k̂_e and k_{min}"),
            [("k̂", false), ("e", true), (" and k", false), ("min", true)]
        );
        // A combining mark stays with its letter in the subscript.
        assert_eq!(texts("a_ê b"), [("a", false), ("ê", true), (" b", false)]);
        assert_eq!(texts("plain"), [("plain", false)]);
        // Broken markup draws what is there, never panics.
        assert_eq!(texts("x_"), [("x", false)]);
        assert_eq!(texts("x_{ab"), [("x", false), ("ab", true)]);
        assert_eq!(plain("σ = M_t ẋ + B_t e"), "σ = Mt ẋ + Bt e");
    }
}
