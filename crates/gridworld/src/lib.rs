//! gridworld: see ARCHITECTURE.md.
