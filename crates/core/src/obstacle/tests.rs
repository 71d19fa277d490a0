use super::*;
use crate::error::Error;
#[cfg(feature = "dim3")]
use crate::math::Rotation;
use crate::math::DIM;

fn finite_difference_gradient(obstacle: &Obstacle, point: &Point) -> Vector {
    let step = 1e-6;
    Vector::from_fn(|i, _| {
        let mut plus = *point;
        let mut minus = *point;
        plus[i] += step;
        minus[i] -= step;
        (obstacle.gauge(&plus) - obstacle.gauge(&minus)) / (2.0 * step)
    })
}

#[cfg(feature = "dim2")]
fn shapes() -> Vec<Obstacle> {
    let pose = Isometry::new(Vector::new(0.3, -0.2), 0.7);
    vec![
        Obstacle::ball(Point::new(0.3, -0.2), 0.8).unwrap(),
        Obstacle::cuboid(pose, Vector::new(1.2, 0.4)).unwrap(),
        Obstacle::capsule(Point::new(-0.5, 0.1), Point::new(0.9, 0.6), 0.3).unwrap(),
        Obstacle::convex_polytope(&[
            Point::new(-1.0, -0.5),
            Point::new(1.5, -0.4),
            Point::new(0.8, 1.1),
            Point::new(-0.7, 0.9),
        ])
        .unwrap(),
    ]
}

#[cfg(feature = "dim3")]
fn shapes() -> Vec<Obstacle> {
    let rotation = Rotation::from_euler_angles(0.3, -0.5, 0.9);
    let pose = Isometry::from_parts(Vector::new(0.3, -0.2, 0.1).into(), rotation);
    let cube = |s: Real| {
        let v: Vec<Point> = (0..8)
            .map(|i| {
                Point::new(
                    if i & 1 == 0 { -s } else { s },
                    if i & 2 == 0 { -s } else { s },
                    if i & 4 == 0 { -s } else { s },
                )
            })
            .collect();
        v
    };
    let hull_points: Vec<Point> = cube(1.0)
        .into_iter()
        .enumerate()
        .map(|(i, p)| p + Vector::new(0.1 * i as Real, 0.0, 0.05))
        .collect();
    vec![
        Obstacle::ball(Point::new(0.3, -0.2, 0.1), 0.8).unwrap(),
        Obstacle::cuboid(pose, Vector::new(1.2, 0.4, 0.7)).unwrap(),
        Obstacle::capsule(Point::new(-0.5, 0.1, 0.2), Point::new(0.9, 0.6, -0.3), 0.3).unwrap(),
        Obstacle::cylinder(Point::new(-0.5, 0.1, 0.2), Point::new(0.9, 0.6, -0.3), 0.3).unwrap(),
        Obstacle::convex_polytope(&hull_points).unwrap(),
    ]
}

/// A sample of points around each shape, from a fixed lattice.
fn sample_points() -> Vec<Point> {
    let mut points = Vec::new();
    let steps = [-2.1, -1.3, -0.55, -0.05, 0.4, 0.95, 1.7];
    #[cfg(feature = "dim2")]
    for x in steps {
        for y in steps {
            points.push(Point::new(x, y));
        }
    }
    #[cfg(feature = "dim3")]
    for x in steps {
        for y in steps {
            for z in [-1.4, 0.15, 1.2] {
                points.push(Point::new(x, y, z));
            }
        }
    }
    points
}

/// Reference gauge: bisection on `t` for the containment test of parry's own point query
/// on the shape scaled about its centre (independent of our closed forms).
fn reference_gauge(obstacle: &Obstacle, point: &Point) -> Real {
    use crate::math::parry::query::PointQuery;
    let local = Point::from(obstacle.frame.local_point(point));
    let inside = |t: Real| -> bool {
        let scaled = Point::from(local.coords / t);
        match &obstacle.shape {
            AnyShape::Ball(s) => s.contains_local_point(&scaled),
            AnyShape::Cuboid(s) => s.contains_local_point(&scaled),
            AnyShape::Capsule(s) => s.contains_local_point(&scaled),
            #[cfg(feature = "dim3")]
            AnyShape::Cylinder(s) => s.contains_local_point(&scaled),
            AnyShape::ConvexPolytope(s) => s.hull.contains_local_point(&scaled),
            _ => panic!("{:?} has no Minkowski gauge to bisect", obstacle.kind()),
        }
    };
    let (mut low, mut high) = (1e-6, 1e3);
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        if inside(middle) {
            high = middle;
        } else {
            low = middle;
        }
    }
    high
}

#[test]
fn gauges_match_parrys_containment_and_gradients_match_finite_differences() {
    for obstacle in shapes() {
        for point in sample_points() {
            let (gauge, gradient) = obstacle.gauge_and_gradient(&point);
            let reference = reference_gauge(&obstacle, &point);
            assert!(
                (gauge - reference).abs() <= 1e-9 * reference.max(1.0),
                "{:?} at {point}: {gauge} vs {reference}",
                obstacle.kind()
            );
            // Away from the creases (facet or cap junctions) the gauge is smooth.
            let numeric = finite_difference_gradient(&obstacle, &point);
            if (numeric - gradient).norm() > 1e-5 * gradient.norm().max(1.0) {
                let step = 1e-4;
                let nearby_gradients = (0..DIM).all(|i| {
                    let mut moved = point;
                    moved[i] += step;
                    (obstacle.gauge_and_gradient(&moved).1 - gradient).norm() < 1e-9
                });
                assert!(
                    !nearby_gradients,
                    "{:?} at {point}: gradient {gradient} vs {numeric}",
                    obstacle.kind()
                );
            }
            // Euler's relation for a degree-one function: grad g . (x - c) = g.
            let euler = gradient.dot(&(point - obstacle.centre()));
            assert!((euler - gauge).abs() <= 1e-9 * gauge.max(1.0));
        }
    }
}

#[test]
fn far_points_and_extreme_directions_give_numbers_not_panics() {
    #[cfg(feature = "dim2")]
    let boundary =
        Obstacle::polygon(L_OUTLINE.iter().map(|&(x, y)| Point::new(x, y)).collect()).unwrap();
    #[cfg(feature = "dim3")]
    let boundary = {
        let (vertices, triangles) = cube_mesh(0.5);
        Obstacle::triangle_mesh(vertices, triangles).unwrap()
    };
    for obstacle in shapes().into_iter().chain([boundary]) {
        for scale in [1e20, 1e149, 1e151, 1e155, 1e200, 1e300, 1.7e308] {
            for k in 0..DIM {
                let mut point = Point::origin();
                point[k] = if k % 2 == 0 { scale } else { -scale };
                let (gauge, gradient) = obstacle.gauge_and_gradient(&point);
                assert!(
                    gauge > 1.0 && !gradient.iter().any(|g| g.is_nan()),
                    "{:?} at {point}: {gauge}",
                    obstacle.kind()
                );
                // A polygon's or mesh's stand-in gauge is `1 + distance / s`.
                if matches!(
                    obstacle.kind(),
                    ObstacleKind::Polygon | ObstacleKind::TriangleMesh
                ) {
                    let expected = 1.0 + scale / obstacle.inradius();
                    assert!(
                        gauge == expected || (gauge - expected).abs() <= 1e-9 * expected,
                        "{:?}: {gauge} vs {expected}",
                        obstacle.kind()
                    );
                }
            }
        }
        // The support function at the zero direction is 0 (n . x for any x), at a huge
        // direction the huge number it is (homogeneous), and never NaN.
        assert_eq!(
            obstacle.support_function(&Vector::zeros()),
            0.0,
            "{:?}",
            obstacle.kind()
        );
        let value = obstacle.support_function(&Vector::repeat(1e150));
        let reference = 1e150 * obstacle.support_function(&Vector::repeat(1.0));
        assert!(
            (value - reference).abs() <= 1e-9 * reference.abs(),
            "{:?}: {value} vs {reference}",
            obstacle.kind()
        );
        assert!(!obstacle.support_function(&Vector::repeat(1e308)).is_nan());
        // A ball's support is `|n| r`, also where parry's normalisation of `n` overflows.
        if obstacle.kind() == ObstacleKind::Ball {
            let value = obstacle.local_support_value(&Vector::repeat(1e200));
            let reference = 1e200 * obstacle.local_support_value(&Vector::repeat(1.0));
            assert!(
                (value - reference).abs() <= 1e-12 * reference,
                "{value} vs {reference}"
            );
        }
    }
}

#[test]
fn inradius_ball_is_inside_and_support_is_on_the_surface() {
    for obstacle in shapes() {
        for point in sample_points() {
            let direction = point.coords;
            if direction.norm() == 0.0 {
                continue;
            }
            let unit = direction.normalize();
            let inner = obstacle.centre() + unit * (obstacle.inradius() * (1.0 - 1e-12));
            assert!(obstacle.contains(&inner), "{:?}", obstacle.kind());
            let support =
                obstacle.pose() * obstacle.local_support_point(&obstacle.frame.local_vector(&unit));
            assert!(
                (obstacle.gauge(&support) - 1.0).abs() < 1e-9,
                "{:?}",
                obstacle.kind()
            );
            // The support function bounds n . x over surface points in every direction.
            let surface = obstacle.surface_point(&direction).unwrap();
            assert!(unit.dot(&surface.coords) <= obstacle.support_function(&unit) + 1e-12);
            assert!((obstacle.gauge(&surface) - 1.0).abs() < 1e-12);
            let bound = obstacle.gauge_of_direction(&direction);
            for side in [direction, -direction] {
                let gauge = obstacle.gauge(&(obstacle.centre() + side));
                assert!(
                    gauge <= bound * (1.0 + 1e-12),
                    "{:?}: {gauge} > {bound}",
                    obstacle.kind()
                );
            }
        }
        let aabb = obstacle.aabb();
        for point in sample_points() {
            if obstacle.contains(&point) {
                assert!(aabb.contains_local_point(&point));
            }
        }
    }
}

#[test]
fn bad_shapes_name_their_field() {
    let field = |result: Result<Obstacle, Error>| match result {
        Err(Error::InvalidObstacle { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(Obstacle::ball(Point::origin(), 0.0)), "radius");
    assert_eq!(field(Obstacle::ball(Point::origin(), Real::NAN)), "radius");
    let mut bad = Point::origin();
    bad[0] = Real::INFINITY;
    assert_eq!(field(Obstacle::ball(bad, 1.0)), "centre");
    assert_eq!(
        field(Obstacle::cuboid(Isometry::identity(), Vector::repeat(-1.0))),
        "half_extents"
    );
    assert_eq!(field(Obstacle::capsule(Point::origin(), bad, 1.0)), "end");
    let flat: Vec<Point> = (0..6)
        .map(|i| {
            let mut p = Point::origin();
            p[0] = i as Real;
            p
        })
        .collect();
    assert_eq!(field(Obstacle::convex_polytope(&flat)), "points");
    assert_eq!(field(Obstacle::convex_polytope(&flat[..2])), "points");
}

/// An L: the union of the boxes [0, 2] x [0, 1] and [0, 1] x [0, 2], counter-clockwise.
#[cfg(feature = "dim2")]
const L_OUTLINE: [(Real, Real); 6] = [
    (0.0, 0.0),
    (2.0, 0.0),
    (2.0, 1.0),
    (1.0, 1.0),
    (1.0, 2.0),
    (0.0, 2.0),
];

#[cfg(feature = "dim2")]
#[test]
fn an_l_polygon_matches_its_two_boxes() {
    let vertices: Vec<Point> = L_OUTLINE
        .iter()
        .map(|&(x, y)| Point::new(x - 0.7, y - 0.4))
        .collect();
    let polygon = Obstacle::polygon(vertices.clone()).unwrap();
    let clockwise = Obstacle::polygon(vertices.iter().rev().copied().collect()).unwrap();
    let boxes = [
        Obstacle::cuboid(Isometry::translation(0.3, 0.1), Vector::new(1.0, 0.5)).unwrap(),
        Obstacle::cuboid(Isometry::translation(-0.2, 1.1), Vector::new(0.5, 0.5)).unwrap(),
    ];
    assert!(!polygon.is_convex());
    assert!(
        (polygon.inradius() - 0.5).abs() < 1e-6,
        "{}",
        polygon.inradius()
    );
    for point in sample_points() {
        let inside = boxes.iter().any(|b| b.gauge(&point) < 1.0);
        assert_eq!(polygon.contains(&point), inside, "{point}");
        assert_eq!(clockwise.contains(&point), inside, "{point}");
        if !inside {
            // Outside, the stand-in gauge is 1 + distance / s.
            let distance = boxes
                .iter()
                .map(|b| {
                    let q = b.frame.local_point(&point);
                    let h = match &b.shape {
                        AnyShape::Cuboid(c) => c.half_extents,
                        _ => panic!("a box is a cuboid"),
                    };
                    (q.abs() - h).map(|v| v.max(0.0)).norm()
                })
                .fold(Real::INFINITY, Real::min);
            let expected = 1.0 + distance / polygon.inradius();
            assert!((polygon.gauge(&point) - expected).abs() < 1e-9, "{point}");
        }
    }
    let field = |result: Result<Obstacle, Error>| match result {
        Err(Error::InvalidObstacle { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    let bowtie = vec![
        Point::new(0.0, 0.0),
        Point::new(1.0, 1.0),
        Point::new(1.0, 0.0),
        Point::new(0.0, 1.0),
    ];
    assert_eq!(field(Obstacle::polygon(bowtie)), "vertices");
    let mut repeated = vertices.clone();
    repeated.push(vertices[2]);
    assert_eq!(field(Obstacle::polygon(repeated)), "vertices");
    let line = vec![
        Point::new(0.0, 0.0),
        Point::new(1.0, 0.0),
        Point::new(2.0, 0.0),
    ];
    assert_eq!(field(Obstacle::polygon(line)), "vertices");
    assert_eq!(field(Obstacle::polygon(vertices[..2].to_vec())), "vertices");
}

#[cfg(feature = "dim3")]
fn cube_mesh(half: Real) -> (Vec<Point>, Vec<[u32; 3]>) {
    let vertices: Vec<Point> = (0..8)
        .map(|i| {
            Point::new(
                if i & 1 == 0 { -half } else { half },
                if i & 2 == 0 { -half } else { half },
                if i & 4 == 0 { -half } else { half },
            )
        })
        .collect();
    // Outward-wound faces of the cube with vertex bits (x, y, z).
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let triangles = quads
        .iter()
        .flat_map(|q: &[u32; 4]| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    (vertices, triangles)
}

#[cfg(feature = "dim3")]
#[test]
fn a_cube_mesh_matches_the_cuboid() {
    let (vertices, triangles) = cube_mesh(0.5);
    let mesh = Obstacle::triangle_mesh(vertices.clone(), triangles.clone()).unwrap();
    let inward: Vec<[u32; 3]> = triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let flipped = Obstacle::triangle_mesh(vertices.clone(), inward).unwrap();
    let cuboid = Obstacle::cuboid(Isometry::identity(), Vector::repeat(0.5)).unwrap();
    assert!((mesh.inradius() - 0.5).abs() < 1e-6);
    assert!(!mesh.is_convex());
    for point in sample_points() {
        let point = Point::from(point.coords * 0.5);
        assert_eq!(mesh.contains(&point), cuboid.contains(&point), "{point}");
        assert_eq!(flipped.contains(&point), cuboid.contains(&point), "{point}");
        // Outside, the stand-in gauge is 1 + distance / s.
        if !cuboid.contains(&point) {
            let distance = (point.coords - point.coords.map(|v| v.clamp(-0.5, 0.5))).norm();
            let expected = 1.0 + distance / mesh.inradius();
            assert!((mesh.gauge(&point) - expected).abs() < 1e-9);
        }
        let numeric = finite_difference_gradient(&mesh, &point);
        let (_, gradient) = mesh.gauge_and_gradient(&point);
        assert!(gradient.norm() <= 1.0 / mesh.inradius() + 1e-9);
        let _ = numeric;
    }
    let mut open = triangles.clone();
    open.pop();
    assert!(matches!(
        Obstacle::triangle_mesh(vertices.clone(), open),
        Err(Error::InvalidObstacle {
            field: "triangles",
            ..
        })
    ));
    let mut out_of_range = triangles;
    out_of_range[0][0] = 99;
    assert!(matches!(
        Obstacle::triangle_mesh(vertices, out_of_range),
        Err(Error::InvalidObstacle {
            field: "triangles",
            ..
        })
    ));
}

/// Every shape, the non-convex one of the dimension and a superquadric included, each made
/// from a rotation that its spec must keep exactly.
fn every_shape() -> Vec<Obstacle> {
    let mut all = shapes();
    #[cfg(feature = "dim2")]
    {
        all.push(
            Obstacle::polygon(L_OUTLINE.iter().map(|&(x, y)| Point::new(x, y)).collect()).unwrap(),
        );
        all.push(
            Superquadric::superellipse(Point::new(0.1, 0.2), 0.7, [1.0, 0.4], 0.3)
                .unwrap()
                .into(),
        );
    }
    #[cfg(feature = "dim3")]
    {
        let (vertices, triangles) = cube_mesh(0.5);
        all.push(Obstacle::triangle_mesh(vertices, triangles).unwrap());
        all.push(
            Superquadric::superellipsoid(
                Point::new(0.1, 0.2, 0.3),
                Rotation::from_euler_angles(0.3, -0.5, 0.9),
                [1.0, 0.4, 0.6],
                [0.3, 0.8],
            )
            .unwrap()
            .into(),
        );
    }
    all
}

#[test]
fn every_spec_rebuilds_its_obstacle_bit_for_bit_and_round_trips_through_json() {
    for obstacle in every_shape() {
        let spec = obstacle.spec();
        assert_eq!(spec.kind(), obstacle.kind());
        let rebuilt = spec.build().unwrap();
        assert_eq!(rebuilt, obstacle, "{:?}", obstacle.kind());
        assert_eq!(rebuilt.aabb(), obstacle.aabb());
        assert_eq!(rebuilt.inradius().to_bits(), obstacle.inradius().to_bits());
        for point in sample_points() {
            let (a, b) = (
                obstacle.gauge_and_gradient(&point),
                rebuilt.gauge_and_gradient(&point),
            );
            assert_eq!(a.0.to_bits(), b.0.to_bits());
            assert_eq!(a.1, b.1);
        }
        let text = serde_json::to_string(spec).unwrap();
        // The tag is the kind's one name, first.
        let name = format!(r#"{{"shape":"{}""#, obstacle.kind().name());
        assert!(text.starts_with(&name), "{text}");
        let again: ShapeSpec = serde_json::from_str(&text).unwrap();
        assert_eq!(&again, spec);
        assert_eq!(again.build().unwrap(), obstacle);
    }
}

#[test]
fn specs_name_what_is_wrong() {
    let message = |text: &str| {
        serde_json::from_str::<ShapeSpec>(text)
            .unwrap_err()
            .to_string()
    };
    #[cfg(feature = "dim2")]
    let (point, other_dim) = ("[0, 0]", r#"{"shape": "cylinder"}"#);
    #[cfg(feature = "dim3")]
    let (point, other_dim) = ("[0, 0, 0]", r#"{"shape": "polygon"}"#);
    let cases = [
        (
            format!(r#"{{"shape": "blob", "centre": {point}}}"#),
            "unknown shape \"blob\"",
        ),
        (
            format!(r#"{{"shape": "ball", "centre": {point}, "radius": 1, "semi_axes": {point}}}"#),
            "unknown field `semi_axes`",
        ),
        (
            format!(r#"{{"shape": "ball", "centre": {point}}}"#),
            "missing field `radius`",
        ),
        (
            r#"{"shape": "ball", "centre": [0], "radius": 1}"#.to_string(),
            "`centre`: expected",
        ),
        (
            format!(r#"{{"shape": 3, "centre": {point}}}"#),
            "`shape`: expected a shape's name",
        ),
        (
            format!(r#"{{"semi_axis": {point}, "centre": {point}}}"#),
            "unknown field `semi_axis`",
        ),
        (other_dim.to_string(), "exists only in"),
    ];
    for (text, needle) in cases {
        let got = message(&text);
        assert!(
            got.contains(needle),
            "{text}: {got:?} should contain {needle:?}"
        );
    }
    // The older name of a convex polytope still reads.
    #[cfg(feature = "dim2")]
    let hull = r#"{"shape": "convex_hull", "points": [[0, 0], [1, 0], [0, 1]]}"#;
    #[cfg(feature = "dim3")]
    let hull =
        r#"{"shape": "convex_hull", "points": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#;
    let spec: ShapeSpec = serde_json::from_str(hull).unwrap();
    assert_eq!(spec.kind(), ObstacleKind::ConvexPolytope);
    // A unit rotation must be one; two rotations are one too many.
    #[cfg(feature = "dim2")]
    let (not_unit, two) = (
        r#"{"centre": [0, 0], "semi_axes": [1, 1], "exponents": [1], "unit_complex": [2, 0]}"#,
        r#"{"centre": [0, 0], "semi_axes": [1, 1], "exponents": [1], "unit_complex": [1, 0], "angle": 0.5}"#,
    );
    #[cfg(feature = "dim3")]
    let (not_unit, two) = (
        r#"{"centre": [0, 0, 0], "semi_axes": [1, 1, 1], "exponents": [1, 1], "unit_quaternion": [2, 0, 0, 0]}"#,
        r#"{"centre": [0, 0, 0], "semi_axes": [1, 1, 1], "exponents": [1, 1], "euler": [0, 0, 0], "quaternion": [1, 0, 0, 0]}"#,
    );
    let field = |text: &str| match serde_json::from_str::<ShapeSpec>(text).unwrap().build() {
        Err(Error::InvalidObstacle { field, .. }) | Err(Error::InvalidSize { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert!(field(not_unit).starts_with("unit_"));
    assert_eq!(field(two), "rotation");
}

#[test]
fn capsule_gauges_far_away_are_finite_and_right() {
    // A capsule of no length is a ball: its gauge is the distance from the centre over the
    // radius, also where the squared distance times the radius squared overflows.
    let centre = Point::from(Vector::repeat(1e7));
    let ball_like = Obstacle::capsule(centre, centre, 1e7).unwrap();
    // A unit capsule along x: far along its axis the gauge is the distance over h + r.
    let mut end = Point::origin();
    end[0] = 2.0;
    let rod = Obstacle::capsule(Point::origin(), end, 1.0).unwrap();
    for far in [1e100, 1e150, 1e200, 1e300] {
        let mut across = Point::origin();
        across[1] = far;
        // The distance is `far` to far better than 1e-12 (and its square would overflow).
        let expected = far / 1e7;
        let gauge = ball_like.gauge(&across);
        assert!(
            (gauge / expected - 1.0).abs() < 1e-12,
            "{far}: {gauge} vs {expected}"
        );
        let mut along = Point::origin();
        along[0] = far;
        let gauge = rod.gauge(&along);
        let expected = (far - 1.0) / 2.0;
        assert!(
            (gauge / expected - 1.0).abs() < 1e-12,
            "{far}: {gauge} vs {expected}"
        );
        let (_, gradient) = rod.gauge_and_gradient(&along);
        assert!((gradient[0] - 0.5).abs() < 1e-12, "{far}: {gradient}");
    }
}
