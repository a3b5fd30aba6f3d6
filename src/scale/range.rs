//! The `--n` value of a scaling study: a list of sizes.
//!
//! Accepted forms, separated by commas: `7`, `a..b` (both ends included) and `a..b:step`, for
//! example `1..12,14..20:2`. The result is sorted and without repeats, because a study stops a
//! subject at its first timeout and assumes that larger members are harder. Sizes go up to
//! [`MAX_MEMBER`].

use super::study::{MAX_MEMBER, ScaleError};

/// The most sizes one `--n` value may name (guards against `1..1000000000`).
pub const MAX_SIZES: usize = 100_000;

/// Read a list of sizes.
///
/// ```
/// use bolt::scale::parse_sizes;
/// assert_eq!(parse_sizes("1..3,8").unwrap(), [1, 2, 3, 8]);
/// assert_eq!(parse_sizes("2..10:4").unwrap(), [2, 6, 10]);
/// assert!(parse_sizes("5..2").is_err());
/// ```
pub fn parse_sizes(text: &str) -> Result<Vec<usize>, ScaleError> {
    let bad = |why: &str| ScaleError::BadSizes {
        text: text.to_owned(),
        why: why.to_owned(),
    };
    let number = |s: &str| -> Result<usize, ScaleError> {
        let v = s
            .trim()
            .parse::<usize>()
            .map_err(|_| bad(&format!("`{}` is not a non-negative integer", s.trim())))?;
        if v == 0 {
            return Err(bad("sizes start at 1"));
        }
        if v > MAX_MEMBER {
            return Err(bad(&format!(
                "{v} is larger than {MAX_MEMBER}, the largest member a study builds"
            )));
        }
        Ok(v)
    };
    let mut sizes = Vec::new();
    for item in text.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(bad("empty item"));
        }
        let (range, step) = match item.split_once(':') {
            Some((r, s)) => (r, number(s)?),
            None => (item, 1),
        };
        let (lo, hi) = match range.split_once("..") {
            Some((a, b)) => (number(a)?, number(b)?),
            None if step == 1 && !item.contains(':') => {
                let v = number(range)?;
                (v, v)
            }
            None => return Err(bad("a step needs a range `a..b:step`")),
        };
        if lo > hi {
            return Err(bad(&format!("empty range {lo}..{hi}")));
        }
        if (hi - lo) / step + sizes.len() >= MAX_SIZES {
            return Err(bad(&format!("more than {MAX_SIZES} sizes")));
        }
        sizes.extend((lo..=hi).step_by(step));
    }
    sizes.sort_unstable();
    sizes.dedup();
    Ok(sizes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        assert_eq!(parse_sizes("4").unwrap(), [4]);
        assert_eq!(parse_sizes("1..3").unwrap(), [1, 2, 3]);
        // 1, 4, 7 from the stepped range; 2 and 4 from the list; sorted, 4 once.
        assert_eq!(parse_sizes("1..8:3, 4,2").unwrap(), [1, 2, 4, 7]);
        assert_eq!(parse_sizes("100000").unwrap(), [MAX_MEMBER]);
    }

    #[test]
    fn errors() {
        for bad in [
            "",
            "0",
            "a",
            "3..1",
            "1..",
            "1..4:0",
            "4:2",
            "1,,2",
            "1..1000000",
            "4294967296",
            "100001",
        ] {
            assert!(parse_sizes(bad).is_err(), "{bad}");
        }
    }
}
