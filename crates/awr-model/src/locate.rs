//! Finding lines in description text, for messages about elements whose parser keeps no
//! positions (serde_yaml values).
//!
//! [`Lines`] indexes the line starts of a text once, so a byte offset's line is a binary
//! search and a search "from line n" starts at line n without rescanning the text before
//! it: loading stays linear in the file size.

/// The line starts of a text.
pub(crate) struct Lines<'a> {
    text: &'a str,
    /// Byte offset of the start of each line (the first is 0).
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    /// Index `text` (one pass).
    pub fn new(text: &'a str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        Self { text, starts }
    }

    /// 1-based line of byte offset `pos`.
    pub fn line_of(&self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        // Number of line starts at or before `pos`.
        self.starts.partition_point(|&s| s <= pos)
    }

    /// The lines from 1-based line `from` on, with their 1-based numbers, as
    /// `str::lines` yields them (no `\n`, no trailing `\r`).
    fn lines_from(&self, from: usize) -> impl Iterator<Item = (usize, &'a str)> + '_ {
        let first = from.saturating_sub(1);
        let start = self.starts.get(first).copied().unwrap_or(self.text.len());
        self.text[start..]
            .lines()
            .enumerate()
            .map(move |(i, l)| (first + i + 1, l))
    }

    /// Line of the first `key: value` YAML mapping entry whose value is `value` (quoted or
    /// not), at or after line `from` (1-based).
    pub fn yaml_key_line(&self, key: &str, value: &str, from: usize) -> Option<usize> {
        for (n, line) in self.lines_from(from) {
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
                            return Some(n);
                        }
                    }
                }
                rest = &rest[p + key.len()..];
            }
        }
        None
    }

    /// Line of the first occurrence of the word `word` at or after line `from`.
    pub fn word_line(&self, word: &str, from: usize) -> Option<usize> {
        if word.is_empty() {
            return None;
        }
        for (n, line) in self.lines_from(from) {
            let mut start = 0;
            while let Some(p) = line[start..].find(word) {
                let a = start + p;
                let b = a + word.len();
                let before = line[..a].chars().next_back();
                let after = line[b..].chars().next();
                let is_word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
                if !is_word(before) && !is_word(after) {
                    return Some(n);
                }
                start = b;
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_lines() {
        let t = "a: 1\n- name: hip\n  x: l0\n- name: hip_2\n";
        let l = Lines::new(t);
        assert_eq!(l.yaml_key_line("name", "hip", 1), Some(2));
        assert_eq!(l.yaml_key_line("name", "hip_2", 1), Some(4));
        assert_eq!(l.yaml_key_line("name", "hip", 3), None);
        assert_eq!(l.word_line("l0", 1), Some(3));
        assert_eq!(l.word_line("l0", 4), None);
        assert_eq!(l.word_line("l", 1), None);
        assert_eq!(l.line_of(0), 1);
        assert_eq!(l.line_of(4), 1);
        assert_eq!(l.line_of(5), 2);
        assert_eq!(l.line_of(6), 2);
        assert_eq!(l.line_of(1000), 5);
    }

    #[test]
    fn line_of_agrees_with_counting() {
        let t = "x\r\n\n<a>\n  <b/>\n\nend";
        let l = Lines::new(t);
        for pos in 0..=t.len() + 2 {
            let counted = t.as_bytes()[..pos.min(t.len())]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1;
            assert_eq!(l.line_of(pos), counted, "at {pos}");
        }
    }
}
