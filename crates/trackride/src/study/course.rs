//! A course by name or file: one of the embedded courses
//! ([`BUILTIN_COURSES`]) or a course file.

use std::path::Path;

use thiserror::Error;

use crate::input::{self, FileKind, InputError};
use crate::terrain::{BUILTIN_COURSES, Course};

/// Why a course cannot be loaded.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CourseError {
    /// The name is empty (or only white space).
    #[error(
        "course '{name}': the course name is empty; give an embedded name ({embedded}) or a course file"
    )]
    EmptyName {
        /// The name as given.
        name: String,
        /// The embedded names, comma-separated.
        embedded: String,
    },
    /// Neither an embedded course nor a file.
    #[error("course {name}: no embedded course and no file of that name; embedded: {embedded}")]
    NotFound {
        /// The name as given.
        name: String,
        /// The embedded names, comma-separated.
        embedded: String,
    },
    /// The file cannot be read or is not a valid course.
    #[error(transparent)]
    Input(#[from] InputError),
}

/// A course with the text it came from (for a content hash).
#[derive(Clone, Debug)]
pub struct LoadedCourse {
    /// The course.
    pub course: Course,
    /// `NAME (embedded)` or the file's path.
    pub label: String,
    /// The TOML text.
    pub text: String,
}

/// The embedded course names, comma-separated.
pub fn embedded_names() -> String {
    BUILTIN_COURSES
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Resolve an embedded course name or a course file: an embedded name wins
/// over a file of the same name.
///
/// # Errors
/// [`CourseError::EmptyName`] for an empty name, [`CourseError::NotFound`]
/// for a name that is neither embedded nor a file (listing the embedded
/// names), [`CourseError::Input`] for a file that cannot be read or is not
/// a valid course.
pub fn load_course(name_or_path: &str) -> Result<LoadedCourse, CourseError> {
    if name_or_path.trim().is_empty() {
        return Err(CourseError::EmptyName {
            name: name_or_path.to_string(),
            embedded: embedded_names(),
        });
    }
    if let Some((n, text)) = BUILTIN_COURSES.iter().find(|(n, _)| *n == name_or_path) {
        return Ok(LoadedCourse {
            course: Course::builtin(n).expect("embedded course"),
            label: format!("{n} (embedded)"),
            text: text.to_string(),
        });
    }
    let path = Path::new(name_or_path);
    if !path.exists() && std::fs::symlink_metadata(path).is_err() {
        return Err(CourseError::NotFound {
            name: name_or_path.to_string(),
            embedded: embedded_names(),
        });
    }
    let text = input::read_text(path, FileKind::Toml)?;
    let course = Course::from_toml_str(&text, &path.display().to_string(), path.parent())?;
    Ok(LoadedCourse {
        course,
        label: path.display().to_string(),
        text,
    })
}
