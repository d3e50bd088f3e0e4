//! The benchmark cases: N particles on themselves or on M independent targets, and how
//! `--sizes` spells them.

use rust_vpm::{Result, VpmError};

/// One benchmark case: N particles and M targets (the particles themselves when
/// `self_targets`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Case {
    pub n: usize,
    pub m: usize,
    pub self_targets: bool,
}

impl Case {
    /// Particle–particle: N particles on themselves.
    pub fn pp(n: usize) -> Self {
        Case { n, m: n, self_targets: true }
    }
    /// N particles → M independent targets.
    pub fn st(n: usize, m: usize) -> Self {
        Case { n, m, self_targets: false }
    }
    /// Points counted in points per second: N + M (a particle–particle case counts 2N).
    pub fn points(&self) -> usize {
        self.n + self.m
    }
    /// Kernel interactions of a direct sum, N·M.
    pub fn interactions(&self) -> f64 {
        self.n as f64 * self.m as f64
    }
    /// Human label: `pp 1e4` or `1e4→1e6`.
    pub fn label(&self) -> String {
        if self.self_targets {
            format!("pp {}", fmt_count(self.n))
        } else {
            format!("{}→{}", fmt_count(self.n), fmt_count(self.m))
        }
    }
    /// The `--sizes` spelling of this case.
    pub fn spec(&self) -> String {
        if self.self_targets {
            format!("{}", self.n)
        } else {
            format!("{}:{}", self.n, self.m)
        }
    }
}

/// `1e4`, `2.5e5`, `1.01e6` for counts ending in at least three zeros, the plain number otherwise.
pub fn fmt_count(n: usize) -> String {
    let s = n.to_string();
    let t = s.trim_end_matches('0');
    if s.len() - t.len() >= 3 {
        let (first, rest) = t.split_at(1);
        let dot = if rest.is_empty() { "" } else { "." };
        return format!("{first}{dot}{rest}e{}", s.len() - 1);
    }
    s
}

/// Parse a count such as `10000`, `1e4`, `2.5e5` or `1_000`.
pub fn parse_count(s: &str) -> Option<usize> {
    let t = s.trim().replace('_', "");
    if let Ok(n) = t.parse::<usize>() {
        return (n > 0).then_some(n);
    }
    let v: f64 = t.parse().ok()?;
    (v.is_finite() && v >= 1.0 && v.fract() == 0.0 && v <= 1e15).then_some(v as usize)
}

/// Parse one `--sizes` entry: `N`, `N:self` or `N:M`.
pub fn parse_case(s: &str) -> Result<Case> {
    let bad =
        |reason: &str| VpmError::InvalidOption { name: "sizes", value: s.to_string(), reason: reason.to_string() };
    let mut parts = s.split(':');
    let n = parts
        .next()
        .and_then(parse_count)
        .ok_or_else(|| bad("expected N, N:self or N:M with positive integer counts"))?;
    let case = match parts.next() {
        None => Case::pp(n),
        Some(x) if x.trim().eq_ignore_ascii_case("self") => Case::pp(n),
        Some(x) => Case::st(n, parse_count(x).ok_or_else(|| bad("M must be a positive integer count"))?),
    };
    if parts.next().is_some() {
        return Err(bad("too many ':'"));
    }
    Ok(case)
}

/// The default full set of cases.
pub fn full_cases() -> Vec<Case> {
    vec![
        Case::pp(1_000),
        Case::pp(10_000),
        Case::pp(100_000),
        Case::pp(1_000_000),
        Case::st(10_000, 10_000),
        Case::st(10_000, 100_000),
        Case::st(10_000, 1_000_000),
    ]
}

/// The `--quick` set.
pub fn quick_cases() -> Vec<Case> {
    vec![Case::pp(1_000), Case::pp(10_000), Case::st(10_000, 100_000)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_counts_and_cases() {
        assert_eq!(parse_count("1e4"), Some(10_000));
        assert_eq!(parse_count("10000"), Some(10_000));
        assert_eq!(parse_count("2.5e5"), Some(250_000));
        assert_eq!(parse_count("1_000"), Some(1000));
        assert_eq!(parse_count("0"), None);
        assert_eq!(parse_count("1.5"), None);
        assert_eq!(parse_count("x"), None);
        assert_eq!(parse_case("1e3").unwrap(), Case::pp(1000));
        assert_eq!(parse_case("1e3:self").unwrap(), Case::pp(1000));
        assert_eq!(parse_case("1e4:1e6").unwrap(), Case::st(10_000, 1_000_000));
        assert!(parse_case("1e4:1e6:3").is_err());
        assert!(parse_case("a:b").is_err());
        assert_eq!(fmt_count(1_000_000), "1e6");
        assert_eq!(fmt_count(1), "1");
        assert_eq!(fmt_count(250), "250");
        assert_eq!(fmt_count(1500), "1500");
        assert_eq!(fmt_count(250_000), "2.5e5");
        assert_eq!(fmt_count(1_010_000), "1.01e6");
        assert_eq!(fmt_count(1000), "1e3");
        for c in full_cases().into_iter().chain(quick_cases()) {
            assert_eq!(parse_case(&c.spec()).unwrap(), c);
        }
        assert_eq!(Case::pp(10).points(), 20);
    }
}
