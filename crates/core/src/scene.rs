//! The obstacle field and its broad phase: a parry `Bvh` over the obstacles' bounding boxes, so
//! that a link step looks only at the obstacles that can reach it.

use crate::math::parry::bounding_volume::BoundingVolume;
use crate::math::parry::partitioning::{Bvh, BvhBuildStrategy};
use crate::math::{Aabb, Point, Real, Vector};
use crate::obstacle::Obstacle;
use crate::segment_distance::{segment_distance, SegmentDistance};

/// Obstacles and the bounding-volume hierarchy over them.
///
/// ```
/// # use hypersnake2d::{Point, Scene, Superquadric};
/// let scene = Scene::new(vec![
///     Superquadric::superellipse(Point::new(2.0, 0.0), 0.0, [0.5, 0.5], 1.0).unwrap(),
///     Superquadric::superellipse(Point::new(50.0, 0.0), 0.0, [0.5, 0.5], 1.0).unwrap(),
/// ]);
/// let mut near = Vec::new();
/// scene.obstacles_near(&Point::origin(), 2.0, &mut near);
/// assert_eq!(near, vec![0]);
/// ```
#[derive(Clone, Debug)]
pub struct Scene {
    obstacles: Vec<Obstacle>,
    bvh: Bvh,
}

impl Default for Scene {
    fn default() -> Self {
        Self::new(Vec::<Obstacle>::new())
    }
}

impl Scene {
    /// A scene over these obstacles (already validated by their constructors): [`Obstacle`]s,
    /// or anything that converts into one, such as [`Superquadric`](crate::Superquadric)s.
    pub fn new<O: Into<Obstacle>>(obstacles: impl IntoIterator<Item = O>) -> Self {
        let obstacles: Vec<Obstacle> = obstacles.into_iter().map(Into::into).collect();
        let aabbs: Vec<Aabb> = obstacles.iter().map(Obstacle::aabb).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        Self { obstacles, bvh }
    }

    /// The obstacles, in the order given.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Replaces `out` by the indices, ascending, of the obstacles whose bounding box meets the
    /// ball of `radius` about `centre` (a superset of those that meet the ball). Reuses
    /// `out`'s storage: no allocation once it has grown to the largest answer.
    pub fn obstacles_near(&self, centre: &Point, radius: Real, out: &mut Vec<u32>) {
        out.clear();
        if self.obstacles.is_empty() {
            return;
        }
        let query = Aabb::from_half_extents(*centre, Vector::repeat(radius));
        out.extend(self.bvh.intersect_aabb(&query));
        if out.len() > 1 {
            out.sort_unstable();
        }
    }

    /// The obstacle that contains the point most deeply (smallest gauge below 1), if any.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Scene, Superquadric};
    /// let scene = Scene::new(vec![Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap()]);
    /// let (index, gauge) = scene.deepest_containing(&Point::new(0.5, 0.0)).unwrap();
    /// assert_eq!(index, 0);
    /// assert!((gauge - 0.5).abs() < 1e-12);
    /// ```
    pub fn deepest_containing(&self, point: &Point) -> Option<(usize, Real)> {
        let query = Aabb::new(*point, *point);
        let mut deepest: Option<(usize, Real)> = None;
        for index in self.bvh.intersect_aabb(&query) {
            let index = index as usize;
            let gauge = self.obstacles[index].gauge(point);
            if gauge < 1.0 && deepest.is_none_or(|(i, g)| gauge < g || (gauge == g && index < i)) {
                deepest = Some((index, gauge));
            }
        }
        deepest
    }

    /// The obstacle nearest to the segment `start`–`end` among those closer than `radius` (a
    /// segment that touches or enters an obstacle is at distance 0), with that distance; `None`
    /// when the segment keeps at least `radius` from every obstacle. The whole-body test of a
    /// link: GJK on the obstacles whose bounding boxes come within `radius`.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Scene, Superquadric};
    /// let scene = Scene::new(vec![Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap()]);
    /// // Both ends are outside the disc, the segment between them is not.
    /// let (start, end) = (Point::new(-2.0, 0.5), Point::new(2.0, 0.5));
    /// assert_eq!(scene.deepest_containing(&start), None);
    /// assert_eq!(scene.segment_within(&start, &end, 0.0), Some((0, 0.0)));
    /// let (index, distance) = scene.segment_within(&Point::new(-2.0, 1.5), &Point::new(2.0, 1.5), 1.0).unwrap();
    /// assert!(index == 0 && (distance - 0.5).abs() < 1e-9);
    /// ```
    pub fn segment_within(
        &self,
        start: &Point,
        end: &Point,
        radius: Real,
    ) -> Option<(usize, Real)> {
        let query = Aabb::new(start.inf(end), start.sup(end)).loosened(radius);
        let mut nearest: Option<(usize, Real)> = None;
        for index in self.bvh.intersect_aabb(&query) {
            let index = index as usize;
            let found = segment_distance(&self.obstacles[index], start, end, radius);
            let distance = found.distance();
            let closer = found == SegmentDistance::Intersecting || distance < radius;
            if closer && nearest.is_none_or(|(i, d)| distance < d || (distance == d && index < i)) {
                nearest = Some((index, distance));
            }
        }
        nearest
    }

    /// The smallest clearance `g - 1` over all obstacles (infinity for an empty scene).
    pub fn clearance(&self, point: &Point) -> Real {
        self.obstacles
            .iter()
            .map(|obstacle| obstacle.clearance(point))
            .fold(Real::INFINITY, Real::min)
    }
}
