//! How a strand sits on its anchor holes once tied, with the cell at rest: its rest length (the
//! knots' distance, unstretched) against the holes' spacing there. Bands at the rest width are
//! just straight; shorter ones are stretched and pull the cell in, longer ones hang slack until
//! it is pressed. The guides tell the maker which, so that a stretched band is not mistaken for
//! a mis-tied one.

/// Closer than this (mm) a strand's rest length and its holes' spacing count as equal: less than
/// a maker can mark on a band.
pub const STRAIGHT_WITHIN_MM: f64 = 0.05;

/// A tied strand at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BandFit {
    /// As long as its holes are apart.
    Straight,
    /// Shorter than its holes' spacing: stretched by this much (mm).
    Stretched(f64),
    /// Longer than its holes' spacing: slack by this much (mm).
    Slack(f64),
}

impl BandFit {
    /// The fit of a strand of `rest_length` between holes `hole_spacing` apart (mm).
    pub fn of(rest_length: f64, hole_spacing: f64) -> BandFit {
        let stretch = hole_spacing - rest_length;
        if stretch.abs() < STRAIGHT_WITHIN_MM {
            BandFit::Straight
        } else if stretch > 0.0 {
            BandFit::Stretched(stretch)
        } else {
            BandFit::Slack(-stretch)
        }
    }
}

impl std::fmt::Display for BandFit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BandFit::Straight => f.write_str("just straight"),
            BandFit::Stretched(by) => write!(f, "stretched by {by:.2} mm"),
            BandFit::Slack(by) => write!(f, "slack by {by:.2} mm"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_strand_shorter_than_its_holes_spacing_is_stretched_and_a_longer_one_slack() {
        assert_eq!(BandFit::of(16.80, 16.849), BandFit::Straight);
        assert_eq!(BandFit::of(16.88, 16.849), BandFit::Straight);
        assert_eq!(BandFit::of(16.91, 16.849), BandFit::Slack(16.91 - 16.849));
        assert_eq!(BandFit::of(14.0, 16.0), BandFit::Stretched(2.0));
        assert_eq!(BandFit::of(17.5, 16.0), BandFit::Slack(1.5));
        assert_eq!(BandFit::of(14.0, 16.0).to_string(), "stretched by 2.00 mm");
        assert_eq!(BandFit::of(17.5, 16.0).to_string(), "slack by 1.50 mm");
    }
}
