//! Parser + checker robustness: random bytes and random token soups never panic, every
//! diagnostic span lies inside the source, and a 5 MB file of matrix literals parses fast.

use proptest::prelude::*;

fn assert_sane(src: &str) {
    let a = dsl::analyze(src);
    let len = src.len() as u32;
    for d in &a.diagnostics {
        assert!(d.span.start <= d.span.end && d.span.end <= len, "{d:?} in {src:?}");
        for (s, _) in &d.labels {
            assert!(s.start <= s.end && s.end <= len, "{d:?}");
        }
        assert!(!d.message.is_empty());
    }
}

const TOKENS: &[&str] = &[
    "let",
    "param",
    "plant",
    "weight",
    "delta",
    "design",
    "interconnect",
    "input",
    "output",
    "G",
    "x",
    "s",
    "A",
    "ss",
    "tf",
    "eye",
    "hinfsyn",
    "musyn",
    "ureal",
    "step",
    "mussv",
    "full",
    "load",
    "order",
    ":",
    "=",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ";",
    "+",
    "-",
    "*",
    "/",
    "^",
    "'",
    "1",
    "0.5",
    "2j",
    "15%",
    "1e-3",
    "\"big.csv\"",
    "\n",
    " ",
    "#c\n",
    "%",
    "1.2.3",
    "\"open",
    "@",
    "export",
    "codegen",
    "lsim",
    "lft",
    "pid",
    "poles",
    "robperf",
    "square",
    "sine",
    "multisine",
    "pulses",
    "constant",
    "true",
    "false",
    "ts",
    "u",
    "\"tustin\"",
    "\"c\"",
    "[1e-3, 1e3, 61]",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let src = String::from_utf8_lossy(&bytes);
        assert_sane(&src);
    }

    #[test]
    fn token_soup_never_panics(idx in proptest::collection::vec(0..TOKENS.len(), 0..120)) {
        let src: String = idx.iter().map(|&i| TOKENS[i]).collect::<Vec<_>>().join(" ");
        assert_sane(&src);
        let glued: String = idx.iter().map(|&i| TOKENS[i]).collect();
        assert_sane(&glued);
    }

    #[test]
    fn mutated_contract_never_panics(cut in 0usize..1200, insert in 0..TOKENS.len(), which in 0usize..3) {
        let base = [
            include_str!("../../../dsl-examples/joint_mixsyn.mu"),
            include_str!("../../../dsl-examples/distillation.mu"),
            include_str!("../../../dsl-examples/export.mu"),
        ][which];
        let mut at = cut.min(base.len());
        while !base.is_char_boundary(at) {
            at -= 1;
        }
        let src = format!("{}{}{}", &base[..at], TOKENS[insert], &base[at..]);
        assert_sane(&src);
        assert_sane(&base[..at]);
    }
}

#[test]
fn five_megabytes_of_matrix_literals_parse_fast() {
    use std::fmt::Write as _;
    let mut src = String::with_capacity(5_300_000);
    let mut k = 0u32;
    let mut i = 0;
    while src.len() < 5_000_000 {
        let _ = write!(src, "let M{i} = [");
        for r in 0..20 {
            for _ in 0..20 {
                k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                let _ = write!(src, "{}.{:04} ", (k >> 16) % 100, k % 10_000);
            }
            src.push_str(if r < 19 { "; " } else { "]\n" });
        }
        i += 1;
    }
    let t = std::time::Instant::now();
    let p = dsl::parse(&src);
    let parse_time = t.elapsed();
    assert!(p.errors.is_empty());
    assert_eq!(p.file.items.len(), i);
    let a = dsl::check(&p.file);
    let total = t.elapsed();
    assert!(a.diagnostics.is_empty());
    // Loose bound: the test profile is opt-level 1 on a shared 2-core machine; in release this
    // takes a small fraction of a second.
    assert!(parse_time.as_secs_f64() < 3.0, "parse took {parse_time:?}");
    assert!(total.as_secs_f64() < 6.0, "parse + check took {total:?}");
}
