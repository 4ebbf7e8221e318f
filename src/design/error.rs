//! Why a design file was refused.

use std::fmt;

/// A design that cannot be used, with everything wrong in it. It displays headed as a
/// design's ([`DesignError::headed`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The file is not valid TOML, has an unknown key or a value of the wrong type. The message
    /// is the TOML reader's, with the line and column.
    Syntax(String),
    /// The file parsed, but values are out of range; one entry per problem.
    Invalid(Vec<FieldError>),
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.headed("design"))
    }
}

impl DesignError {
    /// The message headed for the kind of file refused: `"design"` or `"scene"`.
    pub fn headed(&self, file_kind: &str) -> String {
        match self {
            DesignError::Syntax(message) => quoted_lines_cut(message),
            DesignError::Invalid(errors) => list(file_kind, errors),
        }
    }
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

/// The most characters of one line of a TOML reader's message: it quotes the offending line,
/// which in a hostile file can be megabytes long.
const MAX_QUOTED_LINE_CHARS: usize = 300;

/// `message` with each line cut to [`MAX_QUOTED_LINE_CHARS`]; the line and column it names
/// still place the error.
fn quoted_lines_cut(message: &str) -> String {
    let lines: Vec<String> = message
        .lines()
        .map(|line| match line.char_indices().nth(MAX_QUOTED_LINE_CHARS) {
            Some((end, _)) => format!("{} … (line cut at {MAX_QUOTED_LINE_CHARS} characters)", &line[..end]),
            None => line.to_string(),
        })
        .collect();
    lines.join("\n")
}

fn list(file_kind: &str, errors: &[FieldError]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| format!("  {e}")).collect();
    format!(
        "invalid {file_kind} ({} problem{}):\n{}",
        errors.len(),
        if errors.len() == 1 { "" } else { "s" },
        lines.join("\n")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A TOML reader's message quoting a line of a megabyte is cut to a readable length, and a
    /// short one is kept as it is.
    #[test]
    fn a_syntax_error_quoting_a_huge_line_is_cut() {
        let text = format!("name = \"x\"\nfoo = {}\n", "[".repeat(1_000_000));
        let error = toml::from_str::<toml::Table>(&text).unwrap_err().to_string();
        assert!(error.len() > 1_000_000, "the reader quotes the whole line");
        let said = DesignError::Syntax(error).to_string();
        assert!(said.len() < 2_000, "{} bytes", said.len());
        assert!(said.contains("line 2") && said.contains("(line cut at 300 characters)"), "{said}");
        let short = "TOML parse error at line 1, column 3\n  |\n1 | a =\n  |    ^\n";
        assert_eq!(DesignError::Syntax(short.into()).to_string(), short.trim_end());
    }
}
