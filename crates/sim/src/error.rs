//! Errors of scenario loading and running.

use thiserror::Error;

/// What went wrong with a scenario. `exit_code` maps it to the command line's
/// codes: 2 for bad input, 1 for a run that failed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The TOML does not match the format (syntax, types, unknown or missing keys).
    #[error("{message}{} at line {line}, column {column}{}", if key.is_empty() { String::new() } else { format!(" (key {key})") }, suggestion.as_ref().map(|s| format!("; did you mean {s}?")).unwrap_or_default())]
    Parse {
        /// The key path, like `planner.pseudo_inverse.null_update` (empty if unknown).
        key: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
        /// The closest valid key or value, for a misspelling.
        suggestion: Option<String>,
    },
    /// A value is out of range or inconsistent with the rest.
    #[error("{key}: {message}")]
    Invalid {
        /// The key path.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A valid request this version cannot run.
    #[error("{key}: {message}")]
    Unsupported {
        /// The key path.
        key: String,
        /// What is missing.
        message: String,
    },
    /// The run itself failed (a planner or controller error mid-run).
    #[error("run failed at step {step}: {source}")]
    Run {
        /// The step.
        step: usize,
        /// What failed.
        #[source]
        source: RunFailure,
    },
}

/// What stopped a run: the error of the planner or of the tracking loop.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RunFailure {
    /// A planner step failed.
    #[error(transparent)]
    Planning(#[from] manip_planning::PlanningError),
    /// The tracking loop failed.
    #[error(transparent)]
    Control(#[from] manip_control::ControlError),
    /// The arm cannot start where the scenario puts it (outside its
    /// limits, or touching an obstacle) and the scenario does not allow it,
    /// or its state stopped being finite.
    #[error("{0}")]
    State(String),
}

impl ScenarioError {
    /// The command-line exit code: 1 for a failed run, 2 for bad input.
    pub fn exit_code(&self) -> u8 {
        match self {
            ScenarioError::Run { .. } | ScenarioError::Io { .. } => 1,
            _ => 2,
        }
    }

    pub(crate) fn invalid(key: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// The 1-based line and column of the value of `key` (a path like
/// `arm.kind`, `planner.pseudo_inverse.dug`, `obstacles[1].position` or
/// `initial.q[3]`) in scenario `text`, when it is written there.
pub(crate) fn locate(text: &str, key: &str) -> Option<(usize, usize)> {
    // The table path and the leaf; `arms[1].planner.dt` is the 2nd `[[arms]]`
    // entry's `[arms.planner]` table.
    let strip = |part: &str| part.split('[').next().unwrap_or(part).to_owned();
    let index = |part: &str| -> usize {
        part.split_once('[')
            .and_then(|(_, rest)| rest.trim_end_matches(']').parse().ok())
            .unwrap_or(0)
    };
    let parts: Vec<&str> = key.split('.').collect();
    let (leaf, tables) = parts.split_last()?;
    let leaf = strip(leaf);
    let table: Vec<String> = tables.iter().map(|p| strip(p)).collect();
    let wanted = table.join(".");
    // The entry of an array of tables: the n-th `[[name]]` header.
    let entry = tables.first().map_or(0, |p| index(p));
    // A key that names a table is found at its header.
    let whole = if wanted.is_empty() {
        leaf.clone()
    } else {
        format!("{wanted}.{leaf}")
    };
    let (mut current, mut seen) = (String::new(), 0usize);
    for (n, line) in text.lines().enumerate() {
        let t = line.trim();
        let in_entry = match table.first() {
            Some(name) if text.contains(&format!("[[{name}]]")) => seen == entry + 1,
            _ => true,
        };
        if let Some(rest) = t.strip_prefix('[') {
            let name = rest
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            if t.starts_with("[[") && Some(name) == table.first().map(String::as_str) {
                seen += 1;
            }
            if name == whole && in_entry {
                return Some((n + 1, 1));
            }
            name.clone_into(&mut current);
            continue;
        }
        let key_here = t.split('=').next().unwrap_or("").trim();
        if current == wanted && in_entry && key_here == leaf && t.contains('=') {
            let column = line.find('=').map_or(1, |c| c + 2);
            return Some((n + 1, column));
        }
    }
    None
}

/// Words users reach for that are far from the key they mean.
const ALIASES: [(&str, &str); 4] = [
    ("file", "urdf"),
    ("path", "urdf"),
    ("type", "kind"),
    ("model", "kind"),
];

/// The backquoted words of a parser message: the first is the offending one,
/// the rest the valid choices (serde's "unknown field `x`, expected one of `a`, `b`").
fn quoted(message: &str) -> Vec<&str> {
    message.split('`').skip(1).step_by(2).collect()
}

/// The key path of a byte offset: the last table header before it plus the
/// key on its line.
fn key_path(text: &str, offset: usize) -> String {
    let before = &text[..offset.min(text.len())];
    let mut table = String::new();
    for line in before.lines() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix('[') {
            let name = rest
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            name.clone_into(&mut table);
        }
    }
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    if let Some(rest) = line.trim().strip_prefix('[') {
        // The error points at a table header: the table itself.
        return rest
            .trim_start_matches('[')
            .split(']')
            .next()
            .unwrap_or("")
            .trim()
            .to_owned();
    }
    let key = line.split('=').next().unwrap_or("").trim();
    if line.contains('=') && !key.starts_with('[') && !key.is_empty() {
        if table.is_empty() {
            key.to_owned()
        } else {
            format!("{table}.{key}")
        }
    } else {
        table
    }
}

/// Turns a TOML error into a [`ScenarioError::Parse`] with line, column, key
/// path and a suggestion.
pub(crate) fn parse_error(text: &str, error: &toml::de::Error) -> ScenarioError {
    let message = error.message().trim().to_owned();
    let offset = error.span().map_or(0, |s| s.start);
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    let words = quoted(&message);
    let mut key = key_path(text, offset);
    let mut suggestion = None;
    if let Some((bad, choices)) = words.split_first() {
        // The error points at a whole table (its header, or an inline
        // table's `{`): the bad key is inside it.
        let rest = &text[offset.min(text.len())..];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let at_table = rest.starts_with('{') || text[line_start..].trim_start().starts_with('[');
        if at_table && message.starts_with("unknown field") && !key.is_empty() {
            key = format!("{key}.{bad}");
        } else if message.starts_with("unknown field") || message.starts_with("missing field") {
            let table = key.rsplit_once('.').map(|(t, _)| t.to_owned());
            let leaf_is_bad = key.ends_with(bad);
            key = match (&table, leaf_is_bad) {
                (_, true) => key.clone(),
                (Some(t), false) if message.starts_with("unknown") => format!("{t}.{bad}"),
                _ if key.is_empty() => (*bad).to_owned(),
                _ => format!("{key}.{bad}"),
            };
        }
        let alias = ALIASES
            .iter()
            .find(|(word, key)| *word == *bad && choices.contains(key))
            .map(|(_, key)| (*key).to_owned());
        suggestion = alias.or_else(|| {
            choices
                .iter()
                .map(|c| (manip_kinematics::edit_distance(bad, c), *c))
                .filter(|(d, c)| *d <= 3 && *d < c.len())
                .min()
                .map(|(_, c)| c.to_owned())
        });
    }
    ScenarioError::Parse {
        key,
        line,
        column,
        message,
        suggestion,
    }
}
