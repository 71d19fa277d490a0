"""A thick body (radius 0.05) winding round every obstacle shape, 2D and 3D.

Writes docs/images/shapes_2d.png and docs/images/shapes_3d.png and prints, for each, the smallest
clearance of any link (distance minus the body radius) and how many link steps were in contact.

    python examples/shapes.py
"""

from pathlib import Path

import numpy as np

import hypersnake as hs

HERE = Path(__file__).parent
IMAGES = HERE.parent / "docs" / "images"
BODY = hs.LinkStepSettings(body_radius=0.05)

# 2D: the head weaves over and under each shape in turn.
scene_2d = hs.Scene([
    hs.Ball(centre=[1.0, 0.0], radius=0.3),
    hs.Cuboid(centre=[2.2, 0.0], half_extents=[0.3, 0.2], angle=0.3),
    hs.Capsule(start=[3.3, -0.3], end=[3.3, 0.3], radius=0.2),
    hs.ConvexPolytope([[4.2, -0.3], [4.8, -0.2], [4.4, 0.3]]),
    hs.Polygon([[5.4, -0.35], [6.0, -0.35], [6.0, -0.1], [5.65, -0.1], [5.65, 0.3], [5.4, 0.3]]),
    hs.Superellipse([7.4, 0.0], [0.35, 0.3], exponent=0.3),
])
corners_2d = [[-0.5, 0.0], [1.0, 0.6], [1.6, 0.0], [2.2, -0.7], [2.8, 0.0], [3.3, 0.85],
              [3.8, 0.0], [4.5, -0.8], [5.1, 0.0], [5.7, 0.95], [6.45, 0.0], [7.4, -0.8],
              [8.3, 0.0]]
path_2d = hs.rounded_polyline(corners_2d, radius=0.25, spacing=0.03, steps=400)
chain_2d = hs.Chain.straight([-0.5, 0], [-1, 0], 2.0, 25, settings=BODY)
result_2d = hs.simulate(scene_2d, chain_2d, path_2d)
print(f"2D: {result_2d.steps} steps, smallest link clearance {result_2d.min_clearance.min():.3e}, "
      f"{int(result_2d.links_in_contact.sum())} link steps in contact")
hs.plot_snapshots(scene_2d, result_2d, body_radius=BODY.body_radius, out=str(IMAGES / "shapes_2d.png"),
                  title="a body of radius 0.05 round a disc, a box, a capsule, a hull, an L polygon and a superellipse")

# 3D: a cylinder, a turned box, an L-shaped closed mesh (two boxes' surface) and a ball.
def l_prism(origin, size, depth):
    outline = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    vertices = [[origin[0] + x * size, origin[1] + y * size, origin[2] + z]
                for z in (0.0, depth) for (x, y) in outline]
    n = len(outline)
    triangles = []
    for a, b, c in [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5)]:
        triangles += [[a, c, b], [a + n, b + n, c + n]]
    for i in range(n):
        j = (i + 1) % n
        triangles += [[i, j, j + n], [i, j + n, i + n]]
    return hs.TriangleMesh(vertices, triangles)

scene_3d = hs.Scene([
    hs.Cylinder([1.0, 0.0, -1.0], [1.0, 0.0, 1.0], 0.3),
    hs.Cuboid([2.3, 0.0, 0.0], [0.3, 0.3, 0.5], rotation=[0.95, 0.0, 0.0, 0.3]),
    l_prism((3.3, -0.2, -0.6), 0.4, 0.5),
    hs.Ball([5.6, 0.0, 0.0], 0.35),
])
corners_3d = [[-0.5, 0, 0], [1.0, 0.55, 0.0], [1.6, 0, 0.0], [2.3, -0.75, 0.0], [3.0, 0, 0.0],
              [3.9, 0.3, 0.6], [4.8, 0, 0.0], [5.6, 0.0, 0.6], [6.5, 0, 0]]
path_3d = hs.rounded_polyline(corners_3d, radius=0.25, spacing=0.03, steps=300)
chain_3d = hs.Chain.straight([-0.5, 0, 0], [-1, 0, 0], 2.0, 25, settings=BODY)
result_3d = hs.simulate(scene_3d, chain_3d, path_3d)
print(f"3D: {result_3d.steps} steps, smallest link clearance {result_3d.min_clearance.min():.3e}, "
      f"{int(result_3d.links_in_contact.sum())} link steps in contact")
hs.plot_snapshots(scene_3d, result_3d, body_radius=BODY.body_radius, out=str(IMAGES / "shapes_3d.png"),
                  title="a body of radius 0.05 round a cylinder, a box, an L-shaped mesh and a ball")
# A link whose anchor touches an obstacle to rounding may end up to twice GJK's noise
# (1e-7 r + 1e-9 l) inside the radius: see docs/guarantees.md.
assert np.all(result_2d.min_clearance >= -2e-8) and np.all(result_3d.min_clearance >= -2e-8)
