//! The derive's compile errors, one `tests/ui/*.rs` case and its `.stderr` per class of
//! error. A crate of its own so that trybuild, which builds its cases against the
//! dev-dependencies of the crate it runs in, builds only the facade without its default
//! features (the facade's own tests depend on plotters, criterion and proptest).
#![no_std]
