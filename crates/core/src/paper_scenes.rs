//! The paper's two experiments (Menon & Ghosal, Sec. III) as built-in scenes.
//!
//! The paper gives no coordinates. These scenes keep its parameters (2D: body length 5, 30
//! links, 540 head steps of 0.05; 3D: length 30, 40 links, 400 steps of 0.2, 7 superellipsoids
//! of mixed shapes) and put the obstacles on the inside of the head path's turns, where a body
//! following the leader cuts the corner: the head stays clear, the body has to bend round.

use crate::chain::Chain;
use crate::head_path::rounded_polyline;
use crate::link_step::LinkStepSettings;
use crate::math::{Point, Real, Vector};
use crate::scene::Scene;
use crate::superquadric::Superquadric;

/// A built-in experiment: obstacles, the initial chain and the head path.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// A short name, e.g. `"paper-2d"`.
    pub name: &'static str,
    /// The obstacles.
    pub scene: Scene,
    /// The chain before the first step (straight, head at the path's start).
    pub chain: Chain,
    /// The head positions, one per step.
    pub path: Vec<Point>,
}

/// The paper's 2D experiment: length 5, 30 links, 540 head steps of 0.05 through seven
/// superellipses on the insides of a meander's turns.
///
/// ```
/// let experiment = hypersnake2d::paper_scenes::paper_experiment();
/// assert_eq!((experiment.chain.links(), experiment.path.len()), (30, 540));
/// ```
#[cfg(feature = "dim2")]
pub fn paper_experiment() -> Experiment {
    // A meander: 90-degree turns every 4 units, alternately left and right, so that the
    // body (length 5) is always rounding a corner.
    let corners = [
        Point::new(0.0, 0.0),
        Point::new(4.0, 0.0),
        Point::new(4.0, 4.0),
        Point::new(8.0, 4.0),
        Point::new(8.0, 0.0),
        Point::new(12.0, 0.0),
        Point::new(12.0, 4.0),
        Point::new(16.0, 4.0),
        Point::new(16.0, 0.0),
    ];
    let radius = 1.2;
    let path = rounded_polyline(&corners, radius, 0.05, 540).expect("valid built-in path");
    let shape = |x: Real, y: Real, angle_degrees: Real, a1: Real, a2: Real, eps: Real| {
        Superquadric::superellipse(Point::new(x, y), angle_degrees.to_radians(), [a1, a2], eps)
            .expect("valid built-in obstacle")
    };
    // On the inside of each turn (turn centres 1.2 from the path), mixed shapes.
    let obstacles = vec![
        shape(2.8, 1.2, 0.0, 0.75, 0.75, 0.3),
        shape(5.2, 2.8, 30.0, 0.85, 0.6, 1.0),
        shape(6.8, 2.8, -20.0, 0.7, 0.6, 0.1),
        shape(9.2, 1.2, 45.0, 0.85, 0.5, 0.6),
        shape(10.8, 1.2, 0.0, 0.8, 0.8, 1.0),
        shape(13.2, 2.8, -30.0, 0.75, 0.55, 0.2),
        shape(14.8, 2.8, 0.0, 0.6, 0.8, 0.5),
    ];
    Experiment {
        name: "paper-2d",
        scene: Scene::new(obstacles),
        chain: paper_chain(corners[0], 5.0, 30),
        path,
    }
}

/// The paper's 3D experiment: length 30, 40 links, 400 head steps of 0.2 through seven
/// superellipsoids (sphere, ellipsoid, rounded cube, cylinder, pillow, bar, disc).
///
/// ```
/// let experiment = hypersnake3d::paper_scenes::paper_experiment();
/// assert_eq!((experiment.chain.links(), experiment.path.len()), (40, 400));
/// assert_eq!(experiment.scene.obstacles().len(), 7);
/// ```
#[cfg(feature = "dim3")]
pub fn paper_experiment() -> Experiment {
    use crate::math::Rotation;
    let corners = [
        Point::new(0.0, 0.0, 0.0),
        Point::new(18.0, 0.0, 0.0),
        Point::new(18.0, 18.0, 0.0),
        Point::new(18.0, 18.0, 18.0),
        Point::new(0.0, 18.0, 18.0),
        Point::new(0.0, 0.0, 18.0),
    ];
    let radius = 4.0;
    let path = rounded_polyline(&corners, radius, 0.2, 400).expect("valid built-in path");
    let shape = |centre: [Real; 3], euler: [Real; 3], axes: [Real; 3], eps: [Real; 2]| {
        Superquadric::superellipsoid(
            Point::from(centre),
            Rotation::from_euler_angles(euler[0], euler[1], euler[2]),
            axes,
            eps,
        )
        .expect("valid built-in obstacle")
    };
    let obstacles = vec![
        // Turn centres (4 from the path).
        shape(
            [14.0, 4.0, 0.0],
            [0.0, 0.0, 0.0],
            [2.8, 2.8, 2.8],
            [1.0, 1.0],
        ),
        shape(
            [18.0, 14.0, 4.0],
            [0.4, 0.0, 0.3],
            [2.0, 1.8, 1.8],
            [0.2, 0.2],
        ),
        shape(
            [14.0, 18.0, 14.0],
            [0.0, 0.5, 0.0],
            [1.5, 1.5, 2.9],
            [1.0, 0.1],
        ),
        shape(
            [4.0, 14.0, 18.0],
            [0.3, 0.2, 0.1],
            [2.9, 2.0, 1.4],
            [1.0, 1.0],
        ),
        // Deeper inside the first three turns, where the trailing body cuts across.
        shape(
            [11.0, 7.0, 0.0],
            [0.0, 0.0, 0.785],
            [3.0, 1.0, 2.0],
            [0.1, 0.5],
        ),
        shape(
            [18.0, 11.0, 7.0],
            [0.785, 0.0, 0.0],
            [2.5, 2.5, 0.8],
            [0.5, 1.0],
        ),
        shape(
            [11.0, 18.0, 11.0],
            [0.0, 0.6, 0.0],
            [2.6, 1.2, 1.2],
            [0.3, 0.3],
        ),
    ];
    Experiment {
        name: "paper-3d",
        scene: Scene::new(obstacles),
        chain: paper_chain(corners[0], 30.0, 40),
        path,
    }
}

/// The paper's straight starting chain, with the paper's rule (only the joints keep clear).
fn paper_chain(head: Point, length: Real, links: usize) -> Chain {
    Chain::straight(head, -Vector::x(), length, links)
        .and_then(|chain| chain.with_settings(LinkStepSettings::paper()))
        .expect("valid built-in chain")
}
