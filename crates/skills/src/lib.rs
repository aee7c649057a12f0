//! skills: see ARCHITECTURE.md.
