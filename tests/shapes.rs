//! Obstacles beside superquadrics (ball, cuboid, capsule, cylinder, convex hull, closed
//! triangle mesh) against references that share no code with the crate: closed-form
//! point-to-shape distances written here (a box, a segment, a cylinder, the edges of a
//! polygon; the non-convex mesh is an L-shaped prism whose reference is the union of its two
//! boxes), with the segment distance minimised over the segment by golden section (the
//! distance to a convex set is convex along a segment).
//!
//! Checked: single link steps in both clearance rules against a brute-force scan of
//! directions (2D: every angle, bisected; 3D: sampled directions), and whole simulations
//! through fields of every shape, every joint and (whole body) every link kept clear.

use hypersnake_tests::rng;
use hypersnake_tests::scan::first_clear_angle;
use rand::Rng;

/// Golden-section minimum of a unimodal function on [0, 1].
fn golden(f: impl Fn(f64) -> f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut low, mut high) = (0.0, 1.0);
    let mut a = high - ratio * (high - low);
    let mut b = low + ratio * (high - low);
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..90 {
        if fa < fb {
            high = b;
            (b, fb) = (a, fa);
            a = high - ratio * (high - low);
            fa = f(a);
        } else {
            low = a;
            (a, fa) = (b, fb);
            b = low + ratio * (high - low);
            fb = f(b);
        }
    }
    fa.min(fb).min(f(0.0)).min(f(1.0))
}

macro_rules! references {
    ($hs:ident) => {
        use $hs::{Isometry, Obstacle, Point, Real, Vector};

        /// One reference shape: the same parameters as an obstacle, and its own distance.
        #[derive(Clone, Debug)]
        pub enum Reference {
            Ball {
                centre: Point,
                radius: Real,
            },
            Cuboid {
                pose: Isometry,
                half: Vector,
            },
            Capsule {
                start: Point,
                end: Point,
                radius: Real,
            },
            #[allow(dead_code)]
            Cylinder {
                start: Point,
                end: Point,
                radius: Real,
            },
            /// Convex polygon as half-planes (2D) or an intersection of boxes (3D: hull of a box).
            Polygon {
                corners: Vec<Point>,
            },
            /// A union of boxes (the non-convex mesh).
            #[allow(dead_code)]
            Union {
                boxes: Vec<(Isometry, Vector)>,
            },
        }

        fn box_distance(pose: &Isometry, half: &Vector, p: &Point) -> Real {
            let q = pose.inverse_transform_point(p).coords;
            let outside = q.abs() - half;
            let beyond = outside.map(|v| v.max(0.0)).norm();
            if beyond > 0.0 {
                beyond
            } else {
                outside.max() // <= 0 inside
            }
        }

        pub fn point_segment(p: &Point, a: &Point, b: &Point) -> Real {
            let span = b - a;
            let t = if span.norm_squared() > 0.0 {
                ((p - a).dot(&span) / span.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p - (a + span * t)).norm()
        }

        impl Reference {
            /// Signed distance: negative inside (its value inside matters only by sign).
            pub fn distance(&self, p: &Point) -> Real {
                match self {
                    Reference::Ball { centre, radius } => (p - centre).norm() - radius,
                    Reference::Cuboid { pose, half } => box_distance(pose, half, p),
                    Reference::Capsule { start, end, radius } => {
                        point_segment(p, start, end) - radius
                    }
                    Reference::Cylinder { start, end, radius } => {
                        let axis = end - start;
                        let length = axis.norm();
                        let unit = axis / length;
                        let t = (p - start).dot(&unit);
                        let rho = (p - start - unit * t).norm();
                        let dx = (rho - radius).max(0.0);
                        let dy = (-t).max(t - length).max(0.0);
                        if dx > 0.0 || dy > 0.0 {
                            dx.hypot(dy)
                        } else {
                            (rho - radius).max(-t).max(t - length)
                        }
                    }
                    Reference::Polygon { corners } => polygon_distance(corners, p),
                    Reference::Union { boxes } => boxes
                        .iter()
                        .map(|(pose, half)| box_distance(pose, half, p))
                        .fold(Real::INFINITY, Real::min),
                }
            }

            /// Distance from the segment (0 when it meets the shape).
            pub fn segment_distance(&self, a: &Point, b: &Point) -> Real {
                let along = |f: &dyn Fn(&Point) -> Real| golden(|t| f(&(a + (b - a) * t)).max(0.0));
                match self {
                    Reference::Union { boxes } => boxes
                        .iter()
                        .map(|(pose, half)| along(&|p| box_distance(pose, half, p)))
                        .fold(Real::INFINITY, Real::min),
                    _ => along(&|p| self.distance(p)),
                }
            }
        }

        /// Reference clear test of a link from `a` to `x`: joints rule (`None`) or whole body
        /// of radius `r`.
        pub fn clear(shapes: &[Reference], a: &Point, x: &Point, body: Option<Real>) -> bool {
            match body {
                None => shapes.iter().all(|s| s.distance(x) >= 0.0),
                Some(r) => shapes.iter().all(|s| s.segment_distance(a, x) >= r),
            }
        }

        /// The smallest clearance of a link: the point's distance (joints) or the segment's
        /// distance minus `r` (whole body).
        pub fn gap(shapes: &[Reference], a: &Point, x: &Point, body: Option<Real>) -> Real {
            shapes
                .iter()
                .map(|s| match body {
                    None => s.distance(x),
                    Some(r) => s.segment_distance(a, x) - r,
                })
                .fold(Real::INFINITY, Real::min)
        }

        /// Simulates a body of `links` links, 2 long, from the origin along -x over `path`
        /// under both rules (whole body with r = 0.03): every link at every step keeps clear
        /// of `shapes` by the reference, and some link touches one.
        pub fn check_field(
            label: &str,
            shapes: &[Reference],
            obstacles: &[Obstacle],
            path: &[Point],
            links: usize,
        ) {
            use $hs::{Chain, Clearance, LinkStepSettings, Scene};
            for (rule, body) in [(Clearance::Joints, None), (Clearance::Body, Some(0.03))] {
                let settings = LinkStepSettings {
                    clearance: rule,
                    body_radius: body.unwrap_or(0.0),
                    ..LinkStepSettings::default()
                };
                let mut chain = Chain::straight(Point::origin(), -Vector::x(), 2.0, links)
                    .unwrap()
                    .with_settings(settings)
                    .unwrap();
                let scene = Scene::new(obstacles.to_vec());
                let trajectory = chain
                    .step_along(&scene, path)
                    .unwrap_or_else(|e| panic!("{label} {rule:?}: {e}"));
                assert_eq!(trajectory.steps(), path.len());
                let mut worst = Real::INFINITY;
                for step in 0..trajectory.steps() {
                    for joint in 1..=trajectory.links() {
                        let (a, x) = (
                            trajectory.joint(step, joint - 1),
                            trajectory.joint(step, joint),
                        );
                        worst = worst.min(gap(shapes, &a, &x, body));
                    }
                }
                println!(
                    "{label} field, {rule:?}: {} steps, smallest clearance {worst:e}",
                    trajectory.steps()
                );
                assert!(worst >= -1e-9, "{label} {rule:?}: clearance {worst:e}");
                assert!(
                    worst < 1e-6,
                    "{label} {rule:?}: the body never touched an obstacle ({worst:e})"
                );
            }
        }

        #[allow(dead_code)]
        pub fn obstacles(shapes: &[Reference]) -> Vec<Obstacle> {
            shapes.iter().map(to_obstacle).collect()
        }
    };
}

mod dim2 {
    use super::golden;
    references!(hypersnake2d);

    /// Signed distance to a convex polygon given counter-clockwise.
    pub fn polygon_distance(corners: &[Point], p: &Point) -> Real {
        let n = corners.len();
        let mut inside = true;
        let mut nearest = Real::INFINITY;
        for i in 0..n {
            let (a, b) = (corners[i], corners[(i + 1) % n]);
            let edge = b - a;
            if edge.x * (p.y - a.y) - edge.y * (p.x - a.x) < 0.0 {
                inside = false;
            }
            nearest = nearest.min(point_segment(p, &a, &b));
        }
        if inside {
            -nearest
        } else {
            nearest
        }
    }

    pub fn to_obstacle(shape: &Reference) -> Obstacle {
        match shape {
            Reference::Ball { centre, radius } => Obstacle::ball(*centre, *radius),
            Reference::Cuboid { pose, half } => Obstacle::cuboid(*pose, *half),
            Reference::Capsule { start, end, radius } => Obstacle::capsule(*start, *end, *radius),
            Reference::Polygon { corners } => {
                // Interior points too: the hull must drop them.
                let mut points = corners.clone();
                points.push(Point::from((corners[0].coords + corners[2].coords) * 0.5));
                Obstacle::convex_polytope(&points)
            }
            other => panic!("no 2D obstacle for {other:?} (polygons are built by l_polygon)"),
        }
        .unwrap()
    }

    /// An L-shaped polygon: the union of two boxes.
    pub fn l_polygon(origin: Point, size: Real) -> (Reference, Obstacle) {
        let outline = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        let vertices = outline
            .iter()
            .map(|&(x, y)| origin + Vector::new(x, y) * size)
            .collect();
        let boxes = vec![
            (
                Isometry::translation(origin.x + size, origin.y + 0.5 * size),
                Vector::new(size, 0.5 * size),
            ),
            (
                Isometry::translation(origin.x + 0.5 * size, origin.y + 1.5 * size),
                Vector::new(0.5 * size, 0.5 * size),
            ),
        ];
        (
            Reference::Union { boxes },
            Obstacle::polygon(vertices).unwrap(),
        )
    }

    pub fn random_shape(g: &mut impl rand::Rng, centre: Point) -> Reference {
        let size = g.random_range(0.3..1.0);
        match g.random_range(0..4) {
            0 => Reference::Ball {
                centre,
                radius: size,
            },
            1 => Reference::Cuboid {
                pose: Isometry::new(centre.coords, g.random_range(0.0..3.0)),
                half: Vector::new(size, size * g.random_range(0.1..1.0)),
            },
            2 => {
                let angle: Real = g.random_range(0.0..6.3);
                let half = Vector::new(angle.cos(), angle.sin()) * size;
                Reference::Capsule {
                    start: centre - half,
                    end: centre + half,
                    radius: size * g.random_range(0.1..0.6),
                }
            }
            _ => {
                let turn: Real = g.random_range(0.0..6.3);
                let corners = (0..5)
                    .map(|k| {
                        let angle = turn + k as Real * 1.2566 + g.random_range(-0.3..0.3);
                        centre + Vector::new(angle.cos(), angle.sin()) * size
                    })
                    .collect();
                Reference::Polygon { corners }
            }
        }
    }
}

mod dim3 {
    use super::golden;
    references!(hypersnake3d);
    use hypersnake3d::Rotation;

    /// 3D "polygons" are hulls of boxes: the reference distance is the box's.
    pub fn polygon_distance(corners: &[Point], p: &Point) -> Real {
        let (pose, half) = corner_box(corners);
        box_distance(&pose, &half, p)
    }

    /// The box whose 8 corners (bit order x, y, z) these are.
    fn corner_box(corners: &[Point]) -> (Isometry, Vector) {
        let centre = Point::from((corners[0].coords + corners[7].coords) * 0.5);
        let axes = [
            corners[1] - corners[0],
            corners[2] - corners[0],
            corners[4] - corners[0],
        ];
        let rotation = Rotation::from_basis_unchecked(&[
            axes[0].normalize(),
            axes[1].normalize(),
            axes[2].normalize(),
        ]);
        let half = Vector::new(axes[0].norm(), axes[1].norm(), axes[2].norm()) * 0.5;
        (Isometry::from_parts(centre.coords.into(), rotation), half)
    }

    pub fn box_corners(pose: &Isometry, half: &Vector) -> Vec<Point> {
        (0..8)
            .map(|i| {
                let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                pose * Point::new(sign(1) * half.x, sign(2) * half.y, sign(4) * half.z)
            })
            .collect()
    }

    /// An L-shaped prism: the union of two boxes, meshed as one closed surface.
    pub fn l_prism(origin: Point, size: Real, depth: Real) -> (Reference, Obstacle) {
        // The L in the xy plane: [0, 2s] x [0, s] plus [0, s] x [s, 2s], extruded along z.
        let outline = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        let mut vertices = Vec::new();
        for z in [0.0, depth] {
            for (x, y) in outline {
                vertices.push(origin + Vector::new(x * size, y * size, z));
            }
        }
        let n = outline.len() as u32;
        let mut triangles = Vec::new();
        // Bottom (z = 0, facing -z) and top as fans over a convex split of the L.
        for (a, b, c) in [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5)] {
            triangles.push([a, c, b]);
            triangles.push([a + n, b + n, c + n]);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            triangles.push([i, j, j + n]);
            triangles.push([i, j + n, i + n]);
        }
        let boxes = vec![
            (
                Isometry::translation(
                    origin.x + size,
                    origin.y + 0.5 * size,
                    origin.z + 0.5 * depth,
                ),
                Vector::new(size, 0.5 * size, 0.5 * depth),
            ),
            (
                Isometry::translation(
                    origin.x + 0.5 * size,
                    origin.y + 1.5 * size,
                    origin.z + 0.5 * depth,
                ),
                Vector::new(0.5 * size, 0.5 * size, 0.5 * depth),
            ),
        ];
        let mesh = Obstacle::triangle_mesh(vertices, triangles).unwrap();
        (Reference::Union { boxes }, mesh)
    }

    pub fn to_obstacle(shape: &Reference) -> Obstacle {
        match shape {
            Reference::Ball { centre, radius } => Obstacle::ball(*centre, *radius),
            Reference::Cuboid { pose, half } => Obstacle::cuboid(*pose, *half),
            Reference::Capsule { start, end, radius } => Obstacle::capsule(*start, *end, *radius),
            Reference::Cylinder { start, end, radius } => Obstacle::cylinder(*start, *end, *radius),
            Reference::Polygon { corners } => {
                let mut points = corners.clone();
                points.push(Point::from((corners[0].coords + corners[7].coords) * 0.5));
                Obstacle::convex_polytope(&points)
            }
            Reference::Union { .. } => panic!("meshes are built with l_prism"),
        }
        .unwrap()
    }

    pub fn random_shape(g: &mut impl rand::Rng, centre: Point) -> Reference {
        let size = g.random_range(0.3..1.0);
        let rotation = Rotation::from_euler_angles(
            g.random_range(0.0..6.3),
            g.random_range(0.0..6.3),
            g.random_range(0.0..6.3),
        );
        let pose = Isometry::from_parts(centre.coords.into(), rotation);
        let half = Vector::new(
            size,
            size * g.random_range(0.2..1.0),
            size * g.random_range(0.2..1.0),
        );
        let axis = rotation * Vector::x() * size;
        match g.random_range(0..5) {
            0 => Reference::Ball {
                centre,
                radius: size,
            },
            1 => Reference::Cuboid { pose, half },
            2 => Reference::Capsule {
                start: centre - axis,
                end: centre + axis,
                radius: size * g.random_range(0.1..0.6),
            },
            3 => Reference::Cylinder {
                start: centre - axis,
                end: centre + axis,
                radius: size * g.random_range(0.2..0.8),
            },
            _ => Reference::Polygon {
                corners: box_corners(&pose, &half),
            },
        }
    }
}

/// 2D link steps around one or two random shapes, both rules, against the scan of every angle.
#[test]
fn two_dimensional_link_steps_around_every_shape_match_the_scan() {
    use dim2::*;
    use hypersnake2d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        Clearance, LinkStepSettings, Point, Scene, Vector,
    };
    use std::f64::consts::PI;
    let mut g = rng(71);
    let (mut solved, mut worst_excess, mut worst_gap) = (0, 0.0f64, f64::INFINITY);
    let (mut polygon_body, mut polygon_misses) = (0, 0);
    for case in 0..240 {
        let anchor = Point::origin();
        let length = g.random_range(0.5..1.5);
        let angle: f64 = g.random_range(0.0..2.0 * PI);
        let old =
            anchor + Vector::new(angle.cos(), angle.sin()) * length * g.random_range(0.8..1.3);
        let count = 1 + case % 2;
        let polygon_case = case % 4 == 3;
        let (shapes, obstacles): (Vec<Reference>, Vec<_>) = if polygon_case {
            let size = length * g.random_range(0.3..0.7);
            let shift = Vector::new(g.random_range(0.2..1.8), g.random_range(0.2..1.8));
            let (reference, polygon) = l_polygon(old - shift * size, size);
            (vec![reference], vec![polygon])
        } else {
            let shapes: Vec<Reference> = (0..count)
                .map(|_| {
                    let offset = Vector::new(g.random_range(-0.6..0.6), g.random_range(-0.6..0.6));
                    random_shape(&mut g, old + offset * length)
                })
                .collect();
            let obstacles = obstacles(&shapes);
            (shapes, obstacles)
        };
        let body = if case % 3 == 0 {
            None
        } else {
            Some(length * g.random_range(0.0..0.15))
        };
        // The anchor must itself be clear (the previous link's end).
        if shapes
            .iter()
            .any(|s| s.distance(&anchor) <= body.unwrap_or(0.0) + 1e-6)
        {
            continue;
        }
        let settings = match body {
            None => LinkStepSettings {
                clearance: Clearance::Joints,
                ..LinkStepSettings::default()
            },
            Some(r) => LinkStepSettings {
                body_radius: r,
                ..LinkStepSettings::default()
            },
        };
        let scene = Scene::new(obstacles);
        let mut solver = LinkStepSolver::new(settings).unwrap();
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        // Reference: scan both ways from the free direction, bisect the first clear angle.
        let phi = (old - anchor).y.atan2((old - anchor).x);
        let at = |theta: f64| anchor + Vector::new(theta.cos(), theta.sin()) * length;
        let reference = first_clear_angle(PI / 20_000.0, |t, side| {
            clear(&shapes, &anchor, &at(phi + side * t), body)
        })
        .map(|angle| (at(phi + angle) - old).norm());
        let Some(reference) = reference else {
            assert_eq!(outcome.status, LinkStepStatus::Infeasible, "case {case}");
            continue;
        };
        assert!(
            matches!(
                outcome.status,
                LinkStepStatus::Free | LinkStepStatus::Contact
            ),
            "case {case}: {:?}",
            outcome.status
        );
        let x = outcome.position;
        let gap = gap(&shapes, &anchor, &x, body);
        assert!(
            gap >= -1e-9 * length,
            "case {case}: answer {gap:e} inside ({shapes:?}, {body:?})"
        );
        let excess = ((x - old).norm() - reference) / length;
        if polygon_case && body.is_some() {
            // Not convex: whole-body answers are clear, but need not be the nearest.
            polygon_body += 1;
            if excess > 1e-6 {
                polygon_misses += 1;
            }
        } else {
            assert!(
                excess <= 1e-6,
                "case {case}: {excess:e} l worse than the scan ({shapes:?}, {body:?})"
            );
            worst_excess = worst_excess.max(excess);
        }
        worst_gap = worst_gap.min(gap / length);
        solved += 1;
    }
    println!("2D shapes: {solved} link steps, worst excess over the scan {worst_excess:e} l (all but the L polygon in whole-body mode), smallest gap {worst_gap:e} l; L polygon, whole body: {polygon_misses} of {polygon_body} not the nearest");
    assert!(solved > 120, "only {solved} cases solved");
}

/// 3D link steps around random convex shapes and the L-shaped mesh, both rules: the answer is
/// clear by the reference, and (convex shapes) no sampled direction nearer to the free one is
/// clear, up to a small miss rate (the 3D search samples directions).
#[test]
fn three_dimensional_link_steps_around_every_shape_are_clear_and_nearest() {
    use dim3::*;
    use hypersnake3d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        Clearance, LinkStepSettings, Obstacle, Point, Scene, Vector,
    };
    let mut g = rng(73);
    let directions: Vec<Vector> = (0..3000)
        .map(|k| {
            // Fibonacci sphere.
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / 3000.0;
            let angle = k as f64 * 2.399963229728653;
            let rho = (1.0 - z * z).sqrt();
            Vector::new(rho * angle.cos(), rho * angle.sin(), z)
        })
        .collect();
    let (mut solved, mut misses, mut mesh_misses, mut worst_gap) = (0, 0, 0, f64::INFINITY);
    for case in 0..90 {
        let anchor = Point::origin();
        let length = g.random_range(0.5..1.5);
        let free = Vector::new(
            g.random_range(-1.0..1.0),
            g.random_range(-1.0..1.0),
            g.random_range(-1.0..1.0),
        )
        .normalize();
        let old = anchor + free * length * g.random_range(0.8..1.3);
        let mesh_case = case % 3 == 2;
        let (shapes, obstacles): (Vec<Reference>, Vec<Obstacle>) = if mesh_case {
            let size = length * g.random_range(0.3..0.7);
            let corner =
                old - Vector::new(g.random_range(0.2..1.8), g.random_range(0.2..1.8), 0.5) * size;
            let (reference, mesh) = l_prism(corner, size, size);
            (vec![reference], vec![mesh])
        } else {
            let offset = Vector::new(
                g.random_range(-0.5..0.5),
                g.random_range(-0.5..0.5),
                g.random_range(-0.5..0.5),
            );
            let shapes = vec![random_shape(&mut g, old + offset * length)];
            let obstacles = obstacles(&shapes);
            (shapes, obstacles)
        };
        let body = if case % 2 == 0 {
            None
        } else {
            Some(length * g.random_range(0.0..0.15))
        };
        if shapes
            .iter()
            .any(|s| s.distance(&anchor) <= body.unwrap_or(0.0) + 1e-6)
        {
            continue;
        }
        let settings = match body {
            None => LinkStepSettings {
                clearance: Clearance::Joints,
                ..LinkStepSettings::default()
            },
            Some(r) => LinkStepSettings {
                body_radius: r,
                ..LinkStepSettings::default()
            },
        };
        let scene = Scene::new(obstacles);
        let mut solver = LinkStepSolver::new(settings).unwrap();
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        if outcome.status == LinkStepStatus::Infeasible {
            let any_clear = directions
                .iter()
                .any(|d| clear(&shapes, &anchor, &(anchor + d * length), body));
            assert!(
                !any_clear,
                "case {case}: infeasible, but a sampled direction is clear"
            );
            continue;
        }
        assert!(
            matches!(
                outcome.status,
                LinkStepStatus::Free | LinkStepStatus::Contact
            ),
            "case {case}: {:?}",
            outcome.status
        );
        let x = outcome.position;
        assert!(((x - anchor).norm() - length).abs() <= 1e-12 * length);
        let gap = gap(&shapes, &anchor, &x, body);
        assert!(
            gap >= -1e-9 * length,
            "case {case}: answer {gap:e} inside ({shapes:?}, {body:?})"
        );
        worst_gap = worst_gap.min(gap / length);
        let answer = (x - old).norm();
        let nearer = directions.iter().any(|d| {
            let y = anchor + d * length;
            (y - old).norm() < answer - 1e-6 * length && clear(&shapes, &anchor, &y, body)
        });
        if nearer {
            if mesh_case {
                mesh_misses += 1
            } else {
                misses += 1
            }
        }
        solved += 1;
    }
    println!("3D shapes: {solved} link steps, {misses} convex and {mesh_misses} mesh cases with a nearer clear sampled direction, smallest gap {worst_gap:e} l");
    assert!(solved > 50, "only {solved} cases solved");
    assert!(
        misses * 20 <= solved,
        "{misses} of {solved} convex cases missed a nearer clear direction"
    );
}

/// Whole simulations through fields of every shape: every joint (both rules) and every link
/// (whole body) keeps clear by the reference at every step.
#[test]
fn chains_through_fields_of_every_shape_keep_clear() {
    // 2D: a row of shapes above and below a straight head path with a bend.
    {
        use dim2::*;
        use hypersnake2d::{rounded_polyline, Point, Vector};
        let mut g = rng(75);
        let mut shapes = Vec::new();
        for _ in 0..80 {
            let centre = Point::new(g.random_range(0.5..9.2), g.random_range(-1.5..2.5));
            shapes.push(random_shape(&mut g, centre));
        }
        // Small shapes of each kind inside the bend, where the body cuts the corner.
        shapes.push(Reference::Ball {
            centre: Point::new(9.05, 0.4),
            radius: 0.2,
        });
        shapes.push(Reference::Cuboid {
            pose: hypersnake2d::Isometry::new(Vector::new(8.55, 0.3), 0.4),
            half: Vector::new(0.12, 0.06),
        });
        shapes.push(Reference::Capsule {
            start: Point::new(8.0, 0.3),
            end: Point::new(8.3, 0.45),
            radius: 0.08,
        });
        shapes.push(Reference::Polygon {
            corners: vec![
                Point::new(9.1, 0.8),
                Point::new(9.3, 0.8),
                Point::new(9.3, 1.1),
                Point::new(9.1, 1.0),
            ],
        });
        let path = rounded_polyline(
            &[
                Point::new(0.0, 0.0),
                Point::new(9.5, 0.0),
                Point::new(9.5, 3.0),
            ],
            0.5,
            0.05,
            400,
        )
        .unwrap();
        // Keep the head's path and the initial body (along -x) clear by a margin.
        shapes.retain(|s| {
            path.iter().all(|p| s.distance(p) > 0.1)
                && s.segment_distance(&Point::new(-2.0, 0.0), &Point::origin()) > 0.1
        });
        assert!(shapes.len() >= 8, "{} shapes left", shapes.len());
        let mut obstacles_2d = obstacles(&shapes);
        // An L polygon whose notch holds the inside of the bend.
        let (l_reference, l_shape) = l_polygon(Point::new(7.6, 0.2), 0.55);
        assert!(path.iter().all(|p| l_reference.distance(p) > 0.1));
        shapes.push(l_reference);
        obstacles_2d.push(l_shape);
        check_field("2D", &shapes, &obstacles_2d, &path, 20);
    }
    // 3D: shapes of every kind, the L-shaped mesh among them, around a bent head path.
    {
        use dim3::*;
        use hypersnake3d::{rounded_polyline, Point};
        let mut g = rng(77);
        let mut shapes = Vec::new();
        let mut obstacles_3d = Vec::new();
        for _ in 0..120 {
            let centre = Point::new(
                g.random_range(0.5..8.3),
                g.random_range(-1.2..1.2),
                g.random_range(-2.5..1.2),
            );
            let shape = random_shape(&mut g, centre);
            obstacles_3d.push(to_obstacle(&shape));
            shapes.push(shape);
        }
        for shape in [
            Reference::Ball {
                centre: Point::new(8.1, 0.0, -0.4),
                radius: 0.15,
            },
            Reference::Cylinder {
                start: Point::new(7.7, -0.5, -0.3),
                end: Point::new(7.7, 0.5, -0.3),
                radius: 0.1,
            },
        ] {
            obstacles_3d.push(to_obstacle(&shape));
            shapes.push(shape);
        }
        // The mesh's notch holds the inside of the bend.
        let (l_reference, l_mesh) = l_prism(Point::new(6.9, -0.4, -1.5), 0.7, 0.8);
        shapes.push(l_reference);
        obstacles_3d.push(l_mesh);
        let path = rounded_polyline(
            &[
                Point::origin(),
                Point::new(8.5, 0.0, 0.0),
                Point::new(8.5, 0.0, -3.0),
            ],
            0.5,
            0.05,
            300,
        )
        .unwrap();
        // Keep the head's path and the initial body (along -x) clear by a margin.
        let keep: Vec<bool> = shapes
            .iter()
            .map(|s| {
                path.iter().all(|p| s.distance(p) > 0.1)
                    && s.segment_distance(&Point::new(-2.0, 0.0, 0.0), &Point::origin()) > 0.1
            })
            .collect();
        assert!(keep[keep.len() - 1], "the mesh must stay in the field");
        assert!(keep.iter().filter(|k| **k).count() >= 8);
        let shapes: Vec<_> = shapes
            .into_iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(s, _)| s)
            .collect();
        let obstacles_3d: Vec<_> = obstacles_3d
            .into_iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(o, _)| o)
            .collect();
        check_field("3D", &shapes, &obstacles_3d, &path, 16);
    }
}

/// Every constructor, on every combination of hostile values, returns an obstacle whose gauge
/// is a number or an `InvalidObstacle` error naming a field: never a panic.
#[test]
fn constructors_reject_hostile_input_by_field() {
    let values = [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e-300, 0.5, 1e300];
    let mut built = 0;
    let mut rejected = 0;
    let mut tally = |result: Result<hypersnake3d::Obstacle, hypersnake3d::Error>| match result {
        Ok(obstacle) => {
            let gauge = obstacle.gauge(&hypersnake3d::Point::new(0.3, 0.2, 0.1));
            assert!(!gauge.is_nan(), "{obstacle:?}: NaN gauge");
            built += 1;
        }
        Err(hypersnake3d::Error::InvalidObstacle { field, .. }) => {
            assert!(!field.is_empty());
            rejected += 1;
        }
        Err(other) => panic!("unexpected error {other}"),
    };
    use hypersnake3d::{Isometry, Obstacle, Point, Vector};
    for &a in &values {
        for &b in &values {
            tally(Obstacle::ball(Point::new(a, 0.0, 0.0), b));
            tally(Obstacle::cuboid(
                Isometry::translation(a, 0.0, 0.0),
                Vector::new(b, 1.0, b),
            ));
            tally(Obstacle::capsule(
                Point::origin(),
                Point::new(a, 0.0, 0.0),
                b,
            ));
            tally(Obstacle::cylinder(
                Point::origin(),
                Point::new(0.0, a, 0.0),
                b,
            ));
            tally(Obstacle::convex_polytope(&[
                Point::origin(),
                Point::new(a, 0.0, 0.0),
                Point::new(0.0, b, 0.0),
                Point::new(0.0, 0.0, 1.0),
            ]));
            let vertices = vec![
                Point::origin(),
                Point::new(a, 0.0, 0.0),
                Point::new(0.0, b, 0.0),
                Point::new(0.0, 0.0, 1.0),
            ];
            tally(Obstacle::triangle_mesh(
                vertices,
                vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            ));
        }
    }
    println!("hostile constructors: {built} built, {rejected} rejected by field");
    assert!(built > 0 && rejected > 0);
}
