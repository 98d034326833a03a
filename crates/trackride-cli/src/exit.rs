//! One exit-code convention: 2 for every user error (a bad option value, a
//! bad or refused file, an unknown name, an existing output, a refused
//! size, a model or setting the engine refuses), 1 only for internal
//! failures (a numerical method that failed, an unwritable disk).
//!
//! The engine classifies its own errors ([`trackride::user_error`], shared
//! with the Python package); this module adds the command line's own usage
//! errors.

use crate::usage::UsageError;

/// Exit code for a user error.
pub const USER_ERROR: u8 = 2;
/// Exit code for an internal failure.
pub const INTERNAL_ERROR: u8 = 1;

/// Whether `e` (anywhere in its chain) is the user's error.
pub fn is_user_error(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<UsageError>() || c.is::<clap::Error>() || trackride::user_error::is_users(c)
    })
}

/// The exit code for `e`.
pub fn code(e: &anyhow::Error) -> u8 {
    if is_user_error(e) {
        USER_ERROR
    } else {
        INTERNAL_ERROR
    }
}
