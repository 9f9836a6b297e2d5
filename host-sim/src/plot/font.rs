//! The font the PNGs are drawn with: the DejaVu Sans subset shipped beside this file
//! (`DejaVuSans-subset.ttf`, licence and the subsetting command in `FONT-LICENSE.txt`), so
//! no system font is needed. A character the subset lacks would be drawn as nothing; every
//! text goes through [`drawable`], which shows it as "?" instead.

use ab_glyph::{Font, FontRef};
use plotters::style::FontStyle;
use std::borrow::Cow;
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("DejaVuSans-subset.ttf");

/// The family name the plots ask plotters for.
pub const FAMILY: &str = "sans-serif";

fn font() -> Option<&'static FontRef<'static>> {
    static PARSED: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    PARSED
        .get_or_init(|| FontRef::try_from_slice(FONT).ok())
        .as_ref()
}

/// Registers the embedded font with plotters as [`FAMILY`] (once).
pub(crate) fn register_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font is not a valid TTF".to_owned())
    })
    .clone()
}

/// True if the embedded font has a glyph for `c` (white space always counts).
pub fn has_glyph(c: char) -> bool {
    c.is_whitespace() || font().is_some_and(|f| f.glyph_id(c).0 != 0)
}

/// The characters of `text` the embedded font cannot draw.
pub fn missing(text: &str) -> Vec<char> {
    text.chars().filter(|&c| !has_glyph(c)).collect()
}

/// `text` with each character the font lacks replaced by "?".
pub fn drawable(text: &str) -> Cow<'_, str> {
    if text.chars().all(has_glyph) {
        Cow::Borrowed(text)
    } else {
        Cow::Owned(
            text.chars()
                .map(|c| if has_glyph(c) { c } else { '?' })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_font_draws_accents_greek_and_symbols() {
        assert_eq!(
            missing("Dieudonné spiral, I²C, 10 m → 15 m, ψ − ψ0 ±δ ≥ 2 °/s"),
            []
        );
    }

    #[test]
    fn a_character_outside_the_subset_is_drawn_as_a_question_mark() {
        assert_eq!(missing("潜水"), ['潜', '水']);
        assert_eq!(drawable("AUV 潜"), "AUV ?");
        assert!(matches!(drawable("Dieudonné"), Cow::Borrowed(_)));
    }
}
