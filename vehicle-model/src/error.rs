//! Errors from loading a vehicle file. Every message names the file, and the line and column
//! (parse errors) or the key path with its unit and range (validation errors).

/// Why a vehicle file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    #[error("{path}: cannot read the vehicle file: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// YAML syntax, a wrong type, a missing or an unknown key.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        path: String,
        line: u64,
        column: u64,
        message: String,
    },
    /// A value out of range or inconsistent with the rest of the file; `line` and `column`
    /// (1-based, 0 when unknown) are where `field` is written.
    #[error("{}: `{field}` {message}", at(.path, *.line, *.column))]
    Invalid {
        path: String,
        line: u64,
        column: u64,
        field: String,
        message: String,
    },
}

/// `path:line:column`, or `path` when the place is unknown.
fn at(path: &str, line: u64, column: u64) -> String {
    if line == 0 {
        path.to_string()
    } else {
        format!("{path}:{line}:{}", column.max(1))
    }
}

impl VehicleError {
    /// The file, line and column (1-based; 0 when unknown) this error is about, and what is
    /// wrong there, for a caller that prints `FILE:L:C: error: …`.
    pub fn parts(&self) -> (&str, u64, u64, String) {
        match self {
            VehicleError::Io { path, source } => (
                path,
                0,
                0,
                format!("cannot read the vehicle file: {source}"),
            ),
            VehicleError::Parse {
                path,
                line,
                column,
                message,
            } => (path, *line, *column, message.clone()),
            VehicleError::Invalid {
                path,
                line,
                column,
                field,
                message,
            } => (path, *line, *column, format!("`{field}` {message}")),
        }
    }

    pub(crate) fn parse(path: &str, e: &serde_saphyr::Error) -> VehicleError {
        let (line, column) = e
            .location()
            .map(|l| (l.line(), l.column()))
            .unwrap_or((0, 0));
        // The plain message, without serde-saphyr's own position suffix and snippet.
        let mut message = e.without_snippet().render();
        let suffix = format!(" at line {line}, column {column}");
        if let Some(stripped) = message.strip_suffix(&suffix) {
            message = stripped.to_string();
        }
        VehicleError::Parse {
            path: path.to_string(),
            line,
            column,
            message,
        }
    }
}
