//! XML text escaping, shared by the SVG figures and the MJCF model.

/// `text` with `&`, `<`, `>` and quotes escaped for XML text and attributes (SVG figures drawn
/// by hand, such as the hand snapshots, and the MJCF model).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}
