//! The `serde` feature: obstacles, scenes and trajectories written and read back (JSON) are
//! the same, bit for bit; what does not fit is refused with the field named.

macro_rules! serde_tests {
    ($module:ident, $hs:ident) => {
        mod $module {
            use $hs::{paper_scenes::paper_experiment, Obstacle, Scene, Trajectory};

            /// The paper's obstacles and one of every other shape of the dimension, each made
            /// through the Rust constructors (rotations from poses: kept exactly).
            fn obstacles() -> Vec<Obstacle> {
                let mut all: Vec<Obstacle> = paper_experiment().scene.obstacles().to_vec();
                all.extend(super::other_shapes_of_the_dimension::$module());
                all
            }

            #[test]
            fn obstacles_and_scenes_read_back_bit_for_bit() {
                for obstacle in obstacles() {
                    let text = serde_json::to_string(&obstacle).unwrap();
                    let again: Obstacle = serde_json::from_str(&text).unwrap();
                    assert_eq!(again, obstacle, "{text}");
                    assert_eq!(again.spec(), obstacle.spec());
                }
                let scene = Scene::new(obstacles());
                let again: Scene =
                    serde_json::from_str(&serde_json::to_string(&scene).unwrap()).unwrap();
                assert_eq!(again.obstacles(), scene.obstacles());
                // Read, an obstacle is checked as its constructor checks it.
                let bad = serde_json::to_string(&obstacles()[0])
                    .unwrap()
                    .replace("\"exponents\":[", "\"exponents\":[7,");
                let message = serde_json::from_str::<Obstacle>(&bad)
                    .unwrap_err()
                    .to_string();
                assert!(message.contains("exponents"), "{message}");
            }

            #[test]
            fn a_trajectory_reads_back_bit_for_bit_and_must_fit_together() {
                let experiment = paper_experiment();
                let mut chain = experiment.chain.clone();
                let trajectory = chain
                    .step_along(&experiment.scene, &experiment.path[..40])
                    .expect("the paper's scene is feasible");
                let text = serde_json::to_string(&trajectory).unwrap();
                let again: Trajectory = serde_json::from_str(&text).unwrap();
                assert_eq!(again, trajectory);
                let value: serde_json::Value = serde_json::from_str(&text).unwrap();
                let mut short = value.clone();
                short["positions"].as_array_mut().unwrap().pop();
                let message = serde_json::from_value::<Trajectory>(short)
                    .unwrap_err()
                    .to_string();
                assert!(message.contains("positions"), "{message}");
                let mut contacts = value;
                contacts["link_contacts"]
                    .as_array_mut()
                    .unwrap()
                    .push(0.into());
                let message = serde_json::from_value::<Trajectory>(contacts)
                    .unwrap_err()
                    .to_string();
                assert!(message.contains("link_contacts"), "{message}");
            }
        }
    };
}

mod other_shapes_of_the_dimension {
    pub fn dim2() -> Vec<hypersnake2d::Obstacle> {
        use hypersnake2d::{Isometry, Obstacle, Point, Vector};
        vec![
            Obstacle::ball(Point::new(0.3, -0.2), 0.8).unwrap(),
            Obstacle::cuboid(
                Isometry::new(Vector::new(0.3, -0.2), 0.7),
                Vector::new(1.2, 0.4),
            )
            .unwrap(),
            Obstacle::capsule(Point::new(-0.5, 0.1), Point::new(0.9, 0.6), 0.3).unwrap(),
            Obstacle::convex_polytope(&[
                Point::new(-1.0, -0.5),
                Point::new(1.5, -0.4),
                Point::new(0.8, 1.1),
            ])
            .unwrap(),
            Obstacle::polygon(vec![
                Point::new(0.0, 0.0),
                Point::new(2.0, 0.0),
                Point::new(2.0, 1.0),
                Point::new(1.0, 1.0),
                Point::new(1.0, 2.0),
                Point::new(0.0, 2.0),
            ])
            .unwrap(),
        ]
    }

    pub fn dim3() -> Vec<hypersnake3d::Obstacle> {
        use hypersnake3d::{Isometry, Obstacle, Point, Rotation, Vector};
        let pose = Isometry::from_parts(
            Vector::new(0.3, -0.2, 0.1).into(),
            Rotation::from_euler_angles(0.3, -0.5, 0.9),
        );
        let tetrahedron = vec![
            Point::new(0.0, 0.0, 0.0),
            Point::new(1.0, 0.0, 0.0),
            Point::new(0.0, 1.0, 0.0),
            Point::new(0.0, 0.0, 1.0),
        ];
        vec![
            Obstacle::ball(Point::new(0.3, -0.2, 0.1), 0.8).unwrap(),
            Obstacle::cuboid(pose, Vector::new(1.2, 0.4, 0.7)).unwrap(),
            Obstacle::capsule(Point::new(-0.5, 0.1, 0.2), Point::new(0.9, 0.6, -0.3), 0.3).unwrap(),
            Obstacle::cylinder(Point::new(-0.5, 0.1, 0.2), Point::new(0.9, 0.6, -0.3), 0.3)
                .unwrap(),
            Obstacle::convex_polytope(&tetrahedron).unwrap(),
            Obstacle::triangle_mesh(
                tetrahedron,
                vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            )
            .unwrap(),
        ]
    }
}

serde_tests!(dim2, hypersnake2d);
serde_tests!(dim3, hypersnake3d);
