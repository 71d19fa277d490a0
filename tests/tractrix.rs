//! The classical tractrix: a single link of length 1, tail at (0, 1), head dragged along +x
//! from the origin. The tail follows `x = ln((1 + sqrt(1 - y^2))/y) - sqrt(1 - y^2)`; the
//! discrete follow-the-leader answer must converge to it at first order in the step.

use hypersnake2d::{Chain, Point, Scene};

fn analytic_x(y: f64) -> f64 {
    let root = (1.0 - y * y).sqrt();
    ((1.0 + root) / y).ln() - root
}

/// Euclidean distance from a point to the analytic curve, by golden-section search over y.
fn distance_to_tractrix(point: &Point) -> f64 {
    let distance = |y: f64| ((analytic_x(y) - point.x).powi(2) + (y - point.y).powi(2)).sqrt();
    let (mut lo, mut hi) = ((point.y - 0.05).max(1e-9), (point.y + 0.05).min(1.0));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let a = hi - ratio * (hi - lo);
        let b = lo + ratio * (hi - lo);
        if distance(a) < distance(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    distance(0.5 * (lo + hi))
}

fn max_error(step: f64) -> f64 {
    let mut chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(0.0, 1.0)]).unwrap();
    let steps = (3.0 / step).round() as usize;
    let path: Vec<Point> = (1..=steps)
        .map(|k| Point::new(step * k as f64, 0.0))
        .collect();
    let trajectory = chain.step_along(&Scene::default(), &path).unwrap();
    (0..=steps)
        .map(|k| distance_to_tractrix(&trajectory.joint(k, 1)))
        .fold(0.0, f64::max)
}

#[test]
fn discrete_tractrix_converges_at_first_order() {
    let errors: Vec<f64> = [0.01, 0.005, 0.0025]
        .iter()
        .map(|&h| max_error(h))
        .collect();
    let ratios = [errors[0] / errors[1], errors[1] / errors[2]];
    println!("tractrix max errors {errors:?}, ratios {ratios:?}");
    for ratio in ratios {
        assert!(
            (1.8..=2.2).contains(&ratio),
            "error ratio {ratio} (errors {errors:?})"
        );
    }
    assert!(errors[2] < 1e-2);
}
