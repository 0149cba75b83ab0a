//! Turning toml's byte spans into what a person needs: line, column, key path and value.

use std::ops::Range;

use super::ScenarioError;

/// Longest value text quoted in an error.
const MAX_VALUE_CHARS: usize = 60;

/// 1-based line and column (in characters) of byte `offset`.
pub(super) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = floor_char_boundary(text, offset.min(text.len()));
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn clip(s: &str) -> String {
    let s = s.trim();
    if s.chars().count() <= MAX_VALUE_CHARS {
        return s.to_owned();
    }
    let mut out: String = s.chars().take(MAX_VALUE_CHARS).collect();
    out.push('…');
    out
}

/// The table path in force at byte `offset`: `""`, `"dynamics"` or `"obstacles[2]"`.
fn table_at(text: &str, offset: usize) -> String {
    let mut table = String::new();
    let mut counts: Vec<(String, usize)> = Vec::new();
    let mut pos = 0;
    for line in text.split_inclusive('\n') {
        if pos > offset {
            break;
        }
        pos += line.len();
        let t = line.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let name = name.trim().to_owned();
            let n = match counts.iter_mut().find(|(k, _)| *k == name) {
                Some((_, n)) => {
                    *n += 1;
                    *n
                }
                None => {
                    counts.push((name.clone(), 0));
                    0
                }
            };
            table = format!("{name}[{n}]");
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            table = name.trim().to_owned();
        }
    }
    table
}

fn join(table: &str, key: &str) -> String {
    match (table.is_empty(), key.is_empty()) {
        (true, true) => "(document)".to_owned(),
        (true, false) => key.to_owned(),
        (false, true) => table.to_owned(),
        (false, false) => format!("{table}.{key}"),
    }
}

/// The text between the first pair of backticks of `message`.
fn backticked(message: &str) -> Option<&str> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(&message[start..start + len])
}

/// A toml/serde error as a [`ScenarioError::Parse`] naming file, line, key and value.
pub(super) fn parse_error(text: &str, file: &str, e: &toml::de::Error) -> ScenarioError {
    let span = e.span().unwrap_or(0..0);
    let start = floor_char_boundary(text, span.start.min(text.len()));
    let end = floor_char_boundary(text, span.end.clamp(start, text.len()));
    let (line, column) = line_col(text, start);
    let message = e.message().to_owned();
    let table = table_at(text, start);
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_text = text[line_start..].lines().next().unwrap_or("");
    let (key, value) = if message.starts_with("missing field") {
        (
            backticked(&message).unwrap_or("").to_owned(),
            "(missing)".to_owned(),
        )
    } else if message.starts_with("unknown field") {
        let key = backticked(&message).unwrap_or("").to_owned();
        let value = line_text.split_once('=').map_or("", |(_, v)| v);
        (key, clip(value))
    } else {
        // A value error: the key is what precedes `=` on the line, when the span is after it.
        let key = match line_text.split_once('=') {
            Some((k, _)) if start >= line_start + k.len() => k.trim().to_owned(),
            _ => String::new(),
        };
        let value = match &text[start..end] {
            "" => line_text.split_once('=').map_or(line_text, |(_, v)| v),
            v => v,
        };
        (key, clip(value))
    };
    let value = if value.is_empty() {
        "(empty)".to_owned()
    } else {
        value
    };
    ScenarioError::Parse {
        file: file.to_owned(),
        line,
        column,
        key: join(&table, &key),
        value,
        message,
    }
}

/// The line of `key` (or of its longest spanned prefix, e.g. `obstacles[2]` for
/// `obstacles[2].r`).
pub(super) fn line_of_key(
    text: &str,
    spans: &[(String, Range<usize>)],
    key: &str,
) -> Option<usize> {
    spans
        .iter()
        .filter(|(k, _)| key == k || key.starts_with(&format!("{k}.")))
        .max_by_key(|(k, _)| k.len())
        .map(|(_, span)| line_col(text, span.start).0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one_in_characters() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_col(text, 0), (1, 1));
        assert_eq!(line_col(text, 6), (2, 1));
        assert_eq!(line_col(text, 10), (2, 4));
        assert_eq!(line_col(text, 1_000), (3, 1));
    }

    #[test]
    fn table_at_names_array_tables_by_index() {
        let text = "x = 1\n[[obstacles]]\nr = 1\n[[obstacles]]\nr = 2\n[dynamics]\np = 1\n";
        assert_eq!(table_at(text, 0), "");
        assert_eq!(table_at(text, text.find("r = 1").unwrap()), "obstacles[0]");
        assert_eq!(table_at(text, text.find("r = 2").unwrap()), "obstacles[1]");
        assert_eq!(table_at(text, text.find("p = 1").unwrap()), "dynamics");
    }

    #[test]
    fn long_values_are_clipped() {
        let v = clip(&"9".repeat(200));
        assert_eq!(v.chars().count(), MAX_VALUE_CHARS + 1);
    }
}
