//! The CLI's errors: values with messages, and the exit code each kind maps to.

use std::fmt;
use std::io;

/// Why a command failed.
#[derive(Debug)]
pub enum Error {
    /// The user's input is wrong: a batch line, a `--deg`/`--rad` list, a table file's
    /// contents. Exit code 2.
    Input(String),
    /// Reading or writing failed. Exit code 1.
    Io {
        /// What was being done (`cannot read `q.csv``).
        context: String,
        /// The operating system's reason.
        source: io::Error,
    },
    /// Anything else (an internal failure, such as generated code that does not parse).
    /// Exit code 1.
    Failure(String),
}

impl Error {
    /// An input error with this message.
    pub fn input(message: impl Into<String>) -> Error {
        Error::Input(message.into())
    }

    /// An I/O error while doing `context`.
    pub fn io(context: impl Into<String>, source: io::Error) -> Error {
        Error::Io {
            context: context.into(),
            source,
        }
    }

    /// A failed write to standard output.
    pub fn stdout(source: io::Error) -> Error {
        Error::io("cannot write to standard output", source)
    }

    /// The same error with `prefix: ` put before an input error's message (the line number of
    /// a batch line, the flag of a joint list). Other errors are returned as they are.
    pub fn context(self, prefix: impl fmt::Display) -> Error {
        match self {
            Error::Input(message) => Error::Input(format!("{prefix}: {message}")),
            other => other,
        }
    }

    /// The process exit code: 2 for input errors, 1 for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) => 2,
            Error::Io { .. } | Error::Failure(_) => 1,
        }
    }

    /// Whether this is a write to a closed pipe (`dhkin ... | head`): not worth a message.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, Error::Io { source, .. } if source.kind() == io::ErrorKind::BrokenPipe)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(message) | Error::Failure(message) => f.write_str(message),
            Error::Io { context, source } => write!(f, "{context}: {source}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            Error::Input(_) | Error::Failure(_) => None,
        }
    }
}
