//! SVG figures (placeholder).
