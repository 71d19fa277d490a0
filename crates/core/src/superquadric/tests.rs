//! The superquadric's gauge, gradient, support and bounds against finite differences and
//! the exact values.

use super::*;

fn finite_difference_gradient(obstacle: &Superquadric, point: &Point) -> Vector {
    let step = 1e-6;
    Vector::from_fn(|i, _| {
        let mut plus = *point;
        let mut minus = *point;
        plus[i] += step;
        minus[i] -= step;
        (obstacle.gauge(&plus) - obstacle.gauge(&minus)) / (2.0 * step)
    })
}

fn sample_obstacles() -> Vec<Superquadric> {
    let mut out = Vec::new();
    for eps in [1.0, 0.5, 0.2, 0.1] {
        #[cfg(feature = "dim2")]
        out.push(Superquadric::superellipse(Point::new(0.5, -0.3), 0.7, [1.5, 0.6], eps).unwrap());
        #[cfg(feature = "dim3")]
        out.push(
            Superquadric::superellipsoid(
                Point::new(0.5, -0.3, 0.2),
                crate::math::Rotation::from_euler_angles(0.3, -0.5, 1.1),
                [1.5, 0.6, 0.9],
                [eps, 1.1 - eps],
            )
            .unwrap(),
        );
    }
    out
}

#[test]
fn gradient_matches_finite_differences() {
    for obstacle in sample_obstacles() {
        for k in 0..50 {
            let t = k as Real * 0.37;
            let point =
                obstacle.centre() + Vector::from_fn(|i, _| (t * (i + 1) as Real).sin() * 2.0);
            let (_, gradient) = obstacle.gauge_and_gradient(&point);
            let reference = finite_difference_gradient(&obstacle, &point);
            assert!(
                (gradient - reference).norm() <= 1e-5 * (1.0 + reference.norm()),
                "{gradient:?} vs {reference:?} at {point:?}"
            );
        }
    }
}

#[test]
fn gauge_is_homogeneous_and_finite_everywhere() {
    for obstacle in sample_obstacles() {
        let centre = obstacle.centre();
        let (at_centre, gradient) = obstacle.gauge_and_gradient(&centre);
        assert_eq!(at_centre, 0.0);
        assert!(gradient.iter().all(|g| g.is_finite()));
        let direction = Vector::from_fn(|i, _| 0.3 + i as Real);
        for scale in [1e-300, 1e-200, 1e-12, 1.0, 1e12, 1e200, 1e300] {
            let (gauge, gradient) = obstacle.gauge_and_gradient(&(centre + direction * scale));
            assert!(
                gauge.is_finite() || scale > 1e299,
                "gauge {gauge} at scale {scale}"
            );
            assert!(!gauge.is_nan() && gradient.iter().all(|g| !g.is_nan()));
        }
        let unit = obstacle.gauge(&(centre + direction));
        let double = obstacle.gauge(&(centre + direction * 2.0));
        assert!((double - 2.0 * unit).abs() <= 1e-12 * double);
    }
}

/// Uniform numbers in [0, 1) from a 64-bit linear congruential generator.
fn uniform_numbers(seed: u64) -> impl FnMut() -> Real {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as Real / (1u64 << 53) as Real
    }
}

#[test]
fn the_p_norm_matches_the_powf_formula() {
    // The norm from logarithms against `powf` written out: (|u|^p + |v|^p)^(1/p), both
    // partial derivatives (|u| / norm)^(p-1) sign(u), over magnitudes 1e-6 .. 1e6 and the
    // exponents of every eps in [0.05, 1] (p = 2/eps and its dual p/(p-1)).
    let mut uniform = uniform_numbers(0x9e37_79b9_7f4a_7c15_u64);
    let (mut worst_norm, mut worst_log, mut worst_gradient): (Real, Real, Real) = (0.0, 0.0, 0.0);
    for _ in 0..100_000 {
        let u = (10.0 as Real).powf(12.0 * uniform() - 6.0) * (uniform() - 0.5).signum();
        let v = (10.0 as Real).powf(12.0 * uniform() - 6.0) * (uniform() - 0.5).signum();
        let eps = 0.05 + 0.95 * uniform();
        let primal = 2.0 / eps;
        for p in [primal, primal / (primal - 1.0)] {
            let (norm, log_norm, du, dv) =
                p_norm_from_logs(u, v, u.abs().log2(), v.abs().log2(), p);
            let largest = u.abs().max(v.abs());
            let ratio = u.abs().min(v.abs()) / largest;
            let reference = largest * (1.0 + ratio.powf(p)).powf(1.0 / p);
            worst_norm = worst_norm.max((norm / reference - 1.0).abs());
            worst_log = worst_log.max((log_norm - reference.log2()).abs());
            for (derivative, x) in [(du, u), (dv, v)] {
                let expected = (x.abs() / reference).powf(p - 1.0).copysign(x);
                if expected.abs() > 1e-300 {
                    worst_gradient = worst_gradient.max((derivative / expected - 1.0).abs());
                }
            }
        }
    }
    assert!(worst_norm <= 4e-15, "norm off by {worst_norm:e} (relative)");
    assert!(worst_log <= 1e-14, "log2 of the norm off by {worst_log:e}");
    assert!(
        worst_gradient <= 1e-12,
        "gradient off by {worst_gradient:e} (relative)"
    );
}

#[test]
fn the_p_norm_stays_finite_and_right_over_every_magnitude() {
    // Components from subnormal (1e-320) to 1e300, and zero: the norm and both derivatives
    // finite, and the derivatives (|x| / norm)^(p-1) as worked out in logarithms (the
    // direct product ratio^p (largest / smallest) is 0 * inf there). Found by the
    // whole-body chain bench: a support direction with a subnormal z made GJK assert.
    let mut uniform = uniform_numbers(0x2545_f491_4f6c_dd1d_u64);
    let mut worst: Real = 0.0;
    for case in 0..100_000 {
        let mut magnitude = || match (uniform() * 10.0) as u32 {
            0 => 0.0,
            1 => 5e-324 * (1.0 + 1e6 * uniform()),
            _ => (10.0 as Real).powf(620.0 * uniform() - 320.0),
        };
        let (u, v) = (magnitude(), -magnitude());
        let eps = 0.01 + 0.99 * uniform();
        let primal = 2.0 / eps;
        for p in [primal, primal / (primal - 1.0)] {
            let (norm, _, du, dv) = p_norm_from_logs(u, v, u.abs().log2(), v.abs().log2(), p);
            assert!(
                norm.is_finite() && du.is_finite() && dv.is_finite(),
                "case {case}: ({u:e}, {v:e}), p {p}: {norm:e}, {du:e}, {dv:e}"
            );
            for (derivative, x) in [(du, u), (dv, v)] {
                if x != 0.0 {
                    let expected = ((p - 1.0) * (x.abs().log2() - norm.log2())).exp2();
                    let error = (derivative.abs() - expected).abs() / expected.max(1e-300);
                    // A subnormal norm keeps too few bits to check against.
                    if expected > 1e-290 && norm >= Real::MIN_POSITIVE {
                        worst = worst.max(error);
                    }
                }
            }
        }
    }
    assert!(worst <= 1e-10, "derivative off by {worst:e} (relative)");
}

/// The direction that made GJK assert in the whole-body chain bench (a chain in the plane
/// z = 0): its support point must be finite.
#[cfg(feature = "dim3")]
#[test]
fn the_support_point_is_finite_for_a_direction_with_a_subnormal_component() {
    use crate::math::parry::shape::SupportMap;
    let obstacle = Superquadric::new(
        Isometry::translation(2.8, 1.2, 0.0),
        Vector::repeat(1.1102619999999999),
        [0.8537414051452237, 0.6345721570111791],
    )
    .unwrap();
    let direction = Vector::new(-0.2799999997143032, -0.9600000000833282, 5e-324);
    let point = obstacle.local_support_point(&direction);
    assert!(point.coords.iter().all(|x| x.is_finite()), "{point:?}");
    assert!((obstacle.gauge(&(obstacle.pose() * point)) - 1.0).abs() < 1e-12);
}

#[test]
fn gauge_matches_the_papers_inside_outside_function() {
    // F = g^(2/eps2): compare with eq. (8) written out directly in the local frame.
    for obstacle in sample_obstacles() {
        let point = obstacle.centre() + Vector::from_fn(|i, _| 0.4 - 0.25 * i as Real);
        let y = obstacle.local_point(&point);
        let a = obstacle.semi_axes();
        let e = obstacle.exponents();
        #[cfg(feature = "dim2")]
        let (paper, outer) = (
            ((y.x / a.x).powi(2)).powf(1.0 / e[0]) + ((y.y / a.y).powi(2)).powf(1.0 / e[0]),
            e[0],
        );
        #[cfg(feature = "dim3")]
        let (paper, outer) = (
            (((y.x / a.x).powi(2)).powf(1.0 / e[0]) + ((y.y / a.y).powi(2)).powf(1.0 / e[0]))
                .powf(e[0] / e[1])
                + ((y.z / a.z).powi(2)).powf(1.0 / e[1]),
            e[1],
        );
        let gauge = obstacle.gauge(&point);
        assert!((gauge.powf(2.0 / outer) - paper).abs() < 1e-12 * paper.max(1.0));
    }
}

#[test]
fn aabb_contains_surface_points() {
    for obstacle in sample_obstacles() {
        let aabb = obstacle.aabb();
        for k in 0..200 {
            let t = k as Real * 0.731;
            let direction = Vector::from_fn(|i, _| (t * (i as Real + 1.3)).cos());
            let surface =
                obstacle.centre() + direction / obstacle.gauge(&(obstacle.centre() + direction));
            assert!(
                aabb.contains_local_point(&surface),
                "{surface:?} outside {aabb:?}"
            );
        }
    }
}

#[test]
fn rejects_out_of_range_parameters() {
    let pose = Isometry::identity();
    let axes = Vector::repeat(1.0);
    let mut exponents: Exponents = [1.0; DIM - 1];
    exponents[0] = 0.0;
    let err = Superquadric::new(pose, axes, exponents).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidObstacle {
            field: "exponents",
            ..
        }
    ));
    exponents[0] = 1.0001;
    assert!(Superquadric::new(pose, axes, exponents).is_err());
    exponents[0] = Real::NAN;
    assert!(Superquadric::new(pose, axes, exponents).is_err());
    let err = Superquadric::new(pose, -axes, [1.0; DIM - 1]).unwrap_err();
    assert!(err.to_string().contains("semi_axes"), "{err}");
    let err = Superquadric::new(pose, axes * Real::INFINITY, [1.0; DIM - 1]).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidObstacle {
            field: "semi_axes",
            ..
        }
    ));
    let mut moved = Isometry::identity();
    moved.translation.vector[0] = Real::NAN;
    let err = Superquadric::new(moved, axes, [1.0; DIM - 1]).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidObstacle {
            field: "centre",
            ..
        }
    ));
}

/// The support function against brute force: the support point lies on the surface,
/// attains `h(n)`, and no point of the surface (sampled densely by scaling directions to
/// gauge 1) goes further along `n`.
#[test]
fn support_function_bounds_every_surface_point() {
    use crate::math::parry::shape::SupportMap;
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as Real / (1u64 << 53) as Real * 2.0 - 1.0
    };
    for obstacle in sample_obstacles() {
        let surface: Vec<Point> = (0..20_000)
            .map(|_| {
                let direction = Vector::from_fn(|_, _| uniform());
                let point = obstacle.centre() + direction;
                obstacle.centre() + direction / obstacle.gauge(&point)
            })
            .collect();
        for _ in 0..50 {
            let normal = Vector::from_fn(|_, _| uniform()).normalize();
            let h = obstacle.support_function(&normal);
            let local = obstacle.rotation_matrix.tr_mul(&normal);
            let support = obstacle.pose * obstacle.local_support_point(&local);
            assert!((obstacle.gauge(&support) - 1.0).abs() < 1e-9);
            assert!((normal.dot(&support.coords) - h).abs() < 1e-9);
            let furthest = surface
                .iter()
                .map(|x| normal.dot(&x.coords))
                .fold(Real::NEG_INFINITY, Real::max);
            assert!(furthest <= h + 1e-12, "{furthest} > {h}");
            assert!(
                furthest >= h - 0.05,
                "sampling too coarse: {furthest} vs {h}"
            );
        }
    }
}

/// The cheap floor of the gauge is at most the gauge and the cheap ceiling of the support
/// function at least the support function, everywhere (exponents from ellipse to nearly
/// box, points near and far, along the axes where the floor is exact), and neither is
/// slack by more than the norms' equivalence constants allow.
#[test]
fn cheap_gauge_floor_and_support_ceiling_bound_the_exact_ones() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as Real / (1u64 << 53) as Real * 2.0 - 1.0
    };
    let mut obstacles = sample_obstacles();
    #[cfg(feature = "dim2")]
    obstacles
        .push(Superquadric::superellipse(Point::new(3.0, 1.0), -0.4, [0.2, 2.5], 0.02).unwrap());
    #[cfg(feature = "dim3")]
    obstacles.push(
        Superquadric::superellipsoid(
            Point::new(3.0, 1.0, -2.0),
            crate::math::Rotation::from_euler_angles(-0.9, 0.2, 0.4),
            [0.2, 2.5, 1.0],
            [0.02, 0.7],
        )
        .unwrap(),
    );
    for obstacle in obstacles {
        for k in 0..20_000 {
            let direction = Vector::from_fn(|_, _| uniform());
            let scale = [1e-3, 0.5, 1.0, 1.5, 10.0, 1e4][k % 6];
            let point = obstacle.centre() + direction * scale;
            let (floor, gauge) = (obstacle.gauge_floor(&point), obstacle.gauge(&point));
            assert!(floor <= gauge, "floor {floor} > gauge {gauge} at {point:?}");
            // Two levels of at worst 2^(1/2) each in 3D.
            assert!(
                floor >= gauge / 2.0 - 1e-300,
                "floor {floor} slack, gauge {gauge}"
            );
            let normal = direction.normalize();
            let (ceiling, support) = (
                obstacle.support_ceiling(&normal),
                obstacle.support_function(&normal),
            );
            assert!(ceiling >= support, "ceiling {ceiling} < support {support}");
            let centre_part = normal.dot(&obstacle.centre().coords);
            assert!(ceiling - centre_part <= 2.0 * (support - centre_part) + 1e-12);
        }
        // Exact along the local axes (up to the safety factor) and, for an ellipse, everywhere.
        let axis = obstacle.rotation_matrix.column(0).into_owned() * obstacle.semi_axes[0];
        let on_axis = obstacle.centre() + axis * 2.0;
        assert!((obstacle.gauge_floor(&on_axis) - 2.0).abs() < 1e-12);
    }
    #[cfg(feature = "dim2")]
    let ellipse = Superquadric::superellipse(Point::new(1.0, 2.0), 0.3, [2.0, 0.5], 1.0).unwrap();
    #[cfg(feature = "dim3")]
    let ellipse = Superquadric::superellipsoid(
        Point::new(1.0, 2.0, 3.0),
        crate::math::Rotation::from_euler_angles(0.3, 0.2, 0.1),
        [2.0, 0.5, 1.0],
        [1.0, 1.0],
    )
    .unwrap();
    let point = ellipse.centre() + Vector::from_fn(|i, _| 1.0 + i as Real);
    let normal = Vector::from_fn(|i, _| 1.0 - i as Real).normalize();
    assert!((ellipse.gauge_floor(&point) - ellipse.gauge(&point)).abs() < 1e-12);
    assert!((ellipse.support_ceiling(&normal) - ellipse.support_function(&normal)).abs() < 1e-12);
}
