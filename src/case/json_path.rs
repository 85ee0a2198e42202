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

/// The path of the value being read at the end of `prefix`, and serde_json's `message`
/// (without its position) reworded where it would mislead.
///
/// serde_json reports a missing field or a short array after closing its object or array,
/// so the path already names the container. A long array is reported as "trailing
/// characters" at its extra element; every array of the case format has 3 elements.
pub(crate) fn path_at(prefix: &str, message: &str) -> (String, String) {
    let mut stack = scan(prefix);
    let mut message = message.to_string();
    if message == "trailing characters" && matches!(stack.last(), Some(Open::Array(_))) {
        stack.pop();
        message = "too many elements, expected an array of length 3".into();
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
    (path, message)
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

    fn path(prefix: &str) -> String {
        path_at(prefix, "invalid type").0
    }

    #[test]
    fn path_names_the_key_being_read_inside_nested_objects() {
        let prefix = r#"{"rod": {"length": 1, "section": {"circle": {"radius": "a""#;
        assert_eq!(path(prefix), "rod.section.circle.radius");
    }

    #[test]
    fn path_counts_array_elements_and_names_a_closed_array() {
        assert_eq!(
            path(r#"{"tip": {"pose": {"rotation": [[1, 0, 0], [0, 1"#),
            "tip.pose.rotation[1][1]"
        );
        assert_eq!(
            path(r#"{"tip": {"pose": {"rotation": [[1, 0, 0], [0, 1, 0]]"#),
            "tip.pose.rotation"
        );
    }

    #[test]
    fn a_closed_object_is_named_by_its_key_for_a_missing_field() {
        assert_eq!(path(r#"{"rod": {"length": 1, "density": 0}"#), "rod");
        assert_eq!(path(r#"{"rod": {"length": 1}}"#), "");
    }

    #[test]
    fn a_long_array_is_named_without_its_extra_index() {
        let (path, message) = path_at(r#"{"gravity": [0, 0, 1, "#, "trailing characters");
        assert_eq!(path, "gravity");
        assert!(message.contains("length 3"), "{message}");
    }

    #[test]
    fn keys_after_a_comma_and_escaped_quotes_are_tracked() {
        assert_eq!(
            path(r#"{"name": "a \"b\" , {", "rod": {"lenght""#),
            "rod.lenght"
        );
    }
}
