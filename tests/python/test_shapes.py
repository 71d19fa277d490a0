"""The obstacle shapes beside the superquadrics: Ball, Cuboid, Capsule, Cylinder,
ConvexPolytope and TriangleMesh.

Every check is against an independent numpy reference: gauges from their closed forms (ball
``|x - c| / r``, box ``max |R^T (x - c)| / h`` with R built here from the angle or quaternion),
the capsule's Minkowski gauge by bisection on the distance to its segment, polytopes from
scipy's hull, a cube mesh against the box and an L-shaped mesh against its voxels; and the
clearance of simulated bodies, in both clearance rules, from distances computed here (segment
to centre, segment to segment, segment to box by a convex line search)."""

from __future__ import annotations

import json
import math
import pickle

import numpy as np
import pytest
from scipy.spatial import ConvexHull

import hypersnake as hs

RNG_SEED = 20261213


def round_trip(value):
    return pickle.loads(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))


# ---------------------------------------------------------------------------------------
# Independent references


def rotation_2d(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def rotation_from_quaternion(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def point_segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    length2 = float(d @ d)
    t = np.zeros(len(points)) if length2 == 0 else np.clip((points - a) @ d / length2, 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * d), axis=1)


def segment_segment_distance(p1, q1, p2, q2) -> float:
    """Ericson, Real-Time Collision Detection, 5.1.9 (closest points of two segments)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    eps = 1e-300
    if a <= eps and e <= eps:
        return float(np.linalg.norm(r))
    if a <= eps:
        s, t = 0.0, float(np.clip(f / e, 0.0, 1.0))
    else:
        c = d1 @ r
        if e <= eps:
            t, s = 0.0, float(np.clip(-c / a, 0.0, 1.0))
        else:
            b = d1 @ d2
            denom = a * e - b * b
            s = float(np.clip((b * f - c * e) / denom, 0.0, 1.0)) if denom > 0 else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, float(np.clip(-c / a, 0.0, 1.0))
            elif t > 1.0:
                t, s = 1.0, float(np.clip((b - c) / a, 0.0, 1.0))
    return float(np.linalg.norm((p1 + s * d1) - (p2 + t * d2)))


def box_distance(points: np.ndarray, centre, rotation: np.ndarray, half) -> np.ndarray:
    """Euclidean distance from each point to a solid (rotated) box: 0 inside."""
    local = (np.atleast_2d(points) - centre) @ rotation
    return np.linalg.norm(np.maximum(np.abs(local) - half, 0.0), axis=1)


def segment_convex_distance(a: np.ndarray, b: np.ndarray, distance) -> np.ndarray:
    """For each segment ``a[k]``-``b[k]`` (arrays of shape (n, dim)), the minimum over it of a
    convex point-distance function ``distance`` (points (n, dim) -> (n,)), by golden-section
    search: the distance to a convex set is convex along a line."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    lo, hi = np.zeros(len(a)), np.ones(len(a))
    g = (math.sqrt(5) - 1) / 2
    at = lambda t: distance(a + t[:, None] * (b - a))  # noqa: E731
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = at(x1), at(x2)
    for _ in range(80):
        left = f1 <= f2
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        x1, x2, f1, f2 = (
            np.where(left, hi - g * (hi - lo), x2),
            np.where(left, x1, lo + g * (hi - lo)),
            np.where(left, 0.0, f2),
            np.where(left, f1, 0.0),
        )
        fresh = at(np.where(left, x1, x2))
        f1 = np.where(left, fresh, f1)
        f2 = np.where(left, f2, fresh)
    ends = np.minimum(at(np.zeros(len(a))), at(np.ones(len(a))))
    return np.minimum(np.minimum(f1, f2), ends)


def cylinder_distance(points: np.ndarray, start, end, radius) -> np.ndarray:
    axis = end - start
    length = np.linalg.norm(axis)
    w = axis / length
    rel = np.atleast_2d(points) - start
    along = rel @ w
    radial = np.linalg.norm(rel - along[:, None] * w, axis=1)
    out_axial = np.maximum(np.maximum(-along, along - length), 0.0)
    out_radial = np.maximum(radial - radius, 0.0)
    return np.hypot(out_axial, out_radial)


def capsule_gauge_reference(points: np.ndarray, start, end, radius) -> np.ndarray:
    """The Minkowski gauge about the midpoint, by bisection on t of
    dist(x, c + t (segment - c)) <= t r."""
    centre = (start + end) / 2
    out = []
    for x in points:
        lo, hi = 0.0, 1e3
        for _ in range(200):
            t = (lo + hi) / 2
            a, b = centre + t * (start - centre), centre + t * (end - centre)
            if point_segment_distance(x[None, :], a, b)[0] <= t * radius:
                hi = t
            else:
                lo = t
        out.append(hi)
    return np.array(out)


def hull_gauge_reference(points: np.ndarray, queries: np.ndarray) -> np.ndarray:
    """The Minkowski gauge of the hull (scipy's facets n . x + b <= 0) about the mean of its
    vertices."""
    hull = ConvexHull(points)
    centre = points[hull.vertices].mean(axis=0)
    normals, offsets = hull.equations[:, :-1], hull.equations[:, -1]
    depth = -(normals @ centre + offsets)  # distance of the centre from each facet, > 0
    return np.max(((queries - centre) @ normals.T) / depth, axis=1)


def cube_mesh(half: float, centre=(0.0, 0.0, 0.0)):
    """The 8 corners and 12 outward triangles of a cube (corner bits (x, y, z))."""
    vertices = np.array([[half if i & 1 else -half, half if i & 2 else -half, half if i & 4 else -half]
                         for i in range(8)]) + np.asarray(centre)
    quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    triangles = [t for q in quads for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])]
    return vertices, np.array(triangles)


def voxel_mesh(voxels, size: float = 1.0, origin=(0.0, 0.0, 0.0)):
    """The closed outward-wound surface of a face-connected union of unit cubes (each voxel an
    integer triple): one quad, as two triangles, per face between a voxel and empty space."""
    filled = set(map(tuple, voxels))
    index: dict = {}
    vertices, triangles = [], []

    def vertex(p):
        if p not in index:
            index[p] = len(vertices)
            vertices.append(p)
        return index[p]

    for v in filled:
        for axis in range(3):
            for sign in (-1, 1):
                n = list(v)
                n[axis] += sign
                if tuple(n) in filled:
                    continue
                u_axis, w_axis = (axis + 1) % 3, (axis + 2) % 3
                corner = list(v)
                if sign > 0:
                    corner[axis] += 1
                quad = []
                for du, dw in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = list(corner)
                    p[u_axis] += du
                    p[w_axis] += dw
                    quad.append(vertex(tuple(p)))
                # (u, w, axis) is right-handed, so (0,0)->(1,0)->(1,1) turns about +axis.
                if sign < 0:
                    quad = quad[::-1]
                triangles += [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]]
    return np.array(vertices, dtype=float) * size + np.asarray(origin), np.array(triangles)


L_VOXELS = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (0, 2, 0)]


def voxel_distance(points: np.ndarray, voxels, size: float = 1.0, origin=(0.0, 0.0, 0.0)) -> np.ndarray:
    origin = np.asarray(origin)
    boxes = [origin + (np.asarray(v) + 0.5) * size for v in voxels]
    return np.min([box_distance(points, c, np.eye(3), np.full(3, size / 2)) for c in boxes], axis=0)


L_POLYGON = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]])


def polygon_signed_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Signed distance to a simple polygon's boundary (negative inside), inside by
    matplotlib's even-odd point-in-path test."""
    from matplotlib.path import Path

    points = np.atleast_2d(points)
    edges = [point_segment_distance(points, vertices[i], vertices[(i + 1) % len(vertices)]) for i in range(len(vertices))]
    distance = np.min(edges, axis=0)
    inside = Path(vertices).contains_points(points)
    return np.where(inside, -distance, distance)


def grid(dim: int, low: float, high: float, count: int) -> np.ndarray:
    axes = [np.linspace(low, high, count)] * dim
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)


# ---------------------------------------------------------------------------------------
# Gauges against the references


@pytest.mark.parametrize("dim", [2, 3])
def test_ball_gauge_is_distance_over_radius(dim):
    rng = np.random.default_rng(RNG_SEED)
    centre, radius = rng.normal(size=dim), 0.7
    ball = hs.Ball(centre, radius)
    points = centre + rng.normal(size=(300, dim)) * 1.5
    expected = np.linalg.norm(points - centre, axis=1) / radius
    np.testing.assert_allclose(ball.gauge(points), expected, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(ball.clearance(points), expected - 1, rtol=1e-12, atol=1e-13)
    assert [ball.contains(p) for p in points] == list(expected < 1)
    assert ball.radius == radius and ball.inradius == radius and ball.kind == "ball"
    np.testing.assert_array_equal(ball.centre, centre)


def test_cuboid_gauge_is_the_largest_scaled_local_coordinate():
    rng = np.random.default_rng(RNG_SEED + 1)
    cases = [
        (hs.Cuboid([0.3, -0.2], [1.2, 0.4], angle=0.7), rotation_2d(0.7), [0.3, -0.2], [1.2, 0.4]),
        (hs.Cuboid([0.3, -0.2, 0.1], [1.2, 0.4, 0.7], rotation=[0.8, 0.3, -0.4, 0.2]),
         rotation_from_quaternion([0.8, 0.3, -0.4, 0.2]), [0.3, -0.2, 0.1], [1.2, 0.4, 0.7]),
    ]
    for box, rotation, centre, half in cases:
        dim = len(centre)
        points = np.asarray(centre) + rng.normal(size=(400, dim)) * 1.3
        local = (points - centre) @ rotation  # R^T (x - c), row by row
        expected = np.max(np.abs(local) / half, axis=1)
        np.testing.assert_allclose(box.gauge(points), expected, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(box.rotation_matrix, rotation, atol=1e-14)
        assert box.inradius == min(half)
        np.testing.assert_allclose(box.gauge(box.corners), 1.0, rtol=1e-12)
        # The support function of a box: n . c + sum_i |(R^T n)_i| h_i.
        directions = rng.normal(size=(50, dim))
        support = directions @ centre + np.abs(directions @ rotation) @ half
        np.testing.assert_allclose(box.support(directions), support, rtol=1e-12, atol=1e-12)
        surface = box.surface_points(directions)
        np.testing.assert_allclose(box.gauge(surface), 1.0, rtol=1e-12)
        # The bounds hold every corner, and touch them.
        bounds = box.bounds
        np.testing.assert_allclose(bounds, [box.corners.min(axis=0), box.corners.max(axis=0)], atol=1e-12)
    assert cases[0][0].angle == pytest.approx(0.7, abs=1e-15) and cases[0][0].quaternion is None
    assert cases[1][0].angle is None
    np.testing.assert_allclose(cases[1][0].quaternion, np.array([0.8, 0.3, -0.4, 0.2]) / np.linalg.norm([0.8, 0.3, -0.4, 0.2]))


@pytest.mark.parametrize("dim", [2, 3])
def test_capsule_gauge_matches_its_segment_distance(dim):
    rng = np.random.default_rng(RNG_SEED + 2)
    start, end, radius = rng.normal(size=dim), rng.normal(size=dim) + 1.0, 0.35
    capsule = hs.Capsule(start, end, radius)
    points = (start + end) / 2 + rng.normal(size=(150, dim)) * 1.5
    distance = point_segment_distance(points, start, end)
    gauge = capsule.gauge(points)
    assert np.array_equal(gauge < 1, distance < radius)
    np.testing.assert_allclose(gauge, capsule_gauge_reference(points, start, end, radius), rtol=1e-9)
    # On the surface (distance r from the segment) the gauge is 1.
    directions = rng.normal(size=(100, dim))
    surface = capsule.surface_points(directions)
    np.testing.assert_allclose(point_segment_distance(surface, start, end), radius, rtol=1e-10)
    np.testing.assert_allclose(capsule.centre, (start + end) / 2, rtol=1e-14, atol=1e-15)
    assert capsule.inradius == radius and capsule.kind == "capsule"
    # Support function: max over the two end points of n . p, plus r |n|.
    support = np.maximum(directions @ start, directions @ end) + radius * np.linalg.norm(directions, axis=1)
    np.testing.assert_allclose(capsule.support(directions), support, rtol=1e-12, atol=1e-12)


def test_cylinder_gauge_and_containment():
    rng = np.random.default_rng(RNG_SEED + 3)
    start, end, radius = np.array([0.2, -0.1, 0.3]), np.array([1.1, 0.9, 2.0]), 0.45
    cylinder = hs.Cylinder(start, end, radius)
    points = (start + end) / 2 + rng.normal(size=(600, 3)) * 1.2
    axis = end - start
    length = np.linalg.norm(axis)
    w = axis / length
    rel = points - (start + end) / 2
    along = rel @ w
    radial = np.linalg.norm(rel - along[:, None] * w, axis=1)
    expected = np.maximum(radial / radius, np.abs(along) / (length / 2))
    np.testing.assert_allclose(cylinder.gauge(points), expected, rtol=1e-11, atol=1e-13)
    assert np.array_equal(cylinder.gauge(points) < 1, cylinder_distance(points, start, end, radius) == 0)
    assert cylinder.inradius == pytest.approx(min(radius, length / 2), rel=1e-15)
    np.testing.assert_array_equal(cylinder.start, start)
    np.testing.assert_array_equal(cylinder.end, end)


@pytest.mark.parametrize("dim", [2, 3])
def test_convex_polytope_gauge_matches_scipys_hull(dim):
    rng = np.random.default_rng(RNG_SEED + 4 + dim)
    points = rng.normal(size=(25, dim))
    polytope = hs.ConvexPolytope(points)
    hull = ConvexHull(points)
    np.testing.assert_allclose(polytope.centre, points[hull.vertices].mean(axis=0), rtol=1e-12, atol=1e-14)
    queries = rng.normal(size=(400, dim)) * 1.5
    np.testing.assert_allclose(polytope.gauge(queries), hull_gauge_reference(points, queries), rtol=1e-9, atol=1e-12)
    inside = np.all(queries @ hull.equations[:, :-1].T + hull.equations[:, -1] < 0, axis=1)
    assert [polytope.contains(q) for q in queries] == list(inside)
    np.testing.assert_allclose(polytope.support(queries), np.max(queries @ points.T, axis=1), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(polytope.points, points)
    assert polytope.dim == dim and polytope.kind == "convex_polytope" and polytope.is_convex


def test_cube_mesh_matches_the_cuboid_and_its_distance():
    vertices, triangles = cube_mesh(0.5, centre=(1.0, 2.0, 3.0))
    mesh = hs.TriangleMesh(vertices, triangles)
    inward = hs.TriangleMesh(vertices, triangles[:, [0, 2, 1]])
    box = hs.Cuboid([1.0, 2.0, 3.0], [0.5, 0.5, 0.5])
    assert not mesh.is_convex and mesh.kind == "triangle_mesh"
    assert mesh.inradius == pytest.approx(0.5, abs=1e-6)
    points = grid(3, -0.85, 0.85, 11) + [1.0, 2.0, 3.0]  # no lattice point on the faces
    for p in points:
        assert mesh.contains(p) == box.contains(p) == inward.contains(p)
    # Outside, the mesh's gauge is 1 + distance / inradius.
    distance = box_distance(points, [1.0, 2.0, 3.0], np.eye(3), [0.5, 0.5, 0.5])
    outside = distance > 0
    assert outside.sum() > 100
    np.testing.assert_allclose(mesh.gauge(points[outside]), 1 + distance[outside] / mesh.inradius, rtol=1e-9)
    np.testing.assert_array_equal(mesh.vertices, vertices)
    np.testing.assert_array_equal(mesh.triangles, triangles)
    np.testing.assert_allclose(mesh.bounds, [vertices.min(axis=0), vertices.max(axis=0)], atol=1e-12)
    with pytest.raises(hs.InvalidInputError, match="surface_points"):
        mesh.surface_points([[1.0, 0.0, 0.0]])


def test_l_shaped_mesh_is_a_solid_that_is_not_convex():
    vertices, triangles = voxel_mesh(L_VOXELS, size=0.5)
    mesh = hs.TriangleMesh(vertices, triangles)
    points = grid(3, -0.3, 1.8, 15) + 0.013  # off the voxel faces
    points[:, 2] = np.clip(points[:, 2], -0.3, 0.8)
    distance = voxel_distance(points, L_VOXELS, size=0.5)
    inside = distance == 0
    assert inside.sum() > 20 and (~inside).sum() > 100
    assert [mesh.contains(p) for p in points] == list(inside)
    np.testing.assert_allclose(mesh.gauge(points[~inside]), 1 + distance[~inside] / mesh.inradius, rtol=1e-9)
    # The notch of the L (the corner its two arms enclose) is outside, though inside the hull.
    assert not mesh.contains([0.9, 0.9, 0.25])
    assert mesh.inradius == pytest.approx(0.25, rel=1e-6)


def test_l_shaped_polygon_is_a_solid_that_is_not_convex():
    polygon = hs.Polygon(L_POLYGON)
    reversed_polygon = hs.Polygon(L_POLYGON[::-1])
    points = grid(2, -0.6, 2.6, 41) + 0.0137  # off the edges
    sd = polygon_signed_distance(points, L_POLYGON)
    assert (sd < 0).sum() > 100 and (sd > 0).sum() > 100
    assert [polygon.contains(p) for p in points] == list(sd < 0)
    assert [reversed_polygon.contains(p) for p in points] == list(sd < 0)
    assert polygon.inradius == pytest.approx(0.5, rel=1e-6)
    np.testing.assert_allclose(polygon.gauge(points), 1 + sd / polygon.inradius, rtol=1e-9, atol=1e-12)
    assert not polygon.contains([1.5, 1.5]) and not polygon.is_convex and polygon.kind == "polygon"
    np.testing.assert_array_equal(polygon.vertices, L_POLYGON)
    np.testing.assert_allclose(polygon.bounds, [[0, 0], [2, 2]], atol=1e-12)


def test_far_points_and_extreme_directions():
    # Beyond ~1e154 parry's projection onto a polygon or mesh squared past the largest double
    # and panicked; far out (1e20 from a unit cube) its facets tied in distance and a point
    # could come out inside. Far points are outside, with gauge 1 + distance / inradius.
    polygon = hs.Polygon(L_POLYGON)
    vertices, triangles = voxel_mesh(L_VOXELS, size=0.5)
    mesh = hs.TriangleMesh(vertices, triangles)
    for shape, dim in ((polygon, 2), (mesh, 3)):
        for far in (1e20, 1e100, 1e155, 1e300):
            points = np.vstack([np.eye(dim) * far, -np.eye(dim) * far])
            gauges = shape.gauge(points)
            assert np.all(gauges > 1.0) and not any(shape.contains(p) for p in points), (shape.kind, far)
            np.testing.assert_allclose(gauges, 1.0 + far / shape.inradius, rtol=1e-6)
        assert hs.Scene([shape]).clearance(np.eye(dim) * 1e155)[0] > 1e150
    # A ball's support function is n . c + |n| r: 0 at n = 0 (was NaN), and |n| r (was 0)
    # where |n| squared overflows.
    ball = hs.Ball([1.0, 2.0], 2.0)
    np.testing.assert_allclose(ball.support([[0.0, 0.0], [3.0, 4.0]]), [0.0, 11.0 + 10.0], rtol=1e-12)
    at_origin = hs.Ball([0.0, 0.0], 2.0)
    np.testing.assert_allclose(at_origin.support([[1e200, 1e200]]), [2.0 * 2**0.5 * 1e200], rtol=1e-12)


# ---------------------------------------------------------------------------------------
# Simulations around each shape, clearance checked here


def wrap_path(centre, radius, dim, spacing=0.04):
    """A head path that runs along y = -radius towards the obstacle, a quarter of the way round
    it at ``radius`` and on up along x = +radius: the body behind cuts the corner into the
    obstacle unless the link step stops it."""
    c = np.asarray(centre, dtype=float)
    straight = np.arange(-2.0, 0.0, spacing)
    first = np.stack([straight, np.full_like(straight, -radius)], axis=1)
    angles = np.arange(-np.pi / 2, 0.0, spacing / radius)
    arc = np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1)
    up = np.stack([np.full_like(straight, radius), -straight[::-1]], axis=1)
    path2 = np.concatenate([first[1:], arc, up]) + c[:2]
    if dim == 2:
        return path2, first[0] + c[:2]
    z = np.full((len(path2), 1), c[2])
    return np.hstack([path2, z]), np.append(first[0] + c[:2], c[2])


def simulate_around(obstacle, reach, body_radius, clearance):
    dim = obstacle.dim
    centre = obstacle.centre
    path, head = wrap_path(centre, reach, dim)
    direction = np.zeros(dim)
    direction[0] = -1.0
    settings = hs.LinkStepSettings.paper() if clearance == "joints" else hs.LinkStepSettings(body_radius=body_radius)
    chain = hs.Chain.straight(head, direction, 3.0, 15, settings=settings)
    return hs.simulate(hs.Scene([obstacle]), chain, path)


def shape_cases():
    """(obstacle, head path radius, point-distance function, segment-distance function)."""
    cases = []
    for dim in (2, 3):
        c = np.array([0.3, -0.2, 0.1][:dim])
        ball = hs.Ball(c, 0.6)
        cases.append((ball, 0.75,
                      lambda p, c=c: np.maximum(np.linalg.norm(p - c, axis=1) - 0.6, 0.0),
                      lambda a, b, c=c: np.maximum(
                          segment_convex_distance(a, b, lambda p: np.linalg.norm(p - c, axis=1)) - 0.6, 0.0)))
        start, end = c + np.array([0.0, -0.5, 0.0][:dim]), c + np.array([0.0, 0.5, 0.0][:dim])
        capsule = hs.Capsule(start, end, 0.3)
        cases.append((capsule, 0.9,
                      lambda p, s=start, e=end: np.maximum(point_segment_distance(p, s, e) - 0.3, 0.0),
                      lambda a, b, s=start, e=end: np.maximum(
                          np.array([segment_segment_distance(p, q, s, e) for p, q in zip(a, b)]) - 0.3, 0.0)))
        if dim == 2:
            rotation, box = rotation_2d(0.4), hs.Cuboid(c, [0.5, 0.35], angle=0.4)
            half = np.array([0.5, 0.35])
        else:
            q = [0.9, 0.2, -0.1, 0.3]
            rotation, box = rotation_from_quaternion(q), hs.Cuboid(c, [0.5, 0.35, 0.3], rotation=q)
            half = np.array([0.5, 0.35, 0.3])
        box_d = lambda p, c=c, r=rotation, h=half: box_distance(p, c, r, h)  # noqa: E731
        cases.append((box, 0.8 if dim == 2 else 0.75, box_d, lambda a, b, d=box_d: segment_convex_distance(a, b, d)))
    start, end = np.array([0.3, -0.6, -0.5]), np.array([0.3, 0.4, 0.6])
    cylinder = hs.Cylinder(start, end, 0.35)
    cyl_d = lambda p, s=start, e=end: cylinder_distance(p, s, e, 0.35)  # noqa: E731
    cases.append((cylinder, 0.7, cyl_d, lambda a, b, d=cyl_d: segment_convex_distance(a, b, d)))
    # A triangle (2D) as a polytope: its distance from the three edges.
    tri = np.array([[-0.3, -0.5], [0.6, -0.3], [0.0, 0.6]])

    tri_hull = ConvexHull(tri)

    def tri_d(p, tri=tri, hull=tri_hull):
        p = np.atleast_2d(p)
        inside = np.all(p @ hull.equations[:, :-1].T + hull.equations[:, -1] <= 0, axis=1)
        edges = [point_segment_distance(p, tri[i], tri[(i + 1) % 3]) for i in range(3)]
        return np.where(inside, 0.0, np.min(edges, axis=0))

    cases.append((hs.ConvexPolytope(tri), 0.75, tri_d, lambda a, b, d=tri_d: segment_convex_distance(a, b, d)))
    # The L-shaped polygon (scaled, about the origin), reached round its outer side.
    l_vertices = L_POLYGON * 0.3 - 0.3

    def l_point(p, v=l_vertices):
        return np.maximum(polygon_signed_distance(p, v), 0.0)

    def l_segment(a, b, v=l_vertices):
        # Outside the polygon a segment's distance is the least over the edges; a segment with
        # an end inside is at distance 0.
        edges = np.min([[segment_segment_distance(p, q, v[i], v[(i + 1) % len(v)]) for i in range(len(v))]
                        for p, q in zip(a, b)], axis=1)
        inside = (polygon_signed_distance(a, v) < 0) | (polygon_signed_distance(b, v) < 0)
        return np.where(inside, 0.0, edges)

    cases.append((hs.Polygon(l_vertices), 0.6, l_point, l_segment))
    # The L-shaped mesh, reached round its outer side.
    vertices, triangles = voxel_mesh(L_VOXELS, size=0.3, origin=(-0.45, -0.45, -0.15))
    mesh = hs.TriangleMesh(vertices, triangles)
    mesh_d = lambda p: voxel_distance(p, L_VOXELS, size=0.3, origin=(-0.45, -0.45, -0.15))  # noqa: E731

    def mesh_segment(a, b):
        origin = np.array([-0.45, -0.45, -0.15])
        return np.min([segment_convex_distance(a, b, lambda p, v=v: box_distance(
            p, origin + (np.asarray(v) + 0.5) * 0.3, np.eye(3), np.full(3, 0.15))) for v in L_VOXELS], axis=0)

    cases.append((mesh, 0.75, mesh_d, mesh_segment))
    return cases


CASES = shape_cases()


def link_distances(positions: np.ndarray, segment_distance) -> np.ndarray:
    """The reference distance of every link of every step, shape (steps, links)."""
    steps, joints, dim = positions.shape
    a = positions[:, :-1].reshape(-1, dim)
    b = positions[:, 1:].reshape(-1, dim)
    return np.asarray(segment_distance(a, b)).reshape(steps, joints - 1)


def free_motion(obstacle, reach):
    """The same motion with no obstacle (the plain discrete tractrix)."""
    dim = obstacle.dim
    path, head = wrap_path(obstacle.centre, reach, dim)
    direction = np.zeros(dim)
    direction[0] = -1.0
    chain = hs.Chain.straight(head, direction, 3.0, 15, settings=hs.LinkStepSettings.paper())
    return hs.simulate(hs.Scene([], dim=dim), chain, path)


IDS = [f"{c[0].kind}-{c[0].dim}d" for c in CASES]


@pytest.mark.parametrize("case", range(len(CASES)), ids=IDS)
def test_the_obstacle_is_in_the_way_of_the_free_motion(case):
    obstacle, reach, point_distance, segment_distance = CASES[case]
    free = free_motion(obstacle, reach)
    # Without the obstacle, joints and links would pass through it.
    assert np.any(point_distance(free.positions[1:].reshape(-1, obstacle.dim)) == 0)
    assert link_distances(free.positions[1:], segment_distance).min() == 0


@pytest.mark.parametrize("case", range(len(CASES)), ids=IDS)
def test_body_clearance_around_each_shape(case):
    obstacle, reach, _, segment_distance = CASES[case]
    body_radius = 0.08
    result = simulate_around(obstacle, reach, body_radius, "body")
    distances = link_distances(result.positions[1:], segment_distance)
    # Every link of every step keeps the body radius (the head path keeps it by construction).
    assert distances.min() >= body_radius - 1e-9, (obstacle.kind, distances.min())
    # And the obstacle was in the way: some link touched it, held off at the body radius.
    assert distances.min() <= body_radius + 1e-3, (obstacle.kind, distances.min())
    assert result.links_in_contact.sum() > 0


@pytest.mark.parametrize("case", range(len(CASES)), ids=IDS)
def test_joint_clearance_around_each_shape(case):
    obstacle, reach, point_distance, _ = CASES[case]
    result = simulate_around(obstacle, reach, 0.0, "joints")
    joints = result.positions[1:].reshape(-1, obstacle.dim)
    # No joint inside (the paper's rule), by the reference distance and by the gauge.
    outside = point_distance(joints) > 0
    on_surface = ~outside
    assert np.all(obstacle.gauge(joints) >= 1 - 1e-9)
    assert np.all(np.abs(obstacle.gauge(joints[on_surface]) - 1) <= 1e-6)
    # Some joint was stopped on the surface (the free motion takes joints inside).
    assert point_distance(joints).min() <= 1e-6


def test_joints_rule_lets_segments_cut_a_box_corner_the_body_rule_does_not():
    box = hs.Cuboid([0.0, 0.0], [0.5, 0.5], angle=0.0)
    joints = simulate_around(box, 0.85, 0.0, "joints")
    body = simulate_around(box, 0.85, 0.05, "body")

    def distance(a, b):
        return segment_convex_distance(a, b, lambda x: box_distance(x, [0, 0], np.eye(2), [0.5, 0.5]))

    assert link_distances(joints.positions[1:], distance).min() == 0.0  # a segment crosses a corner
    assert link_distances(body.positions[1:], distance).min() >= 0.05 - 1e-9


def test_mixed_scene_simulates_and_keeps_clear():
    scene = hs.Scene([
        hs.Ball([1.0, 0.9], 0.3),
        hs.Cuboid([2.0, -0.6], [0.3, 0.2], angle=0.3),
        hs.Capsule([3.0, 0.5], [3.0, 1.2], 0.2),
        hs.ConvexPolytope([[4.0, -1.1], [4.6, -0.8], [4.2, -0.5]]),
        hs.Superellipse([5.5, 0.8], [0.4, 0.3], 0.3),
    ])
    path = np.stack([np.linspace(0.05, 6.5, 130), 0.25 * np.sin(np.linspace(0, 6, 130))], axis=1)
    chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 20, settings=hs.LinkStepSettings(body_radius=0.05))
    result = hs.simulate(scene, chain, path)
    assert [type(o).__name__ for o in scene.obstacles] == ["Ball", "Cuboid", "Capsule", "ConvexPolytope", "Superellipse"]
    assert np.all(scene.clearance(result.positions[1:].reshape(-1, 2)) > 0)


# ---------------------------------------------------------------------------------------
# Bad input


BAD = [
    ("radius", lambda: hs.Ball([0, 0], -1.0)),
    ("radius", lambda: hs.Ball([0, 0, 0], 0.0)),
    ("radius", lambda: hs.Ball([0, 0], float("nan"))),
    ("radius", lambda: hs.Ball([0, 0], float("inf"))),
    ("centre", lambda: hs.Ball([0, float("nan")], 1.0)),
    ("centre", lambda: hs.Ball([0, 0, 0, 0], 1.0)),
    ("half_extents", lambda: hs.Cuboid([0, 0], [1.0, -1.0])),
    ("half_extents", lambda: hs.Cuboid([0, 0], [1.0, 1.0, 1.0])),
    ("half_extents", lambda: hs.Cuboid([0, 0, 0], [1.0, 0.0, 1.0])),
    ("centre", lambda: hs.Cuboid([0, float("inf")], [1.0, 1.0])),
    ("angle", lambda: hs.Cuboid([0, 0], [1.0, 1.0], angle=float("nan"))),
    ("angle", lambda: hs.Cuboid([0, 0, 0], [1.0, 1.0, 1.0], angle=0.3)),
    ("rotation", lambda: hs.Cuboid([0, 0], [1.0, 1.0], rotation=[1, 0, 0, 0])),
    ("rotation", lambda: hs.Cuboid([0, 0, 0], [1.0, 1.0, 1.0], rotation=[0, 0, 0, 0])),
    ("rotation", lambda: hs.Cuboid([0, 0, 0], [1.0, 1.0, 1.0], rotation=np.eye(3) * 2)),
    ("radius", lambda: hs.Capsule([0, 0], [1, 0], 0.0)),
    ("start", lambda: hs.Capsule([0, float("nan")], [1, 0], 0.5)),
    ("end", lambda: hs.Capsule([0, 0], [1, 0, 0], 0.5)),
    ("end", lambda: hs.Capsule([0, 0], [1e308, -1e308], 0.5)),
    ("end", lambda: hs.Cylinder([0, 0, 0], [0, 0, 0], 0.5)),
    ("start", lambda: hs.Cylinder([0, 0], [0, 1], 0.5)),
    ("radius", lambda: hs.Cylinder([0, 0, 0], [0, 0, 1], -0.5)),
    ("points", lambda: hs.ConvexPolytope([[0, 0], [1, 0]])),
    ("points", lambda: hs.ConvexPolytope([[0, 0], [1, 1], [2, 2], [3, 3]])),
    ("points", lambda: hs.ConvexPolytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])),
    ("points", lambda: hs.ConvexPolytope([[0, 0], [1, 0], [0, float("nan")]])),
    ("points", lambda: hs.ConvexPolytope([[0, 0, 0, 0]] * 5)),
    ("points", lambda: hs.ConvexPolytope("abc")),
    ("triangles", lambda: hs.TriangleMesh(*cube_mesh(0.5)[:1], cube_mesh(0.5)[1][:-1])),
    ("triangles", lambda: hs.TriangleMesh(cube_mesh(0.5)[0], np.where(cube_mesh(0.5)[1] == 7, 99, cube_mesh(0.5)[1]))),
    ("triangles", lambda: hs.TriangleMesh(cube_mesh(0.5)[0], cube_mesh(0.5)[1].astype(float))),
    ("triangles", lambda: hs.TriangleMesh(cube_mesh(0.5)[0], -cube_mesh(0.5)[1])),
    ("triangles", lambda: hs.TriangleMesh(cube_mesh(0.5)[0], cube_mesh(0.5)[1].reshape(-1, 2))),
    ("triangles", lambda: hs.TriangleMesh(cube_mesh(0.5)[0], [[0, 0, 1]] * 12)),
    ("vertices", lambda: hs.TriangleMesh(cube_mesh(0.5)[0][:, :2], cube_mesh(0.5)[1])),
    ("vertices", lambda: hs.TriangleMesh(np.where(cube_mesh(0.5)[0] > 0, np.inf, -0.5), cube_mesh(0.5)[1])),
    ("vertices", lambda: hs.TriangleMesh(cube_mesh(0.5)[0] * [1, 1, 0], cube_mesh(0.5)[1])),
    ("vertices", lambda: hs.Polygon([[0, 0], [1, 0]])),
    ("vertices", lambda: hs.Polygon([[0, 0], [1, 1], [1, 0], [0, 1]])),  # a bow tie
    ("vertices", lambda: hs.Polygon([[0, 0], [1, 0], [0, float("nan")]])),
    ("vertices", lambda: hs.Polygon([[0, 0, 0], [1, 0, 0], [0, 1, 0]])),
    ("vertices", lambda: hs.Polygon([[0, 0], [1, 0], [1, 0], [0, 1]])),
]


@pytest.mark.parametrize("field, make", BAD, ids=[f"{f}-{k}" for k, (f, _) in enumerate(BAD)])
def test_bad_shape_input_raises_invalid_input_naming_the_field(field, make):
    with pytest.raises(hs.InvalidInputError) as caught:
        make()
    assert field in str(caught.value)
    assert isinstance(caught.value, ValueError)


def test_scenes_reject_mixed_dimensions_and_non_obstacles():
    with pytest.raises(hs.InvalidInputError, match=r"obstacles\[1\]"):
        hs.Scene([hs.Ball([0, 0], 1.0), hs.Ball([0, 0, 0], 1.0)])
    with pytest.raises(hs.InvalidInputError, match=r"obstacles\[0\]"):
        hs.Scene([(0.0, 0.0)])
    with pytest.raises(hs.InvalidInputError, match="dim"):
        hs.Scene([hs.Capsule([0, 0], [1, 0], 0.2)], dim=3)
    with pytest.raises(TypeError):
        hs.Obstacle()
    ball = hs.Ball([0, 0], 1.0)
    with pytest.raises(hs.InvalidInputError, match="points"):
        ball.gauge([[0.0, 0.0, 0.0]])
    with pytest.raises(hs.InvalidInputError, match="directions"):
        ball.surface_points([[0.0, 0.0]])


# ---------------------------------------------------------------------------------------
# Pickling, equality, repr


def every_shape():
    vertices, triangles = cube_mesh(0.5, centre=(0.1, 0.2, 0.3))
    return [
        hs.Ball([0.1, 0.2], 0.3),
        hs.Ball([0.1, 0.2, 0.3], 0.3),
        hs.Cuboid([0.1, 0.2], [0.4, 0.5], angle=1.1),
        hs.Cuboid([0.1, 0.2, 0.3], [0.4, 0.5, 0.6], rotation=[0.3, -0.2, 0.9, 0.1]),
        hs.Cuboid([0.1, 0.2, 0.3], [0.4, 0.5, 0.6], rotation=rotation_from_quaternion([0.7, 0.1, 0.2, 0.3])),
        hs.Capsule([0.1, 0.2], [1.3, -0.7], 0.3),
        hs.Capsule([0.1, 0.2, 0.3], [1.3, -0.7, 0.2], 0.3),
        hs.Cylinder([0.1, 0.2, 0.3], [1.3, -0.7, 0.2], 0.3),
        hs.ConvexPolytope(np.random.default_rng(5).normal(size=(9, 2))),
        hs.ConvexPolytope(np.random.default_rng(6).normal(size=(12, 3))),
        hs.TriangleMesh(vertices, triangles),
        hs.TriangleMesh(*voxel_mesh(L_VOXELS, size=0.3)),
        hs.Polygon(L_POLYGON + 0.5),
    ]


def test_shapes_pickle_exactly_and_compare_by_value():
    shapes = every_shape()
    for shape in shapes:
        again = round_trip(shape)
        assert type(again) is type(shape) and again == shape, shape
        assert again.gauge(np.ones((1, shape.dim))).tobytes() == shape.gauge(np.ones((1, shape.dim))).tobytes()
        assert again.rotation_matrix.tobytes() == shape.rotation_matrix.tobytes()
        assert again.inradius == shape.inradius
        assert isinstance(shape, hs.Obstacle)
        assert repr(shape).lstrip("<").startswith(type(shape).__name__)
    for a, b in zip(shapes, shapes[1:]):
        assert a != b
    assert hs.Ball([0, 0], 1.0) == hs.Ball([0.0, 0.0], 1.0)
    assert hs.Ball([0, 0], 1.0) != hs.Ball([0, 0], 1.5)
    # A capsule of zero length is a ball in shape, but not the same obstacle.
    assert hs.Capsule([0, 0], [0, 0], 1.0) != hs.Ball([0, 0], 1.0)
    assert hs.Ball([0, 0], 1.0) != "ball"
    # The simple shapes' reprs rebuild them.
    for shape in (shapes[0], shapes[1], shapes[5], shapes[6], shapes[7], shapes[8], shapes[12]):
        rebuilt = eval(repr(shape), {k: getattr(hs, k) for k in hs.__all__})
        assert rebuilt == shape


def test_scenes_of_every_shape_pickle_and_keep_their_classes():
    shapes = every_shape()
    for dim in (2, 3):
        chosen = [s for s in shapes if s.dim == dim] + [hs.Superellipse([5, 5], [1, 1], 0.5) if dim == 2
                                                         else hs.Superellipsoid([5, 5, 5], [1, 1, 1], [0.5, 0.5])]
        scene = hs.Scene(chosen)
        assert scene.obstacles == chosen
        assert [type(o) for o in scene.obstacles] == [type(o) for o in chosen]
        again = round_trip(scene)
        assert again == scene and again.obstacles == chosen
        points = np.random.default_rng(dim).normal(size=(50, dim))
        expected = np.min([o.clearance(points) for o in chosen], axis=0)
        np.testing.assert_allclose(scene.clearance(points), expected, rtol=1e-13)


# ---------------------------------------------------------------------------------------
# Scene files


def scene_text(dim, obstacles):
    head = [3.0] + [0.0] * (dim - 1)
    direction = [1.0] + [0.0] * (dim - 1)
    step = [2.95] + [0.0] * (dim - 1)
    return json.dumps({
        "dim": dim,
        "obstacles": obstacles,
        "chain": {"straight": {"head": head, "direction": direction, "length": 1.0, "links": 5}},
        "path": {"points": [step]},
        "settings": {"body_radius": 0.02},
    })


def test_scene_files_with_every_shape_load_as_the_same_obstacles(tmp_path):
    vertices, triangles = cube_mesh(0.5, centre=(-3.0, 0.0, 0.0))
    files = {
        2: ([
            {"shape": "ball", "centre": [0, 1], "radius": 0.5},
            {"shape": "cuboid", "centre": [0, -1], "half_extents": [0.5, 0.25], "angle": 0.3},
            {"shape": "capsule", "start": [-1, 0], "end": [-1, 1], "radius": 0.2},
            {"shape": "convex_hull", "points": [[1, 1], [2, 1], [1.5, 2]]},
            {"centre": [-2, -2], "semi_axes": [0.5, 0.5], "exponents": [0.5]},
            {"shape": "polygon", "vertices": (L_POLYGON - 5.0).tolist()},
        ], [
            hs.Ball([0, 1], 0.5),
            hs.Cuboid([0, -1], [0.5, 0.25], angle=0.3),
            hs.Capsule([-1, 0], [-1, 1], 0.2),
            hs.ConvexPolytope([[1, 1], [2, 1], [1.5, 2]]),
            hs.Superellipse([-2, -2], [0.5, 0.5], 0.5),
            hs.Polygon(L_POLYGON - 5.0),
        ]),
        3: ([
            {"shape": "ball", "centre": [0, 1, 0], "radius": 0.5},
            {"shape": "cuboid", "centre": [0, -1, 0], "half_extents": [0.5, 0.25, 0.3], "quaternion": [1, 0, 0, 0]},
            {"shape": "cuboid", "centre": [0, -2, 0], "half_extents": [0.5, 0.25, 0.3], "euler": [0.1, 0.2, 0.3]},
            {"shape": "capsule", "start": [-1, 0, 0], "end": [-1, 1, 0], "radius": 0.2},
            {"shape": "cylinder", "start": [1, 0, 0], "end": [1, 0, 1], "radius": 0.2},
            {"shape": "convex_hull", "points": [[1, 1, 0], [2, 1, 0], [1.5, 2, 0], [1.5, 1.5, 1]]},
            {"shape": "triangle_mesh", "vertices": vertices.tolist(), "triangles": triangles.tolist()},
        ], [
            hs.Ball([0, 1, 0], 0.5),
            hs.Cuboid([0, -1, 0], [0.5, 0.25, 0.3], rotation=[1, 0, 0, 0]),
            None,
            hs.Capsule([-1, 0, 0], [-1, 1, 0], 0.2),
            hs.Cylinder([1, 0, 0], [1, 0, 1], 0.2),
            hs.ConvexPolytope([[1, 1, 0], [2, 1, 0], [1.5, 2, 0], [1.5, 1.5, 1]]),
            hs.TriangleMesh(vertices, triangles),
        ]),
    }
    for dim, (entries, expected) in files.items():
        path = tmp_path / f"shapes_{dim}d.json"
        path.write_text(scene_text(dim, entries))
        scene, chain, head_path = hs.load_scene_file(path)
        assert [o.kind for o in scene.obstacles] == [
            {"convex_hull": "convex_polytope"}.get(e.get("shape", "superquadric"), e.get("shape", "superquadric"))
            for e in entries]
        for got, want in zip(scene.obstacles, expected):
            if want is not None:
                assert got == want, (got, want)
            assert round_trip(got) == got
        assert round_trip(scene) == scene
        # The Euler-angle box: nalgebra's roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
        if dim == 3:
            roll, pitch, yaw = 0.1, 0.2, 0.3
            rx = np.array([[1, 0, 0], [0, np.cos(roll), -np.sin(roll)], [0, np.sin(roll), np.cos(roll)]])
            ry = np.array([[np.cos(pitch), 0, np.sin(pitch)], [0, 1, 0], [-np.sin(pitch), 0, np.cos(pitch)]])
            rz = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
            np.testing.assert_allclose(scene.obstacles[2].rotation_matrix, rz @ ry @ rx, atol=1e-14)
        result = hs.simulate(scene, chain, head_path)
        assert result.steps == 1
        again, _, _ = hs.parse_scene_file(path.read_text())
        assert again == scene


@pytest.mark.parametrize("entry, dim, field", [
    ({"shape": "cylinder", "start": [0, 0], "end": [0, 1], "radius": 0.2}, 2, "cylinder"),
    ({"shape": "ball", "centre": [0, 1], "radius": -0.5}, 2, "radius"),
    ({"shape": "ball", "centre": [0, 1], "radius": 0.5, "semi_axes": [1, 1]}, 2, "semi_axes"),
    ({"shape": "capsule", "start": [0, 0, 0], "radius": 0.5}, 3, "end"),
    ({"shape": "triangle_mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]]}, 3, "triangles"),
    ({"shape": "blob", "centre": [0, 0]}, 2, "blob"),
])
def test_bad_shape_entries_in_scene_files_name_the_field(entry, dim, field):
    with pytest.raises(hs.InvalidInputError) as caught:
        hs.parse_scene_file(scene_text(dim, [entry]))
    assert field in str(caught.value)


# ---------------------------------------------------------------------------------------
# Pictures


def test_outlines_and_surfaces_lie_on_the_obstacles():
    from hypersnake.plotting import obstacle_outline, obstacle_surface

    for shape in every_shape():
        if shape.dim == 2:
            outline = obstacle_outline(shape)
            np.testing.assert_allclose(shape.gauge(outline), 1.0, rtol=1e-9)
        else:
            surface = obstacle_surface(shape, 12)
            if len(surface) == 3:
                points = np.stack([a.ravel() for a in surface], axis=1)
                np.testing.assert_allclose(shape.gauge(points), 1.0, rtol=1e-9)
            else:
                vertices, triangles = surface
                assert triangles.max() < len(vertices)
                if shape.is_convex:
                    np.testing.assert_allclose(shape.gauge(vertices[np.unique(triangles)]), 1.0, rtol=1e-9)
                    # The hull's triangles cover its whole surface: scipy's area.
                    a, b, c = (vertices[triangles[:, i]] for i in range(3))
                    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
                    assert area == pytest.approx(ConvexHull(vertices).area, rel=1e-9)


@pytest.mark.parametrize("dim", [2, 3])
def test_snapshots_draw_every_shape(dim, tmp_path):
    shapes = [s for s in every_shape() if s.dim == dim]
    scene = hs.Scene(shapes)
    head = [6.0] + [0.0] * (dim - 1)
    direction = [1.0] + [0.0] * (dim - 1)
    chain = hs.Chain.straight(head, direction, 1.0, 5)
    path = [[6.0 - 0.05 * k] + [0.0] * (dim - 1) for k in range(1, 11)]
    result = hs.simulate(scene, chain, path)
    out = tmp_path / "shapes.png"
    fig = hs.plot_snapshots(scene, result, out=out)
    assert out.stat().st_size > 10_000
    ax = fig.axes[0]
    if dim == 2:
        assert len(ax.patches) == len(shapes)  # one filled outline per obstacle
    else:
        assert len(ax.collections) >= len(shapes)
    # The view is fitted to the bodies (here a short body at one end of the scene), and
    # `limits` widens it to every obstacle.
    assert ax.get_xlim()[0] <= result.positions[..., 0].min() and ax.get_xlim()[1] >= result.positions[..., 0].max()
    lower = np.min([s.bounds[0] for s in shapes], axis=0)
    upper = np.max([s.bounds[1] for s in shapes], axis=0)
    assert ax.get_xlim()[0] > lower[0]
    ax = hs.plot_snapshots(scene, result, limits=[lower, upper]).axes[0]
    assert ax.get_xlim()[0] <= lower[0] and ax.get_xlim()[1] >= upper[0]
    hs.animate(scene, result, tmp_path / "shapes.gif", frames=3)
    assert open(tmp_path / "shapes.gif", "rb").read(6) == b"GIF89a"
