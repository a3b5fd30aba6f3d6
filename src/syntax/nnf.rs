//! Negation normal form (placeholder).
