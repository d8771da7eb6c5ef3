//! The code generator under hostile input: random and adversarial attribute
//! contents always give tokens or spanned errors, never a panic.

use proptest::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Fragments a confused or malicious user might put inside an attribute.
fn fragment() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("revolute".to_string()),
        Just("prismatic".to_string()),
        Just("a".to_string()),
        Just("theta".to_string()),
        Just("task".to_string()),
        Just("position".to_string()),
        Just("pose".to_string()),
        Just("=".to_string()),
        Just(",".to_string()),
        Just("-".to_string()),
        Just("1e400".to_string()),
        Just("-0.0".to_string()),
        Just("0".to_string()),
        Just("\"3\"".to_string()),
        Just("'c'".to_string()),
        Just("true".to_string()),
        Just("(a = 1)".to_string()),
        Just(":".to_string()),
        Just("{ a: 1.0 }".to_string()),
        Just("revolute { a: 1.0 }".to_string()),
        Just("prismatic { theta: }".to_string()),
        Just("[x]".to_string()),
        Just("{}".to_string()),
        Just("l3".to_string()),
        Just("self".to_string()),
        Just("::std::f64::consts::PI".to_string()),
        Just("1.0f32".to_string()),
        Just("0x10".to_string()),
        Just("999999999999999999999999999999".to_string()),
        (0.0f64..1e3).prop_map(|v| format!("{v}")),
        "[a-z_][a-z0-9_]{0,8}",
        Just("9".repeat(400)),
    ]
}

fn attribute() -> impl Strategy<Value = String> {
    (
        prop_oneof![
            Just("joints"),
            Just("arm"),
            Just("doc"),
            Just("dh"),
            Just("joints2")
        ],
        prop::collection::vec(fragment(), 0..8),
    )
        .prop_map(|(name, parts)| format!("#[{name}({})]", parts.join(" ")))
}

fn item() -> impl Strategy<Value = String> {
    (
        prop::collection::vec(attribute(), 0..20),
        prop_oneof![
            Just("struct Arm;"),
            Just("struct Arm { l3: f64, a: f32 }"),
            Just("enum Arm { A }"),
            Just("struct Arm<T>(T);")
        ],
    )
        .prop_map(|(attrs, body)| format!("{}\n{body}", attrs.join("\n")))
}

/// Runs the generator; only a panic fails.
fn expand(src: &str) -> Result<(), TestCaseError> {
    let Ok(input) = syn::parse_str::<syn::DeriveInput>(src) else {
        return Ok(()); // not Rust: the compiler rejects it before the derive runs
    };
    let out = catch_unwind(AssertUnwindSafe(|| {
        nullspace_codegen::derive_planar_arm(&input)
    }));
    prop_assert!(out.is_ok(), "panicked on:\n{src}");
    let text = out.unwrap().to_string();
    prop_assert!(
        text.contains("compile_error") || text.contains("impl"),
        "no output for:\n{src}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: if std::env::var_os("NULLSPACE_LONG_TESTS").is_some() { 50_000 } else { 2000 }, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    #[ignore = "slow: CI runs it (cargo test --tests -- --ignored)"]
    fn random_attributes_never_panic(src in item()) {
        expand(&src)?;
    }

    /// Attributes that are valid but for one random fragment.
    #[test]
    fn nearly_valid_inputs_never_panic(extra in fragment(), at in 0usize..3, n in 3usize..8) {
        let mut joints: Vec<String> = (0..n).map(|_| "revolute { a: 1.0 }".to_string()).collect();
        joints[at] = format!("revolute {{ a: 1.0, {extra} }}");
        expand(&format!("#[joints({})]\nstruct Arm {{ l3: f64 }}", joints.join(", ")))?;
    }
}

#[test]
fn truncated_and_nested_garbage_never_panics() {
    let cases = [
        "#[joints(]\nstruct Arm;",
        "#[joints(revolute { a: }, revolute { a: 1.0 }, revolute { a: 1.0 })]\nstruct Arm;",
        "#[joints(revolute { a: ((((1.0)))) })]\nstruct Arm;",
        "#[joints(revolute { prismatic { a: 1 } })]\nstruct Arm;",
        "#[joints(revolute(a = 1.0))]\nstruct Arm;",
        "#[joints]\n#[joints]\n#[joints()]\nstruct Arm;",
        "#[joints = 3]\nstruct Arm;",
        "#[joints(revolute { a: 1.0 },,)]\nstruct Arm;",
        "#[joints(revolute { a = 1.0 })]\nstruct Arm;",
        "#[dh(revolute, a = 1.0)]\n#[dh]\nstruct Arm;",
        "#[arm]\n#[arm(task)]\n#[arm(task = )]\nstruct Arm;",
        "#[joints(revolute { a: -l3 }, revolute { a: 1.0 }, revolute { a: 1.0 })]\nstruct Arm { l3: f64 }",
        "#[joints(revolute { a: 1.0, theta: --1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]\nstruct Arm;",
        "#[joints(revolute { a: 0, theta: 0 }, revolute { a: 0 }, revolute { a: 0 })]\nstruct Arm;",
        "#[joints(revolute { a: 1.0 }, revolute { a: 1.0 }, revolute { a: 1.0 })]\nstruct Arm<T> { x: T, #[joints] y: T }",
    ];
    for src in cases {
        let r = std::panic::catch_unwind(|| expand(src));
        assert!(matches!(r, Ok(Ok(()))), "{src}");
    }
}

#[test]
fn the_largest_supported_arm_expands() {
    let joints = vec!["revolute { a: 1.0 }"; nullspace_codegen::spec::MAX_JOINTS];
    let attrs = format!("#[joints({})]\n", joints.join(", "));
    let input: syn::DeriveInput =
        syn::parse_str(&format!("#[arm(task = pose)]\n{attrs}struct Arm;")).unwrap();
    let (tokens, stats) = nullspace_codegen::expand_with_stats(&input);
    assert!(!tokens.to_string().contains("compile_error"));
    assert!(stats.bundle_lets > 0);
}
