//! End-to-end tests through the root package, in one binary.

mod pipeline;
