//! Diagnostics of the loaders: every problem names the file, the element and, where
//! known, the line; a loader collects all of them before failing.

use std::fmt;

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The description cannot be used.
    Error,
    /// The description loads, but the user should know.
    Warning,
}

/// One problem found in a description file.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The file, as the user named it.
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// The offending element, e.g. "joint `hip_1`".
    pub element: String,
    /// What is wrong (lower case, no trailing period).
    pub message: String,
    /// What to do about it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A new error.
    pub fn error(file: &str, line: Option<usize>, element: &str, message: &str) -> Self {
        Self {
            severity: Severity::Error,
            file: file.to_string(),
            line,
            element: element.to_string(),
            message: message.to_string(),
            help: None,
        }
    }
    /// A new warning.
    pub fn warning(file: &str, line: Option<usize>, element: &str, message: &str) -> Self {
        Self {
            severity: Severity::Warning,
            ..Self::error(file, line, element, message)
        }
    }
    /// Attach a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{kind}: {}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {}: {}", self.element, self.message)?;
        if let Some(h) = &self.help {
            write!(f, "\n  help: {h}")?;
        }
        Ok(())
    }
}

/// All errors of one file (never empty when returned as an `Err`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadErrors {
    /// The diagnostics, in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

impl LoadErrors {
    /// A single error.
    pub fn single(d: Diagnostic) -> Self {
        Self {
            diagnostics: vec![d],
        }
    }
}

impl fmt::Display for LoadErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{d}")?;
        }
        let n = self
            .diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count();
        if n > 1 {
            write!(f, "\n{n} errors")?;
        }
        Ok(())
    }
}

impl std::error::Error for LoadErrors {}

/// Collector used by the loaders.
#[derive(Debug, Default)]
pub(crate) struct Sink {
    pub file: String,
    pub diags: Vec<Diagnostic>,
}

impl Sink {
    pub fn new(file: &str) -> Self {
        Self {
            file: file.to_string(),
            diags: Vec::new(),
        }
    }
    pub fn error(&mut self, line: Option<usize>, element: &str, message: impl AsRef<str>) {
        let d = Diagnostic::error(&self.file, line, element, message.as_ref());
        self.diags.push(d);
    }
    pub fn error_help(
        &mut self,
        line: Option<usize>,
        element: &str,
        message: impl AsRef<str>,
        help: impl Into<String>,
    ) {
        let d = Diagnostic::error(&self.file, line, element, message.as_ref()).with_help(help);
        self.diags.push(d);
    }
    pub fn warn(&mut self, line: Option<usize>, element: &str, message: impl AsRef<str>) {
        let d = Diagnostic::warning(&self.file, line, element, message.as_ref());
        self.diags.push(d);
    }
    pub fn has_errors(&self) -> bool {
        self.diags.iter().any(|d| d.severity == Severity::Error)
    }
    /// Split into (errors → Err) or warnings.
    pub fn finish(self) -> Result<Vec<Diagnostic>, LoadErrors> {
        if self.has_errors() {
            let diagnostics = self
                .diags
                .into_iter()
                .filter(|d| d.severity == Severity::Error)
                .collect();
            Err(LoadErrors { diagnostics })
        } else {
            Ok(self.diags)
        }
    }
}
