//! CSV fields (RFC 4180): a field with a comma, a quote or a line break is quoted, its quotes
//! doubled — so a joint named `a,b` or `x"y` (a URDF may name joints anything) keeps its
//! column.
//!
//! ```
//! assert_eq!(planner::csv::field("f1.joint_0.0"), "f1.joint_0.0");
//! assert_eq!(planner::csv::field("f1.a,b"), "\"f1.a,b\"");
//! assert_eq!(planner::csv::field("x\"y"), "\"x\"\"y\"");
//! ```

use std::borrow::Cow;

/// `s` as one CSV field.
pub fn field(s: &str) -> Cow<'_, str> {
    if s.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", s.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(s)
    }
}

/// One CSV line (without its line break) of `fields`.
pub fn line<S: AsRef<str>>(fields: &[S]) -> String {
    let each: Vec<Cow<str>> = fields.iter().map(|f| field(f.as_ref())).collect();
    each.join(",")
}
