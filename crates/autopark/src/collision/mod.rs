//! Is the car clear? The world's obstacles, each with a kind that selects its margin, the
//! swept check along a path by conservative advancement, and the validity checker.

pub mod checker;
pub mod swept;
pub mod world;

pub use crate::model::world::{Margins, Obstacle, ObstacleId, ObstacleKind, World};
pub use checker::ValidityChecker;
pub use swept::Contact;
pub use world::Slack;
