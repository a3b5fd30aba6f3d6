//! Cheap simplifications (placeholder).
