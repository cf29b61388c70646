//! Seeded random fleet lots (placeholder, filled in below).
