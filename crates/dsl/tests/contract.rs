//! The two contract files of issue 9 parse and check with no diagnostic at all, and the
//! checked program has the expected bindings, kinds and jobs.

use dsl::ast::BindingKind;
use dsl::check::{Role, types::Ty};

fn example(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dsl-examples").join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn primitives_is_clean() {
    let a = dsl::analyze(&example("primitives.mu"));
    assert!(a.diagnostics.is_empty(), "{:#?}", a.diagnostics);
    let p = &a.program;
    assert_eq!(p.bindings.len(), 15);
    let jobs: Vec<_> = p.jobs().map(|b| (b.name.name.as_str(), b.job.unwrap_or(""))).collect();
    assert_eq!(
        jobs,
        vec![
            ("n", "hinfnorm"),
            ("h2", "h2norm"),
            ("ric", "care"),
            ("k", "lqr"),
            ("m", "mussv"),
            ("hs", "hsvd"),
            ("Gr", "balred"),
            ("Gh", "hankelmr"),
            ("st", "step"),
        ]
    );
    assert_eq!(
        p.get("M").map(|b| b.ty.ty.clone()),
        Some(Ty::Num { shape: dsl::check::types::Shape::new(2, 2), complex: true })
    );
    assert_eq!(p.get("G").map(|b| b.deps.clone()), Some(vec!["A".to_owned(), "B".to_owned()]));
}

#[test]
fn joint_mixsyn_is_clean() {
    let a = dsl::analyze(&example("joint_mixsyn.mu"));
    assert!(a.diagnostics.is_empty(), "{:#?}", a.diagnostics);
    let p = &a.program;
    let kinds: Vec<_> = p.bindings.iter().map(|b| (b.name.name.as_str(), b.role)).collect();
    assert_eq!(kinds[0], ("a", Role::Binding(BindingKind::Param)));
    assert_eq!(kinds[5], ("P", Role::Interconnect));
    assert_eq!(
        p.get("P").map(|b| b.ty.ty.clone()),
        Some(Ty::Interconnect { inputs: 3, outputs: 3 })
    );
    assert!(p.get("P").is_some_and(|b| b.ty.uncertain));
    assert!(p.get("G").is_some_and(|b| b.ty.uncertain));
    assert_eq!(p.get("Kr").and_then(|b| b.job), Some("hankelmr"));
    assert_eq!(p.jobs().count(), 5);
}

#[test]
fn docs_describe_every_builtin() {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/dsl.md");
    let doc = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for b in dsl::check::builtins::BUILTINS {
        assert!(doc.contains(&format!("### `{}`", b.name)), "docs/dsl.md lacks `{}`", b.name);
        let sig = b.signature();
        assert!(doc.contains(&format!("`{sig}`")), "docs/dsl.md lacks the signature `{sig}`");
    }
}
