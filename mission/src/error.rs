//! Mission errors: a message with the file, line and column it refers to, rendered with miette.

use miette::{
    Diagnostic, GraphicalReportHandler, GraphicalTheme, NamedSource, SourceSpan, ThemeCharacters,
    ThemeStyles,
};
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
    /// How many characters from `column` on the error is about (the YAML node's span), 0
    /// when not known: the snippet then underlines to the end of the token at `column`.
    pub width: u64,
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
            width: at.span().len(),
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

    /// The one-line form followed by a miette snippet of the source, when available, without
    /// colour.
    pub fn render(&self) -> String {
        self.render_styled(false)
    }

    /// [`MissionError::render`], in colour when `colour` (for a terminal): the first line is
    /// the same text, `error:` in bold red; the snippet underlines the offending span with
    /// `^`, its width from [`MissionError::width`] or else to the end of the token.
    pub fn render_styled(&self, colour: bool) -> String {
        let mut out = if colour {
            format!(
                "{}: \x1b[1;31merror:\x1b[0m {}\n",
                self.location(),
                self.message
            )
        } else {
            format!("{}: error: {}\n", self.location(), self.message)
        };
        if let (Some(src), true) = (&self.source_text, self.line > 0) {
            if let Some((offset, len)) = span_bytes(src, self.line, self.column, self.width) {
                let diag = Snippet {
                    message: self.message.clone(),
                    src: NamedSource::new(self.file.display().to_string(), src.to_string()),
                    span: (offset, len).into(),
                };
                let characters = ThemeCharacters {
                    underbar: '^',
                    underline: '^',
                    uarrow: '^',
                    ..ThemeCharacters::unicode()
                };
                let styles = if colour {
                    ThemeStyles::ansi()
                } else {
                    ThemeStyles::none()
                };
                let handler =
                    GraphicalReportHandler::new_themed(GraphicalTheme { characters, styles });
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

/// The byte offset and byte length of the span at a 1-based line and (character) column, if
/// inside the text: `width` characters when known (never past the end of the line), else the
/// token there, at least one character.
fn span_bytes(src: &str, line: u64, column: u64, width: u64) -> Option<(usize, usize)> {
    let mut offset = 0usize;
    for (i, l) in src.split_inclusive('\n').enumerate() {
        if i as u64 + 1 == line {
            let text = l.trim_end_matches(['\n', '\r']);
            let col = column.saturating_sub(1) as usize;
            let within = text
                .char_indices()
                .nth(col)
                .map(|(b, _)| b)
                .unwrap_or(text.len());
            let rest = &text[within..];
            let chars = match width {
                0 => token_chars(rest),
                w => (w as usize).min(rest.chars().count()),
            };
            let len: usize = rest.chars().take(chars.max(1)).map(char::len_utf8).sum();
            return Some((offset + within, len));
        }
        offset += l.len();
    }
    None
}

/// The characters of the YAML token `rest` starts with: a quoted scalar to its closing quote,
/// else up to the first space or flow indicator (`,` `[` `]` `{` `}`), or a `: ` or ` #`.
fn token_chars(rest: &str) -> usize {
    let mut chars = rest.chars();
    match chars.next() {
        None => 0,
        Some(q @ ('"' | '\'')) => chars
            .position(|c| c == q)
            .map_or(rest.chars().count(), |n| n + 2),
        Some(_) => {
            let v: Vec<char> = rest.chars().collect();
            let mut n = 0;
            while n < v.len() {
                let c = v[n];
                let key_end = c == ':' && v.get(n + 1).is_none_or(|d| d.is_whitespace());
                if c.is_whitespace() || matches!(c, ',' | '[' | ']' | '{' | '}') || key_end {
                    break;
                }
                n += 1;
            }
            n
        }
    }
}

#[cfg(test)]
mod span_tests {
    use super::{span_bytes, token_chars};

    #[test]
    fn the_token_ends_at_a_space_a_flow_indicator_or_a_key_colon() {
        assert_eq!(token_chars("-15"), 3);
        assert_eq!(token_chars("autor: Seahelm"), 5);
        assert_eq!(token_chars("30 m"), 2);
        assert_eq!(token_chars("tcp/127.0.0.1:7447 x"), 18);
        assert_eq!(token_chars("fast}, next"), 4);
        assert_eq!(token_chars("\"a b\" c"), 5);
        assert_eq!(token_chars(""), 0);
    }

    #[test]
    fn a_known_width_is_kept_within_its_line_and_counts_characters() {
        let src = "a: 1\nname: é-x y\n";
        // Line 2, column 7: "é-x"; é is two bytes.
        assert_eq!(span_bytes(src, 2, 7, 3), Some((11, 4)));
        assert_eq!(
            span_bytes(src, 2, 7, 0),
            Some((11, 4)),
            "to the end of the token"
        );
        assert_eq!(
            span_bytes(src, 2, 7, 100),
            Some((11, 6)),
            "not past the line"
        );
        // Past the end of the line: at its end (drawn as a single `^`).
        assert_eq!(span_bytes(src, 1, 9, 0), Some((4, 0)));
        assert_eq!(span_bytes(src, 3, 1, 0), None);
    }
}
