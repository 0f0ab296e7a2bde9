//! Lines of byte offsets in description text (the URDF reader's element positions; YAML
//! nodes get theirs from the parser's spans, `spans.rs`).
//!
//! [`Lines`] indexes the line starts of a text once, so a byte offset's line is a binary
//! search: loading stays linear in the file size.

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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_lines() {
        let t = "a: 1\n- name: hip\n  x: l0\n- name: hip_2\n";
        let l = Lines::new(t);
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
