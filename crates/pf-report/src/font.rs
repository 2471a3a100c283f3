//! The one font of every chart and picture: DejaVu Sans embedded in the binary, so no
//! fontconfig or freetype is needed.

use std::sync::Once;

use plotters::style::FontStyle;

/// Registers the embedded DejaVu Sans as "sans-serif" (once per process).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid; a failure would only lose the text.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}
