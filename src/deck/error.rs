//! Deck errors, each with the place in the deck it refers to.

/// A position in the deck text (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column (characters), from 1.
    pub column: usize,
}

impl Location {
    /// The location of byte offset `offset` in `text`.
    pub fn of_offset(text: &str, offset: usize) -> Self {
        let offset = offset.min(text.len());
        let before = &text[..text.floor_char_boundary_compat(offset)];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location { line, column }
    }
}

trait FloorCharBoundary {
    fn floor_char_boundary_compat(&self, i: usize) -> usize;
}

impl FloorCharBoundary for str {
    fn floor_char_boundary_compat(&self, mut i: usize) -> usize {
        while i > 0 && !self.is_char_boundary(i) {
            i -= 1;
        }
        i
    }
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

fn at(file: &str, loc: &Option<Location>) -> String {
    match loc {
        Some(l) => format!("{file}:{l}"),
        None => file.to_owned(),
    }
}

/// Why a deck could not be loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DeckError {
    /// The file could not be read.
    #[error("cannot read deck {path}: {source}")]
    Read {
        /// Path as given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not valid TOML, or a value has the wrong type.
    #[error("{}: {message}", at(.file, .location))]
    Syntax {
        /// Deck file name.
        file: String,
        /// Where.
        location: Option<Location>,
        /// What.
        message: String,
    },
    /// A key that the deck format does not have.
    #[error("{}: unknown key `{key}`{}{}", at(.file, .location), in_table(.table), hint(.suggestion))]
    UnknownKey {
        /// Deck file name.
        file: String,
        /// Where.
        location: Option<Location>,
        /// The key as written.
        key: String,
        /// Dotted path of the table it appeared in, if known.
        table: Option<String>,
        /// The closest valid key.
        suggestion: Option<String>,
    },
    /// A value that is well-formed but not acceptable (non-physical, inconsistent, unknown name).
    #[error("{}: {path}: {reason}", at(.file, .location))]
    Invalid {
        /// Deck file name.
        file: String,
        /// Where.
        location: Option<Location>,
        /// Dotted parameter path (`vehicle.sat.mass_kg`).
        path: String,
        /// Why, with the numbers.
        reason: String,
    },
    /// A `--set PATH=VALUE` override that cannot be applied.
    #[error("override `{text}`: {reason}")]
    Override {
        /// The override as given.
        text: String,
        /// Why.
        reason: String,
    },
}

fn in_table(t: &Option<String>) -> String {
    t.as_ref().map(|t| format!(" in [{t}]")).unwrap_or_default()
}

fn hint(s: &Option<String>) -> String {
    s.as_ref().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_to_line_and_column() {
        let t = "a = 1\nbb = 2\n";
        assert_eq!(Location::of_offset(t, 0), Location { line: 1, column: 1 });
        assert_eq!(Location::of_offset(t, 6), Location { line: 2, column: 1 });
        assert_eq!(Location::of_offset(t, 9), Location { line: 2, column: 4 });
        assert_eq!(Location::of_offset(t, 999).line, 3);
    }
}
