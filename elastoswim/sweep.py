"""Parameter sweeps: one function of ``SwimmerParams`` over a grid, jit + vmap, in chunks, on every device.

``sweep(fn, params, grid)`` builds the outer product of the ``grid`` axes on top of ``params``, splits
it into chunks (a progress bar counts them), and evaluates each chunk with ``jit(shard_map(vmap(fn)))``
over a 1-D mesh of the devices: each device runs its own slice in its own while loop. For adaptive
solves this is much faster than letting the compiler shard one vmapped ``diffeqsolve`` (whose single
while loop would then synchronise every device at every step; docs/numerics.md). The same code runs on
one CPU, several GPUs, or several processes or hosts: after ``jax.distributed.initialize`` the mesh spans
every process's devices, every process builds the same grid, feeds only the shards on its own devices,
and gets the full result back (docs/howto/devices.md).

vmap of an adaptive solve runs every member of a chunk until its slowest finishes (a batched while loop
stops when all its members do), so a sweep over very different stiffness (e.g. nu over decades) is
cheaper in chunks, grouped by difficulty.

``sweep_mean_velocity(params, grid, tol)`` is the sweep of Ubar at a requested tolerance: it picks the
cheapest method and config that meet it at every corner of the grid (``choose.choose_for_grid``; the
ODE's constant steps where they suffice, at a few microseconds a point), says which, and sweeps it.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Mapping, Sequence
from functools import lru_cache

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jax.experimental import multihost_utils
from jax.sharding import Mesh, NamedSharding, PartitionSpec

from ._progress import Progress
from ._validate import ModelError, readable, require_float64
from .choose import MethodChoice, choose_for_grid
from .cycle import mean_velocity
from .params import SwimmerConfig, SwimmerParams, leaf_at, params_leaf

AXIS = "sweep"


def _leaf(params: SwimmerParams, name: str):
    try:
        return params_leaf(params, name)
    except ValueError as error:
        raise ValueError(f"sweep: grid axis: {error}") from None


def grid_params(
    params: SwimmerParams, grid: Mapping[str, Sequence[float]]
) -> tuple[SwimmerParams, tuple[int, ...]]:
    """``params`` with every array leaf given a leading batch axis: the outer product of the ``grid``
    axes (``{"eps": [...], "L": [...], "forcing.nu": [...]}``, each 1-D, or (n, *leaf shape) for an
    array leaf such as ``"forcing.sin"``), flattened in C order. Returns the batch and the grid shape."""
    if not isinstance(params, SwimmerParams):
        raise TypeError("sweep: params must be a SwimmerParams")
    names = list(grid)
    values = {}
    for name in names:
        leaf = _leaf(params, name)
        given = np.asarray(grid[name]) if isinstance(grid[name], (list, tuple)) else grid[name]
        require_float64(given, where=f"sweep grid axis {name!r}")
        axis = np.asarray(given, dtype=leaf.dtype)
        if axis.ndim != 1 + leaf.ndim or axis.shape[1:] != leaf.shape or axis.shape[0] == 0:
            raise ValueError(
                f"sweep: grid axis {name!r} must have shape (n, *{leaf.shape}) with n >= 1, got {axis.shape}"
            )
        values[name] = axis
    shape = tuple(values[name].shape[0] for name in names)
    size = math.prod(shape)
    index = np.indices(shape).reshape(len(shape), size) if names else np.zeros((0, 1), int)
    # Built on the host with NumPy (one transfer per chunk later), not as many small device operations.
    batched = jax.tree.map(lambda x: np.broadcast_to(np.asarray(x), (size, *np.shape(x))), params)
    for name, idx in zip(names, index, strict=True):
        batched = eqx.tree_at(lambda p, name=name: leaf_at(p, name), batched, values[name][idx])
    return batched, shape


@lru_cache(maxsize=64)
def _compiled(fn: Callable, devices: tuple) -> tuple[Callable, NamedSharding]:
    """``jit(shard_map(vmap(fn)))`` over a 1-D mesh of ``devices``, and the batch's sharding on that mesh;
    cached so a sweep compiles once."""
    mesh = Mesh(np.array(devices), (AXIS,))
    spec = PartitionSpec(AXIS)
    mapped = eqx.filter_jit(
        jax.shard_map(jax.vmap(fn), mesh=mesh, in_specs=spec, out_specs=spec, check_vma=False)
    )
    return mapped, NamedSharding(mesh, spec)


def _across_processes(mapped: Callable, piece, sharding: NamedSharding):
    """``mapped`` over a mesh spanning several processes: the chunk (NumPy leaves, the same on every
    process) goes in as global arrays, of which this process transfers only its own devices' shards,
    and the output comes back whole on every process, on its default device."""
    placed = jax.tree.map(
        lambda x: jax.make_array_from_callback(x.shape, sharding, lambda index: x[index]), piece
    )
    try:
        out, error = jax.block_until_ready(mapped(placed)), None
    except Exception as caught:
        out, error = None, caught
    # Every process learns whether any failed: the others would otherwise wait for it in the gather until
    # the runtime's timeouts end them, minutes later.
    failed = np.flatnonzero(multihost_utils.process_allgather(np.asarray(error is not None)))
    if error is not None:
        raise error
    if failed.size:
        raise ModelError(
            f"sweep: a check inside fn failed in process {', '.join(map(str, failed))}: its reason is raised there"
        )
    return jax.tree.map(jnp.asarray, multihost_utils.process_allgather(out, tiled=True))


@readable
def sweep(
    fn: Callable[[SwimmerParams], object],
    params: SwimmerParams,
    grid: Mapping[str, Sequence[float]] | None = None,
    *,
    chunk_size: int | None = None,
    progress: bool = False,
    devices: Sequence | None = None,
):
    """``fn`` (a pure function of one ``SwimmerParams`` returning arrays) over a parameter grid.

    params: the template; with ``grid=None`` it must already carry a leading batch axis on every leaf.
    grid: ``{leaf path: values}`` axes of an outer product (``grid_params``). chunk_size: points per
    compiled call (default: all at once, rounded up to a multiple of the device count); the last chunk
    is padded with copies of the last point, so every chunk reuses one compiled program. progress:
    print a bar on stderr (process 0 only). devices: default ``jax.devices()``, every device of every
    process (after ``jax.distributed.initialize``; the local devices otherwise); the batch is sharded
    over them, and a mesh spanning several processes needs every process to make the same call.

    Returns ``fn``'s outputs with the grid shape (or the batch length) prepended: sharded over the
    devices when this process owns them all, else gathered, the full result on every process. Errors
    raised inside ``fn`` (``equinox.error_if``) stop the sweep with their message (across processes, in
    the processes holding the bad point; the others raise a ``ModelError`` naming those).
    """
    if grid is not None:
        params, shape = grid_params(params, grid)
    else:
        lengths = {jnp.shape(x)[0] if jnp.ndim(x) else None for x in jax.tree.leaves(params)}
        if len(lengths) != 1 or None in lengths:
            raise ValueError(
                "sweep: without a grid, every array leaf of params needs the same leading batch axis"
            )
        shape = (lengths.pop(),)
    require_float64(*jax.tree.leaves(params), where="sweep")
    devices = tuple(jax.devices() if devices is None else devices)
    if not devices:
        raise ValueError("sweep: devices must not be empty")
    size = math.prod(shape)
    if size == 0:
        raise ValueError("sweep: the batch is empty")
    chunk = size if chunk_size is None else int(chunk_size)
    if chunk < 1:
        raise ValueError(f"sweep: chunk_size must be >= 1, got {chunk_size}")
    chunk = -(-min(chunk, size) // len(devices)) * len(devices)
    chunks = -(-size // chunk)
    padded = jax.tree.map(
        lambda x: np.concatenate([x, np.repeat(x[-1:], chunks * chunk - size, axis=0)]),
        jax.tree.map(np.asarray, params),
    )
    mapped, sharding = _compiled(fn, devices)
    # A process owning every device hands jit the NumPy chunk itself (placing it first measured ~0.25 ms
    # a chunk more). Across processes each chunk's output is gathered at once: concatenating global
    # chunks first would move shards between processes twice.
    local = sharding.is_fully_addressable
    outputs = []
    # One bar for the whole sweep, however many processes run it; an error ends the bar's line first.
    with Progress(chunks, progress and jax.process_index() == 0, label="sweep") as bar:
        for i in range(chunks):
            piece = jax.tree.map(lambda x, i=i: x[i * chunk : (i + 1) * chunk], padded)
            if local:
                outputs.append(jax.block_until_ready(mapped(piece)))
            else:
                outputs.append(_across_processes(mapped, piece, sharding))
            bar.update(i + 1)
    result = outputs[0] if chunks == 1 else jax.tree.map(lambda *xs: jnp.concatenate(xs), *outputs)
    return jax.tree.map(lambda x: x[:size].reshape(*shape, *x.shape[1:]), result)


@readable
def sweep_mean_velocity(
    params: SwimmerParams,
    grid: Mapping[str, Sequence[float]],
    tol: float,
    config: SwimmerConfig = SwimmerConfig(),
    *,
    relative: bool = True,
    chunk_size: int | None = None,
    progress: bool = False,
    devices: Sequence | None = None,
) -> tuple[jax.Array, MethodChoice]:
    """Ubar over a grid at the requested tolerance ``tol`` (relative to |Ubar| unless ``relative=False``):
    ``(ubar, choice)``, ``ubar`` with the grid's shape and ``choice`` the ``MethodChoice`` used for every
    point (``choose.choose_for_grid``: its estimate is the worst corner's). With ``progress`` the choice
    is printed on stderr before the sweep's bar. The other arguments are ``sweep``'s."""
    choice = choose_for_grid(params, grid, tol, config, relative=relative)
    if progress and jax.process_index() == 0:
        print(f"sweep: {describe(choice)}", file=sys.stderr, flush=True)
    ubar = sweep(
        _mean_velocity_of(choice.method, choice.config),
        params,
        grid,
        chunk_size=chunk_size,
        progress=progress,
        devices=devices,
    )
    return ubar, choice


@lru_cache
def _mean_velocity_of(method: str, config: SwimmerConfig) -> Callable[[SwimmerParams], jax.Array]:
    """One function per (method, config), so a repeated sweep reuses its compiled program (``_compiled``
    is cached by the function)."""
    return lambda p: mean_velocity(p, method, config)


def describe(choice: MethodChoice) -> str:
    """One line: the method, its settings and the estimated error of a ``MethodChoice``."""
    config = choice.config
    if choice.method != "ode":
        setting = f"order {config.order}"
    elif config.step == "constant":
        setting = f"{config.steps_per_cycle} constant {config.solver} steps per cycle"
    else:
        setting = f"{config.solver}, rtol {config.rtol:g}"
    return f"method {choice.method!r} ({setting}), estimated error {choice.estimate:.1e}"
