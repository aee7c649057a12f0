//! The table crate compiled to wasm32 and run under node (`wasm-pack test --node
//! crates/tabular`): a table written to bytes reads back exactly, in both layouts — the
//! page loads its pretrained tables this way — and a truncated or corrupted file is
//! refused with an error naming the byte offset, never a panic.
#![cfg(target_arch = "wasm32")]

use tabular::{Format, Table, TableError};
use wasm_bindgen_test::wasm_bindgen_test;

/// A 6⁶ × 9 table (the low level's shape) with a few touched rows and metadata.
fn sample() -> Table {
    let mut t = Table::filled(46_656, 9, -1.5);
    for (i, s) in [0usize, 1, 777, 46_655].into_iter().enumerate() {
        for a in 0..9 {
            t.set(s, a, (i * 9 + a) as f32 * 0.25 - 3.0);
        }
    }
    t.set_meta("skill", "forward");
    t
}

#[wasm_bindgen_test]
fn a_table_round_trips_through_bytes() {
    let t = sample();
    for format in [Format::Dense, Format::Sparse] {
        let bytes = t.to_bytes(format);
        let back = Table::from_bytes(&bytes).unwrap_or_else(|e| panic!("{format:?}: {e}"));
        assert_eq!(back, t, "{format:?} round trip changed the table");
        assert_eq!(back.meta_value("skill"), Some("forward"));
        assert_eq!(back.touched_count(), 4);
    }
    let dense = t.to_bytes(Format::Dense).len();
    let sparse = t.to_bytes(Format::Sparse).len();
    assert!(
        sparse * 10 < dense,
        "sparse ({sparse} B) should be far smaller than dense ({dense} B)"
    );
}

#[wasm_bindgen_test]
fn truncated_or_corrupted_bytes_are_refused() {
    let bytes = sample().to_bytes(Format::Sparse);
    for cut in [0, 4, 8, 20, bytes.len() / 2, bytes.len() - 1] {
        match Table::from_bytes(&bytes[..cut]) {
            Err(TableError::Truncated { len, .. }) => assert_eq!(len, cut as u64),
            Err(e) => assert!(
                e.to_string().contains("byte"),
                "cut at {cut}: {e} names no byte offset"
            ),
            Ok(_) => panic!("a file cut at byte {cut} of {} was accepted", bytes.len()),
        }
    }
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x40;
    assert!(
        Table::from_bytes(&flipped).is_err(),
        "a flipped bit in the body was accepted"
    );
}
