//! What the planner reasons about: angles, the vehicle and its footprint (Eq. 1), paths of
//! gear runs, parking spaces, and the checked scenario with its settings.

pub mod aisle;
pub mod angle;
pub mod fleet;
pub mod limits;
pub mod lot_state;
pub mod path;
pub mod plant;
pub mod scenario;
pub mod settings;
pub mod space;
pub mod space_state;
pub mod vehicle;
pub mod world;
