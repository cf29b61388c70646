//! Is the car clear? The world's obstacles, each with a kind that selects its margin, the
//! swept check along a path by conservative advancement, and the validity checker.

pub mod swept;
pub mod world;

pub use swept::{check_path, Contact};
pub use world::{Margins, Obstacle, ObstacleKind, World};
