//! controller (in progress)
