//! The exact tractrix step (`Follow::ExactTractrix`) against the analytic tractrix, against a
//! fine numerical integration of the tractrix equation, and for independence from the sampling
//! of a straight head path.

mod dim2 {
    use hypersnake2d::{
        kinematics::{tractrix_end, Follow},
        Chain, Point, Scene, Superquadric, Vector,
    };

    /// The classical tractrix: link of 1, follower at (0, 1), anchor dragged from the origin
    /// along +x; after a distance s the follower is at (s - tanh s, sech s).
    fn analytic(s: f64) -> Point {
        Point::new(s - s.tanh(), 1.0 / s.cosh())
    }

    fn max_error(step: f64, follow: Follow) -> f64 {
        let mut chain = Chain::from_points(vec![Point::origin(), Point::new(0.0, 1.0)])
            .unwrap()
            .with_follow(follow);
        let steps = (3.0 / step).round() as usize;
        let path: Vec<Point> = (1..=steps)
            .map(|k| Point::new(step * k as f64, 0.0))
            .collect();
        let trajectory = chain.step_along(&Scene::default(), &path).unwrap();
        (0..=steps)
            .map(|k| (trajectory.joint(k, 1) - analytic(step * k as f64)).norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn single_link_matches_the_analytic_tractrix_at_any_step() {
        for step in [1.5, 0.5, 0.1, 0.01, 0.001] {
            let exact = max_error(step, Follow::ExactTractrix);
            println!("step {step}: exact-tractrix max error {exact:e}");
            assert!(exact < 1e-9, "step {step}: error {exact}");
        }
        // The paper's projection is first order: visibly off at a coarse step.
        assert!(max_error(0.1, Follow::Projection) > 1e-3);
    }

    #[test]
    fn fixed_points_and_zero_motion_are_exact() {
        let a0 = Point::new(0.3, -0.2);
        let a1 = Point::new(1.3, -0.2);
        // Straight behind: dragged along unchanged.
        let behind = tractrix_end(&a0, &a1, &Point::new(-0.7, -0.2)).unwrap();
        assert!((behind - Point::new(0.3, -0.2)).norm() < 1e-15);
        // Straight ahead: pushed back along the line.
        let ahead = tractrix_end(&a0, &a1, &Point::new(2.3, -0.2)).unwrap();
        assert!((ahead - Point::new(3.3, -0.2)).norm() < 1e-15);
        // No motion: no change.
        let q = Point::new(0.1, 0.5);
        assert_eq!(tractrix_end(&a0, &a0, &q).unwrap(), q);
        // Bad input is a typed error.
        assert!(tractrix_end(&a0, &a1, &a0).is_err());
        assert!(tractrix_end(&a0, &Point::new(f64::NAN, 0.0), &q).is_err());
    }

    #[test]
    fn link_one_does_not_depend_on_the_sampling_of_a_straight_head_path() {
        // A bent five-link body; the head runs 3 along a straight line at 30 degrees.
        let joints: Vec<Point> = [0.0, 0.4, 1.3, 2.0, 2.6, 3.5]
            .iter()
            .scan(Point::origin(), |p, &angle: &f64| {
                let here = *p;
                *p += Vector::new(-angle.cos(), angle.sin()) * 0.8;
                Some(here)
            })
            .collect();
        let direction = Vector::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
        let run = |samples: usize, follow: Follow| {
            let mut chain = Chain::from_points(joints.clone())
                .unwrap()
                .with_follow(follow);
            let path: Vec<Point> = (1..=samples)
                .map(|k| Point::origin() + direction * (3.0 * k as f64 / samples as f64))
                .collect();
            chain.step_along(&Scene::default(), &path).unwrap();
            chain.positions().to_vec()
        };
        let coarse = run(10, Follow::ExactTractrix);
        let fine = run(1000, Follow::ExactTractrix);
        let finest = run(10_000, Follow::ExactTractrix);
        let link1 = (coarse[1] - fine[1]).norm();
        println!("exact, 10 vs 1000 samples: joint 1 differs by {link1:e}");
        assert!(link1 < 1e-9, "joint 1: {link1}");
        // The followers' anchors move on curves, taken as their chords over a step: the
        // difference is second order in the step (measured: 1.19e-2 at 10 samples against
        // 1000, 1.19e-6 at 1000 against 10,000, i.e. about 0.13 h^2), against first order
        // (0.23 at 10 against 1000) for the projection.
        let rest = (2..coarse.len())
            .map(|j| (coarse[j] - fine[j]).norm())
            .fold(0.0, f64::max);
        let rest_fine = (2..coarse.len())
            .map(|j| (fine[j] - finest[j]).norm())
            .fold(0.0, f64::max);
        let projection = {
            let (a, b) = (run(10, Follow::Projection), run(1000, Follow::Projection));
            (1..a.len())
                .map(|j| (a[j] - b[j]).norm())
                .fold(0.0, f64::max)
        };
        println!(
            "exact, joints 2..: 10 vs 1000 samples {rest:e}, 1000 vs 10000 {rest_fine:e}; projection 10 vs 1000: {projection:e}"
        );
        assert!(rest < 2e-2, "joints 2..: {rest}");
        assert!(rest_fine < 2e-6, "joints 2.. at fine steps: {rest_fine}");
        assert!(
            projection > 10.0 * rest,
            "projection {projection} vs exact {rest}"
        );
    }

    #[test]
    fn exact_mode_keeps_the_body_clear_of_obstacles() {
        let block = Superquadric::superellipse(Point::new(1.5, 1.0), 0.0, [0.6, 0.6], 0.3).unwrap();
        let scene = Scene::new(vec![block]);
        let mut chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)
            .unwrap()
            .with_follow(Follow::ExactTractrix);
        let path: Vec<Point> = (1..=40)
            .map(|k| {
                if k <= 20 {
                    Point::new(0.1 * k as f64, 0.0)
                } else {
                    Point::new(2.1, 0.1 * (k - 20) as f64)
                }
            })
            .collect();
        let trajectory = chain.step_along(&scene, &path).unwrap();
        for step in 0..=trajectory.steps() {
            for joint in 0..=trajectory.links() {
                let g = scene.obstacles()[0].gauge(&trajectory.joint(step, joint));
                assert!(g >= 1.0 - 1e-9, "step {step} joint {joint}: gauge {g}");
            }
        }
        assert!(trajectory.max_link_length_error(chain.lengths()) < 1e-12);
    }
}

mod dim3 {
    use hypersnake3d::{
        kinematics::{tractrix_end, Follow},
        Chain, Point, Scene, Vector,
    };
    use hypersnake_tests::rng;
    use rand::Rng;

    /// The tractrix equation q' = (u.e) u, u = (a - q)/|a - q|, integrated by classical RK4
    /// with 20,000 steps: an independent reference for the closed form in any plane.
    fn integrate(a0: &Point, e: &Vector, s: f64, q0: &Point) -> Point {
        let steps = 20_000;
        let h = s / steps as f64;
        let velocity = |t: f64, q: &Point| {
            let a = a0 + e * t;
            let u = (a - q).normalize();
            u * u.dot(e)
        };
        let mut q = *q0;
        for k in 0..steps {
            let t = k as f64 * h;
            let k1 = velocity(t, &q);
            let k2 = velocity(t + 0.5 * h, &(q + k1 * (0.5 * h)));
            let k3 = velocity(t + 0.5 * h, &(q + k2 * (0.5 * h)));
            let k4 = velocity(t + h, &(q + k3 * h));
            q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        q
    }

    #[test]
    fn closed_form_matches_the_integrated_tractrix_in_3d() {
        let mut rng = rng(31);
        for _ in 0..40 {
            let a0 = Point::from(Vector::from_fn(|_, _| rng.random_range(-1.0..1.0)));
            let e = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let s = rng.random_range(0.01..4.0);
            let length = rng.random_range(0.2..2.0);
            let u = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let q0 = a0 - u * length;
            let reference = integrate(&a0, &e, s, &q0);
            let end = tractrix_end(&a0, &(a0 + e * s), &q0).unwrap();
            let error = (end - reference).norm();
            assert!(error < 1e-9, "error {error} (s {s}, l {length})");
            assert!(((end - (a0 + e * s)).norm() - length).abs() < 1e-12);
        }
    }

    #[test]
    fn single_link_in_3d_matches_the_integrated_tractrix_at_a_coarse_step() {
        let a0 = Point::new(0.1, 0.2, -0.3);
        let q0 = Point::new(0.4, 1.0, 0.5);
        let e = Vector::new(1.0, -2.0, 0.5).normalize();
        let reference = integrate(&a0, &e, 2.5, &q0);
        for samples in [1, 5, 500] {
            let mut chain = Chain::from_points(vec![a0, q0])
                .unwrap()
                .with_follow(Follow::ExactTractrix);
            for k in 1..=samples {
                let head = a0 + e * (2.5 * k as f64 / samples as f64);
                chain.step(&Scene::default(), &head).unwrap();
            }
            let error = (chain.positions()[1] - reference).norm();
            assert!(error < 1e-9, "{samples} samples: error {error}");
        }
    }
}

#[test]
fn a_follower_behind_a_long_move_trails_it_without_nan() {
    // The anchor moves 450 to 500,000 link lengths away from a follower beside it: the
    // half-angle's cotangent passes 1e154 (its square once overflowed into NaN).
    use hypersnake2d::{kinematics::tractrix_end, Point};
    for follower in [
        Point::new(1.0, 0.0),
        Point::new(1.0, 0.5),
        Point::new(1e-3, 1.0 + 1e-9),
    ] {
        let (from, to) = (Point::new(0.0, 1.0), Point::new(0.0, -503.0));
        let length = (follower - from).norm();
        let end = tractrix_end(&from, &to, &follower).unwrap();
        assert!(end.coords.iter().all(|v| v.is_finite()), "{end}");
        assert!(((end - to).norm() - length).abs() < 1e-12 * (length + 503.0));
        // Straight behind the anchor, along the motion, to rounding.
        assert!(
            (end - Point::new(0.0, -503.0 + length)).norm() < 1e-9,
            "{end}"
        );
    }
}
