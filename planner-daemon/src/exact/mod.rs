//! Exact shortest path for a point among discs.
