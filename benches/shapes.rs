//! Blocked link steps against each obstacle shape: time per link step (criterion's throughput,
//! in link steps) of `LinkStepSolver::solve` when the free point lies inside one obstacle of the
//! given kind, under both clearance rules:
//!
//! - `joints/<kind>`: the paper's rule (`Clearance::Joints`);
//! - `body/<kind>`: whole-body clearance, radius 0.02 l (the default rule).
//!
//! Kinds: `superquadric` (eps 0.5, the baseline), `ball`, `cuboid`, `capsule`, `hull` (a convex
//! polygon of 6 / polyhedron of 8 vertices), and in 3D `cylinder` and `mesh` (a closed
//! icosphere of 1,280 triangles; not convex, so its gauge is the distance stand-in and its
//! whole-body test goes facet by facet).
//!
//! Each set is 64 seeded problems: anchor at the origin, link length 1, the free point inside
//! an obstacle of size 0.3-0.6 centred near the link's circle. One iteration is one pass over
//! the set.
//!
//! Run (from the repository root):
//!
//! ```sh
//! cargo bench -p hypersnake-benches --bench shapes
//! cargo bench -p hypersnake-benches --bench shapes -- 'shapes_3d/body'
//! ```

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
#[path = "criterion_config.rs"]
mod criterion_config;

use std::hint::black_box;

const SET: usize = 64;

macro_rules! shapes_group {
    ($criterion:expr, $crate_name:ident, $group:literal, $shape:expr, $kinds:expr) => {{
        use hs::{link_step::LinkStepSolver, Clearance, LinkStepSettings, Point, Scene, Vector};
        use $crate_name as hs;
        let mut group = $criterion.benchmark_group($group);
        group.throughput(Throughput::Elements(SET as u64));
        for kind in $kinds {
            let mut rng = ChaCha8Rng::seed_from_u64(41);
            let mut problems: Vec<(Scene, Point)> = Vec::with_capacity(SET);
            while problems.len() < SET {
                let mut direction = Vector::zeros();
                for value in direction.iter_mut() {
                    *value = rng.random_range(-1.0..1.0);
                }
                if direction.norm() < 0.1 {
                    continue;
                }
                let direction = direction.normalize();
                let size = rng.random_range(0.3..0.6);
                let centre = Point::from(direction * rng.random_range(1.0..1.2));
                let obstacle = $shape(kind, centre, size, &mut rng);
                let old = Point::from(direction * 1.05);
                // The free point blocked, the anchor well clear.
                if obstacle.contains(&old) && obstacle.gauge(&Point::origin()) > 1.2 {
                    problems.push((Scene::new(vec![obstacle]), old));
                }
            }
            for (rule, settings) in [
                ("joints", LinkStepSettings::paper()),
                (
                    "body",
                    LinkStepSettings {
                        clearance: Clearance::Body,
                        body_radius: 0.02,
                        ..LinkStepSettings::default()
                    },
                ),
            ] {
                let mut solver = LinkStepSolver::new(settings).expect("valid settings");
                let anchor = Point::origin();
                let contacts = problems
                    .iter()
                    .filter(|(scene, old)| {
                        let outcome = solver.solve(scene, &anchor, old, 1.0, &Vector::x());
                        outcome.is_ok_and(|o| o.status == hs::link_step::LinkStepStatus::Contact)
                    })
                    .count();
                eprintln!("{} {rule}/{kind}: {contacts} of {SET} in contact", $group);
                group.bench_function(BenchmarkId::new(rule, kind), |b| {
                    b.iter(|| {
                        for (scene, old) in black_box(&problems[..]) {
                            black_box(solver.solve(scene, &anchor, old, 1.0, &Vector::x()).ok());
                        }
                    })
                });
            }
        }
        group.finish();
    }};
}

fn shape_2d(
    kind: &str,
    centre: hypersnake2d::Point,
    size: f64,
    rng: &mut ChaCha8Rng,
) -> hypersnake2d::Obstacle {
    use hypersnake2d::{Isometry, Obstacle, Superquadric, Vector};
    let angle: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let across = Vector::new(angle.cos(), angle.sin());
    match kind {
        "superquadric" => Superquadric::superellipse(centre, angle, [size, 0.7 * size], 0.5)
            .unwrap()
            .into(),
        "ball" => Obstacle::ball(centre, size).unwrap(),
        "cuboid" => Obstacle::cuboid(
            Isometry::new(centre.coords, angle),
            Vector::new(size, 0.7 * size),
        )
        .unwrap(),
        "capsule" => {
            Obstacle::capsule(centre - across * size, centre + across * size, 0.5 * size).unwrap()
        }
        _ => {
            let corners: Vec<_> = (0..6)
                .map(|k| {
                    let a = angle + k as f64 * std::f64::consts::FRAC_PI_3;
                    centre + Vector::new(a.cos(), a.sin()) * size
                })
                .collect();
            Obstacle::convex_polytope(&corners).unwrap()
        }
    }
}

/// A closed icosphere (an icosahedron subdivided `levels` times, 20 * 4^levels triangles).
fn icosphere(centre: hypersnake3d::Point, radius: f64, levels: usize) -> hypersnake3d::Obstacle {
    use hypersnake3d::{Obstacle, Vector};
    let (mut vertices, faces) = hypersnake_tests::dim3::icosahedron();
    let mut triangles: Vec<[u32; 3]> = faces
        .iter()
        .map(|face| face.map(|corner| corner as u32))
        .collect();
    for _ in 0..levels {
        let mut middles = std::collections::HashMap::new();
        let mut middle = |a: u32, b: u32, vertices: &mut Vec<Vector>| -> u32 {
            *middles.entry((a.min(b), a.max(b))).or_insert_with(|| {
                vertices.push(((vertices[a as usize] + vertices[b as usize]) * 0.5).normalize());
                (vertices.len() - 1) as u32
            })
        };
        let mut finer = Vec::with_capacity(triangles.len() * 4);
        for [a, b, c] in triangles {
            let ab = middle(a, b, &mut vertices);
            let bc = middle(b, c, &mut vertices);
            let ca = middle(c, a, &mut vertices);
            finer.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = finer;
    }
    let points = vertices.iter().map(|v| centre + v * radius).collect();
    Obstacle::triangle_mesh(points, triangles).unwrap()
}

fn shape_3d(
    kind: &str,
    centre: hypersnake3d::Point,
    size: f64,
    rng: &mut ChaCha8Rng,
) -> hypersnake3d::Obstacle {
    use hypersnake3d::{Isometry, Obstacle, Rotation, Superquadric, Vector};
    let rotation = Rotation::from_euler_angles(
        rng.random_range(0.0..std::f64::consts::TAU),
        rng.random_range(0.0..std::f64::consts::TAU),
        rng.random_range(0.0..std::f64::consts::TAU),
    );
    let axis = rotation * Vector::x() * size;
    match kind {
        "superquadric" => Superquadric::superellipsoid(
            centre,
            rotation,
            [size, 0.7 * size, 0.8 * size],
            [0.5, 0.5],
        )
        .unwrap()
        .into(),
        "ball" => Obstacle::ball(centre, size).unwrap(),
        "cuboid" => Obstacle::cuboid(
            Isometry::from_parts(centre.coords.into(), rotation),
            Vector::new(size, 0.7 * size, 0.8 * size),
        )
        .unwrap(),
        "capsule" => Obstacle::capsule(centre - axis, centre + axis, 0.5 * size).unwrap(),
        "cylinder" => Obstacle::cylinder(centre - axis, centre + axis, 0.6 * size).unwrap(),
        "hull" => {
            let corners: Vec<_> = (0..8)
                .map(|i| {
                    let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    centre + rotation * Vector::new(sign(1), sign(2) * 0.7, sign(4) * 0.8) * size
                })
                .collect();
            Obstacle::convex_polytope(&corners).unwrap()
        }
        _ => icosphere(centre, size, 3),
    }
}

fn shapes(criterion: &mut Criterion) {
    shapes_group!(
        criterion,
        hypersnake2d,
        "shapes_2d",
        shape_2d,
        ["superquadric", "ball", "cuboid", "capsule", "hull"]
    );
    shapes_group!(
        criterion,
        hypersnake3d,
        "shapes_3d",
        shape_3d,
        [
            "superquadric",
            "ball",
            "cuboid",
            "capsule",
            "cylinder",
            "hull",
            "mesh"
        ]
    );
}

criterion_group! {
    name = benches;
    config = criterion_config::config(2);
    targets = shapes
}
criterion_main!(benches);
