//! What both experiments' sections share: progress lines on standard error and JSON numbers.

/// A progress line on standard error.
pub fn progress(msg: &str) {
    eprintln!("[dhkin reproduce] {msg}");
}

/// JSON has no NaN or infinity: such values become `null`.
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}
