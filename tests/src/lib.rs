//! Cross-crate and snapshot tests live in `tests/tests/`.
