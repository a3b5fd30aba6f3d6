//! Printing formulas (placeholder until the grammar work lands).
