//! Compile-fail tests: one file per class of error the derive reports.

#[test]
#[ignore = "slow: CI runs it (cargo test --workspace --tests -- --ignored)"]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
