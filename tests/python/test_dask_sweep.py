"""The Dask example (examples/dask_sweep.py) on a small LocalCluster of worker processes: the
package's objects pickled to the workers, every job's result gathered, the failures kept, the
dataset written as Zarr and read back, and each run equal to the same run made here."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

import hypersnake as hs

from conftest import ROOT

distributed = pytest.importorskip("dask.distributed", reason="dask is in the test extra")
xr = pytest.importorskip("xarray")


def load_example():
    spec = importlib.util.spec_from_file_location("dask_sweep", ROOT / "examples" / "dask_sweep.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_monte_carlo_sweep_on_a_local_cluster(tmp_path):
    sweep = load_example()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        data = sweep.sweep(client, fields=3, paths=3, seed=0)
        workers = {w.get("id") or k for k, w in client.scheduler_info()["workers"].items()}
        assert len(workers) == 2
    assert data.sizes["field"] == 3 and data.sizes["path"] == 3
    failed = data["failed"].values
    # Both kinds of outcome, each kept in its place.
    assert failed.any() and not failed.all(), failed
    assert set(data["error_type"].values[failed]) <= {"HeadInsideObstacleError", "InfeasibleLinkStepError"}
    assert all("step" in message for message in data["error"].values[failed])
    assert (data["steps"].values[~failed] == data.attrs["steps_requested"]).all()
    assert (data["steps"].values[failed] < data.attrs["steps_requested"]).all()
    assert (data["max_link_length_error"].values < 1e-12).all()
    # The same job here gives the same final body, bit for bit.
    for field in range(3):
        for p in range(3):
            scene = sweep.random_field(field)
            path = sweep.head_path(float(data["offset"].values[p]))
            chain = hs.Chain.straight(path[0] - [0.05, 0.0], [-1.0, 0.0], sweep.LENGTH, sweep.LINKS,
                                      settings=hs.LinkStepSettings(body_radius=sweep.RADIUS))
            local = sweep.run_job(scene, chain, path)
            assert local["final_body"].tobytes() == data["final_body"].values[field, p].tobytes()
            assert local["steps"] == int(data["steps"].values[field, p])
    store = tmp_path / "sweep.zarr"
    data.to_zarr(store, mode="w", consolidated=False)
    again = xr.open_zarr(store, consolidated=False).load()
    assert again["final_body"].values.tobytes() == data["final_body"].values.tobytes()
    assert list(again["error"].values.ravel()) == list(data["error"].values.ravel())
