//! fuzzy
#![warn(missing_docs)]
