"""Sweeps over several processes (jax.distributed, two CPU processes on localhost) equal one process."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import textwrap
import time

import numpy as np

# argv: process id (-1: a single process with both devices) and the coordinator's port.
WORKER = textwrap.dedent("""
    import json, sys
    import jax
    process_id, port = int(sys.argv[1]), sys.argv[2]
    if process_id >= 0:
        jax.distributed.initialize(
            coordinator_address=f"localhost:{port}", num_processes=2, process_id=process_id
        )
    import numpy as np
    import elastoswim as es
    assert len(jax.devices()) == 2 and jax.process_count() == (1 if process_id < 0 else 2)
    base = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    grid = {"eps": [0.05, 0.1, 0.2], "L": [8.0, 12.0, 20.0]}
    ode = lambda p: es.mean_velocity(p, "ode", es.SwimmerConfig())
    evaluated = []  # the points this process evaluates itself

    def closed(p):  # a pytree output
        jax.debug.callback(lambda *point: evaluated.append([float(x) for x in point]), p.eps, p.L)
        return es.mean_velocity(p, "closed", es.SwimmerConfig()), p.L

    out = {}
    for name, fn in (("ode", ode), ("closed", closed)):
        value = es.sweep(fn, base, grid, chunk_size=4, progress=True)  # 9 points: 3 chunks, 3 padded
        assert all(x.shape == (3, 3) and x.is_fully_addressable for x in jax.tree.leaves(value))
        out[name] = [np.asarray(x).tolist() for x in jax.tree.leaves(value)]
    out["evaluated"] = sorted(evaluated)
    try:  # L = 1.5 lies in the shard of the second process (or device): every process raises
        es.sweep(closed, base, {"eps": [0.1], "L": [8.0, 12.0, 20.0, 1.5]}, chunk_size=4)
    except es.ModelError as error:
        out["error"] = str(error)
    print(json.dumps(out))  # the last line; gloo prints its own lines on stdout
""")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("localhost", 0))
        return sock.getsockname()[1]


def test_two_processes_equal_one_process_over_two_devices(tmp_path):
    # gRPC (the coordinator) honours proxy variables: keep localhost traffic away from any proxy.
    env = {key: value for key, value in os.environ.items() if not key.lower().endswith("_proxy")}
    env.update(JAX_ENABLE_X64="1", JAX_PLATFORMS="cpu")
    port = str(_free_port())
    runs = {"first": (1, "0", port), "second": (1, "1", port), "single": (2, "-1", "0")}
    children = {}
    for name, (devices, *argv) in runs.items():  # to files: a full pipe would stall a child
        with open(tmp_path / f"{name}.out", "w") as out, open(tmp_path / f"{name}.err", "w") as err:
            children[name] = subprocess.Popen(
                [sys.executable, "-c", WORKER, *argv],
                stdout=out,
                stderr=err,
                env={**env, "XLA_FLAGS": f"--xla_force_host_platform_device_count={devices}"},
            )
    deadline = time.monotonic() + 180
    try:
        for child in children.values():
            child.wait(timeout=max(deadline - time.monotonic(), 1))
    finally:  # a process stuck waiting for its peer must not outlive the test
        for child in children.values():
            if child.poll() is None:
                child.kill()
                child.wait()
    err = {name: (tmp_path / f"{name}.err").read_text() for name in runs}
    for name, child in children.items():
        assert child.returncode == 0, f"{name}: {err[name][-3000:]}"
    result = {name: json.loads((tmp_path / f"{name}.out").read_text().splitlines()[-1]) for name in runs}
    assert "3/3 chunks" in err["first"] and "chunks" not in err["second"]  # process 0 draws the bar
    # 3 chunks of 4 lanes (the last padded with the last point): process 0 evaluates the first 2 of each
    points = [[eps, L] for eps in (0.05, 0.1, 0.2) for L in (8.0, 12.0, 20.0)]
    lanes = [points[min(lane, 8)] for lane in range(12)]
    assert result["first"].pop("evaluated") == sorted(lanes[k] for k in range(12) if k % 4 < 2)
    assert result["second"].pop("evaluated") == sorted(lanes[k] for k in range(12) if k % 4 >= 2)
    assert result["single"].pop("evaluated") == sorted(lanes)
    for fn in ("ode", "closed"):
        for first, second, single in zip(*(result[name][fn] for name in runs), strict=True):
            np.testing.assert_array_equal(first, second, err_msg=fn)  # every process has the full result
            np.testing.assert_array_equal(first, single, err_msg=fn)  # bit for bit as in one process
    np.testing.assert_array_equal(result["single"]["closed"][1], [[8.0, 12.0, 20.0]] * 3)
    assert (
        result["first"]["error"] == "sweep: a check inside fn failed in process 1: its reason is raised there"
    )
    assert result["second"]["error"] == result["single"]["error"]
    assert result["single"]["error"].startswith("L must be > 2")
