//! The paper's path model (eq 29-32).
