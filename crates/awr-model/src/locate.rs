//! Finding lines in description text, for messages about elements whose parser keeps no
//! positions (serde_yaml values, urdf-rs structs).

/// 1-based line of byte offset `pos`.
pub(crate) fn line_of(text: &str, pos: usize) -> usize {
    text.as_bytes()[..pos.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Line of the first `key: value` YAML mapping entry whose value is `value` (quoted or not),
/// at or after line `from` (1-based).
pub(crate) fn yaml_key_line(text: &str, key: &str, value: &str, from: usize) -> Option<usize> {
    for (i, line) in text.lines().enumerate().skip(from.saturating_sub(1)) {
        let mut rest = line;
        while let Some(p) = rest.find(key) {
            let before_ok = p == 0
                || !rest[..p]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || c == '_');
            let after = rest[p + key.len()..].trim_start();
            if let (true, Some(v)) = (before_ok, after.strip_prefix(':')) {
                let v = v.trim_start().trim_start_matches(['"', '\'']);
                if let Some(tail) = v.strip_prefix(value) {
                    let next = tail.chars().next();
                    if !next.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                        return Some(i + 1);
                    }
                }
            }
            rest = &rest[p + key.len()..];
        }
    }
    None
}

/// Line of the first occurrence of the word `word` at or after line `from`.
pub(crate) fn word_line(text: &str, word: &str, from: usize) -> Option<usize> {
    for (i, line) in text.lines().enumerate().skip(from.saturating_sub(1)) {
        let mut start = 0;
        while let Some(p) = line[start..].find(word) {
            let a = start + p;
            let b = a + word.len();
            let before = line[..a].chars().next_back();
            let after = line[b..].chars().next();
            let is_word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
            if !is_word(before) && !is_word(after) {
                return Some(i + 1);
            }
            start = b;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_lines() {
        let t = "a: 1\n- name: hip\n  x: l0\n- name: hip_2\n";
        assert_eq!(yaml_key_line(t, "name", "hip", 1), Some(2));
        assert_eq!(yaml_key_line(t, "name", "hip_2", 1), Some(4));
        assert_eq!(word_line(t, "l0", 1), Some(3));
        assert_eq!(word_line(t, "l", 1), None);
        assert_eq!(line_of(t, 6), 2);
    }
}
