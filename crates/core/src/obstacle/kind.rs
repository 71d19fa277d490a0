//! The kinds of shape ([`ObstacleKind`]) and their one name each.

/// Which kind of shape an [`Obstacle`](super::Obstacle) is.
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
    /// # use hypersnake2d::obstacle::ObstacleKind;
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

impl ObstacleKind {
    /// Every kind, in both dimensions (a kind of the other dimension's only is in the list).
    pub const ALL: [ObstacleKind; 8] = [
        ObstacleKind::Superquadric,
        ObstacleKind::Ball,
        ObstacleKind::Cuboid,
        ObstacleKind::Capsule,
        ObstacleKind::Cylinder,
        ObstacleKind::ConvexPolytope,
        ObstacleKind::TriangleMesh,
        ObstacleKind::Polygon,
    ];

    /// The kind of a name, as [`name`](Self::name) spells it; `"convex_hull"` (the scene files'
    /// name of a convex polytope before it had one name everywhere) is read as
    /// `"convex_polytope"`, so that older files still load.
    ///
    /// ```
    /// # use hypersnake2d::obstacle::ObstacleKind;
    /// assert_eq!(ObstacleKind::from_name("convex_hull"), Some(ObstacleKind::ConvexPolytope));
    /// assert_eq!(ObstacleKind::from_name("blob"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<ObstacleKind> {
        if name == "convex_hull" {
            return Some(ObstacleKind::ConvexPolytope);
        }
        ObstacleKind::ALL
            .into_iter()
            .find(|kind| kind.name() == name)
    }

    /// Whether this dimension has the kind (cylinders and meshes are 3D, polygons 2D).
    pub fn in_this_dimension(&self) -> bool {
        match self {
            ObstacleKind::Cylinder | ObstacleKind::TriangleMesh => cfg!(feature = "dim3"),
            ObstacleKind::Polygon => cfg!(feature = "dim2"),
            _ => true,
        }
    }
}
