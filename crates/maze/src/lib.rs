//! maze: see ARCHITECTURE.md.
