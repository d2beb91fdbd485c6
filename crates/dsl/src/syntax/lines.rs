//! Line/column lookup for byte offsets, computed once per source (typst's `lines.rs` idea).
//!
//! [`LineIndex::new`] scans the source once for `\n` and stores the byte offset of every line
//! start; [`LineIndex::line_col`] is then a binary search. Columns count Unicode scalar values
//! (not bytes), so a caret lines up under the right character in a terminal for ASCII and
//! most non-ASCII text.

use super::span::Span;

/// Byte offsets of line starts of one source text.
#[derive(Clone, Debug)]
pub struct LineIndex {
    /// `starts[i]` is the byte offset where line `i` (0-based) begins; `starts[0] == 0`.
    starts: Vec<u32>,
    /// Total length of the source in bytes.
    len: u32,
}

/// A 1-based line and column position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineCol {
    /// 1-based line number.
    pub line: u32,
    /// 1-based column, counted in Unicode scalar values.
    pub col: u32,
}

impl LineIndex {
    /// Indexes the line starts of `src` in one pass.
    pub fn new(src: &str) -> Self {
        let mut starts = vec![0u32];
        starts.extend(
            src.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| u32::try_from(i + 1).unwrap_or(u32::MAX)),
        );
        Self { starts, len: u32::try_from(src.len()).unwrap_or(u32::MAX) }
    }

    /// Number of lines (a trailing newline starts one more, empty, line).
    pub fn line_count(&self) -> usize {
        self.starts.len()
    }

    /// 0-based line containing byte `offset` (offsets past the end map to the last line).
    pub fn line_of(&self, offset: u32) -> usize {
        let offset = offset.min(self.len);
        match self.starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        }
    }

    /// The byte range of 0-based `line`, without its line terminator (`\n` or `\r\n`).
    pub fn line_span(&self, src: &str, line: usize) -> Span {
        let start = self.starts.get(line).copied().unwrap_or(self.len);
        let mut end = self.starts.get(line + 1).map_or(self.len, |&s| s.saturating_sub(1));
        if end > start && src.as_bytes().get(end as usize - 1) == Some(&b'\r') {
            end -= 1;
        }
        Span::new(start, end.max(start))
    }

    /// The text of 0-based `line`, without its line terminator.
    pub fn line_text<'a>(&self, src: &'a str, line: usize) -> &'a str {
        self.line_span(src, line).text(src)
    }

    /// 1-based line and column of byte `offset` in `src`.
    pub fn line_col(&self, src: &str, offset: u32) -> LineCol {
        let line = self.line_of(offset);
        let start = self.starts.get(line).copied().unwrap_or(0) as usize;
        let offset = (offset.min(self.len) as usize).max(start);
        let col = src.get(start..offset).map_or(offset - start, |s| s.chars().count());
        LineCol { line: line as u32 + 1, col: col as u32 + 1 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns() {
        let src = "let a = 1\nlet bé = 2\r\n\nx";
        let idx = LineIndex::new(src);
        assert_eq!(idx.line_count(), 4);
        assert_eq!(idx.line_col(src, 0), LineCol { line: 1, col: 1 });
        assert_eq!(idx.line_col(src, 4), LineCol { line: 1, col: 5 });
        assert_eq!(idx.line_col(src, 10), LineCol { line: 2, col: 1 });
        // "é" is two bytes but one column.
        let eq = src.find(" = 2").unwrap() as u32 + 1;
        assert_eq!(idx.line_col(src, eq), LineCol { line: 2, col: 8 });
        assert_eq!(idx.line_text(src, 1), "let bé = 2");
        assert_eq!(idx.line_text(src, 2), "");
        assert_eq!(idx.line_text(src, 3), "x");
        assert_eq!(idx.line_col(src, 999), LineCol { line: 4, col: 2 });
    }

    #[test]
    fn empty_source() {
        let idx = LineIndex::new("");
        assert_eq!(idx.line_count(), 1);
        assert_eq!(idx.line_col("", 0), LineCol { line: 1, col: 1 });
        assert_eq!(idx.line_text("", 0), "");
    }
}
