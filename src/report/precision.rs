//! How many decimals a report needs to tell a design's value from the limit it crossed: at a
//! fixed three, a band 2e-5 mm too long read "27.042 mm is 0.000 mm longer than 27.042 mm".

/// The most decimals a report prints to tell two values apart; closer than this they print
/// as equal, which at 1e-9 mm or MPa they are for every purpose of a maker or a lab.
const MAX_DECIMALS: usize = 9;

/// The fewest decimals, at least `at_least` and at most [`MAX_DECIMALS`], at which `value` and
/// `limit` print differently and their difference prints as non-zero.
pub fn decimals_to_tell_apart(value: f64, limit: f64, at_least: usize) -> usize {
    let difference = (value - limit).abs();
    (at_least..=MAX_DECIMALS)
        .find(|&decimals| {
            format!("{value:.decimals$}") != format!("{limit:.decimals$}")
                && !format!("{difference:.decimals$}").trim_start_matches(['0', '.']).is_empty()
        })
        .unwrap_or(MAX_DECIMALS.max(at_least))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_far_apart_keep_the_decimals_asked_for() {
        assert_eq!(decimals_to_tell_apart(27.05, 27.0418, 3), 3);
        assert_eq!(decimals_to_tell_apart(12.0, 12.127, 3), 3);
    }

    #[test]
    fn values_close_together_get_the_decimals_that_tell_them_apart() {
        // 27.04180 against 27.04182: equal to four decimals, and their difference 2e-5.
        let decimals = decimals_to_tell_apart(27.0418, 27.041_82, 3);
        assert_eq!(decimals, 5);
        assert_eq!(format!("{:.decimals$}", 27.041_82 - 27.0418), "0.00002");
        // A difference that rounds up to the last decimal still counts at that decimal.
        assert_eq!(decimals_to_tell_apart(1.0, 1.0006, 3), 3);
    }

    #[test]
    fn values_equal_to_every_decimal_stop_at_the_most() {
        assert_eq!(decimals_to_tell_apart(5.0, 5.0, 3), MAX_DECIMALS);
        assert_eq!(decimals_to_tell_apart(5.0, 5.0 + 1e-12, 3), MAX_DECIMALS);
        assert_eq!(decimals_to_tell_apart(5.0, 5.0, 12), 12);
    }
}
