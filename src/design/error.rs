//! Why a design file was refused.

use std::fmt;

/// A design that cannot be used, with everything wrong in it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The file is not valid TOML, has an unknown key or a value of the wrong type. The message
    /// is the TOML reader's, with the line and column.
    #[error("{0}")]
    Syntax(String),
    /// The file parsed, but values are out of range; one entry per problem.
    #[error("{}", list(.0))]
    Invalid(Vec<FieldError>),
}

/// One invalid value: which key, what it was, and why it cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// Dotted key, as in the file: `pattern.alpha`.
    pub field: String,
    /// The value as written, with its unit.
    pub value: String,
    /// Why it is refused and what to change.
    pub reason: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.reason)
    }
}

fn list(errors: &[FieldError]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| format!("  {e}")).collect();
    format!(
        "invalid design ({} problem{}):\n{}",
        errors.len(),
        if errors.len() == 1 { "" } else { "s" },
        lines.join("\n")
    )
}
