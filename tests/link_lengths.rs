//! Link lengths stay exact (relative error <= 1e-12) over a long random walk through obstacles.

use hypersnake_tests::rng;
use rand::Rng;

#[test]
fn link_lengths_hold_over_a_random_walk_of_100_000_steps() {
    use hypersnake2d::{Chain, Point, Scene, Superquadric, Vector};
    let mut rng = rng(7);
    let mut obstacles = Vec::new();
    for _ in 0..40 {
        let centre = Point::new(rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0));
        let axes = [rng.random_range(0.2..1.0), rng.random_range(0.2..1.0)];
        obstacles.push(
            Superquadric::superellipse(
                centre,
                rng.random_range(0.0..3.0),
                axes,
                rng.random_range(0.1..=1.0),
            )
            .unwrap(),
        );
    }
    let scene = Scene::new(obstacles);
    let mut chain = Chain::straight(Point::new(-11.0, -11.0), -Vector::x(), 3.0, 12).unwrap();
    let lengths = chain.lengths().to_vec();
    let mut heading: f64 = 0.7;
    let mut worst: f64 = 0.0;
    let mut contacts = 0u64;
    for _ in 0..100_000 {
        // A wandering head that turns away from obstacles and from the edge of the field.
        let head = chain.positions()[0];
        let next = loop {
            heading += rng.random_range(-0.3..0.3);
            let candidate = head + Vector::new(heading.cos(), heading.sin()) * 0.05;
            let inside_field = candidate.coords.norm() < 16.0;
            if inside_field && scene.deepest_containing(&candidate).is_none() {
                break candidate;
            }
            heading += 1.0;
        };
        let report = chain.step(&scene, &next).unwrap();
        contacts += report.links_in_contact as u64;
        for (link, &length) in lengths.iter().enumerate() {
            let actual = (chain.positions()[link + 1] - chain.positions()[link]).norm();
            worst = worst.max((actual - length).abs() / length);
        }
    }
    println!("100000 steps, {contacts} link contacts, worst relative link-length error {worst:e}");
    assert!(contacts > 1000, "the walk should meet obstacles");
    assert!(worst <= 1e-12, "{worst}");
}
