//! `metrics_by_speed` and `metrics_by_count`: a benchmark run at several mover speeds or
//! counts (`rlpath benchmark --mover-speeds`, `--mover-counts`; groups named `{family}
//! movers {n} speed {s}`): success, collision and time-out rates and SPL against the
//! movers' speed (or number), a panel each, a line per method, over every other setting.

use plotters::coord::Shift;
use plotters::prelude::*;
use rlpath_experiment::benchmark::EpisodeResult;

use super::super::{caption, layout, legend_strip, padded_range, Grid, Sample};
use super::{draw_method_line, legend_of};
use crate::fonts::FONT_FAMILY;
use crate::render::Drawable;

/// Which setting a figure is drawn against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setting {
    Speed,
    Count,
}

impl Setting {
    fn key(self) -> &'static str {
        match self {
            Setting::Speed => " speed ",
            Setting::Count => " movers ",
        }
    }

    fn axis(self) -> &'static str {
        match self {
            Setting::Speed => "mover speed (world units per step)",
            Setting::Count => "movers a map",
        }
    }

    fn title(self) -> &'static str {
        match self {
            Setting::Speed => "Among moving obstacles: the measures by mover speed",
            Setting::Count => "Among moving obstacles: the measures by number of movers",
        }
    }

    /// The value in a group's name (`"sparse movers 2 speed 0.5"`), if it has one.
    pub fn of(self, group: &str) -> Option<f64> {
        let (_, rest) = group.split_once(self.key())?;
        let token = rest.split(' ').next()?;
        token.parse::<f64>().ok().filter(|v| v.is_finite())
    }
}

/// The speed in a group's name (`"sparse speed 0.5"`), if it has one.
pub fn speed_of(group: &str) -> Option<f64> {
    Setting::Speed.of(group)
}

/// The measures of each method at each value of a setting.
pub struct SpeedLines {
    setting: Setting,
    methods: Vec<String>,
    speeds: Vec<f64>,
    /// `rates[measure][method][speed]`: measure 0 success, 1 collisions, 2 time-outs (in
    /// %), 3 SPL (the mean, 0 to 1).
    rates: [Vec<Vec<Option<f64>>>; 4],
}

const PANEL: (u32, u32) = (560, 430);

impl SpeedLines {
    /// `None` unless the results hold at least two values of `setting`.
    pub fn new(results: &[EpisodeResult], methods: &[String], setting: Setting) -> Option<Self> {
        let speed_of = |g: &str| setting.of(g);
        let mut speeds: Vec<f64> = results.iter().filter_map(|r| speed_of(&r.group)).collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        if speeds.len() < 2 {
            return None;
        }
        // The mean of `f` over each method's episodes at each value, `None` without any.
        let measure = |f: fn(&EpisodeResult) -> f64| -> Vec<Vec<Option<f64>>> {
            let speed_of = |g: &str| setting.of(g);
            methods
                .iter()
                .map(|m| {
                    speeds
                        .iter()
                        .map(|&s| {
                            let rs: Vec<&EpisodeResult> = results
                                .iter()
                                .filter(|r| &r.method == m && speed_of(&r.group) == Some(s))
                                .collect();
                            (!rs.is_empty())
                                .then(|| rs.iter().map(|r| f(r)).sum::<f64>() / rs.len() as f64)
                        })
                        .collect()
                })
                .collect()
        };
        Some(Self {
            setting,
            methods: methods.to_vec(),
            rates: [
                measure(|r| if r.success { 100.0 } else { 0.0 }),
                measure(|r| if r.collided { 100.0 } else { 0.0 }),
                measure(|r| if r.timed_out { 100.0 } else { 0.0 }),
                measure(|r| r.spl),
            ],
            speeds,
        })
    }

    pub fn size(&self) -> (u32, u32) {
        Grid::new(1, 4, PANEL, 0).size()
    }
}

impl Drawable for SpeedLines {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let grid = Grid::new(1, 4, PANEL, 0);
        let (legend, panels) = layout(root, &grid, self.setting.title())?;
        legend_strip(&legend, &legend_of(&self.methods, Sample::LineMarker))?;
        let x = padded_range(self.speeds.iter().copied());
        for (k, (panel, name)) in panels
            .iter()
            .zip([
                "(a) success",
                "(b) collisions (movers' strikes and blocked moves)",
                "(c) time-outs",
                "(d) SPL (success weighted by path length)",
            ])
            .enumerate()
        {
            let body = caption(panel, name)?;
            // SPL on its own scale, 0 to 1; the rates in % of the episodes.
            let spl = k == 3;
            let (top, y_desc) = if spl {
                (1.0, "SPL")
            } else {
                (100.0, "episodes (%)")
            };
            let mut chart = ChartBuilder::on(&body)
                .margin(10)
                .margin_right(20)
                .x_label_area_size(48)
                .y_label_area_size(60)
                .build_cartesian_2d(x.0..x.1, -0.04 * top..1.04 * top)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(self.setting.axis())
                .y_desc(y_desc)
                .x_labels(self.speeds.len().max(2))
                .y_labels(6)
                .x_label_formatter(&|v| match self.setting {
                    Setting::Speed => format!("{v:.2}"),
                    Setting::Count => format!("{v:.0}"),
                })
                .y_label_formatter(&|v| format!("{v:.*}", usize::from(spl)))
                .label_style((FONT_FAMILY, 14))
                .axis_desc_style((FONT_FAMILY, 15))
                .light_line_style(WHITE)
                .bold_line_style(RGBColor(225, 225, 225))
                .draw()
                .map_err(err)?;
            let n = self.methods.len();
            for (m, row) in self.rates[k].iter().enumerate() {
                let pts: Vec<(f64, f64)> = self
                    .speeds
                    .iter()
                    .zip(row)
                    .filter_map(|(&s, r)| r.map(|r| (s, r)))
                    .collect();
                draw_method_line(&mut chart, m, n, pts)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(method: &str, group: &str, success: bool, spl: f64) -> EpisodeResult {
        EpisodeResult {
            method: method.into(),
            group: group.into(),
            map: group.into(),
            index: 0,
            start_x: 1.0,
            start_y: 1.0,
            goal_x: 5.0,
            goal_y: 5.0,
            success,
            struck: false,
            collided: !success,
            timed_out: false,
            path_length: 6.0,
            path_to_region: 5.5,
            optimal_length: 5.7,
            optimal_to_region: 5.2,
            published_length: None,
            spl,
            steps: 7,
            seconds_per_decision: 1e-5,
        }
    }

    #[test]
    fn each_panel_is_the_mean_over_a_methods_episodes_at_a_speed() {
        let rs = vec![
            episode("a", "sparse speed 0.25", true, 0.9),
            episode("a", "rooms speed 0.25", false, 0.0),
            episode("a", "sparse speed 1", true, 0.6),
            episode("b", "sparse speed 1", true, 0.8),
        ];
        let methods = vec!["a".to_string(), "b".to_string()];
        let lines = SpeedLines::new(&rs, &methods, Setting::Speed).expect("two speeds");
        assert_eq!(lines.speeds, vec![0.25, 1.0]);
        assert_eq!(lines.rates[0][0], vec![Some(50.0), Some(100.0)]);
        assert_eq!(lines.rates[1][0], vec![Some(50.0), Some(0.0)]);
        assert_eq!(lines.rates[3][0], vec![Some(0.45), Some(0.6)]);
        // A method without episodes at a speed has no point there.
        assert_eq!(lines.rates[3][1], vec![None, Some(0.8)]);
        assert_eq!(lines.rates[2][1], vec![None, Some(0.0)]);
    }

    #[test]
    fn speeds_come_from_group_names() {
        assert_eq!(speed_of("sparse speed 0.5"), Some(0.5));
        assert_eq!(speed_of("rooms speed 1"), Some(1.0));
        assert_eq!(speed_of("sparse"), None);
        assert_eq!(speed_of("a speed x"), None);
        assert_eq!(Setting::Count.of("sparse movers 2 speed 0.5"), Some(2.0));
        assert_eq!(Setting::Speed.of("sparse movers 2 speed 0.5"), Some(0.5));
        assert_eq!(Setting::Count.of("sparse speed 0.5"), None);
    }
}
