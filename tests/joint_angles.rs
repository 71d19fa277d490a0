//! Joint angles: round trips on random chains, and an independent forward kinematics written
//! from the documented convention (cumulative headings in 2D, Rodrigues rotation matrices in
//! 3D).

use hypersnake_tests::rng;
use rand::Rng;
use std::f64::consts::PI;

fn max_distance<P: Copy>(a: &[P], b: &[P], distance: impl Fn(P, P) -> f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| distance(*x, *y))
        .fold(0.0, f64::max)
}

mod dim2 {
    use super::*;
    use hypersnake2d::{kinematics::JointAngles, Chain, Error, Point, Rotation, Vector};

    fn random_chain(rng: &mut rand_chacha::ChaCha8Rng, links: usize) -> Vec<Point> {
        let mut p = Point::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
        let mut joints = vec![p];
        for _ in 0..links {
            let angle: f64 = rng.random_range(-PI..PI);
            p += Vector::new(angle.cos(), angle.sin()) * rng.random_range(0.05..2.0);
            joints.push(p);
        }
        joints
    }

    /// Forward kinematics from the convention: heading_i = base + sum of alpha_1..alpha_i.
    fn forward(head: Point, base: f64, lengths: &[f64], angles: &[f64]) -> Vec<Point> {
        let mut heading = base;
        let mut p = head;
        let mut joints = vec![p];
        for (length, alpha) in lengths.iter().zip(angles) {
            heading += alpha;
            p += Vector::new(heading.cos(), heading.sin()) * *length;
            joints.push(p);
        }
        joints
    }

    #[test]
    fn positions_round_trip_and_match_independent_kinematics() {
        let mut rng = rng(7);
        let mut worst = 0.0f64;
        for trial in 0..200 {
            let links = rng.random_range(1..60);
            let joints = random_chain(&mut rng, links);
            let base_angle = rng.random_range(-PI..PI);
            let base = Rotation::new(base_angle);
            let angles = JointAngles::from_positions(&joints, &base).unwrap();
            assert_eq!(angles.angles().len(), links);
            for &alpha in angles.angles() {
                assert!(alpha > -PI && alpha <= PI, "trial {trial}: angle {alpha}");
            }
            let back = angles.positions();
            let error = max_distance(&back, &joints, |a, b| (a - b).norm());
            worst = worst.max(error);
            assert!(error < 1e-12, "trial {trial}: round trip {error}");
            let reference = forward(joints[0], base_angle, angles.lengths(), angles.angles());
            let error = max_distance(&reference, &joints, |a, b| (a - b).norm());
            assert!(
                error < 1e-12,
                "trial {trial}: independent kinematics {error}"
            );
            // Each angle is the signed angle between consecutive link directions.
            let mut previous = Vector::new(base_angle.cos(), base_angle.sin());
            for (link, pair) in joints.windows(2).enumerate() {
                let d = (pair[1] - pair[0]).normalize();
                let expected = previous.perp(&d).atan2(previous.dot(&d));
                let got = angles.angles()[link];
                let difference = (got - expected).rem_euclid(2.0 * PI);
                assert!(difference.min(2.0 * PI - difference) < 1e-12);
                previous = d;
            }
        }
        println!("2D worst position round trip {worst:e}");
    }

    #[test]
    fn angles_round_trip() {
        let mut rng = rng(8);
        for trial in 0..200 {
            let links = rng.random_range(1..60);
            let lengths: Vec<f64> = (0..links).map(|_| rng.random_range(0.05..2.0)).collect();
            let angles: Vec<f64> = (0..links).map(|_| rng.random_range(-3.1..3.1)).collect();
            let head = Point::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
            let base = Rotation::new(rng.random_range(-PI..PI));
            let original = JointAngles::new(head, base, lengths.clone(), angles.clone()).unwrap();
            let chain = original.to_chain().unwrap();
            assert_eq!(chain.lengths(), lengths.as_slice());
            let back = JointAngles::from_chain(&chain, &base).unwrap();
            let error = max_distance(back.angles(), &angles, |a, b| (a - b).abs());
            assert!(error < 1e-12, "trial {trial}: angle round trip {error}");
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let base = Rotation::identity();
        let doubled = [Point::origin(), Point::new(1.0, 0.0), Point::new(1.0, 0.0)];
        assert!(matches!(
            JointAngles::from_positions(&doubled, &base),
            Err(Error::InvalidLinkLength { link: 1, .. })
        ));
        assert!(matches!(
            JointAngles::from_positions(&[Point::new(f64::NAN, 0.0), Point::origin()], &base),
            Err(Error::NonFinite {
                field: "positions",
                index: 0,
                ..
            })
        ));
        assert!(matches!(
            JointAngles::new(Point::origin(), base, vec![1.0, 1.0], vec![0.0]),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            JointAngles::new(Point::origin(), base, vec![1.0, -1.0], vec![0.0, 0.0]),
            Err(Error::InvalidLinkLength { link: 1, .. })
        ));
        let chain = Chain::from_points(doubled[..2].to_vec()).unwrap();
        assert!(JointAngles::from_chain(&chain, &base).is_ok());
    }
}

mod dim3 {
    use super::*;
    use hypersnake3d::{kinematics::JointAngles, Chain, Point, Rotation, Vector};

    use hypersnake_tests::random::{random_rotation3, random_unit};

    fn random_rotation(rng: &mut rand_chacha::ChaCha8Rng) -> Rotation {
        random_rotation3(rng, PI)
    }

    /// Rodrigues' formula: `v` rotated by `angle` about the unit `axis`.
    fn rodrigues(axis: &Vector, angle: f64, v: &Vector) -> Vector {
        v * angle.cos() + axis.cross(v) * angle.sin() + axis * (axis.dot(v) * (1.0 - angle.cos()))
    }

    /// Forward kinematics from the convention, with frames as three column vectors:
    /// F_i = F_{i-1} R(theta_i, phi_i), R the rotation about (0, -sin phi, cos phi) by theta;
    /// link i along F_i's first column.
    fn forward(head: Point, base: &Rotation, lengths: &[f64], angles: &[f64]) -> Vec<Point> {
        let mut frame = [base * Vector::x(), base * Vector::y(), base * Vector::z()];
        let mut p = head;
        let mut joints = vec![p];
        for (length, pair) in lengths.iter().zip(angles.chunks(2)) {
            let (theta, phi) = (pair[0], pair[1]);
            let axis = Vector::new(0.0, -phi.sin(), phi.cos());
            let columns = [Vector::x(), Vector::y(), Vector::z()]
                .map(|e| rodrigues(&axis, theta, &e))
                .map(|r| frame[0] * r.x + frame[1] * r.y + frame[2] * r.z);
            frame = columns;
            p += frame[0] * *length;
            joints.push(p);
        }
        joints
    }

    #[test]
    fn positions_round_trip_and_match_independent_kinematics() {
        let mut rng = rng(9);
        let mut worst = 0.0f64;
        for trial in 0..200 {
            let links = rng.random_range(1..60);
            let mut p = Point::from(Vector::from_fn(|_, _| rng.random_range(-5.0..5.0)));
            let mut joints = vec![p];
            for _ in 0..links {
                p += random_unit(&mut rng) * rng.random_range(0.05..2.0);
                joints.push(p);
            }
            let base = random_rotation(&mut rng);
            let angles = JointAngles::from_positions(&joints, &base).unwrap();
            assert_eq!(angles.angles().len(), 2 * links);
            let back = angles.positions();
            let error = max_distance(&back, &joints, |a, b| (a - b).norm());
            worst = worst.max(error);
            assert!(error < 1e-12, "trial {trial}: round trip {error}");
            let reference = forward(joints[0], &base, angles.lengths(), angles.angles());
            let error = max_distance(&reference, &joints, |a, b| (a - b).norm());
            assert!(
                error < 1e-12,
                "trial {trial}: independent kinematics {error}"
            );
            // The bend is the angle between consecutive link directions; ranges as documented.
            let mut previous = base * Vector::x();
            for (link, pair) in joints.windows(2).enumerate() {
                let d = (pair[1] - pair[0]).normalize();
                let (theta, phi) = (angles.angles()[2 * link], angles.angles()[2 * link + 1]);
                let expected = previous.cross(&d).norm().atan2(previous.dot(&d));
                assert!(
                    (theta - expected).abs() < 1e-12,
                    "bend {theta} vs {expected}"
                );
                assert!((0.0..=PI).contains(&theta) && phi > -PI && phi <= PI);
                previous = d;
            }
        }
        println!("3D worst position round trip {worst:e}");
    }

    #[test]
    fn frames_are_parallel_transported() {
        // Minimal rotation: the frame turns about an axis perpendicular to both link
        // directions, so each frame's axes other than the first are rotated only about that
        // axis: F_{i-1}^T F_i has no twist, i.e. it maps (0, -sin phi, cos phi) to itself.
        let mut rng = rng(10);
        let mut p = Point::origin();
        let mut joints = vec![p];
        for _ in 0..30 {
            p += random_unit(&mut rng);
            joints.push(p);
        }
        let base = random_rotation(&mut rng);
        let angles = JointAngles::from_positions(&joints, &base).unwrap();
        let frames = angles.frames();
        let mut previous = base;
        for (frame, pair) in frames.iter().zip(angles.angles().chunks(2)) {
            let axis = Vector::new(0.0, -pair[1].sin(), pair[1].cos());
            let relative = previous.inverse() * frame;
            assert!((relative * axis - axis).norm() < 1e-12);
            previous = *frame;
        }
    }

    #[test]
    fn angles_round_trip() {
        let mut rng = rng(11);
        for trial in 0..200 {
            let links = rng.random_range(1..60);
            let lengths: Vec<f64> = (0..links).map(|_| rng.random_range(0.05..2.0)).collect();
            let angles: Vec<f64> = (0..links)
                .flat_map(|_| [rng.random_range(0.01..3.13), rng.random_range(-3.1..3.1)])
                .collect();
            let head = Point::from(Vector::from_fn(|_, _| rng.random_range(-5.0..5.0)));
            let base = random_rotation(&mut rng);
            let original = JointAngles::new(head, base, lengths, angles.clone()).unwrap();
            let chain: Chain = original.to_chain().unwrap();
            let back = JointAngles::from_chain(&chain, &base).unwrap();
            let error = max_distance(back.angles(), &angles, |a, b| (a - b).abs());
            assert!(error < 1e-12, "trial {trial}: angle round trip {error}");
        }
    }
}
