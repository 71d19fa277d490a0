//! The obstacle field and its broad phase: a parry `Bvh` over the obstacles' bounding boxes, so
//! that a link step looks only at the obstacles that can reach it.

use crate::math::parry::bounding_volume::BoundingVolume;
use crate::math::parry::partitioning::{Bvh, BvhBuildStrategy};
use crate::math::{Aabb, Point, Real, Vector, DIM};
use crate::obstacle::Obstacle;
use crate::segment_distance::{segment_distance, smallest_gauge_on_segment, SegmentDistance};
use crate::tolerance::{body_tolerance, GAUGE_TOLERANCE};
use std::sync::atomic::{AtomicU64, Ordering};

/// The identity the next scene made gets (0 is no scene's: an empty [`NearCache`]).
static NEXT_SCENE_ID: AtomicU64 = AtomicU64::new(1);

/// Scenes of at most this many obstacles are queried by testing every bounding box in turn,
/// which is cheaper than descending the tree for so few and needs no sort.
const LINEAR_SCAN_MAX: usize = 8;

/// The obstacles a [`NearCache`] entry holds at most; a region that meets more is cut down
/// until it fits, or not cached.
const NEAR_CACHE_CAPACITY: usize = 16;

/// How far a cached region reaches beyond the query that filled it, in multiples of that
/// query's radius: a link may move this far before its region must be queried again. In
/// clutter, where such a region meets more obstacles than the cache holds, the margin is
/// halved, down to `NEAR_CACHE_MARGIN_MIN`, and grows back where the obstacles thin out.
const NEAR_CACHE_MARGIN: Real = 3.0;
const NEAR_CACHE_MARGIN_MIN: Real = 0.25;

/// parry's `Aabb::intersects` (every `a.mins <= b.maxs` and every `a.maxs >= b.mins`), written
/// without its short-circuits so that it compiles to a few packed compares.
#[inline(always)]
fn boxes_meet(a: &Aabb, b: &Aabb) -> bool {
    let mut meet = true;
    for axis in 0..DIM {
        meet &= a.mins[axis] <= b.maxs[axis];
        meet &= a.maxs[axis] >= b.mins[axis];
    }
    meet
}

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
    // The obstacles' bounding boxes, exactly as the tree holds them at its leaves, so that a
    // linear scan or a filter answers exactly as the tree would.
    aabbs: Vec<Aabb>,
    bvh: Bvh,
    // The smallest obstacle inradius (infinity when empty): a body whose points all move less
    // than this (plus the body radius) in a step cannot tunnel through any obstacle.
    smallest_inradius: Real,
    // Unique to each scene made; a clone shares it, which is sound because a scene never
    // changes once made. Keys the [`NearCache`]s filled from this scene.
    id: u64,
}

/// One link's broad-phase cache: a cube known to meet only the obstacles listed (their
/// bounding boxes, ascending), filled by one tree query and reused while the link's query cube
/// stays inside it. Allocation-free: the list is inline, and a region that meets more than it
/// holds is cut down to a smaller one that fits, or not cached.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NearCache {
    // The scene it was filled from (0: empty).
    scene: u64,
    centre: Point,
    half_extent: Real,
    // The margin of the next fill (in query radii): smaller where the last did not fit.
    margin: Real,
    count: u8,
    indices: [u32; NEAR_CACHE_CAPACITY],
}

impl Default for NearCache {
    fn default() -> Self {
        Self {
            scene: 0,
            centre: Point::origin(),
            half_extent: 0.0,
            margin: NEAR_CACHE_MARGIN,
            count: 0,
            indices: [0; NEAR_CACHE_CAPACITY],
        }
    }
}

impl NearCache {
    // Recomputed the same way at every use, so the fill and the containment test agree to
    // the bit.
    #[inline]
    fn region(&self) -> Aabb {
        Aabb::from_half_extents(self.centre, Vector::repeat(self.half_extent))
    }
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
        let smallest_inradius = obstacles
            .iter()
            .map(Obstacle::inradius)
            .fold(Real::INFINITY, Real::min);
        Self {
            obstacles,
            aabbs,
            bvh,
            smallest_inradius,
            id: NEXT_SCENE_ID.fetch_add(1, Ordering::Relaxed),
        }
    }

    /// The obstacles, in the order given.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Replaces `out` by the indices, ascending, of the obstacles whose bounding box meets the
    /// ball of `radius` about `centre` (a superset of those that meet the ball). Reuses
    /// `out`'s storage: no allocation once it has grown to the largest answer.
    #[inline]
    pub fn obstacles_near(&self, centre: &Point, radius: Real, out: &mut Vec<u32>) {
        out.clear();
        let query = Aabb::from_half_extents(*centre, Vector::repeat(radius));
        self.meeting(&query, out);
    }

    /// The smallest inradius of the obstacles (infinity for an empty scene).
    #[inline]
    pub(crate) fn smallest_inradius(&self) -> Real {
        self.smallest_inradius
    }

    /// Replaces `out` by the indices, ascending, of the obstacles whose bounding box meets
    /// `query`: from `cache` (a link's, as its last query left it) when its region holds the
    /// box, else by the tree (the cache left as it is).
    #[inline]
    pub(crate) fn obstacles_meeting(&self, query: &Aabb, cache: &NearCache, out: &mut Vec<u32>) {
        out.clear();
        if cache.scene == self.id && cache.region().contains(query) {
            for &index in &cache.indices[..cache.count as usize] {
                if boxes_meet(&self.aabbs[index as usize], query) {
                    out.push(index);
                }
            }
            return;
        }
        self.meeting(query, out);
    }

    /// Appends to `out` the indices, ascending, of the obstacles whose bounding box meets
    /// `query` (parry's test, `Aabb::intersects`, which the tree applies at its leaves).
    #[inline(always)]
    fn meeting(&self, query: &Aabb, out: &mut Vec<u32>) {
        if self.aabbs.len() <= LINEAR_SCAN_MAX {
            for (index, aabb) in self.aabbs.iter().enumerate() {
                if boxes_meet(aabb, query) {
                    out.push(index as u32);
                }
            }
            return;
        }
        let first = out.len();
        out.extend(self.bvh.intersect_aabb(query));
        if out.len() > first + 1 {
            out[first..].sort_unstable();
        }
    }

    /// [`obstacles_near`](Self::obstacles_near), the same answer, through a link's cache:
    /// while the query cube lies inside the cached region, the obstacles listed there are a
    /// superset of the answer and are filtered by the same box test; otherwise a region some
    /// radii wider (`NEAR_CACHE_MARGIN`, less in clutter) is queried, kept if it fits (cut
    /// down until it does), and filtered.
    #[inline]
    pub(crate) fn obstacles_near_cached(
        &self,
        centre: &Point,
        radius: Real,
        cache: &mut NearCache,
        out: &mut Vec<u32>,
    ) {
        out.clear();
        let query = Aabb::from_half_extents(*centre, Vector::repeat(radius));
        if cache.scene == self.id && cache.region().contains(&query) {
            for &index in &cache.indices[..cache.count as usize] {
                if boxes_meet(&self.aabbs[index as usize], &query) {
                    out.push(index);
                }
            }
            return;
        }
        self.refill(centre, radius, &query, cache, out);
    }

    /// The miss of [`obstacles_near_cached`](Self::obstacles_near_cached), out of line so that
    /// the hit inlines small into a chain's loop.
    #[inline(never)]
    fn refill(
        &self,
        centre: &Point,
        radius: Real,
        query: &Aabb,
        cache: &mut NearCache,
        out: &mut Vec<u32>,
    ) {
        let aabbs = &self.aabbs;
        let mut margin = cache.margin;
        cache.centre = *centre;
        cache.half_extent = radius * (1.0 + margin);
        self.meeting(&cache.region(), out);
        cache.scene = 0;
        if out.len() <= NEAR_CACHE_CAPACITY {
            cache.scene = self.id;
            cache.count = out.len() as u8;
            cache.indices[..out.len()].copy_from_slice(out);
            if 2 * out.len() <= NEAR_CACHE_CAPACITY {
                cache.margin = (2.0 * margin).min(NEAR_CACHE_MARGIN);
            }
        } else {
            // Too many: a smaller region about the same centre, whose obstacles are those of
            // the answer that meet it (it lies inside the region queried).
            while margin > NEAR_CACHE_MARGIN_MIN {
                margin *= 0.5;
                cache.half_extent = radius * (1.0 + margin);
                let region = cache.region();
                let mut count = 0;
                for &index in out.iter() {
                    if boxes_meet(&aabbs[index as usize], &region) {
                        if count == NEAR_CACHE_CAPACITY {
                            count += 1;
                            break;
                        }
                        cache.indices[count] = index;
                        count += 1;
                    }
                }
                if count <= NEAR_CACHE_CAPACITY {
                    cache.scene = self.id;
                    cache.count = count as u8;
                    break;
                }
            }
            cache.margin = margin;
        }
        out.retain(|&index| boxes_meet(&aabbs[index as usize], query));
    }

    /// The obstacle that contains the point most deeply (smallest gauge below 1, by more than
    /// the tolerance of 1e-12 within which a point counts as on the surface, as the link step
    /// counts it), if any.
    ///
    /// ```
    /// # use hypersnake2d::{Point, Scene, Superquadric};
    /// let scene = Scene::new(vec![Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap()]);
    /// let (index, gauge) = scene.deepest_containing(&Point::new(0.5, 0.0)).unwrap();
    /// assert_eq!(index, 0);
    /// assert!((gauge - 0.5).abs() < 1e-12);
    /// // On the surface to within the tolerance: not inside.
    /// assert_eq!(scene.deepest_containing(&Point::new(1.0 - 1e-13, 0.0)), None);
    /// ```
    pub fn deepest_containing(&self, point: &Point) -> Option<(usize, Real)> {
        let query = Aabb::new(*point, *point);
        let mut deepest: Option<(usize, Real)> = None;
        for index in self.bvh.intersect_aabb(&query) {
            let index = index as usize;
            let gauge = self.obstacles[index].gauge(point);
            if gauge < 1.0 - GAUGE_TOLERANCE
                && deepest.is_none_or(|(i, g)| gauge < g || (gauge == g && index < i))
            {
                deepest = Some((index, gauge));
            }
        }
        deepest
    }

    /// The whole-body check of a link `start`–`end` (of `length`) against the body radius,
    /// with the link step's tolerances: the obstacle nearest the segment among those it
    /// comes closer to than `radius` by more than a link may end inside the radius (see
    /// `tolerance.rs`), with that distance (0 where the segment meets the obstacle: touching,
    /// or entering it by more than the gauge tolerance); `None` when the link is clear.
    pub(crate) fn link_too_close(
        &self,
        start: &Point,
        end: &Point,
        length: Real,
        radius: Real,
    ) -> Option<(usize, Real)> {
        let allowed = radius - body_tolerance(radius, length);
        let query = Aabb::new(start.inf(end), start.sup(end)).loosened(radius);
        let mut nearest: Option<(usize, Real)> = None;
        for index in self.bvh.intersect_aabb(&query) {
            let index = index as usize;
            let obstacle = &self.obstacles[index];
            let distance = match segment_distance(obstacle, start, end, radius) {
                SegmentDistance::Beyond => continue,
                SegmentDistance::Apart { distance, .. } if distance >= allowed => continue,
                SegmentDistance::Apart { distance, .. } => distance,
                SegmentDistance::Intersecting => {
                    // Touching, or inside by less than the gauge tolerance, is at the surface:
                    // the segment scaled about the centre by 1 / (1 - tolerance) meets the
                    // obstacle exactly where the segment itself dips below that gauge.
                    let touching = obstacle.is_convex() && {
                        let centre = obstacle.centre();
                        let scale = 1.0 / (1.0 - GAUGE_TOLERANCE);
                        let (a, b) = (
                            centre + (start - centre) * scale,
                            centre + (end - centre) * scale,
                        );
                        smallest_gauge_on_segment(obstacle, &a, &b).0 >= 1.0
                    };
                    if touching && allowed <= 0.0 {
                        continue;
                    }
                    0.0
                }
            };
            if nearest.is_none_or(|(i, d)| distance < d || (distance == d && index < i)) {
                nearest = Some((index, distance));
            }
        }
        nearest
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_point(rng: &mut ChaCha8Rng, half_width: Real) -> Point {
        Point::from(Vector::from_fn(|_, _| {
            rng.random_range(-half_width..half_width)
        }))
    }

    /// Every obstacle whose bounding box meets the cube, by parry's own test: the reference.
    fn brute_force(scene: &Scene, centre: &Point, radius: Real) -> Vec<u32> {
        let query = Aabb::from_half_extents(*centre, Vector::repeat(radius));
        (0..scene.obstacles().len() as u32)
            .filter(|&index| scene.obstacles()[index as usize].aabb().intersects(&query))
            .collect()
    }

    fn random_scene(rng: &mut ChaCha8Rng, count: usize) -> Scene {
        Scene::new((0..count).map(|_| {
            let centre = random_point(rng, 10.0);
            Obstacle::ball(centre, rng.random_range(0.05..1.5)).unwrap()
        }))
    }

    #[test]
    fn boxes_meet_is_parrys_test() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..20_000 {
            // Coarse coordinates, so that touching faces and shared corners are common.
            let corner = |rng: &mut ChaCha8Rng| {
                Point::from(Vector::from_fn(|_, _| {
                    rng.random_range(-4..4) as Real * 0.5
                }))
            };
            let (a, b) = (corner(&mut rng), corner(&mut rng));
            let (c, d) = (corner(&mut rng), corner(&mut rng));
            let first = Aabb::new(a.inf(&b), a.sup(&b));
            let second = Aabb::new(c.inf(&d), c.sup(&d));
            assert_eq!(boxes_meet(&first, &second), first.intersects(&second));
        }
    }

    /// A cached query answers exactly what the uncached one and the brute force answer, for
    /// queries that wander off the cached region, jump, change radius, and switch between
    /// scenes (a cache filled from one scene must not answer for another; a clone may share),
    /// among them one so dense that regions are cut down to fit the cache.
    #[test]
    fn a_cached_query_is_never_stale() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        // Small scenes take the linear scan, large ones the tree.
        let scenes = [
            random_scene(&mut rng, 3),
            random_scene(&mut rng, 40),
            random_scene(&mut rng, 400),
            random_scene(&mut rng, 8000),
        ];
        let clone = scenes[2].clone();
        let mut cache = NearCache::default();
        let (mut cached, mut uncached) = (Vec::new(), Vec::new());
        let mut centre = Point::origin();
        let mut radius: Real = 0.3;
        let (mut hits, mut refills, mut nonempty, mut cut_down) = (0, 0, 0, 0);
        for step in 0..60_000 {
            let scene = match step / 500 % 5 {
                4 => &clone,
                k => {
                    &scenes[if rng.random_range(0..8) == 0 {
                        rng.random_range(0..4)
                    } else {
                        k
                    }]
                }
            };
            match rng.random_range(0..100) {
                0 => centre = random_point(&mut rng, 11.0),
                1 => radius = rng.random_range(0.01..2.0),
                _ => centre += Vector::from_fn(|_, _| rng.random_range(-0.1..0.1)),
            }
            let was_cached = cache.scene == scene.id
                && cache
                    .region()
                    .contains(&Aabb::from_half_extents(centre, Vector::repeat(radius)));
            scene.obstacles_near_cached(&centre, radius, &mut cache, &mut cached);
            scene.obstacles_near(&centre, radius, &mut uncached);
            assert_eq!(cached, uncached, "step {step}");
            assert_eq!(cached, brute_force(scene, &centre, radius), "step {step}");
            if was_cached {
                hits += 1;
            } else {
                refills += 1;
            }
            nonempty += usize::from(!cached.is_empty());
            cut_down += usize::from(cache.scene == scene.id && cache.margin < NEAR_CACHE_MARGIN);
        }
        // The test covers both paths and answers that are not empty.
        assert!(
            hits > 10_000 && refills > 1_000,
            "hits {hits}, refills {refills}"
        );
        assert!(nonempty > 5_000, "non-empty answers {nonempty}");
        assert!(cut_down > 1_000, "regions cut down to fit {cut_down}");
    }

    #[test]
    fn scenes_have_their_own_identity() {
        let first = Scene::default();
        let second = Scene::default();
        assert_ne!(first.id, second.id);
        assert_eq!(first.clone().id, first.id);
        assert_ne!(first.id, NearCache::default().scene);
    }
}
