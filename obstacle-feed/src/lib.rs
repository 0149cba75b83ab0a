//! Seeded obstacle motion (SPEC §6).
