//! geometry (in progress)
