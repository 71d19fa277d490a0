//! Obstacles of every shape behind one type: the paper's superquadrics, and parry's ball,
//! cuboid, capsule, cylinder (3D), convex polygon / polyhedron, a closed triangle mesh taken as
//! a solid (3D) and a simple polygon taken as an area (2D).
//!
//! The link step asks every obstacle the same questions (DESIGN §2):
//! - a **gauge** `g` (< 1 inside, 1 on the surface, > 1 outside) and its gradient. For a convex
//!   shape `K` about its centre `c` this is the Minkowski gauge `g(x) = min { t >= 0 : x in c +
//!   t (K - c) }`, in closed form per shape; it is sublinear (subadditive, positively
//!   homogeneous), which is what the link step's certified walk needs. A mesh or a polygon is not
//!   convex and has no gauge: there `g = 1 + sd / s`, with `sd` the signed Euclidean distance
//!   to the boundary (negative inside) and `s` its [`Obstacle::inradius`].
//! - an **inradius** `r`: `1 / r` bounds `|grad g|`, so a point of gauge `g < 1` lies at least
//!   `(1 - g) r` inside;
//! - a **support map** for parry's GJK (the whole-body rule);
//! - a bounding box for the broad phase.
//!
//! Each shape is a file that implements those questions (the `Shape` trait of `shape.rs`) and
//! the shape's validating constructor; `shape.rs` lists the shapes once, in `AnyShape`, which
//! [`Obstacle`] dispatches on. A new shape is a new file, a variant of `AnyShape` (and of its
//! `dispatch!`) and of [`ObstacleKind`].

mod axis;
mod ball;
mod boundary;
mod capsule;
mod checks;
mod convex_polytope;
mod coordinates;
mod cuboid;
#[cfg(feature = "dim3")]
mod cylinder;
mod kind;
#[cfg(feature = "dim2")]
mod polygon;
mod rotation;
mod shape;
mod spec;
mod superquadric;
#[cfg(feature = "dim3")]
mod triangle_mesh;

pub use crate::superquadric::Superquadric;
pub use kind::ObstacleKind;
pub use spec::*;

use crate::math::parry::shape::SupportMap;
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use shape::{dispatch, AnyShape, Frame, Shape};
use std::sync::Arc;

#[cfg(feature = "dim2")]
use crate::math::parry::shape::Polyline;
#[cfg(feature = "dim3")]
use crate::math::parry::shape::TriMesh;

/// An obstacle: any of the shapes of [`ObstacleKind`] with a pose. What a [`Scene`](crate::Scene)
/// holds; a [`Superquadric`] converts into one with `into()`.
///
/// ```
/// # use hypersnake2d::{Obstacle, Point};
/// let post = Obstacle::ball(Point::new(2.0, 0.0), 0.5).unwrap();
/// assert!(post.contains(&Point::new(2.2, 0.0)));
/// // The gauge: 1 on the surface, homogeneous about the centre.
/// assert!((post.gauge(&Point::new(3.0, 0.0)) - 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct Obstacle {
    frame: Frame,
    shape: AnyShape,
    aabb: Aabb,
    /// What it was made from.
    spec: Arc<ShapeSpec>,
}

impl PartialEq for Obstacle {
    fn eq(&self, other: &Self) -> bool {
        self.frame.pose == other.frame.pose && self.shape == other.shape
    }
}

impl Obstacle {
    fn from_shape(pose: Isometry, shape: AnyShape, inradius: Real, spec: ShapeSpec) -> Self {
        let aabb = dispatch!(&shape, s => Shape::aabb(s, &pose));
        Obstacle {
            frame: Frame::new(pose, inradius),
            shape,
            aabb,
            spec: Arc::new(spec),
        }
    }

    /// The same obstacle, recorded as made from `spec` (which must describe it).
    fn with_spec(mut self, spec: ShapeSpec) -> Self {
        self.spec = Arc::new(spec);
        self
    }

    /// What the obstacle was made from: its kind and parameters as given, which
    /// [`ShapeSpec::build`] makes into this obstacle again, bit for bit. An obstacle made from a
    /// pose or a [`Superquadric`] keeps its rotation exactly (as `unit_complex` / `unit_quaternion`).
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point};
    /// let post = Obstacle::ball(Point::new(2.0, 0.0), 0.5).unwrap();
    /// assert_eq!(post.spec().build().unwrap(), post);
    /// ```
    pub fn spec(&self) -> &ShapeSpec {
        &self.spec
    }

    /// Which shape this is.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, obstacle::ObstacleKind};
    /// let rod = Obstacle::capsule(Point::origin(), Point::new(1.0, 0.0), 0.1).unwrap();
    /// assert_eq!(rod.kind(), ObstacleKind::Capsule);
    /// assert!(rod.is_convex());
    /// ```
    pub fn kind(&self) -> ObstacleKind {
        dispatch!(&self.shape, s => Shape::kind(s))
    }

    /// The superquadric, if this obstacle is one.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Superquadric};
    /// let disc = Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap();
    /// let obstacle: Obstacle = disc.into();
    /// assert_eq!(obstacle.as_superquadric(), Some(&disc));
    /// ```
    pub fn as_superquadric(&self) -> Option<&Superquadric> {
        match &self.shape {
            AnyShape::Superquadric(superquadric) => Some(superquadric),
            _ => None,
        }
    }

    /// Whether the shape is convex (every kind but the triangle mesh and the polygon). The
    /// link step's guarantees of the nearest clear direction rest on convexity; on a mesh the
    /// direction found is clear, but may not be the nearest one.
    #[inline]
    pub fn is_convex(&self) -> bool {
        dispatch!(&self.shape, s => Shape::is_convex(s))
    }

    /// The obstacle's pose: its frame's rotation, then the translation to its centre.
    pub fn pose(&self) -> &Isometry {
        &self.frame.pose
    }

    /// The obstacle's centre (the origin of its frame).
    pub fn centre(&self) -> Point {
        self.frame.pose.translation.vector.into()
    }

    /// A length `r` such that `1 / r` bounds the gauge's gradient: for a convex shape the
    /// radius of a ball about the centre that lies inside; for a mesh the half-thickness of
    /// its thinnest wall, as ray casts inward from every vertex and facet centre find it.
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Obstacle, Vector};
    /// let plank = Obstacle::cuboid(Isometry::identity(), Vector::new(2.0, 0.25)).unwrap();
    /// assert_eq!(plank.inradius(), 0.25);
    /// assert_eq!(plank.aabb().maxs.x, 2.0);
    /// ```
    pub fn inradius(&self) -> Real {
        self.frame.inradius
    }

    /// An axis-aligned box that contains the obstacle.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// The gauge `g` at a point: < 1 inside, 1 on the surface, > 1 outside (module docs).
    // This and the next three: the link step's inner loops. The superquadric's answer is
    // inlined, the other shapes' are one call (`AnyShape`'s), as inlining them all would crowd
    // the paper's shape out of its callers.
    #[inline]
    pub fn gauge(&self, point: &Point) -> Real {
        match &self.shape {
            AnyShape::Superquadric(s) => Shape::gauge(s, &self.frame, point),
            _ => self.shape.gauge(&self.frame, point),
        }
    }

    /// The clearance `g - 1` of a point: negative inside, zero on the surface.
    #[inline]
    pub fn clearance(&self, point: &Point) -> Real {
        self.gauge(point) - 1.0
    }

    /// Whether the point lies strictly inside the obstacle (`g < 1`).
    #[inline]
    pub fn contains(&self, point: &Point) -> bool {
        self.gauge(point) < 1.0
    }

    /// The gauge and its gradient with respect to the point, in world coordinates (zero,
    /// never NaN, where the gauge is not differentiable at the centre).
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Obstacle, Point, Vector};
    /// let block = Obstacle::cuboid(Isometry::identity(), Vector::new(2.0, 1.0)).unwrap();
    /// let (gauge, gradient) = block.gauge_and_gradient(&Point::new(4.0, 1.0));
    /// assert_eq!(gauge, 2.0);
    /// assert_eq!(gradient, Vector::new(0.5, 0.0));
    /// ```
    #[inline]
    pub fn gauge_and_gradient(&self, point: &Point) -> (Real, Vector) {
        match &self.shape {
            AnyShape::Superquadric(s) => Shape::gauge_and_gradient(s, &self.frame, point),
            _ => self.shape.gauge_and_gradient(&self.frame, point),
        }
    }

    /// A bound on how much a displacement can raise the gauge: for a convex shape the larger
    /// of the gauges of `c + direction` and `c - direction` (the shape's norm of `direction`
    /// when it is symmetric), so that `g(x + d) <= g(x) + gauge_of_direction(d)` whichever way
    /// `d` points. Infinite for a mesh, which has no such bound.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let post = Obstacle::ball(Point::new(5.0, 5.0), 2.0).unwrap();
    /// assert_eq!(post.gauge_of_direction(&Vector::new(1.0, 0.0)), 0.5);
    /// ```
    #[inline]
    pub fn gauge_of_direction(&self, direction: &Vector) -> Real {
        match &self.shape {
            AnyShape::Superquadric(s) => Shape::gauge_of_direction(s, &self.frame, direction),
            _ => self.shape.gauge_of_direction(&self.frame, direction),
        }
    }

    /// An upper bound on [`gauge_of_direction`](Self::gauge_of_direction), cheaper for a
    /// superquadric (no `powf`, see `Superquadric::gauge_of_direction_bound`); the gauge itself
    /// for the other shapes, whose gauges are cheap already.
    #[inline]
    pub(crate) fn gauge_of_direction_bound(&self, direction: &Vector) -> Real {
        match &self.shape {
            AnyShape::Superquadric(s) => Shape::gauge_of_direction_bound(s, &self.frame, direction),
            _ => self.shape.gauge_of_direction_bound(&self.frame, direction),
        }
    }

    /// Where the ray from the centre along `direction` leaves a convex obstacle (its surface
    /// point in that direction); `None` for a mesh or a zero direction. For drawing.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let post = Obstacle::ball(Point::new(1.0, 0.0), 2.0).unwrap();
    /// let point = post.surface_point(&Vector::new(0.0, 5.0)).unwrap();
    /// assert!((point - Point::new(1.0, 2.0)).norm() < 1e-15);
    /// ```
    pub fn surface_point(&self, direction: &Vector) -> Option<Point> {
        let gauge =
            dispatch!(&self.shape, s => Shape::displacement_gauge(s, &self.frame, direction))?;
        (gauge > 0.0 && gauge.is_finite()).then(|| self.centre() + direction / gauge)
    }

    /// The support function `h(n) = max { n . x : x in the obstacle }` in world coordinates.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let rod = Obstacle::capsule(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 0.5).unwrap();
    /// assert!((rod.support_function(&Vector::new(1.0, 0.0)) - 4.5).abs() < 1e-12);
    /// ```
    pub fn support_function(&self, direction: &Vector) -> Real {
        direction.dot(&self.frame.pose.translation.vector)
            + self.local_support_value(&self.frame.local_vector(direction))
    }

    /// The support function in the obstacle's frame.
    #[inline]
    pub(crate) fn local_support_value(&self, direction: &Vector) -> Real {
        dispatch!(&self.shape, s => Shape::support_value(s, direction))
    }

    /// The support function and support point together, in the obstacle's frame, for the
    /// shapes whose support point moves smoothly with the direction (superquadrics and balls,
    /// [`has_smooth_support`](Self::has_smooth_support)); NaN for the others.
    #[inline]
    pub(crate) fn local_smooth_support(&self, direction: &Vector) -> (Real, Vector) {
        dispatch!(&self.shape, s => Shape::smooth_support(s, direction))
    }

    /// The gauge and its gradient at a point in the obstacle's frame, for the shapes of
    /// [`local_smooth_support`](Self::local_smooth_support) (NaN for the others).
    #[inline]
    pub(crate) fn local_smooth_gauge(&self, local: &Vector) -> (Real, Vector) {
        dispatch!(&self.shape, s => Shape::smooth_gauge(s, local))
    }

    /// Whether [`local_smooth_support`](Self::local_smooth_support) and
    /// [`local_smooth_gauge`](Self::local_smooth_gauge) answer for this obstacle.
    #[inline]
    pub(crate) fn has_smooth_support(&self) -> bool {
        dispatch!(&self.shape, s => Shape::has_smooth_support(s))
    }

    /// The polygon's boundary, in the obstacle's frame, if this obstacle is one.
    #[cfg(feature = "dim2")]
    pub(crate) fn as_polygon(&self) -> Option<&Polyline> {
        match &self.shape {
            AnyShape::Polygon(polygon) => Some(&polygon.boundary),
            _ => None,
        }
    }

    /// The capsule, in the obstacle's frame, if this obstacle is one.
    pub(crate) fn as_capsule(&self) -> Option<&crate::math::parry::shape::Capsule> {
        match &self.shape {
            AnyShape::Capsule(capsule) => Some(capsule),
            _ => None,
        }
    }

    /// The centre and radius, if this obstacle is a ball: a [`Obstacle::ball`], or a
    /// superquadric with every exponent 1 and equal semi-axes (the same set).
    #[cfg(feature = "dim3")]
    pub(crate) fn as_ball(&self) -> Option<(Point, Real)> {
        match &self.shape {
            AnyShape::Ball(ball) => Some((self.frame.pose.translation.vector.into(), ball.radius)),
            AnyShape::Superquadric(s) => {
                let axes = s.semi_axes();
                let round =
                    s.exponents().iter().all(|&e| e == 1.0) && axes.iter().all(|&a| a == axes[0]);
                round.then(|| (s.centre(), axes[0]))
            }
            _ => None,
        }
    }

    /// The mesh, in the obstacle's frame, if this obstacle is one.
    #[cfg(feature = "dim3")]
    pub(crate) fn as_mesh(&self) -> Option<&TriMesh> {
        match &self.shape {
            AnyShape::TriangleMesh(mesh) => Some(&mesh.mesh),
            _ => None,
        }
    }
}

/// parry's support map: the obstacle's furthest point in a direction, in its own frame (for a
/// mesh, of its convex hull: GJK on a mesh goes triangle by triangle instead).
impl SupportMap for Obstacle {
    #[inline]
    fn local_support_point(&self, direction: &Vector) -> Point {
        dispatch!(&self.shape, s => Shape::support_point(s, direction))
    }
}

#[cfg(test)]
mod tests;
