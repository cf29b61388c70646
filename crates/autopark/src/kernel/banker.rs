//! Deadlock avoidance for the fleet by Habermann's banker's algorithm: a car takes the
//! resources of its next step only if, afterwards, every car in the lot could still
//! finish in some order.
//!
//! Whole-route reservation (`Policy::Reservation`) is deadlock-free because a car that
//! moves holds everything it will need; but then a car waits for every resource of its
//! route to be free at once, and in one aisle the cars go one at a time. The banker's
//! policy takes resources step by step, as `Policy::Naive` does, and refuses a step that
//! would leave an **unsafe** state.
//!
//! A state is safe when the cars can be ordered so that each, in turn, finds every
//! resource it still claims (the union of the sets it will hold from its next step to
//! its end) free or its own, given that the cars before it in the order have finished
//! and given back all they held except what they keep at their end (a parked car's
//! space). The check is greedy and polynomial (at most cars^2 set tests): any car that
//! can finish may go first, because finishing only frees resources.
//!
//! Why it cannot deadlock, for any number of cars: the start is safe (no car holds
//! anything another claims), and only steps that keep the state safe are taken. In a
//! safe state the first car of the order has every resource of its next step free or
//! its own, so that step is enabled, and taking it keeps the state safe (the same order
//! still works). So some car can always move: no deadlock is reachable. The claims are
//! exact (the planned route's sets), so the check is only as conservative as the
//! routes; a car re-planned gets new claims before it asks again. The fleet's glue,
//! which gathers the claims of the cars on their routes, is `sim::fleet::banker`.

use std::collections::BTreeSet;

/// What one car holds now and still claims.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Claim {
    /// Resources held now.
    pub held: BTreeSet<usize>,
    /// Resources the car will hold from its next step to its end (held ones included
    /// when it keeps them).
    pub claims: BTreeSet<usize>,
    /// Resources it keeps once done (a parked car's space).
    pub keeps: BTreeSet<usize>,
}

/// Whether every car of `cars` can finish in some order, with the resources `free`
/// free now. Returns the order found (indices into `cars`), or `None` when the state is
/// unsafe.
pub fn safe_order(cars: &[Claim], free: &BTreeSet<usize>) -> Option<Vec<usize>> {
    let mut free = free.clone();
    let mut left: Vec<usize> = (0..cars.len()).collect();
    let mut order = Vec::with_capacity(cars.len());
    while !left.is_empty() {
        let next = left.iter().position(|&c| {
            cars[c]
                .claims
                .iter()
                .all(|r| free.contains(r) || cars[c].held.contains(r))
        })?;
        let c = left.remove(next);
        free.extend(cars[c].held.iter().copied());
        free.extend(cars[c].claims.iter().copied());
        for r in &cars[c].keeps {
            free.remove(r);
        }
        order.push(c);
    }
    Some(order)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(v: &[usize]) -> BTreeSet<usize> {
        v.iter().copied().collect()
    }

    #[test]
    fn head_on_in_a_corridor_is_unsafe_before_it_happens() {
        // A corridor of cells 0-1-2-3: car A at 0 going to 3, car B at 3 going to 0.
        // Each holds its own end and claims the whole corridor.
        let a = Claim {
            held: set(&[0]),
            claims: set(&[0, 1, 2, 3]),
            keeps: set(&[]),
        };
        let b = Claim {
            held: set(&[3]),
            claims: set(&[0, 1, 2, 3]),
            keeps: set(&[]),
        };
        // Both in: neither can finish (each needs the other's cell): unsafe.
        assert_eq!(safe_order(&[a.clone(), b.clone()], &set(&[1, 2])), None);
        // Only A in: safe, A first.
        let b_out = Claim {
            held: set(&[]),
            ..b.clone()
        };
        assert_eq!(safe_order(&[a, b_out], &set(&[1, 2, 3])), Some(vec![0, 1]));
    }

    #[test]
    fn a_follower_may_enter_behind_a_leader() {
        // Cells 0..5 one way; the leader holds 2-3 and claims up to 4 then parks off the
        // corridor in space 9 (kept); the follower holds 0 and claims 0..3. The leader
        // can finish first, then the follower: safe, though they share cells 2 and 3.
        let leader = Claim {
            held: set(&[2, 3]),
            claims: set(&[3, 4, 9]),
            keeps: set(&[9]),
        };
        let follower = Claim {
            held: set(&[0]),
            claims: set(&[0, 1, 2, 3]),
            keeps: set(&[]),
        };
        assert_eq!(
            safe_order(&[follower, leader], &set(&[1, 4, 5, 9])),
            Some(vec![1, 0])
        );
    }

    #[test]
    fn a_kept_space_is_not_given_back() {
        // Two cars both claiming space 7 to keep it: once the first parks there, the
        // second can never finish.
        let c = Claim {
            held: set(&[]),
            claims: set(&[7]),
            keeps: set(&[7]),
        };
        assert_eq!(safe_order(&[c.clone(), c], &set(&[7])), None);
    }
}
