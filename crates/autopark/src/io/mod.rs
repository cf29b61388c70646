//! File formats as text: the domain parses strings and readers and never opens a file.

pub mod aisle_table;
pub mod batch_row;
pub mod fleet_record;
pub mod fleet_toml;
pub mod plan_file;
pub mod plant_table;
pub mod pose_file;
pub mod run_record;
pub mod scenario_toml;
pub mod tpcap_csv;
pub mod tpcap_solution;
