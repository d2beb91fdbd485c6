//! Helpers shared by the integration tests.

/// Tag balance of an XML document, loosely: every `<x …>` closed by `</x>`, or self-closed.
pub(crate) fn assert_well_formed_xml(s: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = s;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').map(|j| i + j).expect("unclosed tag");
        let tag = &rest[i + 1..j];
        assert!(!tag.contains('<'), "`<` inside a tag: {tag}");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched </{name}>");
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            stack.push(tag.split_whitespace().next().unwrap_or("").to_owned());
        }
        let text = &rest[..i];
        assert!(!text.contains('>'), "stray `>` in text: {text}");
        rest = &rest[j + 1..];
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    for amp in s.match_indices('&') {
        let ent = &s[amp.0..s.len().min(amp.0 + 6)];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;"].iter().any(|e| ent.starts_with(e)),
            "raw & in {ent}"
        );
    }
}
