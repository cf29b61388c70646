//! genetic
#![warn(missing_docs)]
