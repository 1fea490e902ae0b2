//! Errors from loading a vehicle file. Every message names the file, line and column, and a
//! validation error also the key path with its unit and range.

/// Why a vehicle file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// Not readable, not a regular file, too large or not text.
    #[error("{}: cannot read the vehicle file: {source}", at(.path, io_at(.source).0, io_at(.source).1))]
    Io {
        path: String,
        #[source]
        source: seahelm_input::InputError,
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
    /// (1-based, 0 when unknown: a spec built in code) are where `field` is written, as the
    /// parsed spec keeps it.
    #[error("{}: `{field}` {message}", at(.path, *.line, *.column))]
    Invalid {
        path: String,
        line: u64,
        column: u64,
        field: String,
        message: String,
    },
}

/// Where an unreadable file is at fault: its start when the whole file is (not a regular
/// file, too large), the first byte that is not UTF-8, unknown for an I/O error.
fn io_at(e: &seahelm_input::InputError) -> (u64, u64) {
    use seahelm_input::InputError as E;
    match e {
        E::Io(_) => (0, 0),
        E::NotRegular { .. } | E::TooLarge { .. } => (1, 1),
        E::NotUtf8 { line, column } => (*line, *column),
    }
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
    /// The stable machine code of this kind of error (`seahelm check --json`): an unreadable
    /// file by why it could not be read, else `vehicle.parse` or `vehicle.invalid`.
    pub fn code(&self) -> &'static str {
        match self {
            VehicleError::Io { source, .. } => source.code(),
            VehicleError::Parse { .. } => "vehicle.parse",
            VehicleError::Invalid { .. } => "vehicle.invalid",
        }
    }

    /// The file, line and column (1-based; 0 when unknown) this error is about, and what is
    /// wrong there, for a caller that prints `FILE:L:C: error: …`.
    pub fn parts(&self) -> (&str, u64, u64, String) {
        match self {
            VehicleError::Io { path, source } => {
                let (line, column) = io_at(source);
                (
                    path,
                    line,
                    column,
                    format!("cannot read the vehicle file: {source}"),
                )
            }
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
