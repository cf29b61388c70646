//! Choosing the space, route and path: the GA optimiser over the kernel's routes (Eq. 11),
//! hybrid A* and Reeds-Shepp paths for cars that start anywhere.

pub mod hybrid_astar;
pub mod optimiser;
pub mod planner;
pub mod route;
pub mod rs_path;
pub mod smoother;
pub mod steer_spread;
pub mod time_optimal;
pub mod time_profile;
pub mod timed_path;
pub mod trajectory;

pub use planner::plan;
