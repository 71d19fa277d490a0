//! Scene files (JSON), read by serde so that the same file loads in Rust and Python.
