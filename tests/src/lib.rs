//! Cross-crate integration tests of the manip workspace live in `tests/`;
//! this library is empty.
