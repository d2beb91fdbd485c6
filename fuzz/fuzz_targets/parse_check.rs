//! Fuzz target: the parser and checker must never panic, whatever the input, and every
//! diagnostic span must lie inside the source.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    let analysis = dsl::analyze(&src);
    for d in &analysis.diagnostics {
        assert!(d.span.end as usize <= src.len(), "diagnostic span past the end of the source");
    }
});
