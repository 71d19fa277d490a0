//! No tunnelling: a head step long enough to carry a joint or a link across a thin wall is split
//! into sub-steps. The reference is the same motion with the head path itself sampled finely
//! (each sample an ordinary unsplit step, none longer than the wall is thick).

use hypersnake2d::{Chain, LinkStepSettings, Point, Scene, Superquadric};

/// One link from (0, 0) to (1, 0) whose head is dragged straight down to (0, -2.2) in one step:
/// 22 times the thickness of the wall, which stands at x = 0.5 between `bottom` and `top`.
fn scenario(bottom: f64, top: f64, settings: LinkStepSettings) -> (Scene, Chain, Point) {
    let centre = Point::new(0.5, 0.5 * (bottom + top));
    let wall = Superquadric::superellipse(centre, 0.0, [0.05, 0.5 * (top - bottom)], 0.2).unwrap();
    let chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)])
        .unwrap()
        .with_settings(settings)
        .unwrap();
    (Scene::new(vec![wall]), chain, Point::new(0.0, -2.2))
}

/// Whether the straight move from `from` to `to` passes through the wall (sampled densely):
/// through its inner part (gauge < 0.9), not along its surface, where a move sliding along a
/// face runs at gauge 1 up to rounding, or dips by its sagitta on a curved part.
fn crosses(scene: &Scene, from: &Point, to: &Point) -> bool {
    let wall = &scene.obstacles()[0];
    (0..=10_000).any(|k| wall.gauge(&(from + (to - from) * (k as f64 / 1e4))) < 0.9)
}

/// The follower after the head path sampled in 4096 unsplit steps, checking that no sample's
/// move of the follower crosses the wall.
fn finely_sampled(scene: &Scene, chain: &Chain, head: &Point) -> Point {
    let mut fine = chain.clone().with_max_substeps(1).unwrap();
    let start = fine.positions()[0];
    let mut previous = fine.positions()[1];
    for k in 1..=4096 {
        let target = start + (head - start) * (k as f64 / 4096.0);
        assert_eq!(fine.step(scene, &target).unwrap().substeps, 1);
        let next = fine.positions()[1];
        assert!(
            !crosses(scene, &previous, &next),
            "fine step {k} crosses the wall"
        );
        previous = next;
    }
    previous
}

/// Paper rule (joints only): the wall stands between head and follower; unsplit, the follower
/// jumps across it; split, it slides down the wall on its own side, as the finely
/// sampled path does.
#[test]
fn a_joint_does_not_jump_across_a_thin_wall() {
    let (scene, chain, head) = scenario(-1.5, 0.5, LinkStepSettings::paper());
    let mut unsplit = chain.clone().with_max_substeps(1).unwrap();
    let before = unsplit.positions()[1];
    assert_eq!(unsplit.step(&scene, &head).unwrap().substeps, 1);
    let jumped = unsplit.positions()[1];
    assert!(!scene.obstacles()[0].contains(&jumped));
    assert!(
        crosses(&scene, &before, &jumped),
        "the unsplit step should tunnel"
    );

    let mut split = chain.clone();
    let report = split.step(&scene, &head).unwrap();
    let end = split.positions()[1];
    let reference = finely_sampled(&scene, &chain, &head);
    println!(
        "joints: one step of 2.2 split into {} sub-steps, follower at {end}, {:.3e} from the fine path (unsplit: {:.3e})",
        report.substeps,
        (end - reference).norm(),
        (jumped - reference).norm()
    );
    assert!(report.substeps > 1 && report.substeps < 1024);
    assert_eq!(split.steps_taken(), 1);
    assert!(end.x > 0.5, "follower at {end}: through the wall");
    assert!((end - reference).norm() < 0.05);
    assert!((jumped - reference).norm() > 0.1);
}

/// Whole body: the wall stands below the link; unsplit, the link's far end sweeps through it;
/// split, the link swings over the wall's top, as the finely sampled path does.
#[test]
fn a_link_does_not_sweep_through_a_thin_wall() {
    let (scene, chain, head) = scenario(-3.0, -0.2, LinkStepSettings::default());
    let mut unsplit = chain.clone().with_max_substeps(1).unwrap();
    let before = unsplit.positions()[1];
    unsplit.step(&scene, &head).unwrap();
    let swept = unsplit.positions()[1];
    assert!(
        crosses(&scene, &before, &swept),
        "the unsplit step should tunnel"
    );

    let mut split = chain.clone();
    let report = split.step(&scene, &head).unwrap();
    let end = split.positions()[1];
    let reference = finely_sampled(&scene, &chain, &head);
    println!(
        "whole body: one step of 2.2 split into {} sub-steps, follower at {end}, {:.3e} from the fine path (unsplit: {:.3e})",
        report.substeps,
        (end - reference).norm(),
        (swept - reference).norm()
    );
    assert!(report.substeps > 1 && report.substeps < 1024);
    assert!((end - reference).norm() < 0.05);
    assert!((swept - reference).norm() > 0.2);
}

#[test]
fn sub_steps_are_bounded_and_reported() {
    let (scene, chain, head) = scenario(-1.5, 0.5, LinkStepSettings::paper());
    let mut capped = chain.with_max_substeps(4).unwrap();
    assert_eq!(capped.step(&scene, &head).unwrap().substeps, 4);
    assert!(
        Chain::from_points(vec![Point::origin(), Point::new(1.0, 0.0)])
            .unwrap()
            .with_max_substeps(0)
            .is_err()
    );
}
