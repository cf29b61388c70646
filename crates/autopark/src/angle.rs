//! angle (in progress)
