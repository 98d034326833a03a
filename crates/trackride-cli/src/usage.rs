//! The error of a bad combination of command-line arguments.

/// A bad combination of command-line arguments that clap cannot check on
/// its own (e.g. a minimum above a maximum); exits with code 2 like clap's
/// own argument errors.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}
