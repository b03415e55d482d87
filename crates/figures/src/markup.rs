//! Text inside the XML and HTML this crate writes: the animated SVG, the OpenSim files and
//! the HTML page.

/// `s` with `&`, `<`, `>` and `"` escaped: safe as element text and inside a
/// double-quoted attribute value (a parser reads it back as `s`).
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    #[test]
    fn markup_characters_are_escaped_and_the_ampersand_first() {
        assert_eq!(
            super::escape(r#"K <1> & "B""#),
            "K &lt;1&gt; &amp; &quot;B&quot;"
        );
        assert_eq!(super::escape("&lt;"), "&amp;lt;");
    }
}
