//! Series colours: ten well-separated hues (no pale yellows), then the same hues dashed.

use plotters::style::RGBColor;

const HUES: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

/// The colour of series `i`.
pub fn colour(i: usize) -> RGBColor {
    HUES[i % HUES.len()]
}

/// Whether series `i` is dashed (it reuses an earlier series' colour).
pub fn dashed(i: usize) -> bool {
    i >= HUES.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_ten_series_have_distinct_colours() {
        for i in 0..10 {
            for j in 0..i {
                assert_ne!(colour(i), colour(j));
            }
            assert!(!dashed(i));
        }
        assert!(dashed(10) && colour(10) == colour(0));
    }
}
