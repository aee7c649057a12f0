//! web: the wasm-bindgen layer; see ARCHITECTURE.md.
