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

mod axis;
mod ball;
mod boundary;
mod capsule;
mod checks;
mod convex_polytope;
mod cuboid;
#[cfg(feature = "dim3")]
mod cylinder;
#[cfg(feature = "dim2")]
mod polygon;
#[cfg(feature = "dim3")]
mod triangle_mesh;

use crate::error::Error;
use crate::math::parry::shape::{Ball, Capsule, Cuboid, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector, DIM};
use crate::superquadric::Superquadric;
#[cfg(feature = "dim3")]
use axis::radial;
use capsule::capsule_gauge;
use convex_polytope::Polytope;
use nalgebra::SMatrix;

#[cfg(feature = "dim2")]
use crate::math::parry::shape::Polyline;
#[cfg(feature = "dim3")]
use crate::math::parry::shape::{Cylinder, TriMesh};
#[cfg(feature = "dim2")]
use polygon::Polygon;
#[cfg(feature = "dim3")]
use triangle_mesh::Mesh;

/// Which kind of shape an [`Obstacle`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ObstacleKind {
    /// A superellipse (2D) or superellipsoid (3D), the paper's obstacles.
    Superquadric,
    /// A disc (2D) or ball (3D).
    Ball,
    /// A rectangle (2D) or box (3D).
    Cuboid,
    /// The points within a radius of a segment (a stadium in 2D).
    Capsule,
    /// A solid circular cylinder (3D only).
    Cylinder,
    /// The convex hull of a set of points: a convex polygon (2D) or polyhedron (3D).
    ConvexPolytope,
    /// A closed, consistently oriented triangle mesh, taken as the solid it bounds (3D only).
    TriangleMesh,
    /// A simple polygon, not necessarily convex, taken as the area it bounds (2D only).
    Polygon,
}

impl ObstacleKind {
    /// The kind's name as the scene files and the Python package spell it.
    ///
    /// ```
    /// # use hypersnake2d::ObstacleKind;
    /// assert_eq!(ObstacleKind::ConvexPolytope.name(), "convex_polytope");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            ObstacleKind::Superquadric => "superquadric",
            ObstacleKind::Ball => "ball",
            ObstacleKind::Cuboid => "cuboid",
            ObstacleKind::Capsule => "capsule",
            ObstacleKind::Cylinder => "cylinder",
            ObstacleKind::ConvexPolytope => "convex_polytope",
            ObstacleKind::TriangleMesh => "triangle_mesh",
            ObstacleKind::Polygon => "polygon",
        }
    }
}

#[derive(Clone, Debug)]
enum Shape {
    Superquadric(Superquadric),
    Ball(Ball),
    Cuboid(Cuboid),
    Capsule(Capsule),
    #[cfg(feature = "dim3")]
    Cylinder(Cylinder),
    Polytope(Box<Polytope>),
    #[cfg(feature = "dim3")]
    Mesh(Box<Mesh>),
    #[cfg(feature = "dim2")]
    Polygon(Box<Polygon>),
}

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
    pose: Isometry,
    rotation_matrix: SMatrix<Real, DIM, DIM>,
    shape: Shape,
    inradius: Real,
    aabb: Aabb,
}

impl From<Superquadric> for Obstacle {
    fn from(superquadric: Superquadric) -> Self {
        Obstacle {
            pose: *superquadric.pose(),
            rotation_matrix: superquadric
                .pose()
                .rotation
                .to_rotation_matrix()
                .into_inner(),
            inradius: superquadric.inradius(),
            aabb: superquadric.aabb(),
            shape: Shape::Superquadric(superquadric),
        }
    }
}

impl PartialEq for Obstacle {
    fn eq(&self, other: &Self) -> bool {
        if self.pose != other.pose {
            return false;
        }
        match (&self.shape, &other.shape) {
            (Shape::Superquadric(a), Shape::Superquadric(b)) => a == b,
            (Shape::Ball(a), Shape::Ball(b)) => a.radius == b.radius,
            (Shape::Cuboid(a), Shape::Cuboid(b)) => a.half_extents == b.half_extents,
            (Shape::Capsule(a), Shape::Capsule(b)) => {
                a.segment.a == b.segment.a && a.segment.b == b.segment.b && a.radius == b.radius
            }
            #[cfg(feature = "dim3")]
            (Shape::Cylinder(a), Shape::Cylinder(b)) => {
                a.half_height == b.half_height && a.radius == b.radius
            }
            (Shape::Polytope(a), Shape::Polytope(b)) => a.hull.points() == b.hull.points(),
            #[cfg(feature = "dim2")]
            (Shape::Polygon(a), Shape::Polygon(b)) => {
                a.boundary.vertices() == b.boundary.vertices()
            }
            #[cfg(feature = "dim3")]
            (Shape::Mesh(a), Shape::Mesh(b)) => {
                a.mesh.vertices() == b.mesh.vertices() && a.mesh.indices() == b.mesh.indices()
            }
            _ => false,
        }
    }
}

impl Obstacle {
    fn from_shape(pose: Isometry, shape: Shape, inradius: Real) -> Self {
        let aabb = match &shape {
            Shape::Superquadric(s) => s.aabb(),
            Shape::Ball(s) => s.compute_aabb(&pose),
            Shape::Cuboid(s) => s.compute_aabb(&pose),
            Shape::Capsule(s) => s.compute_aabb(&pose),
            #[cfg(feature = "dim3")]
            Shape::Cylinder(s) => s.compute_aabb(&pose),
            Shape::Polytope(s) => s.hull.compute_aabb(&pose),
            #[cfg(feature = "dim3")]
            Shape::Mesh(s) => s.mesh.compute_aabb(&pose),
            #[cfg(feature = "dim2")]
            Shape::Polygon(s) => s.boundary.aabb(&pose),
        };
        Obstacle {
            pose,
            rotation_matrix: pose.rotation.to_rotation_matrix().into_inner(),
            shape,
            inradius,
            aabb,
        }
    }

    /// Which shape this is.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, ObstacleKind, Point};
    /// let rod = Obstacle::capsule(Point::origin(), Point::new(1.0, 0.0), 0.1).unwrap();
    /// assert_eq!(rod.kind(), ObstacleKind::Capsule);
    /// assert!(rod.is_convex());
    /// ```
    pub fn kind(&self) -> ObstacleKind {
        match &self.shape {
            Shape::Superquadric(_) => ObstacleKind::Superquadric,
            Shape::Ball(_) => ObstacleKind::Ball,
            Shape::Cuboid(_) => ObstacleKind::Cuboid,
            Shape::Capsule(_) => ObstacleKind::Capsule,
            #[cfg(feature = "dim3")]
            Shape::Cylinder(_) => ObstacleKind::Cylinder,
            Shape::Polytope(_) => ObstacleKind::ConvexPolytope,
            #[cfg(feature = "dim3")]
            Shape::Mesh(_) => ObstacleKind::TriangleMesh,
            #[cfg(feature = "dim2")]
            Shape::Polygon(_) => ObstacleKind::Polygon,
        }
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
            Shape::Superquadric(superquadric) => Some(superquadric),
            _ => None,
        }
    }

    /// Whether the shape is convex (every kind but the triangle mesh). The link step's
    /// guarantees of the nearest clear direction rest on convexity; on a mesh the direction
    /// found is clear, but may not be the nearest one.
    pub fn is_convex(&self) -> bool {
        #[cfg(feature = "dim3")]
        if let Shape::Mesh(_) = self.shape {
            return false;
        }
        #[cfg(feature = "dim2")]
        if let Shape::Polygon(_) = self.shape {
            return false;
        }
        true
    }

    /// The obstacle's pose: its frame's rotation, then the translation to its centre.
    pub fn pose(&self) -> &Isometry {
        &self.pose
    }

    /// The obstacle's centre (the origin of its frame).
    pub fn centre(&self) -> Point {
        self.pose.translation.vector.into()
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
        self.inradius
    }

    /// An axis-aligned box that contains the obstacle.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    #[inline]
    fn local_vector(&self, world: &Vector) -> Vector {
        self.rotation_matrix.tr_mul(world)
    }

    #[inline]
    fn local_point(&self, point: &Point) -> Vector {
        self.local_vector(&(point.coords - self.pose.translation.vector))
    }

    /// The gauge `g` at a point: < 1 inside, 1 on the surface, > 1 outside (module docs).
    #[inline]
    pub fn gauge(&self, point: &Point) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.gauge(point),
            _ => self.gauge_and_gradient(point).0,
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
        if let Shape::Superquadric(s) = &self.shape {
            return s.gauge_and_gradient(point);
        }
        #[cfg(feature = "dim3")]
        if let Shape::Mesh(mesh) = &self.shape {
            return self.mesh_gauge(mesh, point);
        }
        #[cfg(feature = "dim2")]
        if let Shape::Polygon(polygon) = &self.shape {
            return self.polygon_gauge(polygon, point);
        }
        let (gauge, local_gradient) = self.local_gauge(&self.local_point(point));
        (gauge, self.rotation_matrix * local_gradient)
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
            Shape::Superquadric(s) => s.gauge_of_direction(direction),
            #[cfg(feature = "dim3")]
            Shape::Mesh(_) => Real::INFINITY,
            #[cfg(feature = "dim2")]
            Shape::Polygon(_) => Real::INFINITY,
            Shape::Polytope(_) => {
                let local = self.local_vector(direction);
                self.local_gauge(&local).0.max(self.local_gauge(&-local).0)
            }
            _ => self.local_gauge(&self.local_vector(direction)).0,
        }
    }

    /// An upper bound on [`gauge_of_direction`](Self::gauge_of_direction), cheaper for a
    /// superquadric (no `powf`, see `Superquadric::gauge_of_direction_bound`); the gauge itself
    /// for the other shapes, whose gauges are cheap already.
    #[inline]
    pub(crate) fn gauge_of_direction_bound(&self, direction: &Vector) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.gauge_of_direction_bound(direction),
            _ => self.gauge_of_direction(direction),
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
        if !self.is_convex() {
            return None;
        }
        let gauge = match &self.shape {
            Shape::Superquadric(s) => s.gauge_of_direction(direction),
            _ => self.local_gauge(&self.local_vector(direction)).0,
        };
        (gauge > 0.0 && gauge.is_finite()).then(|| self.centre() + direction / gauge)
    }

    /// The Minkowski gauge of a convex, non-superquadric shape at a point in its frame, and
    /// its gradient in that frame.
    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        match &self.shape {
            Shape::Ball(ball) => {
                let norm = local.norm();
                if norm > 0.0 {
                    (norm / ball.radius, local / (norm * ball.radius))
                } else {
                    (0.0, Vector::zeros())
                }
            }
            Shape::Cuboid(cuboid) => {
                let mut best = (0.0, Vector::zeros());
                for i in 0..DIM {
                    let value = local[i].abs() / cuboid.half_extents[i];
                    if value > best.0 {
                        let mut gradient = Vector::zeros();
                        gradient[i] = (1.0 / cuboid.half_extents[i]).copysign(local[i]);
                        best = (value, gradient);
                    }
                }
                best
            }
            Shape::Capsule(capsule) => capsule_gauge(local, capsule.half_height(), capsule.radius),
            #[cfg(feature = "dim3")]
            Shape::Cylinder(cylinder) => {
                let (distance, away) = radial(local);
                let across = distance / cylinder.radius;
                let along = local.y.abs() / cylinder.half_height;
                if across >= along {
                    (across, away / cylinder.radius)
                } else {
                    (
                        along,
                        Vector::y() * (1.0 / cylinder.half_height).copysign(local.y),
                    )
                }
            }
            Shape::Polytope(polytope) => {
                let mut best = (Real::NEG_INFINITY, Vector::zeros());
                for scaled_normal in &polytope.scaled_normals {
                    let value = scaled_normal.dot(local);
                    if value > best.0 {
                        best = (value, *scaled_normal);
                    }
                }
                if best.0 <= 0.0 {
                    (0.0, Vector::zeros())
                } else {
                    best
                }
            }
            Shape::Superquadric(_) => unreachable!("superquadrics have their own gauge"),
            #[cfg(feature = "dim3")]
            Shape::Mesh(_) => unreachable!("a mesh has no Minkowski gauge"),
            #[cfg(feature = "dim2")]
            Shape::Polygon(_) => unreachable!("a polygon has no Minkowski gauge"),
        }
    }

    /// The support function `h(n) = max { n . x : x in the obstacle }` in world coordinates.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, Vector};
    /// let rod = Obstacle::capsule(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 0.5).unwrap();
    /// assert!((rod.support_function(&Vector::new(1.0, 0.0)) - 4.5).abs() < 1e-12);
    /// ```
    pub fn support_function(&self, direction: &Vector) -> Real {
        direction.dot(&self.pose.translation.vector)
            + self.local_support_value(&self.local_vector(direction))
    }

    /// The support function in the obstacle's frame.
    #[inline]
    pub(crate) fn local_support_value(&self, direction: &Vector) -> Real {
        match &self.shape {
            Shape::Superquadric(s) => s.local_support(direction).0,
            // `|n| r`: parry's support point divides by `|n|`, NaN for n = 0, and 0 where `|n|`
            // overflows.
            Shape::Ball(_) => self.local_smooth_support(direction).0,
            _ => direction.dot(&self.local_support_point(direction).coords),
        }
    }

    /// The support function and support point together, in the obstacle's frame, for the
    /// shapes whose support point moves smoothly with the direction (superquadrics and balls,
    /// [`has_smooth_support`](Self::has_smooth_support)); NaN for the others.
    #[inline]
    pub(crate) fn local_smooth_support(&self, direction: &Vector) -> (Real, Vector) {
        match &self.shape {
            Shape::Superquadric(s) => s.local_support(direction),
            Shape::Ball(ball) => {
                let mut norm = direction.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    // Squared, the components over- or underflowed: scaled by the largest.
                    let largest = direction.amax();
                    if largest > 0.0 && largest.is_finite() {
                        norm = largest * (direction / largest).norm();
                    }
                }
                let point = if norm > 0.0 {
                    direction * (ball.radius / norm)
                } else {
                    Vector::zeros()
                };
                (norm * ball.radius, point)
            }
            _ => (Real::NAN, Vector::repeat(Real::NAN)),
        }
    }

    /// The gauge and its gradient at a point in the obstacle's frame, for the shapes of
    /// [`local_smooth_support`](Self::local_smooth_support) (NaN for the others).
    #[inline]
    pub(crate) fn local_smooth_gauge(&self, local: &Vector) -> (Real, Vector) {
        match &self.shape {
            Shape::Superquadric(s) => s.local_gauge_and_gradient(local),
            Shape::Ball(ball) => {
                let norm = local.norm();
                let gradient = if norm > 0.0 {
                    local / (norm * ball.radius)
                } else {
                    Vector::zeros()
                };
                (norm / ball.radius, gradient)
            }
            _ => (Real::NAN, Vector::repeat(Real::NAN)),
        }
    }

    /// Whether [`local_smooth_support`](Self::local_smooth_support) and
    /// [`local_smooth_gauge`](Self::local_smooth_gauge) answer for this obstacle.
    #[inline]
    pub(crate) fn has_smooth_support(&self) -> bool {
        matches!(self.shape, Shape::Superquadric(_) | Shape::Ball(_))
    }

    /// The polygon's boundary, in the obstacle's frame, if this obstacle is one.
    #[cfg(feature = "dim2")]
    pub(crate) fn as_polygon(&self) -> Option<&Polyline> {
        match &self.shape {
            Shape::Polygon(polygon) => Some(&polygon.boundary),
            _ => None,
        }
    }

    /// The mesh, in the obstacle's frame, if this obstacle is one.
    #[cfg(feature = "dim3")]
    pub(crate) fn as_mesh(&self) -> Option<&TriMesh> {
        match &self.shape {
            Shape::Mesh(mesh) => Some(&mesh.mesh),
            _ => None,
        }
    }
}

/// parry's support map: the obstacle's furthest point in a direction, in its own frame (for a
/// mesh, of its convex hull: GJK on a mesh goes triangle by triangle instead).
impl SupportMap for Obstacle {
    #[inline]
    fn local_support_point(&self, direction: &Vector) -> Point {
        match &self.shape {
            Shape::Superquadric(s) => s.local_support_point(direction),
            Shape::Ball(s) => s.local_support_point(direction),
            Shape::Cuboid(s) => s.local_support_point(direction),
            Shape::Capsule(s) => s.local_support_point(direction),
            #[cfg(feature = "dim3")]
            Shape::Cylinder(s) => s.local_support_point(direction),
            Shape::Polytope(s) => s.hull.local_support_point(direction),
            #[cfg(feature = "dim2")]
            Shape::Polygon(s) => s
                .boundary
                .vertices()
                .iter()
                .copied()
                .max_by(|a, b| {
                    direction
                        .dot(&a.coords)
                        .total_cmp(&direction.dot(&b.coords))
                })
                .unwrap_or_else(Point::origin),
            #[cfg(feature = "dim3")]
            Shape::Mesh(s) => s
                .mesh
                .vertices()
                .iter()
                .copied()
                .max_by(|a, b| {
                    direction
                        .dot(&a.coords)
                        .total_cmp(&direction.dot(&b.coords))
                })
                .unwrap_or_else(Point::origin),
        }
    }
}

#[cfg(test)]
mod tests;
