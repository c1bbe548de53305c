//! Text positions for error messages.

/// The line (from 1) of byte `offset` in `src` (offsets past the end give the last line).
pub fn line_of(src: &str, offset: usize) -> usize {
    src.as_bytes()[..offset.min(src.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    #[test]
    fn lines_count_from_one() {
        let s = "a\nbb\nc";
        assert_eq!(
            [0, 1, 2, 5, 99].map(|o| super::line_of(s, o)),
            [1, 1, 2, 3, 3]
        );
    }
}
