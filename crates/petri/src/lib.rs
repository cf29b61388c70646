//! petri
#![warn(missing_docs)]
