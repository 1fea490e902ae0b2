//! Mission errors: a message with the file, line and column it refers to, rendered with miette.

use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme, NamedSource, SourceSpan};
use serde_saphyr::Location;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One error in a mission file. `line` and `column` are 1-based; 0 means unknown.
#[derive(Debug, Clone)]
pub struct MissionError {
    pub file: PathBuf,
    pub line: u64,
    pub column: u64,
    pub message: String,
    /// The stable machine code of this kind of error, `area.kind` in snake_case
    /// (`seahelm check --json` prints it). It comes from the kind of the error that caused
    /// it (an enum variant, or the check that failed), never from the message: the text may
    /// be reworded, the code stays.
    pub code: &'static str,
    /// The file's text, for the source snippet (absent for I/O errors).
    pub source_text: Option<Arc<str>>,
}

impl MissionError {
    pub fn new(file: &Path, at: Location, message: impl Into<String>) -> Self {
        MissionError {
            file: file.to_path_buf(),
            line: at.line(),
            column: at.column(),
            message: message.into(),
            code: codes::MISSION_INVALID,
            source_text: None,
        }
    }

    /// The same error with another [`MissionError::code`].
    pub fn with_code(mut self, code: &'static str) -> Self {
        self.code = code;
        self
    }

    pub fn with_source(mut self, src: &Arc<str>) -> Self {
        self.source_text = Some(src.clone());
        self
    }

    /// `file:line:column` (line and column omitted when unknown).
    pub fn location(&self) -> String {
        if self.line == 0 {
            format!("{}", self.file.display())
        } else {
            format!(
                "{}:{}:{}",
                self.file.display(),
                self.line,
                self.column.max(1)
            )
        }
    }

    /// The one-line form followed by a miette snippet of the source, when available.
    pub fn render(&self) -> String {
        let mut out = format!("{}: error: {}\n", self.location(), self.message);
        if let (Some(src), true) = (&self.source_text, self.line > 0) {
            if let Some(offset) = byte_offset(src, self.line, self.column) {
                let diag = Snippet {
                    message: self.message.clone(),
                    src: NamedSource::new(self.file.display().to_string(), src.to_string()),
                    span: (offset, 0).into(),
                };
                let handler = GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor());
                let mut s = String::new();
                if handler.render_report(&mut s, &diag).is_ok() {
                    out.push_str(&s);
                }
            }
        }
        out
    }
}

/// The codes of errors the mission crate itself finds (others come from the error types of
/// the crates that find them: `seahelm_input::InputError::code`, the vehicle's, the plugin
/// host's, the chain's).
pub mod codes {
    /// A value the expansion refuses: out of range, a wrong unit, an unknown reference.
    pub const MISSION_INVALID: &str = "mission.invalid";
    /// The vehicle the mission names is not found.
    pub const VEHICLE_NOT_FOUND: &str = "mission.vehicle_not_found";
    /// `vehicle:` is not a vehicle name.
    pub const BAD_VEHICLE_NAME: &str = "mission.bad_vehicle_name";

    /// The code of a YAML error, from serde-saphyr's kind of error.
    pub fn yaml(e: &serde_saphyr::Error) -> &'static str {
        use serde_saphyr::Error as E;
        match e.without_snippet() {
            E::SerdeUnknownField { .. } => "yaml.unknown_key",
            E::SerdeMissingField { .. } => "yaml.missing_key",
            E::SerdeUnknownVariant { .. } => "yaml.unknown_variant",
            E::DuplicateMappingKey { .. } => "yaml.duplicate_key",
            E::SerdeInvalidType { .. }
            | E::SerdeInvalidValue { .. }
            | E::SerdeInvalidLength { .. }
            | E::InvalidScalar { .. }
            | E::InvalidBooleanStrict { .. }
            | E::NullIntoString { .. }
            | E::NonFiniteFloat { .. } => "yaml.wrong_type",
            E::Budget { .. }
            | E::AliasReplayCounterOverflow { .. }
            | E::AliasReplayLimitExceeded { .. }
            | E::AliasExpansionLimitExceeded { .. }
            | E::AliasReplayStackDepthExceeded { .. } => "yaml.too_complex",
            // A message of the mission format's own parsers (a quantity without its unit).
            E::Message { .. } | E::ExternalMessage { .. } => "yaml.invalid_value",
            _ => "yaml.syntax",
        }
    }
}

impl fmt::Display for MissionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location(), self.message)
    }
}

impl std::error::Error for MissionError {}

#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("{message}")]
struct Snippet {
    message: String,
    #[source_code]
    src: NamedSource<String>,
    #[label("here")]
    span: SourceSpan,
}

/// Byte offset of a 1-based line and (character) column, if inside the text.
fn byte_offset(src: &str, line: u64, column: u64) -> Option<usize> {
    let mut offset = 0usize;
    for (i, l) in src.split_inclusive('\n').enumerate() {
        if i as u64 + 1 == line {
            let col = column.saturating_sub(1) as usize;
            let within = l.char_indices().nth(col).map(|(b, _)| b).unwrap_or(l.len());
            return Some(offset + within);
        }
        offset += l.len();
    }
    None
}
