//! The lengths SPL compares: a path up to where it enters the goal region, for a
//! planner's polyline and for a stepped method's positions alike.

use rlpath_map::Point;

/// The length travelled by a stepped method (`travelled`, its positions at every step in
/// `trajectory`) up to where its last step enters the goal region, when the episode
/// `reached` it: the last step's part inside the region is taken off. Steps before the
/// last that cut through the region without ending in it did not end the episode and
/// count whole.
pub fn stepped_length_to_region(
    travelled: f64,
    trajectory: &[Point],
    goal: Point,
    tolerance: f64,
    reached: bool,
) -> f64 {
    let n = trajectory.len();
    if !reached || n < 2 {
        return travelled;
    }
    let last = [trajectory[n - 2], trajectory[n - 1]];
    let inside = last[0].dist(last[1]) - length_to_region(&last, goal, tolerance);
    (travelled - inside).max(0.0)
}

/// The length of `points` up to where it first comes within `tolerance` of `goal`.
pub fn length_to_region(points: &[Point], goal: Point, tolerance: f64) -> f64 {
    let mut length = 0.0;
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        if p.dist(goal) <= tolerance {
            return length;
        }
        let d = p.dist(q);
        // The first t in [0, 1] with |p + t (q - p) - goal| = tolerance, if any.
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        let (fx, fy) = (p.x - goal.x, p.y - goal.y);
        let a = dx * dx + dy * dy;
        let b = 2.0 * (fx * dx + fy * dy);
        let c = fx * fx + fy * fy - tolerance * tolerance;
        let disc = b * b - 4.0 * a * c;
        if a > 0.0 && disc >= 0.0 {
            let t = (-b - disc.sqrt()) / (2.0 * a);
            if (0.0..=1.0).contains(&t) {
                return length + t * d;
            }
        }
        length += d;
    }
    length
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_is_cut_where_it_enters_the_goal_region() {
        let pts = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let l = length_to_region(&pts, Point::new(10.0, 0.0), 0.5);
        assert!((l - 9.5).abs() < 1e-12, "{l}");
        let bent = [
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(4.0, 4.0),
        ];
        let l = length_to_region(&bent, Point::new(4.0, 4.0), 1.0);
        assert!((l - 7.0).abs() < 1e-12, "{l}");
        // Never entering: the whole length.
        assert_eq!(length_to_region(&pts, Point::new(5.0, 5.0), 0.5), 10.0);
    }

    #[test]
    fn a_stepped_path_loses_only_its_last_steps_part_inside_the_region() {
        // Steps of 1 along x to a goal at (3.2, 0) with a tolerance of 0.5: the third step
        // ends at 3, 0.2 from the goal; it entered the region at 2.7.
        let goal = Point::new(3.2, 0.0);
        let steps: Vec<Point> = (0..4).map(|i| Point::new(f64::from(i), 0.0)).collect();
        let l = stepped_length_to_region(3.0, &steps, goal, 0.5, true);
        assert!((l - 2.7).abs() < 1e-12, "{l}");
        // An episode that did not reach the goal keeps its whole length.
        assert_eq!(stepped_length_to_region(3.0, &steps, goal, 0.5, false), 3.0);
        // An earlier step that cut through the region without ending in it counts whole:
        // from (2.5, 0.3) to (3.5, 0.3) the robot passes 0.3 from a goal at (3, 0) and
        // ends 0.58 from it; its step back to (3, 0.3) enters the region at x = 3.4.
        let goal = Point::new(3.0, 0.0);
        let path = [
            Point::new(2.5, 0.3),
            Point::new(3.5, 0.3),
            Point::new(3.0, 0.3),
        ];
        let l = stepped_length_to_region(1.5, &path, goal, 0.5, true);
        assert!((l - 1.1).abs() < 1e-12, "{l}");
        // Cut anywhere, as a planner's polyline is, it would have been 0.1.
        assert!((length_to_region(&path, goal, 0.5) - 0.1).abs() < 1e-12);
    }
}
