//! hierarchy: see ARCHITECTURE.md.
