//! The table file format and its loader.
//!
//! All integers and floats are little-endian. A file is a fixed 32-byte header, a
//! metadata section, a body and a CRC-32 trailer:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0  | 8 | magic `HRLNVTAB` |
//! | 8  | 2 | version (`u16`, currently 1) |
//! | 10 | 1 | format: 0 dense, 1 sparse |
//! | 11 | 1 | reserved, 0 |
//! | 12 | 4 | states (`u32`) |
//! | 16 | 4 | actions (`u32`) |
//! | 20 | 4 | fill value (`f32`, the value of every untouched row) |
//! | 24 | 4 | touched states (`u32`) |
//! | 28 | 4 | metadata section length in bytes (`u32`) |
//! | 32 | … | metadata: count (`u32`), then per entry key length (`u32`), key (UTF-8), value length (`u32`), value (UTF-8) |
//! | … | … | dense body: touched bitset (`⌈states/8⌉` bytes, state `8i+j` is bit `j` of byte `i`), then `states × actions` `f32` row-major |
//! | … | … | sparse body: per touched state in increasing order, state (`u32`) then its `actions` `f32` |
//! | end − 4 | 4 | CRC-32 (IEEE, as zlib) of every byte before it |
//!
//! The loader checks, in this order: header length, magic, version, format byte,
//! reserved byte, dimensions (at most [`MAX_VALUES`] values), the exact file length the
//! header implies (a shorter file is *truncated*, a longer one has *trailing bytes*), the
//! checksum, and then the contents (metadata UTF-8 and uniqueness, bitset padding,
//! sparse states increasing and in range, untouched rows equal to the fill value, the
//! fill value and every value finite). Every refusal is a [`TableError`] naming the byte
//! offset or the field; nothing panics.
//! A saved table loads back bit for bit, in either format.

use crate::table::Table;
use thiserror::Error;

/// The magic number at byte offset 0 of every table file.
pub const MAGIC: [u8; 8] = *b"HRLNVTAB";
/// The file format version this build writes and reads.
pub const VERSION: u16 = 1;
/// Size of the fixed header in bytes.
pub const HEADER_LEN: usize = 32;
/// The largest table (states × actions) the loader accepts: 2²⁶ values (256 MiB), so
/// that a corrupted header cannot make it allocate without bound.
pub const MAX_VALUES: u64 = 1 << 26;
/// The largest table file [`Table::read_file`] reads: [`MAX_VALUES`] dense values and
/// their bitset, plus 64 MiB of metadata (a high-level table's memorised paths and graph
/// are a few kilobytes).
pub const MAX_FILE_BYTES: u64 = 4 * MAX_VALUES + MAX_VALUES / 8 + (64 << 20);

/// How a table is laid out in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Every row, plus a bitset of the touched states.
    Dense,
    /// Touched rows only, each prefixed by its state index; untouched rows are
    /// restored to the fill value.
    Sparse,
}

/// Why a table file was refused. Every variant names the place.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TableError {
    /// The file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// An error found in a named file.
    #[error("{path}: {error}")]
    File {
        /// The file.
        path: String,
        /// What is wrong with it.
        error: Box<TableError>,
    },
    /// The file ends before the header says it should.
    #[error(
        "truncated table file: it ends at byte {len}, inside the {field} starting at byte offset {offset} (a complete file has {expected} bytes)"
    )]
    Truncated {
        /// Actual length of the file.
        len: u64,
        /// Where the incomplete field starts.
        offset: u64,
        /// The incomplete field.
        field: &'static str,
        /// The length a complete file would have (0 if the header itself is cut).
        expected: u64,
    },
    /// The first eight bytes are not [`MAGIC`].
    #[error(
        "not a table file: bad magic number at byte offset 0 (found {found:?}, expected \"HRLNVTAB\")"
    )]
    BadMagic {
        /// The bytes found.
        found: [u8; 8],
    },
    /// A version this build cannot read.
    #[error(
        "unsupported table file version {found} at byte offset 8 (this build reads version {VERSION})"
    )]
    Version {
        /// The version found.
        found: u16,
    },
    /// A field holds an impossible value.
    #[error("invalid {field} at byte offset {offset}: {reason}")]
    Field {
        /// Where the field starts.
        offset: u64,
        /// The field.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// Bytes after the checksum.
    #[error("{count} unexpected trailing bytes starting at byte offset {offset}")]
    Trailing {
        /// Where the table file should have ended.
        offset: u64,
        /// How many bytes follow.
        count: u64,
    },
    /// The stored checksum does not match the contents.
    #[error(
        "checksum mismatch: the CRC-32 stored at byte offset {offset} is {stored:#010x} but the preceding bytes give {computed:#010x} (the file is corrupted)"
    )]
    Checksum {
        /// Where the checksum is stored.
        offset: u64,
        /// The stored value.
        stored: u32,
        /// The value computed from the contents.
        computed: u32,
    },
    /// A file could not be read or written (not a regular file, over its size limit, or
    /// refused by the operating system).
    #[error(transparent)]
    Files(#[from] files::FileError),
    /// A table holding NaN or an infinity, refused before it is written.
    #[error(
        "state {state} action {action} is {value}, not a finite number; the table is not written"
    )]
    NotFinite {
        /// The state.
        state: usize,
        /// The action.
        action: usize,
        /// The value.
        value: f32,
    },
    /// A valid table of the wrong shape.
    #[error("table dimensions mismatch: expected {expected} {field}, the file has {found}")]
    Mismatch {
        /// `"states"` or `"actions"`.
        field: &'static str,
        /// What the caller needs.
        expected: u64,
        /// What the file holds.
        found: u64,
    },
}

impl TableError {
    /// This error, attributed to the file `path`.
    pub fn in_file(self, path: &std::path::Path) -> TableError {
        TableError::File {
            path: path.display().to_string(),
            error: Box::new(self),
        }
    }
}

const CRC_TABLE: [u32; 256] = {
    let mut table = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        table[i] = c;
        i += 1;
    }
    table
};

/// CRC-32 (IEEE 802.3, the zlib / PNG polynomial) of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c = CRC_TABLE[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

fn meta_len(table: &Table) -> usize {
    4 + table
        .meta()
        .iter()
        .map(|(k, v)| 8 + k.len() + v.len())
        .sum::<usize>()
}

/// Serialises `table` (see the module documentation for the layout).
pub(crate) fn encode(table: &Table, format: Format) -> Vec<u8> {
    let states = table.states();
    let actions = table.actions();
    let touched = table.touched_count();
    let body = match format {
        Format::Dense => states.div_ceil(8) + 4 * states * actions,
        Format::Sparse => touched * (4 + 4 * actions),
    };
    let meta = meta_len(table);
    let mut out = Vec::with_capacity(HEADER_LEN + meta + body + 4);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.push(match format {
        Format::Dense => 0,
        Format::Sparse => 1,
    });
    out.push(0);
    out.extend_from_slice(&(states as u32).to_le_bytes());
    out.extend_from_slice(&(actions as u32).to_le_bytes());
    out.extend_from_slice(&table.fill().to_le_bytes());
    out.extend_from_slice(&(touched as u32).to_le_bytes());
    out.extend_from_slice(&(meta as u32).to_le_bytes());
    out.extend_from_slice(&(table.meta().len() as u32).to_le_bytes());
    for (k, v) in table.meta() {
        out.extend_from_slice(&(k.len() as u32).to_le_bytes());
        out.extend_from_slice(k.as_bytes());
        out.extend_from_slice(&(v.len() as u32).to_le_bytes());
        out.extend_from_slice(v.as_bytes());
    }
    match format {
        Format::Dense => {
            let mut bits = vec![0u8; states.div_ceil(8)];
            for s in table.touched_states() {
                bits[s / 8] |= 1 << (s % 8);
            }
            out.extend_from_slice(&bits);
            for v in table.values() {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        Format::Sparse => {
            for s in table.touched_states() {
                out.extend_from_slice(&(s as u32).to_le_bytes());
                for v in table.row(s) {
                    out.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
    }
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// Header fields by offset, for naming the field a truncated header stops in.
const HEADER_FIELDS: [(u64, &str); 10] = [
    (0, "magic number"),
    (8, "version"),
    (10, "format byte"),
    (11, "reserved byte"),
    (12, "states field"),
    (16, "actions field"),
    (20, "fill value"),
    (24, "touched-states field"),
    (28, "metadata length field"),
    (32, "metadata section"),
];

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

fn f32_at(b: &[u8], at: usize) -> f32 {
    f32::from_bits(u32_at(b, at))
}

fn field(offset: usize, field: &'static str, reason: impl Into<String>) -> TableError {
    TableError::Field {
        offset: offset as u64,
        field,
        reason: reason.into(),
    }
}

/// Parses and validates a table file (see the module documentation).
/// A value that is NaN or infinite: no learner in this project writes one, so a file
/// that holds one is corrupted or was written by a diverged run.
fn not_finite(offset: usize, state: usize, action: usize, v: f32) -> TableError {
    field(
        offset,
        "values",
        format!("state {state} action {action} is {v}, not a finite number"),
    )
}

pub(crate) fn decode(bytes: &[u8]) -> Result<Table, TableError> {
    let len = bytes.len() as u64;
    if bytes.len() < HEADER_LEN {
        let (offset, name) = HEADER_FIELDS
            .iter()
            .rev()
            .find(|(o, _)| *o <= len)
            .copied()
            .unwrap_or((0, "magic number"));
        // The field that contains byte `len` is the last one starting at or before it,
        // unless `len` is exactly a field boundary, in which case that field is missing
        // entirely — either way it is the one named.
        return Err(TableError::Truncated {
            len,
            offset,
            field: name,
            expected: 0,
        });
    }
    let mut magic = [0u8; 8];
    magic.copy_from_slice(&bytes[0..8]);
    if magic != MAGIC {
        return Err(TableError::BadMagic { found: magic });
    }
    let version = u16_at(bytes, 8);
    if version != VERSION {
        return Err(TableError::Version { found: version });
    }
    let format = match bytes[10] {
        0 => Format::Dense,
        1 => Format::Sparse,
        other => {
            return Err(field(
                10,
                "format byte",
                format!("{other} is neither 0 (dense) nor 1 (sparse)"),
            ));
        }
    };
    if bytes[11] != 0 {
        return Err(field(
            11,
            "reserved byte",
            format!("{} is not 0", bytes[11]),
        ));
    }
    let states = u32_at(bytes, 12) as u64;
    let actions = u32_at(bytes, 16) as u64;
    let fill = f32_at(bytes, 20);
    let touched = u32_at(bytes, 24) as u64;
    let meta_len = u32_at(bytes, 28) as u64;
    if states * actions > MAX_VALUES {
        return Err(field(
            12,
            "states field",
            format!("{states} states × {actions} actions exceeds the limit of {MAX_VALUES} values"),
        ));
    }
    if touched > states {
        return Err(field(
            24,
            "touched-states field",
            format!("{touched} touched states in a table of {states} states"),
        ));
    }
    if meta_len < 4 {
        return Err(field(
            28,
            "metadata length field",
            format!("{meta_len} bytes cannot hold the 4-byte entry count"),
        ));
    }
    let meta_start = HEADER_LEN as u64;
    let body_start = meta_start + meta_len;
    let body_len = match format {
        Format::Dense => states.div_ceil(8) + 4 * states * actions,
        Format::Sparse => touched * (4 + 4 * actions),
    };
    let crc_at = body_start + body_len;
    let expected = crc_at + 4;
    if len < expected {
        let (offset, name) = if len < body_start {
            (meta_start, "metadata section")
        } else if len < crc_at {
            match format {
                Format::Dense if len < body_start + states.div_ceil(8) => {
                    (body_start, "touched bitset")
                }
                Format::Dense => (body_start + states.div_ceil(8), "values"),
                Format::Sparse => (body_start, "sparse rows"),
            }
        } else {
            (crc_at, "checksum")
        };
        return Err(TableError::Truncated {
            len,
            offset,
            field: name,
            expected,
        });
    }
    if len > expected {
        return Err(TableError::Trailing {
            offset: expected,
            count: len - expected,
        });
    }
    // From here on every offset is below `len`, which fits in usize.
    let crc_at = crc_at as usize;
    let stored = u32_at(bytes, crc_at);
    let computed = crc32(&bytes[..crc_at]);
    if stored != computed {
        return Err(TableError::Checksum {
            offset: crc_at as u64,
            stored,
            computed,
        });
    }
    let states = states as usize;
    let actions = actions as usize;
    if !fill.is_finite() {
        return Err(field(
            20,
            "fill value",
            format!("{fill} is not a finite number"),
        ));
    }
    let meta = decode_meta(bytes, meta_start as usize, body_start as usize)?;
    let body = body_start as usize;
    let mut touched_states = Vec::with_capacity(touched as usize);
    let values = match format {
        Format::Dense => {
            let bits = &bytes[body..body + states.div_ceil(8)];
            for s in 0..states {
                if bits[s / 8] & (1 << (s % 8)) != 0 {
                    touched_states.push(s);
                }
            }
            if !states.is_multiple_of(8) {
                let last = bits[bits.len() - 1];
                if last >> (states % 8) != 0 {
                    return Err(field(
                        body + bits.len() - 1,
                        "touched bitset",
                        "padding bits after the last state are set",
                    ));
                }
            }
            if touched_states.len() as u64 != touched {
                return Err(field(
                    24,
                    "touched-states field",
                    format!(
                        "says {touched} touched states, the bitset marks {}",
                        touched_states.len()
                    ),
                ));
            }
            let start = body + bits.len();
            let mut values = Vec::with_capacity(states * actions);
            for i in 0..states * actions {
                let v = f32_at(bytes, start + 4 * i);
                if !v.is_finite() {
                    return Err(not_finite(start + 4 * i, i / actions, i % actions, v));
                }
                values.push(v);
            }
            let mut next = 0;
            for s in 0..states {
                if touched_states.get(next) == Some(&s) {
                    next += 1;
                    continue;
                }
                let row = &values[s * actions..(s + 1) * actions];
                if let Some(a) = row.iter().position(|v| v.to_bits() != fill.to_bits()) {
                    return Err(field(
                        start + 4 * (s * actions + a),
                        "values",
                        format!(
                            "state {s} is untouched but action {a} differs from the fill value"
                        ),
                    ));
                }
            }
            values
        }
        Format::Sparse => {
            let mut values = vec![fill; states * actions];
            let stride = 4 + 4 * actions;
            for i in 0..touched as usize {
                let at = body + i * stride;
                let s = u32_at(bytes, at) as usize;
                if s >= states {
                    return Err(field(
                        at,
                        "sparse state index",
                        format!("state {s} out of range 0..{states}"),
                    ));
                }
                if let Some(&prev) = touched_states.last()
                    && s <= prev
                {
                    return Err(field(
                        at,
                        "sparse state index",
                        format!("state {s} does not follow state {prev} in increasing order"),
                    ));
                }
                touched_states.push(s);
                for a in 0..actions {
                    let v = f32_at(bytes, at + 4 + 4 * a);
                    if !v.is_finite() {
                        return Err(not_finite(at + 4 + 4 * a, s, a, v));
                    }
                    values[s * actions + a] = v;
                }
            }
            values
        }
    };
    Ok(Table::from_parts(
        states,
        actions,
        fill,
        values,
        &touched_states,
        meta,
    ))
}

fn decode_meta(
    bytes: &[u8],
    start: usize,
    end: usize,
) -> Result<Vec<(String, String)>, TableError> {
    let count = u32_at(bytes, start) as usize;
    let mut at = start + 4;
    let mut meta: Vec<(String, String)> = Vec::new();
    let read_str = |at: &mut usize, what: &'static str| -> Result<String, TableError> {
        if *at + 4 > end {
            return Err(field(
                *at,
                what,
                "length runs past the end of the metadata section",
            ));
        }
        let n = u32_at(bytes, *at) as usize;
        let from = *at + 4;
        if n > end - from {
            return Err(field(
                *at,
                what,
                format!("length {n} runs past the end of the metadata section at byte {end}"),
            ));
        }
        let text = std::str::from_utf8(&bytes[from..from + n])
            .map_err(|e| field(from + e.valid_up_to(), what, "not valid UTF-8"))?;
        *at = from + n;
        Ok(text.to_owned())
    };
    for _ in 0..count {
        let key_at = at;
        let key = read_str(&mut at, "metadata key")?;
        let value = read_str(&mut at, "metadata value")?;
        if meta.iter().any(|(k, _)| *k == key) {
            return Err(field(
                key_at,
                "metadata key",
                format!("duplicate key {key:?}"),
            ));
        }
        meta.push((key, value));
    }
    if at != end {
        return Err(field(
            at,
            "metadata section",
            format!("{} bytes left over after {count} entries", end - at),
        ));
    }
    Ok(meta)
}
