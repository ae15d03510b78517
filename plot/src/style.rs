//! How the panels look: the themes (light, dark, projector), the overlay
//! styles of pinned runs, and sizes scaled to device pixels.

use plotters::prelude::*;

/// Runs that can be drawn over the current one: five pinned runs and the
/// frozen-estimate baseline.
pub const OVERLAY_SLOTS: usize = 6;

/// How an overlay looks in every panel: a colour and a dash pattern (on/off
/// lengths in CSS px), each its own, so overlays differ in both (readable
/// with a colour-vision deficiency, and in grey). The pins' colours are from
/// Paul Tol's "muted" scheme, apart from the current run's Okabe–Ito colours;
/// the baseline is a neutral grey (a reference, as it was). Overlays are
/// drawn on top of the current run, which shows through their gaps.
///
/// Curves that coincide exactly (a pin of the current run, two runs apart
/// only in `K_t`, which cancels) must all stay visible, whichever is on top.
/// So every pattern has the same period, 39 px: its first 18 px are
/// the slot's own shape (long dash, dots, dash-dot, …), drawn over each
/// other; then each slot has a 3 px window where it alone is on (slot `i` at
/// `18 + 3i`), and the last 3 px are left to the current run.
#[derive(Debug, Clone, Copy)]
pub struct OverlayStyle {
    /// A CSS colour, `#rrggbb`, on the light theme.
    pub colour: &'static str,
    /// The same hue lightened for the dark theme (Paul Tol's "light" scheme
    /// where it has one): the muted colours vanish on a dark background.
    pub colour_on_dark: &'static str,
    pub dash: &'static [f64],
}

pub const OVERLAY_STYLES: [OverlayStyle; OVERLAY_SLOTS] = [
    OverlayStyle {
        colour: "#882255", // wine: a long dash (its window joins it)
        colour_on_dark: "#ee8899",
        dash: &[21.0, 18.0],
    },
    OverlayStyle {
        colour: "#332288", // indigo: dots
        colour_on_dark: "#99aaff",
        dash: &[2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 15.0],
    },
    OverlayStyle {
        colour: "#999933", // olive: dash-dot
        colour_on_dark: "#dddd77",
        dash: &[10.0, 3.0, 2.0, 9.0, 3.0, 12.0],
    },
    OverlayStyle {
        colour: "#cc6677", // rose: two dashes
        colour_on_dark: "#ffaabb",
        dash: &[6.0, 3.0, 6.0, 12.0, 3.0, 9.0],
    },
    OverlayStyle {
        colour: "#44aa99", // teal: three short dashes
        colour_on_dark: "#44ddcc",
        dash: &[4.0, 2.0, 4.0, 2.0, 4.0, 14.0, 3.0, 6.0],
    },
    OverlayStyle {
        colour: "#777777", // grey, the frozen-estimate baseline: dash and tick
        colour_on_dark: "#bbbbbb",
        dash: &[14.0, 19.0, 3.0, 3.0],
    },
];

impl OverlayStyle {
    /// Its colour on `theme`, as a CSS colour.
    pub fn colour_for(&self, theme: Theme) -> &'static str {
        if theme.dark {
            self.colour_on_dark
        } else {
            self.colour
        }
    }
}

/// `#rrggbb` → a colour (black for anything else; the table above is all
/// `#rrggbb`, which a test checks).
pub fn parse_hex(colour: &str) -> RGBColor {
    let channel = |at: usize| {
        colour
            .get(at..at + 2)
            .and_then(|hex| u8::from_str_radix(hex, 16).ok())
            .unwrap_or(0)
    };
    if colour.len() == 7 && colour.starts_with('#') {
        RGBColor(channel(1), channel(3), channel(5))
    } else {
        BLACK
    }
}

/// The colours and sizes of one way of showing the panels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    /// Its name in the page and the CLI: `light`, `dark`, `projector`.
    pub name: &'static str,
    pub dark: bool,
    pub background: RGBColor,
    pub ink: RGBColor,
    pub grid: RGBColor,
    pub grid_bold: RGBColor,
    /// The current run's series (Okabe–Ito, distinguishable with the common
    /// colour-vision deficiencies).
    pub blue: RGBColor,
    pub orange: RGBColor,
    pub green: RGBColor,
    pub vermilion: RGBColor,
    /// Bands marking where the proof's assumptions fail (V rising, k̂_e at
    /// its floor), drawn at [`Theme::band_alpha`].
    pub warning: RGBColor,
    pub band_alpha: f64,
    /// Line widths, CSS px: the main curve, a curve drawn over it, a thin
    /// reference line.
    pub thick: f64,
    pub medium: f64,
    pub thin: f64,
    /// Text sizes, CSS px: caption, tick labels and legend, axis titles.
    pub caption_size: f64,
    pub label_size: f64,
    pub axis_size: f64,
}

impl Theme {
    /// The default: white paper.
    pub const LIGHT: Theme = Theme {
        name: "light",
        dark: false,
        background: WHITE,
        ink: RGBColor(40, 40, 40),
        grid: RGBColor(238, 238, 238),
        grid_bold: RGBColor(214, 214, 214),
        blue: RGBColor(0, 114, 178),
        orange: RGBColor(230, 159, 0),
        green: RGBColor(0, 158, 115),
        vermilion: RGBColor(213, 94, 0),
        warning: RGBColor(213, 94, 0),
        band_alpha: 0.16,
        thick: 2.5,
        medium: 1.75,
        thin: 1.25,
        caption_size: 15.0,
        label_size: 12.0,
        axis_size: 13.0,
    };

    /// For `prefers-color-scheme: dark`: light ink on a dark grey, the
    /// Okabe–Ito hues lightened where they are too dark to read on it.
    pub const DARK: Theme = Theme {
        name: "dark",
        dark: true,
        background: RGBColor(24, 26, 30),
        ink: RGBColor(225, 225, 225),
        grid: RGBColor(44, 47, 53),
        grid_bold: RGBColor(66, 70, 78),
        blue: RGBColor(86, 180, 233),
        orange: RGBColor(240, 180, 40),
        green: RGBColor(40, 200, 150),
        vermilion: RGBColor(240, 120, 60),
        warning: RGBColor(240, 120, 60),
        band_alpha: 0.22,
        ..Theme::LIGHT
    };

    /// For a projector at the back of a room: lines at least 3 CSS px, text
    /// at least 16 px, black on white with saturated colours.
    pub const PROJECTOR: Theme = Theme {
        name: "projector",
        dark: false,
        ink: BLACK,
        grid: RGBColor(215, 215, 215),
        grid_bold: RGBColor(170, 170, 170),
        blue: RGBColor(0, 80, 200),
        orange: RGBColor(220, 120, 0),
        green: RGBColor(0, 140, 60),
        vermilion: RGBColor(200, 40, 0),
        warning: RGBColor(220, 0, 0),
        band_alpha: 0.2,
        thick: 5.0,
        medium: 4.0,
        thin: 3.0,
        caption_size: 19.0,
        label_size: 16.0,
        axis_size: 17.0,
        ..Theme::LIGHT
    };

    pub const ALL: [Theme; 3] = [Theme::LIGHT, Theme::DARK, Theme::PROJECTOR];

    /// The theme called `name`, or an error naming the choices.
    pub fn named(name: &str) -> Result<Theme, String> {
        Theme::ALL
            .into_iter()
            .find(|theme| theme.name == name)
            .ok_or_else(|| {
                format!("unknown theme {name:?}: the themes are light, dark and projector")
            })
    }
}

/// A theme at a device pixel ratio: everything the drawing needs to size
/// lines and text in device pixels.
#[derive(Debug, Clone, Copy)]
pub struct Look {
    /// Device pixels per CSS pixel (`window.devicePixelRatio`; 2 for a PNG
    /// for slides).
    pub scale: f64,
    pub theme: Theme,
    /// Combining marks placed by hand (a bitmap backend: see
    /// [`crate::text::draw`]).
    pub hand_marks: bool,
}

impl Look {
    pub fn new(scale: f64, theme: Theme) -> Look {
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        Look {
            scale,
            theme,
            hand_marks: false,
        }
    }

    /// `css` CSS px in device pixels, at least 1.
    pub fn px(self, css: f64) -> u32 {
        (css * self.scale).round().max(1.0) as u32
    }

    pub fn ipx(self, css: f64) -> i32 {
        self.px(css) as i32
    }

    pub fn font(self, css: f64) -> TextStyle<'static> {
        (FontFamily::SansSerif, css * self.scale)
            .into_font()
            .color(&self.theme.ink)
    }

    pub fn caption_font(self) -> TextStyle<'static> {
        self.font(self.theme.caption_size)
    }

    pub fn label_font(self) -> TextStyle<'static> {
        self.font(self.theme.label_size)
    }

    pub fn axis_font(self) -> TextStyle<'static> {
        self.font(self.theme.axis_size)
    }

    pub fn thick(self, colour: RGBColor) -> ShapeStyle {
        colour.stroke_width(self.px(self.theme.thick))
    }

    pub fn medium(self, colour: RGBColor) -> ShapeStyle {
        colour.stroke_width(self.px(self.theme.medium))
    }

    pub fn thin(self, colour: RGBColor) -> ShapeStyle {
        colour.stroke_width(self.px(self.theme.thin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The common period of the overlays' dash patterns, CSS px.
    const DASH_PERIOD: f64 = 39.0;

    /// Whether a dash pattern is on at `at` px along its period.
    fn is_on(dash: &[f64], at: f64) -> bool {
        let mut start = 0.0;
        for (i, length) in dash.iter().enumerate() {
            if at < start + length {
                return i % 2 == 0;
            }
            start += length;
        }
        false
    }

    #[test]
    fn every_overlay_has_its_own_colour_and_a_pattern_of_the_common_period() {
        for (i, style) in OVERLAY_STYLES.iter().enumerate() {
            assert_eq!(style.dash.len() % 2, 0, "slot {i}: on/off pairs");
            assert_eq!(style.dash.iter().sum::<f64>(), DASH_PERIOD, "slot {i}");
            for colour in [style.colour, style.colour_on_dark] {
                assert_ne!(parse_hex(colour), BLACK, "slot {i}: {colour} is #rrggbb");
            }
            for other in &OVERLAY_STYLES[..i] {
                assert_ne!(style.colour, other.colour, "slot {i}'s colour");
                assert_ne!(
                    style.colour_on_dark, other.colour_on_dark,
                    "slot {i}'s dark colour"
                );
                assert_ne!(style.dash, other.dash, "slot {i}'s dash");
            }
        }
    }

    #[test]
    fn coincident_overlays_each_keep_a_window_of_their_own_and_leave_one_to_the_run() {
        // Sample the middle of each pixel of the period.
        for step in 0..DASH_PERIOD as usize {
            let at = step as f64 + 0.5;
            let on: Vec<usize> = (0..OVERLAY_SLOTS)
                .filter(|&slot| is_on(OVERLAY_STYLES[slot].dash, at))
                .collect();
            let window = (at - 18.0) / 3.0;
            if (0.0..OVERLAY_SLOTS as f64).contains(&window) {
                assert_eq!(on, vec![window as usize], "at {at} px");
            } else if at >= 18.0 {
                assert!(on.is_empty(), "the current run's window at {at} px: {on:?}");
            }
        }
    }

    #[test]
    fn the_projector_meets_its_minimum_sizes_and_themes_are_found_by_name() {
        let projector = Theme::named("projector").unwrap();
        assert!(projector.thin >= 3.0 && projector.label_size >= 16.0);
        for theme in Theme::ALL {
            assert_eq!(Theme::named(theme.name).unwrap(), theme);
            assert!(theme.thick > theme.medium && theme.medium > theme.thin);
        }
        let unknown = Theme::named("neon").unwrap_err();
        assert!(
            unknown.contains("\"neon\"") && unknown.contains("projector"),
            "{unknown}"
        );
    }

    /// WCAG relative luminance of a colour.
    fn luminance(colour: RGBColor) -> f64 {
        let linear = |channel: u8| {
            let c = f64::from(channel) / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * linear(colour.0) + 0.7152 * linear(colour.1) + 0.0722 * linear(colour.2)
    }

    fn contrast(a: RGBColor, b: RGBColor) -> f64 {
        let (a, b) = (luminance(a), luminance(b));
        (a.max(b) + 0.05) / (a.min(b) + 0.05)
    }

    #[test]
    fn every_curve_colour_stands_out_from_its_background() {
        // WCAG asks 4.5:1 for text and 3:1 for graphics. The dark and
        // projector themes meet 3:1 with the run's own series; the light one
        // keeps Okabe–Ito's orange (x_r, σ) at 2.25:1 for its colour-vision
        // safety, and Paul Tol's muted teal overlay is 2.82:1 on white.
        for theme in Theme::ALL {
            let ink = contrast(theme.ink, theme.background);
            assert!(ink >= 4.5, "{}: ink at {ink:.2}", theme.name);
            let series = if theme == Theme::LIGHT { 2.2 } else { 3.0 };
            for colour in [theme.blue, theme.orange, theme.green, theme.vermilion] {
                let ratio = contrast(colour, theme.background);
                assert!(ratio >= series, "{}: {colour:?} at {ratio:.2}", theme.name);
            }
            for style in OVERLAY_STYLES {
                let ratio = contrast(parse_hex(style.colour_for(theme)), theme.background);
                assert!(
                    ratio >= 2.8,
                    "{}: {} at {ratio:.2}",
                    theme.name,
                    style.colour
                );
            }
        }
    }
}
