//! Typed errors of the core. Every problem with user data is a [`SpecIssue`] carrying the path of the
//! offending field, so that the front ends can name the file, the field and the reason.

use std::fmt;

/// One problem found in a specification.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecIssue {
    /// Which input the field belongs to: `train`, `topology`, `profile` or `options`.
    pub doc: String,
    /// Dotted path of the field, e.g. `components.motor.efficiency.values[3][2]`.
    pub path: String,
    /// Why the value is refused.
    pub message: String,
}

impl SpecIssue {
    pub fn new(doc: impl Into<String>, path: impl Into<String>, message: impl Into<String>) -> Self {
        SpecIssue { doc: doc.into(), path: path.into(), message: message.into() }
    }
}

impl fmt::Display for SpecIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.doc.is_empty(), self.path.is_empty()) {
            (true, true) => write!(f, "{}", self.message),
            (false, true) => write!(f, "{}: {}", self.doc, self.message),
            (true, false) => write!(f, "{}: {}", self.path, self.message),
            (false, false) => write!(f, "{}: {}: {}", self.doc, self.path, self.message),
        }
    }
}

/// Errors of the core.
#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    /// The input (train, topology, profile, options) is invalid: every problem found is listed.
    #[error("{}", format_issues(.0))]
    Spec(Vec<SpecIssue>),
    /// The input was valid but the simulation could not be carried out.
    #[error("{0}")]
    Simulation(String),
}

fn format_issues(issues: &[SpecIssue]) -> String {
    issues.iter().map(|i| i.to_string()).collect::<Vec<_>>().join("; ")
}

impl Error {
    pub fn spec(doc: &str, path: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Spec(vec![SpecIssue::new(doc, path, message)])
    }
    /// The issues of a spec error (empty for other kinds).
    pub fn issues(&self) -> &[SpecIssue] {
        match self {
            Error::Spec(v) => v,
            Error::Simulation(_) => &[],
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

/// Collects issues while a spec is checked, with a path stack.
pub struct Issues {
    doc: String,
    pub list: Vec<SpecIssue>,
}

impl Issues {
    /// A collector for the issues of one input document (`train`, `topology`, ...).
    pub fn new(doc: &str) -> Self {
        Issues { doc: doc.to_string(), list: Vec::new() }
    }
    pub fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.list.push(SpecIssue::new(self.doc.clone(), path, message));
    }
    pub fn into_result<T>(self, value: T) -> Result<T> {
        if self.list.is_empty() {
            Ok(value)
        } else {
            Err(Error::Spec(self.list))
        }
    }
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// A finite number.
    pub fn finite(&mut self, path: &str, v: f64) -> bool {
        if v.is_finite() {
            true
        } else {
            self.push(path, format!("{v} is not a finite number"));
            false
        }
    }
    /// A finite number > 0.
    pub fn positive(&mut self, path: &str, v: f64) -> bool {
        if self.finite(path, v) {
            if v > 0.0 {
                return true;
            }
            self.push(path, format!("{v} must be greater than 0"));
        }
        false
    }
    /// A finite number in (0, max]: the upper bound catches values off by orders of magnitude.
    pub fn positive_upto(&mut self, path: &str, v: f64, max: f64) -> bool {
        if self.positive(path, v) {
            if v <= max {
                return true;
            }
            self.push(path, format!("{v} is implausibly large (at most {max})"));
        }
        false
    }
    /// A finite number in [0, max].
    pub fn non_negative_upto(&mut self, path: &str, v: f64, max: f64) -> bool {
        if self.non_negative(path, v) {
            if v <= max {
                return true;
            }
            self.push(path, format!("{v} is implausibly large (at most {max})"));
        }
        false
    }
    /// A finite number >= 0.
    pub fn non_negative(&mut self, path: &str, v: f64) -> bool {
        if self.finite(path, v) {
            if v >= 0.0 {
                return true;
            }
            self.push(path, format!("{v} must not be negative"));
        }
        false
    }
    /// A finite number inside [lo, hi].
    pub fn within(&mut self, path: &str, v: f64, lo: f64, hi: f64) -> bool {
        if self.finite(path, v) {
            if v >= lo && v <= hi {
                return true;
            }
            self.push(path, format!("{v} is outside [{lo}, {hi}]"));
        }
        false
    }
    /// An efficiency in (0, 1].
    pub fn efficiency(&mut self, path: &str, v: f64) -> bool {
        if self.finite(path, v) {
            if v > 0.0 && v <= 1.0 {
                return true;
            }
            self.push(path, format!("efficiency {v} is outside (0, 1]"));
        }
        false
    }
    /// Strictly increasing finite axis with at least `min_len` points.
    pub fn axis(&mut self, path: &str, xs: &[f64], min_len: usize) -> bool {
        if xs.len() < min_len {
            self.push(path, format!("needs at least {min_len} points, has {}", xs.len()));
            return false;
        }
        let mut ok = true;
        for (i, &x) in xs.iter().enumerate() {
            if !self.finite(&format!("{path}[{i}]"), x) {
                ok = false;
            }
        }
        if ok {
            for i in 1..xs.len() {
                if xs[i] <= xs[i - 1] {
                    self.push(format!("{path}[{i}]"), format!("axis not strictly increasing ({} after {})", xs[i], xs[i - 1]));
                    return false;
                }
            }
        }
        ok
    }
}
