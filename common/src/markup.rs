//! Text in HTML, SVG and XML: the one escape of `&`, `<`, `>` and `"`, which makes any string
//! safe as element text and as a double-quoted attribute value.

/// `s` with `&`, `<`, `>` and `"` written as entities.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_four_characters_become_entities_and_ampersands_are_not_escaped_twice() {
        assert_eq!(
            super::escape(r#"a<b & "c">"#),
            "a&lt;b &amp; &quot;c&quot;&gt;"
        );
        assert_eq!(super::escape("&lt;"), "&amp;lt;");
        assert_eq!(super::escape("plain"), "plain");
    }
}
