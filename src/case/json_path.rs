//! The JSON path (`rod.section.circle.radius`, `tip.pose.rotation[1]`) at the point where
//! serde_json stopped, so that a parse error names the field even when serde's own message
//! names only the last key (`unknown field `lenght``).
//!
//! serde_json reports a line and column; the text before that point is valid JSON for data
//! errors (wrong type, unknown field, missing field), so a small scanner that tracks the
//! open objects and arrays recovers the path. For syntax errors the path is a best-effort
//! hint; the scanner never fails.

/// One open container of the scan.
enum Open {
    /// An object and the key whose value is being read (none before the first key, or
    /// right after a comma).
    Object(Option<String>),
    /// An array and the index of the element being read.
    Array(usize),
}

/// The path of the value being read at the end of `prefix`. `message` is serde_json's
/// message without its position: a `missing field` names a field of the enclosing object,
/// and an `invalid length` is about the array itself, not its last element.
pub(crate) fn path_at(prefix: &str, message: &str) -> String {
    let mut stack = scan(prefix);
    if message.starts_with("missing field") {
        if let Some(Open::Object(key)) = stack.last_mut() {
            *key = None;
        }
    }
    if message.starts_with("invalid length") && matches!(stack.last(), Some(Open::Array(_))) {
        stack.pop();
    }
    let mut path = String::new();
    for open in &stack {
        match open {
            Open::Object(Some(key)) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
            }
            Open::Object(None) => {}
            Open::Array(index) => path.push_str(&format!("[{index}]")),
        }
    }
    path
}

/// The containers open at the end of `prefix`, outermost first.
fn scan(prefix: &str) -> Vec<Open> {
    let mut stack: Vec<Open> = Vec::new();
    let mut chars = prefix.chars();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                let text = read_string(&mut chars);
                // A string in key position (no key yet) is the key; otherwise a value.
                if let Some(Open::Object(key @ None)) = stack.last_mut() {
                    *key = Some(text);
                }
            }
            '{' => stack.push(Open::Object(None)),
            '[' => stack.push(Open::Array(0)),
            '}' | ']' => {
                stack.pop();
            }
            ',' => match stack.last_mut() {
                Some(Open::Object(key)) => *key = None,
                Some(Open::Array(index)) => *index += 1,
                None => {}
            },
            _ => {}
        }
    }
    stack
}

/// Reads a string's content up to its closing quote (or the end of the prefix), keeping
/// escapes as written except `\"` and `\\`.
fn read_string(chars: &mut std::str::Chars<'_>) -> String {
    let mut text = String::new();
    while let Some(c) = chars.next() {
        match c {
            '"' => break,
            '\\' => match chars.next() {
                Some(e @ ('"' | '\\')) => text.push(e),
                Some(e) => {
                    text.push('\\');
                    text.push(e);
                }
                None => break,
            },
            _ => text.push(c),
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::path_at;

    #[test]
    fn path_names_the_key_being_read_inside_nested_objects() {
        let prefix = r#"{"rod": {"length": 1, "section": {"circle": {"radius": "a""#;
        assert_eq!(path_at(prefix, "invalid type"), "rod.section.circle.radius");
    }

    #[test]
    fn path_counts_array_elements_and_drops_them_for_a_length_error() {
        let prefix = r#"{"tip": {"pose": {"rotation": [[1, 0, 0], [0, 1"#;
        assert_eq!(path_at(prefix, "invalid type"), "tip.pose.rotation[1]");
        assert_eq!(path_at(prefix, "invalid length 2"), "tip.pose.rotation");
    }

    #[test]
    fn a_missing_field_is_named_by_its_enclosing_object() {
        let prefix = r#"{"rod": {"length": 1, "density": 0"#;
        assert_eq!(path_at(prefix, "missing field `section`"), "rod");
    }

    #[test]
    fn keys_after_a_comma_and_escaped_quotes_are_tracked() {
        let prefix = r#"{"name": "a \"b\" , {", "rod": {"lenght""#;
        assert_eq!(path_at(prefix, "unknown field `lenght`"), "rod.lenght");
    }
}
