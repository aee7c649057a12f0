//! tabular: see ARCHITECTURE.md.
