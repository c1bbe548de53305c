//! [`Cost`]: a totally ordered `f64` path cost for `pathfinding`'s searches, which need
//! `Ord + Zero`.

use pathfinding::num_traits::Zero;
use std::cmp::Ordering;
use std::ops::Add;

/// A path cost in world units, ordered by [`f64::total_cmp`].
///
/// The planners only ever build costs from distances between finite points, so costs are
/// finite and non-negative; `total_cmp` keeps the order total (and `Eq` lawful) anyway.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cost(pub f64);

impl PartialEq for Cost {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Cost {}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cost {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl Add for Cost {
    type Output = Cost;
    fn add(self, other: Cost) -> Cost {
        Cost(self.0 + other.0)
    }
}

impl Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }

    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_like_numbers() {
        assert!(Cost(1.0) < Cost(2.0));
        assert_eq!(Cost(1.5) + Cost(0.5), Cost(2.0));
        assert!(Cost::zero().is_zero());
    }
}

/// An entry of a hand-written A* open list (`BinaryHeap`, a max-heap): the smallest `f`
/// comes first, then the largest `g`, then the smallest node index, so the search is
/// deterministic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Open {
    pub f: f64,
    pub g: f64,
    pub node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
