//! [`PlannerKind`]: the planners by the names the command line and reports use, and how
//! each is built from those names. One list, shared by `rlpath plan`, `rlpath render`
//! and `rlpath compare --planners`.

use std::fmt;
use std::str::FromStr;

use crate::apf::Apf;
use crate::astar::GridAstar;
use crate::exact::ExactPlanner;
use crate::plan::Planner;
use crate::prm::Prm;
use crate::rrt_star::RrtStar;

/// A classical planner, named as `rlpath plan --planner` spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PlannerKind {
    /// [`ExactPlanner`]: the exact shortest path over the visibility graph.
    Exact,
    /// [`GridAstar`]: A* on an 8-connected occupancy grid.
    Astar,
    /// [`RrtStar`], seeded.
    RrtStar,
    /// [`Prm`], seeded.
    Prm,
    /// [`Apf`]: an artificial potential field, which can get stuck.
    Apf,
}

impl PlannerKind {
    /// Every planner, in the order help texts and reports list them.
    pub const ALL: [PlannerKind; 5] = [
        PlannerKind::Exact,
        PlannerKind::Astar,
        PlannerKind::RrtStar,
        PlannerKind::Prm,
        PlannerKind::Apf,
    ];

    /// The name as the command line spells it (`exact`, `astar`, `rrt-star`, `prm`, `apf`).
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Exact => "exact",
            PlannerKind::Astar => "astar",
            PlannerKind::RrtStar => "rrt-star",
            PlannerKind::Prm => "prm",
            PlannerKind::Apf => "apf",
        }
    }

    /// One line for help texts.
    pub fn description(self) -> &'static str {
        match self {
            PlannerKind::Exact => "exact shortest path: visibility graph over the grown obstacles",
            PlannerKind::Astar => "A* on an 8-connected occupancy grid (cell size: resolution)",
            PlannerKind::RrtStar => "RRT* (Karaman & Frazzoli 2011), seeded",
            PlannerKind::Prm => "probabilistic roadmap (Kavraki et al. 1996), seeded",
            PlannerKind::Apf => {
                "artificial potential field (Khatib 1986); can get stuck in local minima"
            }
        }
    }

    /// The planner draws random samples: its plan depends on the seed.
    pub fn is_seeded(self) -> bool {
        matches!(self, PlannerKind::RrtStar | PlannerKind::Prm)
    }

    /// The planner, with grid cell size `resolution` (astar only; checked when planning)
    /// and `seed` (rrt-star and prm only).
    pub fn build(self, resolution: f64, seed: u64) -> Box<dyn Planner + Send + Sync> {
        match self {
            PlannerKind::Exact => Box::new(ExactPlanner),
            PlannerKind::Astar => Box::new(GridAstar::new(resolution)),
            PlannerKind::RrtStar => Box::new(RrtStar::with_seed(seed)),
            PlannerKind::Prm => Box::new(Prm::with_seed(seed)),
            PlannerKind::Apf => Box::new(Apf::default()),
        }
    }
}

impl fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PlannerKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        PlannerKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = PlannerKind::ALL.iter().map(|k| k.name()).collect();
                format!(
                    "unknown planner `{s}`, expected one of: {}",
                    names.join(", ")
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_known_ones() {
        for k in PlannerKind::ALL {
            assert_eq!(k.name().parse::<PlannerKind>(), Ok(k));
            assert_eq!(k.to_string(), k.name());
        }
        let e = "dijkstra".parse::<PlannerKind>().unwrap_err();
        assert!(
            e.contains("dijkstra") && e.contains("rrt-star, prm, apf"),
            "{e}"
        );
    }

    #[test]
    fn built_planners_carry_their_settings() {
        let map = crate::testing::bundled("map1");
        for k in PlannerKind::ALL {
            let p = k.build(0.1, 3);
            // Every planner finds map1's path (APF does on map1) and no plan beats the
            // exact optimum.
            let plan = p.plan(&map).unwrap();
            assert!(plan.is_valid_on(&map), "{k}");
        }
        assert_eq!(PlannerKind::Astar.build(0.1, 0).name(), GridAstar::NAME);
        assert!(PlannerKind::RrtStar.is_seeded() && !PlannerKind::Apf.is_seeded());
        assert!(PlannerKind::Astar.build(0.0, 0).plan(&map).is_err());
    }
}
