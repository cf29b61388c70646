//! The two-stage fuzzy steering controller of Lee, Lin & Shiu (2009), §4.
//!
//! Goal `(x_G, y_G, theta_f)`, car `(x, y, theta_c)`; Eqs. 12-15:
//!
//! ```text
//! theta_G = atan2(y_G - y, x_G - x),  d_e = |goal - car|,
//! u1 = theta_G - theta_c,  u2 = theta_f - theta_G     (wrapped to (-pi, pi])
//! ```
//!
//! Stage 1 maps `(u1, u2)` to a heading command `theta_e`; stage 2 maps
//! `(d_e, theta_e)` to the steering angle `phi`. Both are Mamdani engines of the
//! [`fuzzy`] crate (AND = min, implication = min, aggregation = max, exact
//! centroid). The engines work in degrees (so that the FLL file reads naturally
//! in other tools); everything else in autopark is radians, converted here.
//!
//! # Terms (the paper's unoptimised controller)
//!
//! `u1`, `u2`, `theta_e` on [-180, 180] deg and `phi` on [-45, 45] deg each have
//! seven Eq. 16 triangles NB NM NS ZE PS PM PB equally partitioning the domain,
//! symmetric about zero (peaks every 60 deg, resp. 15 deg; neighbours cross at
//! 0.5). `d_e` on [0, 100] m (the paper gives no terms) has four, finer near the
//! goal: VN (peak 0 m, zero from 2 m), NR (0-2-6 m), MD (2-6-20 m) and FR (a
//! shoulder rising from 6 m, full from 20 m).
//!
//! # Table 1 (stage 1): theta_e from u1 (rows) and u2 (columns)
//!
//! | u1 \ u2 | NB | NM | NS | ZE | PS | PM | PB |
//! |---------|----|----|----|----|----|----|----|
//! | **NB**  | NB | NB | NB | NB | NB | NB | NB |
//! | **NM**  | NB | NB | NB | NB | NB | NB | NB |
//! | **NS**  | ZE | ZE | NS | NM | NB | NB | NB |
//! | **ZE**  | PM | PM | PS | ZE | NS | NM | NM |
//! | **PS**  | PB | PB | PB | PM | PS | ZE | ZE |
//! | **PM**  | PB | PB | PB | PB | PB | PB | PB |
//! | **PB**  | PB | PB | PB | PB | PB | PB | PB |
//!
//! Why, pattern by pattern:
//!
//! - **The ZE column is `theta_e = 2 u1`**: steer towards the goal, with twice
//!   the bearing as heading command. The factor 2 is there because the terms are
//!   60 deg apart: the small-signal gain from a heading error to `phi` is the
//!   product of both stages' slopes, the closed loop's heading error decays over
//!   a distance of about `2 l / gain` (l the wheelbase), and with a slope of 1 in
//!   stage 1 that distance exceeds the length of a parking manoeuvre (measured:
//!   the Fig. 22 cases end 15-45 deg off with slope 1).
//! - **Across a row, `u2` subtracts**: `theta_e ≈ 2 u1 - u2`, the fuzzy form of
//!   the polar pose-stabilising law `omega = k_a alpha + k_b beta` with
//!   `k_b < 0` (Astolfi; Aicardi et al.). If the final heading lies to the right
//!   of the line of sight (`u2 < 0`) the car must come onto the goal's extended
//!   line from its left, so it aims left of the goal, and vice versa. Near a
//!   goal ahead with lateral offset `e` at distance `d` and heading error `psi`
//!   this is `theta_e ≈ -3 e / d - 2 psi`: the offset shrinks faster than the
//!   distance, so the car arrives on the extended line with heading `theta_f`.
//! - **The correction is saturated** at two terms, and the rows with
//!   `|u1| >= 60 deg` are full lock whatever `u2`: when the goal is well to the
//!   side or behind, the first need is to turn towards it, and `u2` near ±180 deg
//!   is ambiguous (which way round to approach), so it must not decide.
//! - **Antisymmetry** `T(-u1, -u2) = -T(u1, u2)`: left and right behave alike,
//!   and `u1 = u2 = 0` (on the extended line, heading at the goal) gives ZE.
//!
//! # Table 2 (stage 2): phi from d_e (rows) and theta_e (columns)
//!
//! | d_e \ theta_e | NB | NM | NS | ZE | PS | PM | PB |
//! |---------------|----|----|----|----|----|----|----|
//! | **VN**        | NB | NM | NS | ZE | PS | PM | PB |
//! | **NR**        | NB | NB | NM | ZE | PM | PB | PB |
//! | **MD**        | NB | NB | NB | ZE | PB | PB | PB |
//! | **FR**        | NB | NB | NB | ZE | PB | PB | PB |
//!
//! Why: `phi` has the sign of `theta_e` and grows with `|theta_e|` in every row
//! (steer harder for a larger heading error). Far from the goal (MD, FR) a heading
//! error of one term (60 deg) already means full lock: there is room to turn and
//! a late correction costs path length. Closer in the slope halves (NR) and then
//! halves again (VN, strictly proportional): as `d_e -> 0` a small lateral offset
//! makes `u1` swing quickly, and full lock there would overshoot and spoil the
//! final heading. The table is antisymmetric in `theta_e`.
//!
//! # FLL layout
//!
//! fuzzylite reads one engine per file and does not chain engines, so the FLL
//! file holds ONE engine with inputs `u1`, `u2`, `d_e`, `theta_e_in`, outputs
//! `theta_e` and `phi`, and two rule blocks `stage1` (u1, u2 -> theta_e) and
//! `stage2` (d_e, theta_e_in -> phi). In another tool, evaluate once with the
//! measured `u1`, `u2`, `d_e`, copy the `theta_e` output into `theta_e_in` and
//! evaluate again for `phi`. Internally the controller splits the file into two
//! engines (faster: each stage only runs its own rules).
//!
//! # Reverse driving
//!
//! From Eq. 1 with `v < 0`, reversing with steering `phi` moves the car like a
//! virtual car facing `theta + pi` driving forward with steering `-phi`. So in
//! reverse the controller steers the virtual car towards a virtual goal facing
//! `theta_f + pi` and negates the result.

use super::rules::{combined_engine, TABLE1, TABLE2};
use crate::model::angle::wrap_pi;
use crate::model::path::Gear;
use crate::model::vehicle::Pose;
use fuzzy::{Engine, FuzzyError, Rule, RuleBlock};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What can go wrong building or running the controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// The fuzzy engine refused the definition or an input.
    #[error(transparent)]
    Fuzzy(#[from] FuzzyError),
    /// The FLL engine does not have the two-stage layout (see the module docs).
    #[error("two-stage layout: {0}")]
    Layout(String),
    /// A parameter is out of its domain.
    #[error("invalid {field} = {value}: {rule}")]
    Invalid {
        /// Field name.
        field: &'static str,
        /// The value given.
        value: String,
        /// The rule it broke.
        rule: &'static str,
    },
}

/// Eqs. 12-15 for one car pose and goal (radians, metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlInputs {
    /// Bearing of the goal from the car, `theta_G`.
    pub theta_g: f64,
    /// Distance to the goal, `d_e`.
    pub d_e: f64,
    /// `u1 = theta_G - theta_c`, wrapped.
    pub u1: f64,
    /// `u2 = theta_f - theta_G`, wrapped.
    pub u2: f64,
}

/// Eqs. 12-15: bearing, distance, u1 and u2 of `goal` seen from `car`.
///
/// ```
/// use autopark::control::control_inputs;
/// use autopark::model::vehicle::Pose;
/// let c = control_inputs(Pose::new(0.0, 0.0, 0.0), Pose::new(3.0, 3.0, std::f64::consts::FRAC_PI_2));
/// assert!((c.theta_g - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// assert!((c.d_e - 18f64.sqrt()).abs() < 1e-12);
/// assert!((c.u1 - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// assert!((c.u2 - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// ```
pub fn control_inputs(car: Pose, goal: Pose) -> ControlInputs {
    let (dx, dy) = (goal.x - car.x, goal.y - car.y);
    let theta_g = dy.atan2(dx);
    ControlInputs {
        theta_g,
        d_e: dx.hypot(dy),
        u1: wrap_pi(theta_g - car.theta),
        u2: wrap_pi(goal.theta - theta_g),
    }
}

/// One steering decision.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Steering {
    /// Steering angle to apply, radians, positive left.
    pub phi_rad: f64,
    /// Stage-1 output, radians (of the virtual car in reverse).
    pub theta_e_rad: f64,
    /// Eqs. 12-15 (of the virtual car and goal in reverse).
    pub inputs: ControlInputs,
    /// Whether both stages had a rule firing (otherwise defaults were used).
    pub fired: bool,
}

/// Both stages' outputs for one evaluation, in the engines' degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageOutputs {
    /// Stage 1 output, degrees.
    pub theta_e_deg: f64,
    /// Stage 2 output, degrees.
    pub phi_deg: f64,
    /// Whether stage 1 had a rule firing.
    pub stage1_fired: bool,
    /// Whether stage 2 had a rule firing.
    pub stage2_fired: bool,
}

/// The two-stage controller: stage 1 `(u1, u2) -> theta_e`, stage 2
/// `(d_e, theta_e) -> phi`.
///
/// ```
/// use autopark::control::TwoStageController;
/// let mut c = TwoStageController::paper_unoptimised();
/// // Goal dead ahead, final heading along the line of sight: go straight.
/// let o = c.evaluate_deg(0.0, 0.0, 30.0).unwrap();
/// assert!(o.theta_e_deg.abs() < 1e-9 && o.phi_deg.abs() < 1e-9);
/// // Goal to the left: steer left.
/// assert!(c.evaluate_deg(40.0, 0.0, 30.0).unwrap().phi_deg > 5.0);
/// // The FLL text loads back into an equal controller.
/// let again = TwoStageController::from_fll(&c.to_fll()).unwrap();
/// assert_eq!(again.combined_engine(), c.combined_engine());
/// ```
#[derive(Debug, Clone)]
pub struct TwoStageController {
    combined: Engine,
    stage1: Engine,
    stage2: Engine,
}

const STAGE1_INPUTS: [&str; 2] = ["u1", "u2"];
const STAGE2_INPUTS: [&str; 2] = ["d_e", "theta_e_in"];

impl TwoStageController {
    /// The paper's unoptimised controller with this module's tables 1 and 2.
    pub fn paper_unoptimised() -> Self {
        // A constant of this crate; `paper_controller_builds` in the tests checks it.
        Self::with_tables(&TABLE1, &TABLE2)
            .unwrap_or_else(|e| unreachable!("the built-in controller definition is valid: {e}"))
    }

    /// The controller for other rule tables (indices 0 = NB .. 6 = PB), with the
    /// paper's unoptimised terms.
    pub fn with_tables(
        table1: &[[u8; 7]; 7],
        table2: &[[u8; 7]; 4],
    ) -> Result<Self, ControllerError> {
        if table1.iter().chain(table2.iter()).flatten().any(|&i| i > 6) {
            return Err(ControllerError::Invalid {
                field: "table entry",
                value: "> 6".into(),
                rule: "term indices are 0 (NB) to 6 (PB)",
            });
        }
        Self::split(combined_engine(table1, table2)?)
    }

    /// Loads the controller from FLL text in the layout of the module docs.
    pub fn from_fll(text: &str) -> Result<Self, ControllerError> {
        Self::split(fuzzy::fll::from_fll(text)?)
    }

    /// Builds the controller from a combined engine (the FLL layout), e.g. after a
    /// tuner moved its membership functions.
    pub fn from_engine(engine: Engine) -> Result<Self, ControllerError> {
        Self::split(engine)
    }

    /// The FLL text of the combined engine.
    pub fn to_fll(&self) -> String {
        fuzzy::fll::to_fll(&self.combined)
    }

    /// The combined engine (both stages, the FLL layout).
    pub fn combined_engine(&self) -> &Engine {
        &self.combined
    }

    /// Stage 1 alone: inputs `u1`, `u2` (deg), output `theta_e` (deg).
    pub fn stage1(&self) -> &Engine {
        &self.stage1
    }

    /// Stage 2 alone: inputs `d_e` (m), `theta_e_in` (deg), output `phi` (deg).
    pub fn stage2(&self) -> &Engine {
        &self.stage2
    }

    fn split(combined: Engine) -> Result<Self, ControllerError> {
        let layout = |m: String| ControllerError::Layout(m);
        let input = |n: &str| {
            combined
                .inputs()
                .iter()
                .find(|v| v.name == n)
                .cloned()
                .ok_or_else(|| layout(format!("missing InputVariable `{n}`")))
        };
        let output = |n: &str| {
            combined
                .outputs()
                .iter()
                .find(|v| v.name == n)
                .cloned()
                .ok_or_else(|| layout(format!("missing OutputVariable `{n}`")))
        };
        let ins1 = vec![input(STAGE1_INPUTS[0])?, input(STAGE1_INPUTS[1])?];
        let ins2 = vec![input(STAGE2_INPUTS[0])?, input(STAGE2_INPUTS[1])?];
        let outs1 = vec![output("theta_e")?];
        let outs2 = vec![output("phi")?];
        if combined.inputs().len() != 4 || combined.outputs().len() != 2 {
            return Err(layout(format!(
                "expected inputs u1, u2, d_e, theta_e_in and outputs theta_e, phi; found {} inputs and {} outputs",
                combined.inputs().len(),
                combined.outputs().len()
            )));
        }
        let (mut b1, mut b2) = (Vec::new(), Vec::new());
        for b in combined.rule_blocks() {
            let texts: Vec<String> = b
                .rules
                .iter()
                .map(|r| r.to_text(combined.inputs(), combined.outputs(), fuzzy::Dialect::Fll))
                .collect();
            let reparse = |ins: &[fuzzy::InputVariable],
                           outs: &[fuzzy::OutputVariable]|
             -> Option<Vec<Rule>> {
                texts
                    .iter()
                    .map(|t| Rule::parse(t, ins, outs).ok())
                    .collect()
            };
            let with = |rules: Vec<Rule>| RuleBlock { rules, ..b.clone() };
            if let Some(r) = reparse(&ins1, &outs1) {
                b1.push(with(r));
            } else if let Some(r) = reparse(&ins2, &outs2) {
                b2.push(with(r));
            } else {
                return Err(layout(format!(
                    "rule block `{}` mixes the stages: stage 1 rules use u1, u2 -> theta_e, stage 2 rules d_e, theta_e_in -> phi",
                    b.name
                )));
            }
        }
        if b1.is_empty() || b2.is_empty() {
            return Err(layout(
                "need a stage 1 rule block and a stage 2 rule block".into(),
            ));
        }
        let stage1 = Engine::new("stage1", ins1, outs1, b1)?;
        let stage2 = Engine::new("stage2", ins2, outs2, b2)?;
        Ok(TwoStageController {
            combined,
            stage1,
            stage2,
        })
    }

    /// Runs both stages on `u1`, `u2` (deg) and `d_e` (m). Inputs outside the
    /// ranges are clamped to them (the variables lock their ranges).
    pub fn evaluate_deg(
        &mut self,
        u1_deg: f64,
        u2_deg: f64,
        d_e_m: f64,
    ) -> Result<StageOutputs, ControllerError> {
        let o1 = *self
            .stage1
            .evaluate(&[u1_deg, u2_deg])?
            .first()
            .ok_or_else(|| ControllerError::Layout("stage 1 has no output".into()))?;
        let o2 = *self
            .stage2
            .evaluate(&[d_e_m, o1.value])?
            .first()
            .ok_or_else(|| ControllerError::Layout("stage 2 has no output".into()))?;
        Ok(StageOutputs {
            theta_e_deg: o1.value,
            phi_deg: o2.value,
            stage1_fired: o1.fired,
            stage2_fired: o2.fired,
        })
    }

    /// Steering for `car` towards `goal` in `gear` (reverse via the virtual car
    /// of the module docs).
    pub fn steer(
        &mut self,
        car: Pose,
        goal: Pose,
        gear: Gear,
    ) -> Result<Steering, ControllerError> {
        let (car_v, goal_v) = match gear {
            Gear::Forward => (car, goal),
            Gear::Reverse => (
                Pose::new(car.x, car.y, wrap_pi(car.theta + PI)),
                Pose::new(goal.x, goal.y, wrap_pi(goal.theta + PI)),
            ),
        };
        let inputs = control_inputs(car_v, goal_v);
        let o = self.evaluate_deg(inputs.u1.to_degrees(), inputs.u2.to_degrees(), inputs.d_e)?;
        let phi = o.phi_deg.to_radians();
        Ok(Steering {
            phi_rad: match gear {
                Gear::Forward => phi,
                Gear::Reverse => -phi,
            },
            theta_e_rad: o.theta_e_deg.to_radians(),
            inputs,
            fired: o.stage1_fired && o.stage2_fired,
        })
    }
}
