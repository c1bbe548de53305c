//! The `--planner` / `--planners` argument: the names of [`PlannerKind`], with their
//! descriptions in `--help`, parsed by the planners crate's own list.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use rlpath_planners::PlannerKind;

/// A clap value parser for one planner name.
pub fn planner_parser() -> impl TypedValueParser<Value = PlannerKind> {
    PossibleValuesParser::new(
        PlannerKind::ALL.map(|k| PossibleValue::new(k.name()).help(k.description())),
    )
    .try_map(|s| s.parse::<PlannerKind>())
}
