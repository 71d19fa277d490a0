"""A Monte Carlo sweep on a Dask cluster: random obstacle fields x head paths, each run on a
worker, the results gathered into one xarray dataset and written as Zarr, with every failed
run kept (its error and the steps it completed).

Needs the extra ``dask`` (``python3 -m pip install '.[dask]'``: dask.distributed, xarray, zarr).

On this machine (a LocalCluster of worker processes):

    python3 examples/dask_sweep.py --fields 16 --paths 8 --out sweep.zarr

On a cluster of machines: start a scheduler and workers (each machine with the same version of
hypersnake installed), and pass the scheduler's address; write to storage every worker and the
client can reach:

    dask scheduler                                  # on one machine; prints tcp://HOST:8786
    dask worker tcp://HOST:8786 --nthreads 1        # on each machine, as many as it has cores
    python3 examples/dask_sweep.py --scheduler tcp://HOST:8786 --fields 1000 --paths 20 --out /shared/sweep.zarr

(On a batch system, ``dask_jobqueue.SLURMCluster`` and its kin start the workers as jobs; hand
its ``Client`` to :func:`sweep` the same way.) The scenes, chains and paths are pickled to the
workers (hypersnake's objects pickle bit for bit), each job runs ``hs.simulate`` (which
releases the GIL: a worker may run several threads), and only the small summaries travel
back, with the final body of each run.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

import hypersnake as hs

#: The body every job moves: 12 links, 2 long, whole-body clearance of radius 0.02.
LINKS, LENGTH, RADIUS = 12, 2.0, 0.02


def random_field(seed: int, count: int = 6) -> hs.Scene:
    """``count`` superellipses and discs at random in the box [2, 10] x [-2, 2], seeded."""
    rng = np.random.default_rng(seed)
    obstacles: List[hs.Obstacle] = []
    for _ in range(count):
        centre = [rng.uniform(2.0, 10.0), rng.uniform(-2.0, 2.0)]
        if rng.random() < 0.5:
            obstacles.append(hs.Ball(centre, rng.uniform(0.15, 0.4)))
        else:
            semi_axes = rng.uniform(0.15, 0.45, size=2)
            obstacles.append(hs.Superellipse(centre, semi_axes, rng.uniform(0.3, 1.0), angle=rng.uniform(0, np.pi)))
    return hs.Scene(obstacles)


def head_path(offset: float, steps: int = 240) -> np.ndarray:
    """A gentle wave along +x at height ``offset``, from x = 0 to x = 12."""
    x = np.linspace(0.05, 12.0, steps)
    return np.stack([x, offset + 0.4 * np.sin(0.8 * x)], axis=1)


def run_job(scene: hs.Scene, chain: hs.Chain, path: np.ndarray) -> Dict[str, Any]:
    """One run, on a worker: its summary, and its final body; a failure is a result too."""
    start = time.perf_counter()
    try:
        result = hs.simulate(scene, chain, path)
        error, kind = "", ""
    except hs.HypersnakeError as failure:
        if failure.partial is None:
            raise
        result, error, kind = failure.partial, str(failure), type(failure).__name__
    seconds = time.perf_counter() - start
    clearance = result.min_clearance
    return {
        "failed": bool(kind),
        "error_type": kind,
        "error": error,
        "steps": result.steps,
        "seconds": seconds,
        "min_clearance": float(clearance.min()) if len(clearance) else float("inf"),
        "max_link_length_error": result.max_link_length_error(),
        "steps_with_contact": int(np.count_nonzero(result.links_in_contact)),
        "final_body": result.positions[-1],
    }


def sweep(client: Any, fields: int, paths: int, seed: int = 0) -> Any:
    """Runs every (field, path) pair on the cluster behind ``client`` and gathers the results
    into one ``xarray.Dataset`` over (``field``, ``path``)."""
    import xarray as xr

    offsets = np.linspace(-1.5, 1.5, paths)
    chain = hs.Chain.straight([0.0, 0.0], [-1.0, 0.0], LENGTH, LINKS,
                              settings=hs.LinkStepSettings(body_radius=RADIUS))
    scenes = [random_field(seed + k) for k in range(fields)]
    heads = [head_path(offset) for offset in offsets]
    jobs = []
    for scene in scenes:
        for path in heads:
            start = hs.Chain.straight(path[0] - [0.05, 0.0], [-1.0, 0.0], LENGTH, LINKS, settings=chain.settings)
            # The scene, chain and path are pickled to the worker that runs the job.
            jobs.append(client.submit(run_job, scene, start, path, pure=False))
    results = client.gather(jobs)
    shape = (fields, paths)

    def table(name: str) -> np.ndarray:
        return np.array([r[name] for r in results]).reshape(shape)

    return xr.Dataset(
        {
            "failed": (("field", "path"), table("failed")),
            "error_type": (("field", "path"), table("error_type").astype(object)),
            "error": (("field", "path"), table("error").astype(object)),
            "steps": (("field", "path"), table("steps")),
            "seconds": (("field", "path"), table("seconds")),
            "min_clearance": (("field", "path"), table("min_clearance")),
            "max_link_length_error": (("field", "path"), table("max_link_length_error")),
            "steps_with_contact": (("field", "path"), table("steps_with_contact")),
            "final_body": (("field", "path", "joint", "axis"),
                           np.stack([r["final_body"] for r in results]).reshape(shape + (LINKS + 1, 2))),
        },
        coords={"field": np.arange(fields), "path": np.arange(paths), "offset": ("path", offsets),
                "joint": np.arange(LINKS + 1), "axis": np.array(["x", "y"], dtype=object)},
        attrs={"seed": seed, "links": LINKS, "length": LENGTH, "body_radius": RADIUS,
               "steps_requested": len(heads[0]), "hypersnake_version": hs.__version__},
    )


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fields", type=int, default=8, help="random obstacle fields (default 8)")
    parser.add_argument("--paths", type=int, default=4, help="head paths per field (default 4)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    parser.add_argument("--scheduler", help="the address of a running Dask scheduler (default: a LocalCluster)")
    parser.add_argument("--out", default="sweep.zarr", help="the Zarr store to write (default sweep.zarr)")
    args = parser.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        data = sweep(client, args.fields, args.paths, args.seed)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    data.to_zarr(args.out, mode="w", consolidated=False)
    failed = int(data["failed"].sum())
    print(f"{data.sizes['field'] * data.sizes['path']} runs, {failed} failed "
          f"({', '.join(sorted(set(data['error_type'].values.ravel()) - {''})) or 'none'}); wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
