//! The one place where angles cross between degrees (files and reports) and radians (code).

/// Degrees, as written in design files and reports, to radians.
pub fn deg_to_rad(degrees: f64) -> f64 {
    degrees.to_radians()
}

/// Radians, as used in the code, to degrees for files and reports.
pub fn rad_to_deg(radians: f64) -> f64 {
    radians.to_degrees()
}
