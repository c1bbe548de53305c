//! Episodes you can watch: the robot's positions step by step over the map figure, movers
//! included, as an animated GIF (one frame a step, the path so far drawn behind the robot)
//! or an animated SVG that browsers play (SMIL `<animate>`: the static map drawn once, the
//! path faint behind, the robot and the movers moving). Written atomically, as every figure.

use std::fmt::Write as _;
use std::path::Path;

use plotters::style::RGBColor;
use rlpath_map::{Map, Point};

use super::map::{check_overlays, Figure, Instant, PathOverlay};
use super::movers::{MOVER_COLOR, ROBOT_COLOR};
use super::pipeline::{draw_rgb, draw_svg, write_atomically, RenderError};
use crate::fonts::register_fonts;

/// Seconds each step is shown.
pub const STEP_SECONDS: f64 = 0.1;
/// Seconds the last frame is held before the GIF starts again.
pub const HOLD_SECONDS: f64 = 1.5;
/// Positions of each mover per step in the SVG (it may turn at a waypoint mid-step).
const SVG_SAMPLES_PER_STEP: usize = 4;

/// The formats [`render_animation`] writes, by the output's extension (any case).
pub const ANIMATION_EXTENSIONS: [&str; 2] = ["gif", "svg"];

/// Writes the episode `trajectory` (the robot's position at times 0, 1, ..., T: one per
/// step, blocked ones included) on `map` to `out`, a `.gif` or an `.svg`, the path labelled
/// `label` in `color`.
pub fn render_animation(
    map: &Map,
    trajectory: &[Point],
    label: &str,
    color: RGBColor,
    out: &Path,
) -> Result<(), RenderError> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let overlay = PathOverlay {
        label: label.to_string(),
        points: trajectory.to_vec(),
        color,
        dashed: false,
    };
    check_overlays(map, std::slice::from_ref(&overlay))?;
    if trajectory.is_empty() {
        return Err(RenderError::Draw {
            path: out.to_path_buf(),
            message: "an episode to animate needs at least its start".into(),
        });
    }
    register_fonts()?;
    let draw_err = |message: String| RenderError::Draw {
        path: out.to_path_buf(),
        message,
    };
    let bytes = match ext.as_deref() {
        Some("gif") => gif_bytes(map, &overlay, out)?,
        Some("svg") => svg_text(map, &overlay).map_err(draw_err)?.into_bytes(),
        _ => {
            return Err(RenderError::UnsupportedAnimation {
                path: out.to_path_buf(),
            })
        }
    };
    write_atomically(out, &bytes)
}

/// One frame as RGB bytes (row-major, 3 bytes a pixel; at most 800 x 800, cut to the
/// world's shape, and the size returned beside them): `map` with the
/// episode `trajectory` so far (positions at times 0..=T) drawn as a path labelled
/// `label`, the robot at its last position and the movers where they are at time T
/// (what `render_mode="rgb_array"` of the Python environment returns).
///
/// # Errors
/// An empty trajectory, or a position off the map.
pub fn render_frame_rgb(
    map: &Map,
    trajectory: &[Point],
    label: &str,
    color: RGBColor,
) -> Result<(Vec<u8>, (u32, u32)), String> {
    let Some(&robot) = trajectory.last() else {
        return Err("a frame needs at least the episode's start".into());
    };
    let overlays = [PathOverlay {
        label: label.to_string(),
        points: trajectory.to_vec(),
        color,
        dashed: false,
    }];
    check_overlays(map, &overlays).map_err(|e| e.to_string())?;
    register_fonts().map_err(|e| e.to_string())?;
    let figure = Figure::new(map, &overlays).at(Instant {
        time: (trajectory.len() - 1) as f64,
        robot: Some(robot),
    });
    let size = figure.layout().image;
    Ok((draw_rgb(&figure, size)?, size))
}

/// One frame a step: the path up to it, the robot and the movers where they are.
fn gif_bytes(map: &Map, overlay: &PathOverlay, out: &Path) -> Result<Vec<u8>, RenderError> {
    let (w, h) = Figure::new(map, &[]).layout().image;
    let encode_err = |e: gif::EncodingError| RenderError::Draw {
        path: out.to_path_buf(),
        message: format!("GIF encoding: {e}"),
    };
    let mut bytes = Vec::new();
    {
        let mut encoder =
            gif::Encoder::new(&mut bytes, w as u16, h as u16, &[]).map_err(encode_err)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(encode_err)?;
        let n = overlay.points.len();
        for k in 0..n {
            let so_far = PathOverlay {
                points: overlay.points[..=k].to_vec(),
                ..overlay.clone()
            };
            let overlays = [so_far];
            let figure = Figure::new(map, &overlays).at(Instant {
                time: k as f64,
                robot: Some(overlay.points[k]),
            });
            let rgb = draw_rgb(&figure, (w, h)).map_err(|message| RenderError::Draw {
                path: out.to_path_buf(),
                message,
            })?;
            let mut frame = gif::Frame::from_rgb_speed(w as u16, h as u16, &rgb, 30);
            let seconds = if k + 1 == n {
                HOLD_SECONDS
            } else {
                STEP_SECONDS
            };
            frame.delay = (seconds * 100.0).round() as u16;
            encoder.write_frame(&frame).map_err(encode_err)?;
        }
    }
    Ok(bytes)
}

/// The static map once, then the animated robot and movers.
fn svg_text(map: &Map, overlay: &PathOverlay) -> Result<String, String> {
    let background = Figure::new(map, &[]).background();
    let layout = *background.layout();
    let mut svg = draw_svg(&background, layout.image)?;
    let end = svg
        .rfind("</svg>")
        .ok_or_else(|| "the SVG backend wrote no closing tag".to_string())?;
    let steps = overlay.points.len() - 1;
    let duration = (steps.max(1) as f64) * STEP_SECONDS + HOLD_SECONDS;
    // The last step ends at `play`, then the last frame holds.
    let play = (steps as f64 * STEP_SECONDS) / duration;
    let px = |p: Point| layout.position_of(p);
    let scale = layout.scale;
    let hex = |c: RGBColor| format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2);
    let mut s = String::new();
    // The whole path, faint, behind the robot.
    let points: Vec<String> = overlay
        .points
        .iter()
        .map(|&p| {
            let (x, y) = px(p);
            format!("{x:.2},{y:.2}")
        })
        .collect();
    let _ = writeln!(
        s,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-opacity=\"0.45\" \
         stroke-width=\"2\"><title>{}</title></polyline>",
        points.join(" "),
        hex(overlay.color),
        super::markup::escape(&overlay.label)
    );
    // `values` at the instants `key_times` (fractions of the duration), then held.
    let animate = |attr: &str, values: &[f64], key_times: &[f64]| -> String {
        let v: Vec<String> = values.iter().map(|v| format!("{v:.2}")).collect();
        let k: Vec<String> = key_times.iter().map(|t| format!("{t:.5}")).collect();
        format!(
            "<animate attributeName=\"{attr}\" dur=\"{duration:.3}s\" repeatCount=\"indefinite\" \
             calcMode=\"linear\" values=\"{}\" keyTimes=\"{}\"/>",
            v.join(";"),
            k.join(";")
        )
    };
    let with_hold = |mut times: Vec<f64>, mut values: Vec<f64>| {
        times.push(1.0);
        values.push(*values.last().unwrap_or(&0.0));
        (times, values)
    };
    let step_times = |n: usize| -> Vec<f64> {
        (0..=n)
            .map(|i| {
                if n == 0 {
                    0.0
                } else {
                    play * i as f64 / n as f64
                }
            })
            .collect()
    };
    for m in map.movers() {
        let n = steps * SVG_SAMPLES_PER_STEP;
        let times = step_times(n);
        let half = m.half_size();
        let corners: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let t = i as f64 / SVG_SAMPLES_PER_STEP as f64;
                let c = m.centre(t);
                px(Point::new(c.x - half.x, c.y + half.y))
            })
            .collect();
        let (tx, xs) = with_hold(times.clone(), corners.iter().map(|c| c.0).collect());
        let (ty, ys) = with_hold(times, corners.iter().map(|c| c.1).collect());
        let _ = writeln!(
            s,
            "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\" \
             fill-opacity=\"0.85\" stroke=\"black\">{}{}</rect>",
            xs[0],
            ys[0],
            2.0 * half.x * scale,
            2.0 * half.y * scale,
            hex(MOVER_COLOR),
            animate("x", &xs, &tx),
            animate("y", &ys, &ty)
        );
    }
    let times = step_times(steps);
    let centres: Vec<(f64, f64)> = overlay.points.iter().map(|&p| px(p)).collect();
    let (tx, xs) = with_hold(times.clone(), centres.iter().map(|c| c.0).collect());
    let (ty, ys) = with_hold(times, centres.iter().map(|c| c.1).collect());
    let _ = writeln!(
        s,
        "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"{}\" stroke=\"black\">{}{}</circle>",
        xs[0],
        ys[0],
        map.robot_radius().max(0.15) * scale,
        hex(ROBOT_COLOR),
        animate("cx", &xs, &tx),
        animate("cy", &ys, &ty)
    );
    svg.insert_str(end, &s);
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::parse_map;

    fn crossing() -> Map {
        parse_map(
            "start = [1, 5]\ngoal = [9, 5]\nwidth = 10\nheight = 10\n\
             [[obstacles]]\nmin = [4, 0]\nmax = [6, 2]\n\
             [[movers]]\nsize = [1, 1]\npath = [[5, 3], [5, 9]]\nspeed = 1\n",
            None,
        )
        .expect("valid map")
    }

    fn trajectory() -> Vec<Point> {
        (0..4)
            .map(|k| Point::new(1.0 + f64::from(k), 5.0))
            .collect()
    }

    #[test]
    fn a_gif_has_one_frame_a_step_and_holds_the_last() {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("episode.GIF");
        render_animation(
            &crossing(),
            &trajectory(),
            "policy",
            RGBColor(0, 0, 255),
            &out,
        )
        .expect("animated");
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut d = opts
            .read_info(std::fs::File::open(&out).expect("written"))
            .expect("a GIF");
        let image = Figure::new(&crossing(), &[]).layout().image;
        assert_eq!((u32::from(d.width()), u32::from(d.height())), image);
        assert_eq!(image.1, 800);
        let mut delays = Vec::new();
        while let Some(f) = d.read_next_frame().expect("a frame") {
            delays.push(f.delay);
        }
        assert_eq!(delays, vec![10, 10, 10, 150]);
        let left: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
        assert_eq!(left.len(), 1, "no temporary file is left behind");
    }

    #[test]
    fn an_svg_parses_and_moves_the_robot_and_every_mover() {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("episode.svg");
        render_animation(
            &crossing(),
            &trajectory(),
            "a <policy>",
            RGBColor(0, 0, 255),
            &out,
        )
        .expect("animated");
        let text = std::fs::read_to_string(&out).expect("written");
        let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
        let animated: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("animate"))
            .map(|n| {
                let parent = n.parent_element().expect("inside an element");
                (
                    parent.tag_name().name().to_string(),
                    n.attribute("attributeName"),
                )
            })
            .collect();
        let count = |tag: &str| animated.iter().filter(|(t, _)| t == tag).count();
        assert_eq!((count("circle"), count("rect")), (2, 2), "{animated:?}");
        // The robot's x goes through its four positions, then holds.
        let cx = doc
            .descendants()
            .find(|n| n.attribute("attributeName") == Some("cx"))
            .expect("cx");
        let values: Vec<f64> = cx
            .attribute("values")
            .expect("values")
            .split(';')
            .map(|v| v.parse().expect("a number"))
            .collect();
        assert_eq!(values.len(), 5);
        assert!(values.windows(2).take(3).all(|w| w[1] > w[0]) && values[3] == values[4]);
        assert!(text.contains("a &lt;policy&gt;"), "the label is escaped");
    }

    #[test]
    fn bad_requests_are_errors_not_files() {
        let dir = tempfile::tempdir().expect("tempdir");
        let map = crossing();
        let e = render_animation(
            &map,
            &trajectory(),
            "p",
            RGBColor(0, 0, 0),
            &dir.path().join("a.png"),
        )
        .expect_err("png is no animation");
        assert!(matches!(e, RenderError::UnsupportedAnimation { .. }), "{e}");
        let mut outside = trajectory();
        outside.push(Point::new(11.0, 5.0));
        let e = render_animation(
            &map,
            &outside,
            "p",
            RGBColor(0, 0, 0),
            &dir.path().join("a.gif"),
        )
        .expect_err("outside the world");
        assert!(
            matches!(e, RenderError::InvalidPoint { index: 4, .. }),
            "{e}"
        );
        let e = render_animation(&map, &[], "p", RGBColor(0, 0, 0), &dir.path().join("a.svg"))
            .expect_err("nothing to animate");
        assert!(e.to_string().contains("at least its start"), "{e}");
        assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
    }
}
