"""Type stubs of the Rust extension ``hypersnake._core`` (hand-written; checked by
``python -m mypy.stubtest hypersnake._core``)."""

import os
from typing import (
    IO,
    Any,
    Callable,
    Dict,
    Iterable,
    List,
    Literal,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    Union,
    final,
    overload,
)

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import disjoint_base

__version__: str
__all__ = [
    "__version__",
    "HypersnakeError",
    "InvalidInputError",
    "HeadInsideObstacleError",
    "InfeasibleLinkStepError",
    "SolverError",
    "TooLargeError",
    "Interrupted",
    "MAX_SCENE_FILE_BYTES",
    "Obstacle",
    "Ball",
    "Cuboid",
    "Capsule",
    "Cylinder",
    "ConvexPolytope",
    "TriangleMesh",
    "Polygon",
    "_restore_shape",
    "Superellipse",
    "Superellipsoid",
    "LinkStepSettings",
    "StepReport",
    "Scene",
    "Chain",
    "_restore_obstacle",
    "_restore_chain",
    "Trajectory",
    "simulate",
    "simulate_batch",
    "paper_experiment_2d",
    "paper_experiment_3d",
    "parse_scene_file",
    "load_scene_file",
    "_scene_file_name",
    "_read_scene_file",
    "rounded_polyline",
    "_rust_simulate_seconds",
    "_rust_paper_positions",
    "solve_link_step",
    "_time_link_steps",
    "JointAngles",
    "ReachReport",
    "FixedBaseChain",
    "tractrix_end",
    "_restore_fixed_base",
    "_restore_joint_angles_2d",
]

_Follow = Literal["projection", "exact_tractrix"]
_ReachStatus = Literal["reached", "out_of_reach", "not_converged"]
_Clearance = Literal["body", "joints"]
_ObstacleKind = Literal[
    "superquadric",
    "ball",
    "cuboid",
    "capsule",
    "cylinder",
    "convex_polytope",
    "triangle_mesh",
    "polygon",
]

_Experiment = Tuple["Scene", "Chain", NDArray[np.float64]]

class HypersnakeError(Exception):
    """Base class of every error the package raises.

    Attributes (``None`` where they do not apply):

    - ``step``: the step (1 for the first head-path point) at which the simulation stopped;
    - ``link``: the link (0 at the head);
    - ``obstacle``: the obstacle involved (the first of ``obstacles`` for an infeasible step);
    - ``obstacles``: all the obstacles involved, for an infeasible link step;
    - ``joint``: the joint (0 at the head) of an initial chain that lies inside an obstacle;
    - ``partial``: the :class:`Trajectory` of the steps completed before the error;
    - ``job``: the index of the failed job, for :func:`simulate_batch`.

    >>> import hypersnake as hs
    >>> try:
    ...     hs.Superellipse([0, 0], [1, 1], exponent=2.0)
    ... except hs.HypersnakeError as error:
    ...     print(type(error).__name__, isinstance(error, ValueError))
    InvalidInputError True
    """
    step: Optional[int]
    link: Optional[int]
    obstacle: Optional[int]
    obstacles: Optional[Tuple[int, ...]]
    joint: Optional[int]
    partial: Optional["Trajectory"]
    job: Optional[int]

class InvalidInputError(HypersnakeError, ValueError):
    """Invalid input: a parameter out of range, an array of the wrong shape, dtype or
    with non-finite values, an initial chain inside an obstacle, a bad scene file.
    Also a ``ValueError``. The message names the argument and what was expected.

    >>> import hypersnake as hs
    >>> try:
    ...     hs.Chain.from_points([[0.0, 0.0, 0.0, 0.0]])
    ... except hs.InvalidInputError as error:
    ...     print('points' in str(error))
    True
    """
class HeadInsideObstacleError(HypersnakeError):
    """The prescribed head position of step ``step`` lies inside obstacle ``obstacle``:
    the motion is impossible. ``partial`` holds the steps completed before it.

    >>> import hypersnake as hs
    >>> scene = hs.Scene([hs.Superellipse([2, 0], [0.5, 0.5], 1.0)])
    >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
    >>> try:
    ...     hs.simulate(scene, chain, [[0.1 * k, 0] for k in range(1, 31)])
    ... except hs.HeadInsideObstacleError as error:
    ...     print(error.step, error.obstacle, error.partial.steps)
    16 0 15
    """
class InfeasibleLinkStepError(HypersnakeError):
    """Every direction of link ``link`` is blocked at step ``step``: the joint in front
    sits in a pocket smaller than the link. ``obstacles`` lists the obstacles near the
    link (``obstacle`` is the first); ``partial`` holds the steps completed before it.

    >>> import hypersnake as hs
    >>> issubclass(hs.InfeasibleLinkStepError, hs.HypersnakeError)
    True
    """
class SolverError(HypersnakeError):
    """The link-step solver and its fallback both ran out of iterations at step ``step``,
    link ``link`` (a bug or a pathological scene: please report it). ``partial`` holds
    the steps completed before it.

    >>> import hypersnake as hs
    >>> issubclass(hs.SolverError, hs.HypersnakeError)
    True
    """
class TooLargeError(HypersnakeError, MemoryError):
    """A result too large to hold in memory (the trajectory of a long path for a long chain,
    say): checked before anything is allocated. Also a ``MemoryError``. The message names the
    argument and the bytes it would take.

    >>> import hypersnake as hs
    >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1e5, 10_000_000)
    >>> try:
    ...     hs.simulate(hs.Scene([], dim=2), chain, [[0.1 * k, 0.0] for k in range(1, 10_001)])
    ... except hs.TooLargeError as error:
    ...     print(isinstance(error, MemoryError), 'path' in str(error), error.partial.steps)
    True True 0
    """

class Interrupted(KeyboardInterrupt):
    """Ctrl-C (a ``KeyboardInterrupt`` from the signal handler) stopped a simulation, a batch, a
    chain step or a reach while it ran without the GIL. Also a ``KeyboardInterrupt`` (and not an
    ``Exception``, so that ``except Exception`` does not swallow it); the original interrupt is its
    ``__cause__``.

    - ``partial``: for :func:`simulate`, the :class:`Trajectory` of the steps completed before the
      interrupt (``step`` is the one under way, undone); for :func:`simulate_batch`, a list with,
      for each job, its trajectory so far (complete for the jobs that had finished) or the
      exception of a job that had failed; for :meth:`FixedBaseChain.reach_path`, the pair
      ``(positions, reports)`` of the targets reached for before it;
    - a chain step or reach that is interrupted is undone (the object is left as it was).

    >>> import hypersnake as hs
    >>> issubclass(hs.Interrupted, KeyboardInterrupt), issubclass(hs.Interrupted, Exception)
    (True, False)
    """
    step: Optional[int]
    link: Optional[int]
    obstacle: Optional[int]
    obstacles: Optional[Tuple[int, ...]]
    joint: Optional[int]
    partial: Any
    job: Optional[int]

MAX_SCENE_FILE_BYTES: int

@disjoint_base
class Obstacle:
    """An obstacle of any shape, in 2D or 3D: the base class of :class:`Superellipse`,
    :class:`Superellipsoid`, :class:`Ball`, :class:`Cuboid`, :class:`Capsule`,
    :class:`Cylinder`, :class:`ConvexPolytope`, :class:`TriangleMesh` and :class:`Polygon`. Not
    made directly;
    every obstacle is immutable, picklable (bit for bit), compared by value with ``==``, and
    any mix of them of one dimension makes a :class:`Scene`.

    Every obstacle answers the questions the link step asks (the same clearance constraint
    for every shape):

    - :meth:`gauge`: ``g`` < 1 inside, 1 on the surface, > 1 outside. For a convex shape about
      its ``centre`` this is the Minkowski gauge (``g(c + t (x - c)) = t g(x)``, in closed form
      per shape); a triangle mesh or a polygon, not convex, has ``g = 1 + sd / inradius``
      instead, with ``sd`` the signed distance to its surface (negative inside);
    - :attr:`inradius`: ``1 / inradius`` bounds the gauge's gradient;
    - :meth:`support`: the support function ``h(n) = max n . x`` over the obstacle (what GJK
      measures the whole-body clearance with);
    - :attr:`bounds`: an axis-aligned box holding it.

    Examples
    --------
    >>> import hypersnake as hs
    >>> shapes = [hs.Ball([0, 0], 1.0), hs.Cuboid([3, 0], [0.5, 1.0]), hs.Superellipse([6, 0], [1, 1], 0.5)]
    >>> all(isinstance(s, hs.Obstacle) for s in shapes), [s.kind for s in shapes]
    (True, ['ball', 'cuboid', 'superquadric'])
    >>> len(hs.Scene(shapes))
    3
    """
    @property
    def dim(self) -> int:
        """2 or 3."""
    @property
    def kind(self) -> _ObstacleKind:
        """The shape's name: ``"superquadric"``, ``"ball"``, ``"cuboid"``, ``"capsule"``,
        ``"cylinder"``, ``"convex_polytope"``, ``"triangle_mesh"`` or ``"polygon"`` (as scene
        files spell it).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Capsule([0, 0], [1, 0], 0.2).kind
        'capsule'
        """
    @property
    def centre(self) -> NDArray[np.float64]:
        """The centre (the origin of the obstacle's frame, which the gauge scales about), shape
        (dim,): a ball's or box's centre, the midpoint of a capsule's or cylinder's axis, the
        mean of a polytope's vertices, the centre of a mesh's bounding box.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Capsule([0, 0], [2, 0], 0.5).centre
        array([1., 0.])
        """
    @property
    def rotation_matrix(self) -> NDArray[np.float64]:
        """The rotation of the obstacle's frame as a (dim, dim) matrix (columns: its axes in
        world coordinates). A capsule's or cylinder's axis is its frame's y axis.

        Examples
        --------
        >>> import hypersnake as hs
        >>> import numpy as np
        >>> hs.Cuboid([0, 0], [1, 1], angle=np.pi / 2).rotation_matrix.round(12) + 0.0
        array([[ 0., -1.],
               [ 1.,  0.]])
        """
    @property
    def inradius(self) -> float:
        """A length ``r`` with ``|grad g| <= 1 / r``: for a convex shape the radius of a ball
        about the centre that lies inside it; for a mesh the half-thickness of its thinnest
        wall.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Cuboid([0, 0, 0], [1.0, 0.25, 2.0]).inradius
        0.25
        """
    @property
    def is_convex(self) -> bool:
        """Whether the shape is convex (every shape but :class:`TriangleMesh`).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Ball([0, 0, 0], 1.0).is_convex
        True
        """
    @property
    def bounds(self) -> NDArray[np.float64]:
        """An axis-aligned box holding the obstacle: ``[lower, upper]``, shape (2, dim).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Ball([1, 0], 0.5).bounds
        array([[ 0.5, -0.5],
               [ 1.5,  0.5]])
        """
    def gauge(self, points: ArrayLike) -> NDArray[np.float64]:
        """The gauge at each point: < 1 inside, 1 on the surface, > 1 outside (see the class docs).

        Parameters
        ----------
        points : array_like
            Shape (n, dim).

        Returns
        -------
        numpy.ndarray
            float64, shape (n,).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Ball([0, 0], 2.0).gauge([[3.0, 4.0], [1.0, 0.0]])
        array([2.5, 0.5])
        """
    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """The clearance ``g - 1`` at each point: negative inside, 0 on the surface.

        Parameters
        ----------
        points : array_like
            Shape (n, dim).

        Returns
        -------
        numpy.ndarray
            float64, shape (n,).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Ball([0, 0], 2.0).clearance([[3.0, 4.0]])
        array([1.5])
        """
    def contains(self, point: ArrayLike) -> bool:
        """Whether ``point`` lies strictly inside (``g < 1``).

        Parameters
        ----------
        point : array_like
            Shape (dim,).

        Returns
        -------
        bool

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Cuboid([0, 0], [1.0, 0.5]).contains([0.9, 0.4])
        True
        """
    def support(self, directions: ArrayLike) -> NDArray[np.float64]:
        """The support function ``h(n) = max { n . x : x in the obstacle }`` for each direction. For a
        mesh, that of its convex hull.

        Parameters
        ----------
        directions : array_like
            Shape (n, dim), any lengths.

        Returns
        -------
        numpy.ndarray
            float64, shape (n,).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Capsule([0, 0], [4, 0], 0.5).support([[1.0, 0.0], [0.0, 2.0]])
        array([4.5, 1. ])
        """
    def surface_points(self, directions: ArrayLike) -> NDArray[np.float64]:
        """Where the ray from :attr:`centre` along each direction leaves the obstacle: points of gauge
        1. Convex shapes only (a mesh raises :class:`InvalidInputError`: draw its triangles).

        Parameters
        ----------
        directions : array_like
            Shape (n, dim), non-zero.

        Returns
        -------
        numpy.ndarray
            float64, shape (n, dim).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Cuboid([0, 0], [2.0, 1.0]).surface_points([[1.0, 1.0], [0.0, -3.0]])
        array([[ 1.,  1.],
               [ 0., -1.]])
        """
    def boundary(self, resolution: int = 64) -> Any:
        """The obstacle's boundary, for drawing: parry's own tessellation of its ball, box, capsule or
        cylinder, the convex hull parry computes for a polytope, a polygon's or mesh's own vertices,
        and the paper's parametric form for a superquadric; in world coordinates.

        Parameters
        ----------
        resolution : int
            Points a full turn (3 to 4096) for the curved shapes.

        Returns
        -------
        numpy.ndarray or (numpy.ndarray, numpy.ndarray)
            2D: the vertices of a closed polygon, counter-clockwise, float64 (m, 2). 3D:
            ``(vertices, triangles)``, float64 (m, 3) and int64 (k, 3).

        Examples
        --------
        >>> import hypersnake as hs
        >>> disc = hs.Ball([1.0, 0.0], 0.5)
        >>> outline = disc.boundary(32)
        >>> outline.shape, bool(abs(disc.gauge(outline) - 1).max() < 1e-12)
        ((32, 2), True)
        >>> vertices, triangles = hs.Cuboid([0, 0, 0], [1, 2, 3]).boundary()
        >>> vertices.shape, triangles.shape
        ((8, 3), (12, 3))
        """
    def __reduce__(self) -> Tuple[Any, ...]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Superellipse(Obstacle):
    """A superellipse obstacle (2D), the paper's eq. (8):
    ``|x'/a1|^(2/eps) + |y'/a2|^(2/eps) <= 1`` in its own frame.

    Parameters
    ----------
    centre : array_like
        Shape (2,).
    semi_axes : array_like
        Shape (2,): ``[a1, a2]``, positive.
    exponent : float
        eps in (0, 1]: 1 is an ellipse, small values give a rounded rectangle.
    angle : float
        The rotation about ``centre``, radians.

    Raises
    ------
    InvalidInputError
        Naming the parameter that is out of range.

    Examples
    --------
    >>> import hypersnake as hs
    >>> block = hs.Superellipse(centre=[3.0, 0.0], semi_axes=[1.0, 0.5], exponent=0.2, angle=0.3)
    >>> block.contains([3.0, 0.1]), round(float(block.gauge([[5.0, 0.0]])[0]), 3) > 1
    (True, True)
    """
    def __new__(
        cls, centre: ArrayLike, semi_axes: ArrayLike, exponent: float, angle: float = 0.0
    ) -> "Superellipse": ...
    @property
    def semi_axes(self) -> NDArray[np.float64]:
        """The semi-axes ``[a1, a2]``, shape (2,)."""
    @property
    def exponent(self) -> float:
        """The exponent eps in (0, 1]."""
    @property
    def angle(self) -> float:
        """The rotation angle in radians."""

@final
class Superellipsoid(Obstacle):
    """A superellipsoid obstacle (3D), the paper's eq. (8):
    ``(|x'/a1|^(2/eps1) + |y'/a2|^(2/eps1))^(eps1/eps2) + |z'/a3|^(2/eps2) <= 1`` in its own frame.

    Parameters
    ----------
    centre : array_like
        Shape (3,).
    semi_axes : array_like
        Shape (3,): ``[a1, a2, a3]``, positive.
    exponents : array_like
        ``[eps1, eps2]``, each in (0, 1].
    rotation : array_like, optional
        A quaternion ``[w, x, y, z]`` (normalised) or a 3x3 rotation matrix; ``None``: no
        rotation.

    Raises
    ------
    InvalidInputError
        Naming the parameter that is out of range.

    Examples
    --------
    >>> import hypersnake as hs
    >>> cylinder = hs.Superellipsoid([0, 0, 5], [1, 1, 3], [1.0, 0.1])
    >>> cylinder.contains([0.0, 0.9, 7.5])
    True
    """
    def __new__(
        cls,
        centre: ArrayLike,
        semi_axes: ArrayLike,
        exponents: ArrayLike,
        rotation: Optional[ArrayLike] = None,
    ) -> "Superellipsoid": ...
    @property
    def semi_axes(self) -> NDArray[np.float64]:
        """The semi-axes ``[a1, a2, a3]``, shape (3,)."""
    @property
    def exponents(self) -> NDArray[np.float64]:
        """The exponents ``[eps1, eps2]``, shape (2,)."""
    @property
    def quaternion(self) -> NDArray[np.float64]:
        """The rotation as a unit quaternion ``[w, x, y, z]``, shape (4,)."""

@final
class Ball(Obstacle):
    """A disc (2D) or ball (3D). Its gauge is ``|x - c| / r``.

    Parameters
    ----------
    centre : array_like
        Shape (2,) or (3,); its length sets the dimension.
    radius : float
        Positive.

    Examples
    --------
    >>> import hypersnake as hs
    >>> post = hs.Ball(centre=[2.0, 0.0], radius=0.5)
    >>> post.contains([2.2, 0.0]), post.gauge([[3.0, 0.0]])
    (True, array([2.]))
    """
    def __new__(cls, centre: ArrayLike, radius: float) -> "Ball": ...
    @property
    def radius(self) -> float:
        """The radius.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Ball([0, 0, 0], 1.5).radius
        1.5
        """

@final
class Cuboid(Obstacle):
    """A rectangle (2D) or box (3D). Its gauge is ``max_i |(R^T (x - c))_i| / h_i``.

    Parameters
    ----------
    centre : array_like
        Shape (2,) or (3,); its length sets the dimension.
    half_extents : array_like
        Shape (dim,): the half-widths along the box's own axes, positive.
    angle : float, optional
        2D: the rotation in radians.
    rotation : array_like, optional
        3D: a quaternion ``[w, x, y, z]`` or a 3x3 rotation matrix, as for
        :class:`Superellipsoid` (``None``: no rotation).

    Examples
    --------
    >>> import hypersnake as hs
    >>> wall = hs.Cuboid(centre=[0.0, 2.0], half_extents=[3.0, 0.1], angle=0.0)
    >>> wall.contains([2.9, 2.05]), wall.contains([0.0, 2.2])
    (True, False)
    >>> hs.Cuboid([0, 0, 0], [1, 2, 3], rotation=[1, 0, 0, 0]).half_extents
    array([1., 2., 3.])
    """
    def __new__(
        cls,
        centre: ArrayLike,
        half_extents: ArrayLike,
        angle: Optional[float] = None,
        rotation: Optional[ArrayLike] = None,
    ) -> "Cuboid": ...
    @property
    def half_extents(self) -> NDArray[np.float64]:
        """The half-extents along the cuboid's own axes, shape (dim,)."""
    @property
    def angle(self) -> Optional[float]:
        """2D: the rotation angle in radians (``None`` in 3D).

        Examples
        --------
        >>> import hypersnake as hs
        >>> round(hs.Cuboid([0, 0], [1, 1], angle=0.5).angle, 12)
        0.5
        """
    @property
    def quaternion(self) -> Optional[NDArray[np.float64]]:
        """3D: the rotation as a unit quaternion ``[w, x, y, z]``, shape (4,) (``None`` in 2D).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Cuboid([0, 0, 0], [1, 1, 1]).quaternion
        array([1., 0., 0., 0.])
        """
    @property
    def corners(self) -> NDArray[np.float64]:
        """The corners, shape (4, 2) counter-clockwise in 2D or (8, 3) in 3D (corner ``k`` has
        sign ``+`` on axis ``i`` where bit ``i`` of ``k`` is set).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Cuboid([0, 0], [2.0, 1.0]).corners
        array([[-2., -1.],
               [ 2., -1.],
               [ 2.,  1.],
               [-2.,  1.]])
        """

@final
class Capsule(Obstacle):
    """The points within ``radius`` of the segment from ``start`` to ``end``: a stadium in 2D, a
    capsule in 3D (``start == end`` gives a ball). The obstacle of choice for a rod, a pipe or
    another body of the same kind.

    Parameters
    ----------
    start, end : array_like
        Shape (2,) or (3,) each: the ends of the axis.
    radius : float
        Positive.

    Examples
    --------
    >>> import hypersnake as hs
    >>> rod = hs.Capsule(start=[0.0, 0.0], end=[4.0, 0.0], radius=0.5)
    >>> rod.contains([4.4, 0.0]), float(rod.gauge([[2.0, 1.0]])[0])
    (True, 2.0)
    """
    def __new__(cls, start: ArrayLike, end: ArrayLike, radius: float) -> "Capsule": ...
    @property
    def start(self) -> NDArray[np.float64]:
        """One end of the axis, shape (dim,)."""
    @property
    def end(self) -> NDArray[np.float64]:
        """The other end of the axis, shape (dim,)."""
    @property
    def radius(self) -> float:
        """The radius about the axis.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Capsule([0, 0, 0], [0, 0, 1], 0.25).radius
        0.25
        """

@final
class Cylinder(Obstacle):
    """A solid circular cylinder (3D only).

    Parameters
    ----------
    start, end : array_like
        Shape (3,) each: the centres of its flat ends.
    radius : float
        Positive.

    Examples
    --------
    >>> import hypersnake as hs
    >>> pillar = hs.Cylinder(start=[0, 0, 0], end=[0, 0, 3], radius=0.5)
    >>> pillar.contains([0.4, 0.0, 2.9]), pillar.contains([0.4, 0.0, 3.1])
    (True, False)
    """
    def __new__(cls, start: ArrayLike, end: ArrayLike, radius: float) -> "Cylinder": ...
    @property
    def start(self) -> NDArray[np.float64]:
        """The centre of one flat end, shape (3,)."""
    @property
    def end(self) -> NDArray[np.float64]:
        """The centre of the other flat end, shape (3,)."""
    @property
    def radius(self) -> float:
        """The radius.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Cylinder([0, 0, 0], [0, 0, 1], 0.25).radius
        0.25
        """

@final
class ConvexPolytope(Obstacle):
    """The convex hull of a point set: a convex polygon (2D) or polyhedron (3D). Its centre is the
    mean of the hull's vertices.

    Parameters
    ----------
    points : array_like
        Shape (n, 2) or (n, 3): at least dim + 1 points not all on one line (2D) or plane (3D);
        points inside the hull are allowed and ignored.

    Examples
    --------
    >>> import hypersnake as hs
    >>> triangle = hs.ConvexPolytope([[0, 0], [3, 0], [0, 3], [0.5, 0.5]])
    >>> triangle.contains([1.0, 1.0]), triangle.contains([2.0, 2.0]), triangle.dim
    (True, False, 2)
    """
    def __new__(cls, points: ArrayLike) -> "ConvexPolytope": ...
    @property
    def points(self) -> NDArray[np.float64]:
        """The points as given, shape (n, dim).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.ConvexPolytope([[0, 0], [1, 0], [0, 1]]).points.shape
        (3, 2)
        """

@final
class TriangleMesh(Obstacle):
    """The solid bounded by a closed triangle mesh (3D only).

    Every edge must be shared by exactly two triangles running it in opposite directions (a
    closed, consistently wound surface); a mesh wound inward is turned outward. It need not be
    convex: its gauge is ``1 + sd / inradius`` with ``sd`` the signed distance to the surface
    (negative inside), and the link step's direction is then clear but not always the nearest
    clear one. :meth:`from_file` reads one from an STL, OBJ or PLY file.

    Parameters
    ----------
    vertices : array_like
        Shape (n, 3).
    triangles : array_like
        Integers, shape (m, 3): indices into ``vertices``.

    Examples
    --------
    >>> import hypersnake as hs
    >>> tetrahedron = hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
    ...                               [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> tetrahedron.contains([0.1, 0.1, 0.1]), tetrahedron.contains([0.5, 0.5, 0.5])
    (True, False)
    """
    def __new__(cls, vertices: ArrayLike, triangles: ArrayLike) -> "TriangleMesh": ...
    @staticmethod
    def from_file(path: Union[str, "os.PathLike[str]"]) -> "TriangleMesh":
        """Reads a closed triangle mesh from a file (STL, OBJ, PLY and the other formats trimesh
        reads, the optional extra ``hypersnake[mesh]``), the vertices a format repeats per facet
        (STL) merged.

        Parameters
        ----------
        path : path-like
            The mesh file.

        Returns
        -------
        TriangleMesh

        Raises
        ------
        ImportError
            Without trimesh, naming the extra to install.
        InvalidInputError
            Naming the file when it cannot be read as one closed mesh.
        """
    @property
    def vertices(self) -> NDArray[np.float64]:
        """The vertices as given, shape (n, 3)."""
    @property
    def triangles(self) -> NDArray[np.int64]:
        """The triangles as given (before any turning outward), int64 of shape (m, 3).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
        ...                 [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).triangles.shape
        (4, 3)
        """

@final
class Polygon(Obstacle):
    """The area bounded by a simple polygon (2D only), not necessarily convex (the 2D counterpart
    of :class:`TriangleMesh`): its gauge is ``1 + sd / inradius`` with ``sd`` the signed
    distance to the boundary (negative inside).

    Parameters
    ----------
    vertices : array_like
        Shape (n, 2), n >= 3, in order, either way round, the closing edge implied; no two edges
        may cross or touch but neighbours at their shared vertex.

    Examples
    --------
    >>> import hypersnake as hs
    >>> l = hs.Polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
    >>> l.contains([0.5, 1.5]), l.contains([1.5, 0.5]), l.contains([1.5, 1.5]), l.is_convex
    (True, True, False, False)
    """
    def __new__(cls, vertices: ArrayLike) -> "Polygon": ...
    @property
    def vertices(self) -> NDArray[np.float64]:
        """The vertices as given, shape (n, 2).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Polygon([[0, 0], [1, 0], [0, 1]]).vertices.shape
        (3, 2)
        """

_Obstacle = Obstacle

@final
class LinkStepSettings:
    """Settings of the link-step solver: one flat set of fields, given by keyword and checked when
    made (the same fields, and defaults, as Rust's ``LinkStepSettings``). Immutable, compared by
    value.

    Parameters
    ----------
    angle_tolerance : float
        How near (radians) the answer's angle from the free direction comes to the least
        angle of any clear direction: exits along an arc are certified to it, and in 3D the
        cap of directions within the answer's angle less this (at least 1e-9) is certified
        blocked. Default 1e-10.
    max_iterations : int
        Iterations of one arc walk before the fallback takes over.
    contact_tolerance : float
        Clearance below which an obstacle counts as a contact.
    fallback : bool
        Whether an unconverged walk is handed to the clarabel SOCP fallback (joints mode only).
    clearance : {"body", "joints"}
        What keeps clear of the obstacles: ``"body"`` (every link, as a capsule of radius
        ``body_radius`` about its segment; the default) or ``"joints"`` (only the joints, the
        paper's rule: segments may cut corners).
    body_radius : float
        The capsules' radius, a finite number >= 0 (and 0 in joints mode).

    Raises
    ------
    InvalidInputError
        Naming the setting that is out of range.

    Examples
    --------
    >>> import hypersnake as hs
    >>> hs.LinkStepSettings(max_iterations=200).max_iterations
    200
    >>> hs.LinkStepSettings(body_radius=0.05).clearance, hs.LinkStepSettings.paper().clearance
    ('body', 'joints')
    """
    def __new__(
        cls,
        *,
        angle_tolerance: float = ...,
        max_iterations: int = ...,
        contact_tolerance: float = ...,
        fallback: bool = ...,
        clearance: _Clearance = ...,
        body_radius: float = ...,
    ) -> "LinkStepSettings": ...
    @staticmethod
    def paper() -> "LinkStepSettings":
        """The paper's rule: only the joints keep clear (the other fields at their defaults).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.LinkStepSettings.paper().body_radius
        0.0
        """
    @property
    def angle_tolerance(self) -> float:
        """Width (radians) below which an arc's exit bracket counts as converged."""
    @property
    def max_iterations(self) -> int:
        """Iterations allowed to one arc walk before the fallback takes over."""
    @property
    def contact_tolerance(self) -> float:
        """An obstacle whose clearance at the solution is below this counts as a contact."""
    @property
    def fallback(self) -> bool:
        """Whether an unconverged walk is handed to the clarabel fallback."""
    @property
    def clearance(self) -> _Clearance:
        """``"body"`` (every link keeps clear) or ``"joints"`` (only the joints: the paper's rule)."""
    @property
    def body_radius(self) -> float:
        """The body's radius: each link keeps this distance from every obstacle (body mode)."""
    def __reduce__(self) -> Tuple[Any, ...]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class StepReport:
    """What one chain step did.

    Examples
    --------
    >>> import hypersnake as hs
    >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
    >>> report = chain.step(hs.Scene([], dim=2), [0.1, 0.0])
    >>> report.links_in_contact, report.min_clearance, report.substeps
    (0, inf, 1)
    """
    def __new__(
        cls,
        links_in_contact: int = 0,
        min_clearance: float = ...,
        iterations: int = 0,
        fallbacks: int = 0,
        substeps: int = 1,
    ) -> "StepReport": ...
    @property
    def links_in_contact(self) -> int:
        """Links whose follower point touches an obstacle after the step."""
    @property
    def min_clearance(self) -> float:
        """The smallest clearance ``g - 1`` of any follower joint near an obstacle (inf if none)."""
    @property
    def iterations(self) -> int:
        """Solver iterations over all links."""
    @property
    def fallbacks(self) -> int:
        """Links solved by the clarabel fallback."""
    @property
    def substeps(self) -> int:
        """How many sub-steps the step was split into against tunnelling (1: not split)."""
    def __reduce__(self) -> Tuple[Any, ...]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Scene:
    """The obstacles of a simulation: any mix of :class:`Obstacle` shapes of one dimension.

    Immutable; picklable; shared without a copy by every simulation that uses it; compared by
    value. In a notebook it shows a summary of itself.

    Parameters
    ----------
    obstacles : iterable of Obstacle, optional
        2D: :class:`Superellipse`, :class:`Ball`, :class:`Cuboid`, :class:`Capsule`,
        :class:`ConvexPolytope`, :class:`Polygon`; 3D: :class:`Superellipsoid`, :class:`Ball`,
        :class:`Cuboid`, :class:`Capsule`, :class:`Cylinder`, :class:`ConvexPolytope`,
        :class:`TriangleMesh`.
    dim : {2, 3}, optional
        Needed for an empty scene; else it must agree with the obstacles.

    Raises
    ------
    InvalidInputError
        For a mix of dimensions, or an item that is no obstacle.

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene = hs.Scene([hs.Superellipse([2, 0], [0.5, 0.5], 1.0), hs.Ball([0, 3], 0.5)])
    >>> scene.dim, len(scene), len(hs.Scene([], dim=3))
    (2, 2, 0)
    >>> names = [type(o).__name__ for o in scene.obstacles]
    >>> names
    ['Superellipse', 'Ball']
    """
    def __new__(
        cls, obstacles: Optional[Iterable[_Obstacle]] = None, dim: Optional[int] = None
    ) -> "Scene": ...
    @property
    def dim(self) -> int:
        """2 or 3."""
    @property
    def obstacles(self) -> List[Obstacle]:
        """The obstacles, in the order given (new Python objects of their own classes, equal to
        the originals).
        """
    def __len__(self) -> int: ...
    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """The smallest clearance ``g - 1`` over all obstacles at each point.

        Parameters
        ----------
        points : array_like
            Shape (n, dim).

        Returns
        -------
        numpy.ndarray
            float64, shape (n,): negative inside an obstacle; inf for an empty scene.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Scene([hs.Superellipse([0, 0], [1, 1], 1.0)]).clearance([[2.0, 0.0]])
        array([1.])
        """
    def deepest_containing(self, point: ArrayLike) -> Optional[Tuple[int, float]]:
        """The obstacle that contains ``point`` most deeply (a point within 1e-12 of gauge 1 is
        on the surface, as the link step counts it).

        Parameters
        ----------
        point : array_like
            Shape (dim,).

        Returns
        -------
        (int, float) or None
            ``(index, gauge)`` of that obstacle, or ``None`` when the point is in none.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Scene([hs.Superellipse([0, 0], [1, 1], 1.0)]).deepest_containing([0.5, 0])
        (0, 0.5)
        """
    def segment_distance(self, starts: ArrayLike, ends: ArrayLike) -> NDArray[np.float64]:
        """The Euclidean distance from each segment ``starts[k]``-``ends[k]`` to the nearest obstacle
        of the scene: the core's segment distance (parry's GJK on the obstacle's support map, its
        normal refined), a certified lower bound, within 1e-12 relative for superquadrics and balls.

        Parameters
        ----------
        starts, ends : array_like
            Shape (n, dim) each.

        Returns
        -------
        numpy.ndarray
            float64, shape (n,): 0 where a segment touches or enters an obstacle (or is within
            GJK's accuracy of one: see :meth:`segment_meets` for the exact test); inf for an empty
            scene.

        Examples
        --------
        >>> import hypersnake as hs
        >>> disc = hs.Scene([hs.Ball([0.0, 0.0], 1.0)])
        >>> disc.segment_distance([[-2.0, 1.5], [-2.0, 0.5]], [[2.0, 1.5], [2.0, 0.5]]).round(12)
        array([0.5, 0. ])
        """
    def segment_meets(self, starts: ArrayLike, ends: ArrayLike) -> NDArray[np.bool_]:
        """Whether each segment ``starts[k]``-``ends[k]`` touches or enters an obstacle of the scene,
        exactly (the smallest gauge along the segment, to 1e-13 of it; for a mesh or a polygon, its
        facets).

        Parameters
        ----------
        starts, ends : array_like
            Shape (n, dim) each.

        Returns
        -------
        numpy.ndarray
            bool, shape (n,).

        Examples
        --------
        >>> import hypersnake as hs
        >>> disc = hs.Scene([hs.Ball([0.0, 0.0], 1.0)])
        >>> disc.segment_meets([[-2.0, 0.999], [-2.0, 1.001]], [[2.0, 0.999], [2.0, 1.001]])
        array([ True, False])
        """
    def to_json(self, chain: "Chain", path: ArrayLike, *, name: Optional[str] = None) -> str:
        """The text of the scene file (JSON) of this scene with an initial chain and a head path, as
        the core's ``SceneFile::to_json`` writes it; :func:`load_scene_file` reads it back.

        Every number is written so that it reads back bit for bit; a straight chain is written as
        one where that rebuilds it exactly, any other as its joints; the chain's settings, follow
        rule, joint limits and sub-step bound are written too. Rotations come back to rounding where
        no angle (2D) or unit quaternion (3D) reproduces them exactly.

        Parameters
        ----------
        chain : Chain
            The body before the first step (of this scene's dimension).
        path : array_like
            Shape (steps, dim): the head's position after each step.
        name : str, optional
            The scene's name.

        Returns
        -------
        str

        Examples
        --------
        >>> import hypersnake as hs, json
        >>> scene = hs.Scene([hs.Ball([1.0, 0.5], 0.3)])
        >>> text = scene.to_json(hs.Chain.straight([0, 0], [-1, 0], 1.0, 4), [[0.1, 0.0]], name="one")
        >>> json.loads(text)["obstacles"]
        [{'shape': 'ball', 'centre': [1.0, 0.5], 'radius': 0.3}]
        >>> hs.parse_scene_file(text)[0] == scene
        True
        """
    def _repr_html_(self) -> str: ...
    def __reduce__(self) -> Tuple[Any, ...]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class Chain:
    """A body of ``links`` rigid links joining ``links + 1`` joints, head (joint 0) first.

    Make one with :meth:`Chain.straight` or :meth:`Chain.from_points`; move it one step with
    :meth:`step`, or a whole head path with :func:`simulate` (which leaves the chain as it
    was). Picklable and copyable.

    Examples
    --------
    >>> import hypersnake as hs
    >>> chain = hs.Chain.straight(head=[0, 0], direction=[-1, 0], length=5.0, links=30)
    >>> chain.links, chain.dim, chain.positions.shape
    (30, 2, (31, 2))
    """
    @staticmethod
    def straight(
        head: ArrayLike,
        direction: ArrayLike,
        length: float,
        links: int,
        settings: Optional[LinkStepSettings] = None,
        follow: _Follow = "projection",
    ) -> "Chain":
        """A straight chain of ``links`` equal links from ``head`` along ``direction``.

        Parameters
        ----------
        head : array_like
            Shape (2,) or (3,): joint 0; its length sets the dimension.
        direction : array_like
            From the head towards the tail (any non-zero length).
        length : float
            The body's whole length.
        links : int
            The number of links (at least 1).
        settings : LinkStepSettings, optional
            The link-step settings (default ``LinkStepSettings()``).
        follow : {"projection", "exact_tractrix"}
            How each follower moves: ``"projection"`` (the paper's rule, to the clear point nearest
            its old position) or ``"exact_tractrix"`` (to the clear point nearest the end of the
            analytic tractrix of its anchor's straight motion over the step: exact in free space
            for the first link at any step size; for the others it takes each anchor's motion over
            a step as straight).

        Returns
        -------
        Chain

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Chain.straight([0, 0, 0], [0, 0, -2], 3.0, 3).positions[-1]
        array([ 0.,  0., -3.])
        """
    @staticmethod
    def from_points(
        points: ArrayLike,
        settings: Optional[LinkStepSettings] = None,
        follow: _Follow = "projection",
        lengths: Optional[ArrayLike] = None,
    ) -> "Chain":
        """A chain through the given joints, head first; each link's length is the distance between
        its joints, which must be positive, or, with ``lengths``, exactly those lengths: a state
        of a run, ``result.positions[k]`` with ``result.lengths``, continues bit for bit as the
        run did.

        Parameters
        ----------
        points : array_like
            Shape (links + 1, 2) or (links + 1, 3).
        settings : LinkStepSettings, optional
            The link-step settings (default ``LinkStepSettings()``).
        follow : {"projection", "exact_tractrix"}
            As for :meth:`straight`.
        lengths : array_like, optional
            Shape (links,): the links' lengths, each within 1e-9 (relative) of its joints'
            distance; by default the distances themselves.

        Returns
        -------
        Chain

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Chain.from_points([[0, 0], [-1, 0], [-1, -2]]).lengths
        array([1., 2.])
        """
    @property
    def dim(self) -> int:
        """2 or 3."""
    @property
    def links(self) -> int:
        """The number of links."""
    @property
    def positions(self) -> NDArray[np.float64]:
        """The joints, head first: a new float64 array of shape (links + 1, dim)."""
    @property
    def lengths(self) -> NDArray[np.float64]:
        """The link lengths from the head, shape (links,)."""
    @property
    def steps_taken(self) -> int:
        """Steps taken since the chain was made."""
    @property
    def settings(self) -> LinkStepSettings:
        """The link-step settings in force."""
    @property
    def follow(self) -> _Follow:
        """How the followers move: ``"projection"`` or ``"exact_tractrix"`` (see :meth:`straight`).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 2, follow="exact_tractrix").follow
        'exact_tractrix'
        """
    def with_max_bend(self, max_bend: Union[float, Sequence[float]]) -> "Chain":
        """The same chain with joint limits: the largest bend between consecutive links.

        Each link step then keeps the obstacles and the limit together; where clear directions
        exist but none within the limit, the step raises :class:`InfeasibleLinkStepError` with
        ``.step`` and ``.joint``.

        Parameters
        ----------
        max_bend : float or sequence of float
            Radians in [0, pi]: one number for every joint, or one per joint between two links
            (``links - 1`` values); an empty list removes the limits.

        Returns
        -------
        Chain
            A new chain; this one is unchanged.

        Examples
        --------
        >>> import hypersnake as hs, numpy as np
        >>> chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 10).with_max_bend(0.2)
        >>> path = [[0.0, 0.05 * k] for k in range(1, 21)]        # a sharp turn
        >>> p = hs.simulate(hs.Scene([], dim=2), chain, path).positions[-1]
        >>> links = np.diff(p, axis=0)
        >>> bends = np.arccos(np.clip(np.sum(links[1:] * links[:-1], axis=1) / 0.04, -1, 1))
        >>> bool(bends.max() <= 0.2 + 1e-9), chain.max_bend
        (True, [0.2])
        """
    @property
    def max_bend(self) -> List[float]:
        """The joint limits (radians; empty: none), see ``with_max_bend``.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 4).max_bend
        []
        """
    def with_max_substeps(self, max_substeps: int) -> "Chain":
        """The same chain with at most ``max_substeps`` sub-steps per step.

        A step in which a joint would move further than the thinnest obstacle near the body is
        thick is made again as 2, 4, 8, ... sub-steps, so that no joint jumps and no link sweeps
        across a thin obstacle; ``StepReport.substeps`` says how many were made. A head that
        jumps across an obstacle between two clear head positions raises
        :class:`HeadInsideObstacleError` naming the step and the jump.

        Parameters
        ----------
        max_substeps : int
            At least 1 (1 turns splitting off); the default is 1024.

        Returns
        -------
        Chain
            A new chain; this one is unchanged.

        Examples
        --------
        >>> import hypersnake as hs
        >>> wall = hs.Superellipse([0.5, -0.5], [0.05, 1.0], 0.2)
        >>> chain = hs.Chain.from_points([[0, 0], [1, 0]], settings=hs.LinkStepSettings.paper())
        >>> chain.step(hs.Scene([wall]), [0.0, -2.2]).substeps > 1
        True
        >>> chain.with_max_substeps(1).max_substeps
        1
        """
    @property
    def max_substeps(self) -> int:
        """The bound on sub-steps per step, see ``with_max_substeps``."""
    @property
    def link_contacts(self) -> NDArray[np.uint8]:
        """For the last step, the number of obstacles touching each link's follower point,
        uint8 of shape (links,).
        """
    def step(self, scene: Scene, head: ArrayLike) -> StepReport:
        """One step: moves the head to ``head``, then every link follows the one in front. The GIL is
        released while the step is solved (other threads using this chain wait for the step),
        and Ctrl-C stops it.

        Parameters
        ----------
        scene : Scene
            The obstacles.
        head : array_like
            Shape (dim,): the head's new position.

        Returns
        -------
        StepReport

        Raises
        ------
        HeadInsideObstacleError, InfeasibleLinkStepError, SolverError, InvalidInputError
            When the step cannot be made; the chain is then left as it was.
        Interrupted
            On Ctrl-C (the step is undone).

        Examples
        --------
        >>> import hypersnake as hs
        >>> chain = hs.Chain.straight([0, 0], [-1, 0], 5.0, 30)
        >>> chain.step(hs.Scene([], dim=2), [0.05, 0]).iterations
        0
        """
    def check_clear(self, scene: Scene) -> None:
        """Checks that no joint lies inside an obstacle of ``scene``.

        Parameters
        ----------
        scene : Scene

        Raises
        ------
        InvalidInputError
            With ``joint`` and ``obstacle``, if a joint lies inside an obstacle.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 2).check_clear(hs.Scene([], dim=2))
        """
    def copy(self) -> "Chain":
        """An independent copy.

        Examples
        --------
        >>> import hypersnake as hs
        >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 2)
        >>> chain.copy().positions.shape
        (3, 2)
        """
    def __copy__(self) -> "Chain": ...
    def __deepcopy__(self, memo: Optional[Any] = None) -> "Chain": ...
    def __reduce__(self) -> Tuple[Any, ...]: ...

@final
class Trajectory:
    """The result of :func:`simulate`: every joint at every step and what each step did.

    Its arrays are handed over from Rust without a copy. Save it with :meth:`save` (``.npz``,
    read back by :meth:`load`), or turn it into an :class:`xarray.Dataset` with
    :meth:`to_xarray`. Picklable.

    Parameters
    ----------
    positions : array_like
        Shape (steps + 1, links + 1, dim): every joint at every step, row 0 the chain before the
        first head move.
    lengths : array_like
        Shape (links,): the link lengths.
    links_in_contact, iterations, fallbacks : array_like
        Shape (steps,), unsigned integers: per step, the links touching an obstacle, the solver's
        iterations and the links solved by the fallback.
    min_clearance : array_like
        Shape (steps,): per step, the smallest clearance the solver reported (inf where nothing
        is near the body).
    link_contacts : array_like
        Shape (steps, links), uint8: obstacles touching each link's follower after each step.

    Examples
    --------
    >>> import hypersnake as hs
    >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 2)
    >>> result = hs.simulate(hs.Scene([], dim=2), chain, [[0.1, 0], [0.2, 0]])
    >>> result.positions.shape, result.steps, result.min_clearance.dtype
    ((3, 3, 2), 2, dtype('float64'))
    """
    def __new__(
        cls,
        positions: ArrayLike,
        lengths: ArrayLike,
        links_in_contact: ArrayLike,
        min_clearance: ArrayLike,
        iterations: ArrayLike,
        fallbacks: ArrayLike,
        link_contacts: ArrayLike,
    ) -> "Trajectory": ...
    @property
    def positions(self) -> NDArray[np.float64]:
        """float64 (steps + 1, links + 1, dim): every joint at every step."""
    @property
    def lengths(self) -> NDArray[np.float64]:
        """float64 (links,): the link lengths."""
    @property
    def links_in_contact(self) -> NDArray[np.uint32]:
        """uint32 (steps,): links touching an obstacle after each step."""
    @property
    def min_clearance(self) -> NDArray[np.float64]:
        """float64 (steps,): the smallest clearance ``g - 1`` of any joint after each step."""
    @property
    def iterations(self) -> NDArray[np.uint32]:
        """uint32 (steps,): solver iterations of each step."""
    @property
    def fallbacks(self) -> NDArray[np.uint32]:
        """uint32 (steps,): links solved by the fallback in each step."""
    @property
    def link_contacts(self) -> NDArray[np.uint8]:
        """uint8 (steps, links): obstacles touching each link's follower after each step."""
    @property
    def steps(self) -> int:
        """Steps recorded (``positions.shape[0] - 1``)."""
    @property
    def links(self) -> int:
        """Links of the chain."""
    @property
    def dim(self) -> int:
        """2 or 3."""
    def max_link_length_error(self) -> float:
        """The largest relative link-length error ``|len - l| / l`` over every link and step.

        Returns
        -------
        float
            0 for a perfect body; NaN if a position was overwritten with NaN.

        Examples
        --------
        >>> import hypersnake as hs
        >>> scene, chain, path = hs.paper_experiment_2d()
        >>> hs.simulate(scene, chain, path[:50]).max_link_length_error() < 1e-12
        True
        """
    def save(
        self,
        file: Union[str, "os.PathLike[str]", IO[bytes]],
        *,
        attrs: Optional[Mapping[str, Any]] = None,
    ) -> None:
        """Writes the trajectory to a NumPy ``.npz`` file, compressed (see :meth:`load`).

        The file holds one array per field of the trajectory, its format and the package version,
        and ``attrs`` as JSON: ``numpy.load`` reads it without pickles.

        Parameters
        ----------
        file : str, path-like or binary file
            Where to write; NumPy appends ``.npz`` to a path without it.
        attrs : dict, optional
            JSON-able values to keep with the trajectory (a seed, a scene's name, an error).

        Raises
        ------
        InvalidInputError
            When ``attrs`` is not JSON-able.

        Examples
        --------
        >>> import hypersnake as hs, tempfile, os
        >>> scene, chain, path = hs.paper_experiment_2d()
        >>> result = hs.simulate(scene, chain, path[:20])
        >>> with tempfile.TemporaryDirectory() as d:
        ...     result.save(os.path.join(d, "run.npz"), attrs={"seed": 1})
        ...     again, attrs = hs.Trajectory.load(os.path.join(d, "run.npz"), attrs=True)
        >>> bool((again.positions == result.positions).all()), attrs
        (True, {'seed': 1})
        """
    @overload
    @staticmethod
    def load(
        file: Union[str, "os.PathLike[str]", IO[bytes]], *, attrs: Literal[False] = False
    ) -> "Trajectory":
        """Reads a trajectory written by :meth:`save`.

        Parameters
        ----------
        file : str, path-like or binary file
            The ``.npz`` file.
        attrs : bool
            Whether to return the file's ``attrs`` too.

        Returns
        -------
        Trajectory, or (Trajectory, dict) with ``attrs=True``
            The trajectory, bit for bit as saved.

        Raises
        ------
        InvalidInputError
            When the file cannot be read or is not a hypersnake trajectory.
        """
    @overload
    @staticmethod
    def load(
        file: Union[str, "os.PathLike[str]", IO[bytes]], *, attrs: Literal[True]
    ) -> Tuple["Trajectory", Dict[str, Any]]: ...
    def to_xarray(self, *, attrs: Optional[Mapping[str, Any]] = None) -> Any:
        """The trajectory as an :class:`xarray.Dataset` (needs the optional ``xarray``).

        ``positions`` is over (``step``, ``joint``, ``axis``), step 0 the chain before the first
        move; the per-step reports (``links_in_contact``, ``min_clearance``, ``iterations``,
        ``fallbacks``, ``link_contacts``) are over ``move``, 1 to steps, the step each reports on;
        ``lengths`` over ``link``. Write it with ``to_zarr`` or ``to_netcdf``.

        Parameters
        ----------
        attrs : dict, optional
            JSON-able values added to the dataset's ``attrs``.

        Returns
        -------
        xarray.Dataset

        Examples
        --------
        >>> import hypersnake as hs
        >>> scene, chain, path = hs.paper_experiment_2d()
        >>> data = hs.simulate(scene, chain, path[:20]).to_xarray()
        >>> data["positions"].dims, data.sizes["move"]
        (('step', 'joint', 'axis'), 20)
        """
    def _repr_html_(self) -> str: ...
    def __len__(self) -> int: ...
    def __reduce__(self) -> Tuple[Any, ...]: ...

def simulate(
    scene: Scene,
    chain: Chain,
    path: ArrayLike,
    settings: Optional[LinkStepSettings] = None,
    *,
    progress: Union[bool, Mapping[str, Any], None] = None,
    callback: Optional[Callable[[int, NDArray[np.float64]], Optional[bool]]] = None,
    threads: int = 1,
) -> Trajectory:
    """Runs a whole head path and returns the :class:`Trajectory`.

    The chain itself is not moved (the simulation runs on a copy; its final configuration is
    ``result.positions[-1]``). The GIL is released while the simulation runs. With ``progress``
    or ``callback`` the run is made in chunks of steps, the GIL released during each, and Python
    looks in between: the result is the same, bit for bit.

    Parameters
    ----------
    scene : Scene
        The obstacles.
    chain : Chain
        The body before the first step.
    path : array_like
        Shape (steps, dim): ``path[k]`` is the head's position after step ``k + 1``.
    settings : LinkStepSettings, optional
        Overrides the chain's settings for this run.
    progress : bool or dict, optional
        ``True`` shows a tqdm progress bar (a widget in a notebook); a dict of tqdm options
        (``desc``, ``delay``, ``file``, ...) shows one made with them.
    callback : callable, optional
        ``callback(step, body)`` for every step, in order, with the step number (from 1) and the
        body after it (float64, shape (links + 1, dim)). Returning ``False`` stops the run there
        (the trajectory so far is returned); an exception it raises stops the run and is raised
        with the completed steps as its ``partial`` attribute.
    threads : int, optional
        Threads to run the one body on (at least 1; default 1): a wavefront over steps and
        links, with exactly the serial result, error and partial trajectory. Bodies of fewer
        than 2,000 links, where threads do not pay, run serially.

    Returns
    -------
    Trajectory

    Raises
    ------
    HeadInsideObstacleError, InfeasibleLinkStepError, SolverError
        When a step cannot be made; ``.partial`` is the trajectory of the steps completed before
        it, ``.step`` the failing step (counted from 1: ``path[step - 1]``).
    TooLargeError
        When the trajectory would not fit in memory (checked before the run).
    Interrupted
        On Ctrl-C, within milliseconds (with ``progress`` or ``callback`` too), carrying the
        steps completed in ``.partial`` (a callback may not have seen the last of them).
    InvalidInputError
        Naming the argument that is wrong.

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> result = hs.simulate(scene, chain, path)
    >>> result.positions.shape, int(result.links_in_contact.max()) > 0
    ((541, 31, 2), True)
    >>> tails = []
    >>> _ = hs.simulate(scene, chain, path[:10], callback=lambda step, body: tails.append(body[-1]))
    >>> len(tails)
    10
    """
def simulate_batch(
    jobs: Iterable[Sequence[Any]], return_exceptions: bool = False
) -> List[Any]:
    """Runs many independent simulations in parallel (rayon, without the GIL).

    Parameters
    ----------
    jobs : iterable of tuples
        Each ``(scene, chain, path)`` or ``(scene, chain, path, settings)``, as for
        :func:`simulate`.
    return_exceptions : bool
        If a job fails (its input is invalid, or its run fails), by default the error of the
        first failing job (in input order) is raised, with its index in ``.job``; with ``True``
        the exception objects take the failed jobs' places in the returned list instead, and
        every other job still runs.

    Returns
    -------
    list of Trajectory
        In input order (with ``return_exceptions``, exceptions in the failed jobs' places).

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> results = hs.simulate_batch([(scene, chain, path[:100]), (scene, chain, path[:200])])
    >>> [r.steps for r in results]
    [100, 200]
    """
def paper_experiment_2d() -> _Experiment:
    """The paper's 2D experiment (Menon & Ghosal, Fig. 3-4): a body of length 5 with 30 links, 540
    head steps of 0.05 through seven superellipses (the Rust
    ``hypersnake2d::paper_scenes::paper_experiment()``).

    Returns
    -------
    scene : Scene
    chain : Chain
        With the paper's rule (``LinkStepSettings.paper()``: only the joints keep clear).
    path : numpy.ndarray
        float64, shape (540, 2).

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> scene.dim, chain.links, path.shape
    (2, 30, (540, 2))
    """
def paper_experiment_3d() -> _Experiment:
    """The paper's 3D experiment (Fig. 5-6): a body of length 30 with 40 links, 400 head steps of
    0.2 through seven superellipsoids of mixed shapes (the Rust
    ``hypersnake3d::paper_scenes::paper_experiment()``).

    Returns
    -------
    scene : Scene
    chain : Chain
        With the paper's rule (``LinkStepSettings.paper()``: only the joints keep clear).
    path : numpy.ndarray
        float64, shape (400, 3).

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_3d()
    >>> scene.dim, chain.links, path.shape
    (3, 40, (400, 3))
    """
def parse_scene_file(text: str) -> _Experiment:
    """Parses a scene file's JSON text into ``(scene, chain, path)`` (the reader of
    :func:`hypersnake.parse_scene_file`, which adds mesh ``file`` names).

    Parameters
    ----------
    text : str
        The scene file's JSON text.

    Returns
    -------
    scene : Scene
    chain : Chain
        With the file's settings.
    path : numpy.ndarray
        float64, shape (steps, dim).

    Raises
    ------
    InvalidInputError
        Naming the field that is wrong and what was expected.

    Examples
    --------
    >>> import hypersnake as hs
    >>> text = '''{"dim": 2, "obstacles": [],
    ...   "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 1, "links": 4}},
    ...   "path": {"points": [[0.1, 0], [0.2, 0]]}}'''
    >>> scene, chain, path = hs._core.parse_scene_file(text)
    >>> scene.dim, chain.links, path.shape
    (2, 4, (2, 2))
    """
def load_scene_file(path: Union[str, "os.PathLike[str]"]) -> _Experiment:
    """Reads a scene file (JSON) into ``(scene, chain, path)``, as the Rust
    ``hypersnake2d::scene_file::load_scene_file`` / ``hypersnake3d::scene_file::load_scene_file`` do
    (:func:`hypersnake.load_scene_file` reads mesh ``file`` names too).

    Parameters
    ----------
    path : path-like
        The scene file.

    Returns
    -------
    scene : Scene
    chain : Chain
    path : numpy.ndarray
        float64, shape (steps, dim).

    Raises
    ------
    InvalidInputError
        When the file cannot be read, or naming the field that is wrong.

    Examples
    --------
    >>> import hypersnake as hs, pathlib
    >>> files = sorted(pathlib.Path('examples/scenes').glob('*.json'))
    >>> all(hs._core.load_scene_file(f)[0].dim in (2, 3) for f in files)
    True
    """
def _scene_file_name(text: str) -> Optional[str]:
    """The ``name`` a scene file's JSON text gives (``None`` if none), for the command line."""
def _read_scene_file(path: Union[str, "os.PathLike[str]"]) -> str:
    """A scene file's text, as the Rust reader reads it (for :func:`hypersnake.load_scene_file`,
    which then reads the mesh ``file`` names too).
    """
def rounded_polyline(
    corners: ArrayLike, radius: float, spacing: float, steps: int
) -> NDArray[np.float64]:
    """A head path: the polyline through ``corners``, each interior corner rounded by an arc of
    ``radius``, sampled every ``spacing`` of arc length.

    Parameters
    ----------
    corners : array_like
        Shape (k, dim): the polyline's corners, the first where the head starts.
    radius : float
        The radius of the arcs that round the interior corners (shrunk to fit short sides).
    spacing : float
        The arc length between head positions.
    steps : int
        The most head positions to give.

    Returns
    -------
    numpy.ndarray
        float64, shape (at most steps, dim), starting one spacing from ``corners[0]``.

    Examples
    --------
    >>> import hypersnake as hs
    >>> hs.rounded_polyline([[0, 0], [2, 0], [2, 2]], 0.5, 0.1, 10)[-1]
    array([1., 0.])
    """
def solve_link_step(
    scene: Scene,
    anchor: ArrayLike,
    old_position: ArrayLike,
    length: float,
    settings: Optional[LinkStepSettings] = None,
    previous_direction: Optional[ArrayLike] = None,
) -> Tuple[NDArray[np.float64], str]:
    """Solves one link step: the point ``x`` with ``|x - anchor| = length`` nearest ``old_position``
    that is clear of every obstacle of ``scene`` (the paper's eq. 6), as one link of a
    :class:`Chain` step does.

    Parameters
    ----------
    scene : Scene
        The obstacles.
    anchor : array_like
        Shape (dim,): the joint in front, already moved.
    old_position : array_like
        Shape (dim,): the follower's position before the step.
    length : float
        The link's length (positive).
    settings : LinkStepSettings, optional
        The solver's settings (default ``LinkStepSettings()``: whole-body clearance).
    previous_direction : array_like, optional
        Shape (dim,): the direction the link takes when ``old_position == anchor`` (default the
        +x axis).

    Returns
    -------
    position : numpy.ndarray
        float64, shape (dim,): the follower's new position (the free point when infeasible).
    status : str
        ``"free"`` (the closed-form tractrix point is clear), ``"contact"`` (the solution
        touches an obstacle), ``"fallback"`` (solved by the clarabel fallback), ``"infeasible"``
        (no clear point at that distance) or ``"unconverged"``.

    Raises
    ------
    InvalidInputError
        Naming the argument that is wrong.

    Examples
    --------
    >>> import hypersnake as hs
    >>> disc = hs.Scene([hs.Superellipse([0, -1], [0.5, 0.5], 1.0)])
    >>> x, status = hs.solve_link_step(disc, [0, 0], [0, -1.2], 1.0)
    >>> status, round(float((x ** 2).sum()), 12)
    ('contact', 1.0)
    """

# Private helpers (pickling, benchmark, tests).
def _restore_obstacle(
    centre: Sequence[float],
    semi_axes: Sequence[float],
    exponents: Sequence[float],
    rotation: Sequence[float],
) -> Union[Superellipse, Superellipsoid]:
    """Rebuilds an obstacle from [`obstacle_state`] (used by pickling)."""
def _restore_shape(class_name: str, dim: int, state: Dict[str, Any]) -> Obstacle:
    """Rebuilds a shape from its class name, dimension and parameters (used by pickling)."""
def _restore_chain(
    points: ArrayLike,
    lengths: Sequence[float],
    settings: LinkStepSettings,
    steps_taken: int,
    follow: _Follow = "projection",
    max_bend: Optional[Sequence[float]] = None,
    max_substeps: int = 1024,
) -> Chain:
    """Rebuilds a chain from its joints, lengths, settings, step count and follow rule (used by
    pickling): bit for bit, lengths as saved.
    """
def _rust_simulate_seconds(dim: int, repeats: int) -> List[float]:
    """Benchmark helper: seconds taken by ``repeats`` runs of the Rust ``simulate`` on the paper
    experiment of dimension ``dim``, timed in Rust around the call alone (a fresh copy of the
    chain each run, made outside the timed region).
    """
def _rust_paper_positions(dim: int) -> NDArray[np.float64]:
    """Test helper: the positions of the paper experiment of dimension ``dim`` computed entirely
    in Rust (``paper_experiment()`` then ``simulate``), as a float64 array.
    """
def _time_link_steps(
    scenes: Sequence[Scene],
    anchors: ArrayLike,
    old_positions: ArrayLike,
    lengths: ArrayLike,
    method: str = "solver",
    repeats: int = 1,
    settings: Optional[LinkStepSettings] = None,
) -> Tuple[NDArray[np.float64], List[str], List[float]]:
    """Benchmark helper: solves the link steps ``k = 0 .. n - 1`` (``scenes[k]``, ``anchors[k]``,
    ``old_positions[k]``, ``lengths[k]``; arrays of shape (n, dim), (n, dim), (n,)) ``repeats``
    times by ``method``, timing each whole pass in Rust with ``std::time::Instant`` (inputs
    converted before, results converted after; the GIL is released). Methods:

    - ``"solver"``: ``LinkStepSolver::solve`` (one solver for the whole batch, as in a chain);
    - ``"socp"``: the clarabel sequential SOCP ``solve_link_step_socp`` (the solver's fallback
      and cross-check) on the obstacles the broad phase finds, started from the free direction;
      statuses ``"solved"`` or ``"failed"`` (position NaN);
    - ``"free"``: the bare closed form ``a + l (q - a)/|q - a|``.

    Returns ``(positions, statuses, seconds)``: the positions of the last pass (float64,
    shape (n, dim)), their statuses, and the seconds of each pass.
    """

def tractrix_end(
    anchor_from: ArrayLike, anchor_to: ArrayLike, follower: ArrayLike
) -> NDArray[np.float64]:
    """Where a follower ends when its anchor moves in a straight line: the end point of the
    analytic tractrix, ``tan(theta_1/2) = tan(theta_0/2) exp(-s/l)`` with ``theta`` the angle
    between the motion and the link (the step of ``follow="exact_tractrix"`` in free space).

    Parameters
    ----------
    anchor_from, anchor_to : array_like
        Shape (2,) or (3,) each: the anchor's start and end.
    follower : array_like
        The follower's start; the link length is ``|follower - anchor_from|``.

    Returns
    -------
    numpy.ndarray
        float64, shape (dim,).

    Examples
    --------
    >>> import hypersnake as hs, numpy as np
    >>> end = hs.tractrix_end([0, 0], [2, 0], [0, 1])
    >>> bool(np.allclose(end, [2 - np.tanh(2), 1 / np.cosh(2)], atol=1e-12))
    True
    """
@final
class JointAngles:
    """A chain as joint angles: the head position, a base frame, the link lengths and the angles of
    each link relative to the frame in front of it.

    Link ``i`` points from joint ``i - 1`` to joint ``i``; its frame has that direction as first
    axis, and the base frame stands in front of link 1.

    - 2D: one angle per link, in (-pi, pi]: ``angles[0]`` is link 1's heading relative to the
      base angle (with ``base=None``, its absolute heading), ``angles[i]`` the angle of link
      ``i + 1`` relative to link ``i``, counter-clockwise positive.
    - 3D: two angles per link, ``angles[i] = [bend, plane]``: in the frame in front, the link
      direction is ``(cos bend, sin bend cos plane, sin bend sin plane)``, bend in [0, pi],
      plane in (-pi, pi]; frames are carried by the minimal rotation between consecutive links
      (parallel transport, no twist).

    :meth:`positions` is the forward kinematics; the round trip holds to rounding (1e-12).

    Parameters
    ----------
    head : array_like
        Shape (2,) or (3,): joint 0; its length sets the dimension.
    lengths : array_like
        Shape (n,): the link lengths, positive.
    angles : array_like
        Shape (n,) in 2D, (n, 2) in 3D.
    base : float or array_like, optional
        2D: an angle in radians; 3D: a quaternion ``[w, x, y, z]`` or a rotation matrix
        (``None``: no rotation).

    Examples
    --------
    >>> import hypersnake as hs, numpy as np
    >>> ja = hs.JointAngles.from_positions([[0, 0], [1, 0], [1, 1]])
    >>> np.round(ja.angles, 12).tolist()
    [0.0, 1.570796326795]
    >>> bool(np.allclose(ja.positions(), [[0, 0], [1, 0], [1, 1]], atol=1e-15))
    True
    """
    def __new__(
        cls,
        head: ArrayLike,
        lengths: ArrayLike,
        angles: ArrayLike,
        base: Optional[Union[float, ArrayLike]] = None,
    ) -> "JointAngles": ...
    @staticmethod
    def from_positions(
        points: ArrayLike, base: Optional[Union[float, ArrayLike]] = None
    ) -> "JointAngles":
        """The joint angles of a chain's joints.

        Parameters
        ----------
        points : array_like
            Shape (n + 1, 2) or (n + 1, 3), head first; the lengths are the joints' distances,
            which must be positive.
        base : float or array_like, optional
            The base frame, as for the constructor.

        Returns
        -------
        JointAngles
        """
    @staticmethod
    def from_chain(
        chain: Chain, base: Optional[Union[float, ArrayLike]] = None
    ) -> "JointAngles":
        """The joint angles of ``chain``, keeping its exact link lengths.

        Parameters
        ----------
        chain : Chain
        base : float or array_like, optional
            The base frame, as for the constructor.

        Returns
        -------
        JointAngles

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.JointAngles.from_chain(hs.Chain.straight([0, 0, 0], [0, 0, -1], 2.0, 2)).angles.shape
        (2, 2)
        """
    @property
    def dim(self) -> int:
        """2 or 3."""
    @property
    def links(self) -> int:
        """The number of links."""
    @property
    def head(self) -> NDArray[np.float64]:
        """The head position, shape (dim,)."""
    @property
    def base(self) -> Union[float, NDArray[np.float64]]:
        """The base frame: an angle (2D) or a quaternion ``[w, x, y, z]`` (3D)."""
    @property
    def lengths(self) -> NDArray[np.float64]:
        """The link lengths from the head, shape (n,)."""
    @property
    def angles(self) -> NDArray[np.float64]:
        """The angles: shape (n,) in 2D, (n, 2) ``[bend, plane]`` rows in 3D."""
    def positions(self) -> NDArray[np.float64]:
        """Forward kinematics: the joints, head first, shape (n + 1, dim)."""
    def frames(self) -> NDArray[np.float64]:
        """The link frames as rotation matrices, shape (n, dim, dim): the first column of
        ``frames()[i]`` is link ``i + 1``'s direction.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.JointAngles([0, 0], [1.0], [0.0]).frames().tolist()
        [[[1.0, -0.0], [0.0, 1.0]]]
        """
    def to_chain(self, settings: Optional[LinkStepSettings] = None) -> Chain:
        """The chain with these joints and exactly these lengths.

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.JointAngles([0, 0], [1.0, 2.0], [0.0, 0.0]).to_chain().positions[-1].tolist()
        [3.0, 0.0]
        """
    def __reduce__(self) -> Tuple[Any, ...]: ...

@final
class ReachReport:
    """What one reach of a :class:`FixedBaseChain` did.

    - ``status``: ``"reached"`` (the head is within the tolerance), ``"out_of_reach"`` (the
      target is further from the base than the total length; the arm ends stretched towards
      it) or ``"not_converged"`` (within the length, but the passes stalled or ran out:
      obstacles in the way, or a target at the edge of the workspace);
    - ``head_error``: the head's distance from the target after the last pass;
    - ``passes``: forward-and-backward passes made;
    - ``min_clearance``: the smallest ``g - 1`` of any joint near an obstacle after the last
      pass (inf if none);
    - ``iterations``, ``fallbacks``: link-step solver work over all passes.

    Examples
    --------
    >>> import hypersnake as hs
    >>> hs.ReachReport("reached", 0.0, 3).reached
    True
    """
    def __new__(
        cls,
        status: _ReachStatus,
        head_error: float,
        passes: int,
        min_clearance: float = ...,
        iterations: int = 0,
        fallbacks: int = 0,
    ) -> "ReachReport": ...
    @property
    def status(self) -> _ReachStatus:
        """``"reached"``, ``"out_of_reach"`` or ``"not_converged"``."""
    @property
    def head_error(self) -> float:
        """The head's distance from the target."""
    @property
    def passes(self) -> int:
        """Passes made."""
    @property
    def min_clearance(self) -> float:
        """The smallest joint clearance ``g - 1`` after the last pass."""
    @property
    def iterations(self) -> int:
        """Link-step solver iterations over all passes."""
    @property
    def fallbacks(self) -> int:
        """Link steps solved by the clarabel fallback."""
    @property
    def reached(self) -> bool:
        """Whether the head got within the tolerance."""
    def __reduce__(self) -> Tuple[Any, ...]: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class FixedBaseChain:
    """A chain whose tail joint is anchored at a base (a manipulator): the head reaches for targets
    by forward and backward passes, as FABRIK does, each link solved by the link step so that
    obstacles hold in both passes.

    A pass puts the head on the target and lets every link follow from the head (the tail leaves
    the base), then puts the tail back on the base and lets every link follow from the tail.
    After every pass the tail is on the base, the lengths are exact and every joint is clear.
    :meth:`reach` repeats passes until the head is within ``tolerance`` of the target, the passes
    stall, or ``max_passes`` are spent, and says which in its :class:`ReachReport`.

    Parameters
    ----------
    chain : Chain
        Its joints, lengths, settings and joint limits; the base is its tail.
    tolerance : float
        Distance from the target at which the head counts as there.
    max_passes : int
        Passes allowed per target.

    Examples
    --------
    >>> import hypersnake as hs
    >>> arm = hs.FixedBaseChain(hs.Chain.straight([3, 0], [-1, 0], 3.0, 3))
    >>> report = arm.reach(hs.Scene([], dim=2), [1.0, 2.0])
    >>> report.status, bool(report.head_error <= 1e-9), arm.positions[-1].tolist()
    ('reached', True, [0.0, 0.0])
    >>> arm.reach(hs.Scene([], dim=2), [5.0, 0.0]).status
    'out_of_reach'
    """
    def __new__(
        cls, chain: Chain, tolerance: float = 1e-9, max_passes: int = 1000
    ) -> "FixedBaseChain": ...
    @property
    def dim(self) -> int:
        """2 or 3."""
    @property
    def links(self) -> int:
        """The number of links."""
    @property
    def positions(self) -> NDArray[np.float64]:
        """The joints, head first (the last is the base): shape (links + 1, dim)."""
    @property
    def lengths(self) -> NDArray[np.float64]:
        """The link lengths from the head, shape (links,)."""
    @property
    def base(self) -> NDArray[np.float64]:
        """Where the tail is anchored, shape (dim,)."""
    @property
    def total_length(self) -> float:
        """The sum of the link lengths: the radius of the workspace."""
    @property
    def tolerance(self) -> float:
        """Distance from the target at which the head counts as there."""
    @property
    def max_passes(self) -> int:
        """Passes allowed per target."""
    @property
    def max_bend(self) -> List[float]:
        """The joint limits (radians) of the chain the arm was made from, as given to
        :meth:`Chain.with_max_bend` (empty: none).

        Examples
        --------
        >>> import hypersnake as hs
        >>> hs.FixedBaseChain(hs.Chain.straight([0, 4], [0, -1], 4.0, 8).with_max_bend(0.2)).max_bend
        [0.2]
        """
    @property
    def settings(self) -> LinkStepSettings:
        """The link-step settings in force."""
    @property
    def steps_taken(self) -> int:
        """Targets reached for since the arm was made."""
    def reach(self, scene: Scene, target: ArrayLike) -> ReachReport:
        """Passes towards ``target`` until the head is there, the passes stall or the budget runs out.
        The GIL is released meanwhile (other threads using the arm wait), and Ctrl-C stops it.

        Parameters
        ----------
        scene : Scene
        target : array_like
            Shape (dim,).

        Returns
        -------
        ReachReport

        Raises
        ------
        HeadInsideObstacleError
            For a target inside an obstacle (the arm is left as it was).
        InvalidInputError
            For a bad target or a base inside an obstacle.
        InfeasibleLinkStepError, SolverError
            From the link steps.
        Interrupted
            On Ctrl-C (the arm is left as it was).
        """
    def reach_pass(self, scene: Scene, target: ArrayLike) -> float:
        """One pass (a forward and a backward sweep) towards ``target``.

        Parameters
        ----------
        scene : Scene
        target : array_like
            Shape (dim,).

        Returns
        -------
        float
            The head's distance from the target afterwards.

        Raises
        ------
        HeadInsideObstacleError, InvalidInputError, InfeasibleLinkStepError, SolverError
            As for :meth:`reach`.

        Examples
        --------
        >>> import hypersnake as hs
        >>> arm = hs.FixedBaseChain(hs.Chain.straight([2, 0], [-1, 0], 2.0, 2))
        >>> first = arm.reach_pass(hs.Scene([], dim=2), [0.0, 1.5])
        >>> bool(arm.reach_pass(hs.Scene([], dim=2), [0.0, 1.5]) < first)
        True
        """
    def reach_path(
        self, scene: Scene, targets: ArrayLike
    ) -> Tuple[NDArray[np.float64], List[ReachReport]]:
        """Reaches for each target in turn. Stops at the first error (raised, the arm left after the
        last target completed; an :class:`Interrupted` carries the ``(positions, reports)`` of the
        targets completed in ``partial``).

        Parameters
        ----------
        scene : Scene
        targets : array_like
            Shape (k, dim).

        Returns
        -------
        positions : numpy.ndarray
            float64, shape (k, links + 1, dim): the joints after each target.
        reports : list of ReachReport

        Examples
        --------
        >>> import hypersnake as hs
        >>> arm = hs.FixedBaseChain(hs.Chain.straight([0, 2], [0, -1], 2.0, 4))
        >>> positions, reports = arm.reach_path(hs.Scene([], dim=2), [[1, 1], [1.5, 0.5]])
        >>> positions.shape, [r.status for r in reports]
        ((2, 5, 2), ['reached', 'reached'])
        """
    def to_chain(self) -> Chain:
        """The arm as a free :class:`Chain` (same joints, lengths, settings and joint limits)."""
    def copy(self) -> "FixedBaseChain":
        """An independent copy."""
    def __copy__(self) -> "FixedBaseChain": ...
    def __deepcopy__(self, memo: Optional[Any] = None) -> "FixedBaseChain": ...
    def __reduce__(self) -> Tuple[Any, ...]: ...

def _restore_joint_angles_2d(
    head: ArrayLike, lengths: ArrayLike, angles: ArrayLike, base: Tuple[float, float]
) -> JointAngles:
    """Rebuilds 2D joint angles with the base rotation `(cos, sin)` as stored (used by pickling)."""
def _restore_fixed_base(
    points: ArrayLike,
    lengths: Sequence[float],
    settings: LinkStepSettings,
    tolerance: float,
    max_passes: int,
    steps_taken: int,
    max_bend: Optional[Sequence[float]] = None,
) -> FixedBaseChain:
    """Rebuilds an arm from its joints, lengths, settings, reach settings, step count and joint
    limits (used by pickling).
    """
