//! Fine-tuning (in progress).
