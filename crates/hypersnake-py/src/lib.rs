//! Python bindings (filled by the Python work).
