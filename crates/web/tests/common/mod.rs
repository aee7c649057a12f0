//! Helpers the wasm test files share: what a page script sees of a thrown error and of a
//! returned value.
#![allow(dead_code)]

use wasm_bindgen::{JsCast, JsValue};

/// The `message` of a thrown JS `Error`.
pub fn message(v: JsValue) -> String {
    v.dyn_into::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .unwrap_or_else(|v| format!("{v:?}"))
}

/// A value the binding returned, as JSON: through `JSON.stringify`, the text a page
/// script would print.
pub fn json(v: &JsValue) -> serde_json::Value {
    let text = js_sys::JSON::stringify(v)
        .ok()
        .and_then(|t| t.as_string())
        .expect("the binding returns plain JS values");
    serde_json::from_str(&text).expect("JSON.stringify gives JSON")
}
