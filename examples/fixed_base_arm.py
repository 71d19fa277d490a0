"""A fixed-base arm reaching round obstacles: the picture in docs/features.md, "Fixed base".

The tail of a 12-link arm (6 long) is anchored at the origin; its head reaches in turn for
targets behind two obstacles, by FABRIK-style passes in which every link step keeps its joint
clear. The last target is beyond the arm's length and is reported out of reach.

    python examples/fixed_base_arm.py [OUT.png]      # default docs/images/fixed_base_arm.png
"""

import sys

import numpy as np

import hypersnake as hs


def main(out: str = "docs/images/fixed_base_arm.png") -> None:
    scene = hs.Scene([
        hs.Superellipse([2.0, 2.0], [0.9, 0.5], 0.3, angle=0.6),
        hs.Superellipse([-1.6, 2.6], [0.6, 0.6], 1.0),
    ])
    arm = hs.FixedBaseChain(hs.Chain.straight([0, 6], [0, -1], 6.0, 12))
    targets = np.array([[3.0, 3.2], [-2.2, 3.8], [0.5, 4.0], [2.8, 1.2], [5.0, 5.0]])
    poses, reports = arm.reach_path(scene, targets)
    for target, report in zip(targets, reports):
        print(f"target {target}: {report.status}, head error {report.head_error:.2e}, "
              f"{report.passes} passes")
    clearance = min(float(scene.clearance(pose).min()) for pose in poses)
    print(f"smallest joint clearance g - 1 over all poses: {clearance:.3e}")
    hs.plot_reach(scene, poses, targets, reached=[r.reached for r in reports], out=out,
                  title="fixed-base arm (12 links) reaching round obstacles")
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
