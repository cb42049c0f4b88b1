"""Structured grid jobs from TOML files (``meshloom build JOB.toml``).

A job has one ``[[block]]`` table per block and optional ``[[connection]]`` tables and an
``[output]`` table. Lengths are in the units of the coordinates; angles in degrees.

    [output]
    file = "channel.x"            # .x/.xyz/.p3d/.g (Plot3D), .vts, .vtm
    format = "plot3d-ascii"       # plot3d-ascii | plot3d (unformatted, float64) | vts | vtm
    plot = "channel.png"          # optional picture of grid + quality

    [[block]]
    name = "channel"
    method = "tfi"                # tfi | domain-vertex | example
    ni = 61
    nj = 31
    parametrization = "arclength" # or "uniform"
    orthogonal = { bottom = 1e-3 }
    [block.bottom]                # bottom, right, top, left: counter-clockwise, shared corners
    type = "parametric"           # line | polyline | spline | arc | parametric
    x = "t"                       # numpy expressions of t (sin, cos, exp, sqrt, pi, ...)
    y = "0.1*sin(pi*t)"
    t = [0.0, 2.0]
    distribution = { kind = "tanh", first = 0.01, last = 0.01 }   # spacings in length units

Side types: ``line`` (``from``, ``to``), ``polyline``/``spline`` (``points``), ``arc``
(``center``, ``radius``, ``start``, ``end`` in degrees, counter-clockwise when end > start) and
``parametric``. ``example`` blocks take ``example = "two-ellipses"`` (see meshloom.examples.registry.ALL) plus
that example's keyword arguments; ``domain-vertex`` blocks take ``vertices`` and ni, nj (, nk).
Connections: ``blocks = ["a", "b"]``, ``faces = ["imax", "imin"]``, ``transform = [1]``; or a
top-level ``connect = "auto"`` to find every matching face pair.
"""
from __future__ import annotations

import ast
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._core import InputError
from ..examples.registry import ALL as EXAMPLES
from ..structured.curve import CubicSpline, ParametricCurve, Polyline, discretize
from ..structured.domain_vertex import domain_vertex
from ..structured.grid import StructuredGrid
from ..structured.multiblock import Connection, MultiBlockGrid, find_connections
from ..structured.stretching import distribution as named_distribution
from ..structured.tfi import tfi

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["Job", "load_job", "run_job"]

_SIDES = ("bottom", "right", "top", "left")
_MATH = {name: getattr(np, name) for name in (
    "sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh", "exp", "log",
    "log10", "sqrt", "abs", "sign", "minimum", "maximum", "where", "clip")}
_MATH.update(pi=np.pi, e=np.e)


@dataclass
class Job:
    """A parsed job: the raw tables plus where relative paths are taken from."""

    blocks: list[dict]
    connections: list[dict] = field(default_factory=list)
    output: dict = field(default_factory=dict)
    connect: str = "none"
    folder: Path = Path(".")
    source: str = "<job>"


def load_job(path: str | Path) -> Job:
    """Read and check a TOML job file; InputError naming the file and problem otherwise."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"job file not found: {path}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"job file {path} is not valid TOML: {err}") from None
    blocks = data.get("block", [])
    if not isinstance(blocks, list) or not blocks:
        raise InputError(f"job file {path} has no [[block]] tables")
    unknown = set(data) - {"block", "connection", "output", "connect"}
    if unknown:
        raise InputError(f"job file {path}: unknown top-level keys {sorted(unknown)}")
    return Job(blocks, data.get("connection", []), data.get("output", {}), data.get("connect", "none"),
               path.parent, str(path))


def _expression(text: str, where: str):
    """A numpy expression of t, checked to use only arithmetic and the functions in _MATH."""
    try:
        tree = ast.parse(str(text), mode="eval")
    except SyntaxError as err:
        raise InputError(f"{where}: cannot parse expression '{text}': {err.msg}") from None
    allowed = (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Call, ast.Name, ast.Load, ast.Constant,
               ast.operator, ast.unaryop, ast.Compare, ast.cmpop, ast.IfExp)
    for node in ast.walk(tree):
        if not isinstance(node, allowed):
            raise InputError(f"{where}: '{text}' uses {type(node).__name__}, which expressions may not")
        if isinstance(node, ast.Name) and node.id != "t" and node.id not in _MATH:
            raise InputError(f"{where}: unknown name '{node.id}' in '{text}' (use t and numpy functions)")
    code = compile(tree, where, "eval")
    return lambda t: np.broadcast_to(eval(code, {"__builtins__": {}}, {**_MATH, "t": t}), np.shape(t))


def _curve(spec: dict, where: str):
    kind = spec.get("type", "polyline")
    if kind == "line":
        if "from" not in spec or "to" not in spec:
            raise InputError(f"{where}: a line needs 'from' and 'to'")
        return Polyline([spec["from"], spec["to"]])
    if kind in ("polyline", "spline"):
        if "points" not in spec:
            raise InputError(f"{where}: a {kind} needs 'points'")
        return Polyline(spec["points"]) if kind == "polyline" else CubicSpline(spec["points"])
    if kind == "arc":
        for key in ("center", "radius", "start", "end"):
            if key not in spec:
                raise InputError(f"{where}: an arc needs '{key}'")
        c, r = np.asarray(spec["center"], float), float(spec["radius"])
        a0, a1 = np.radians(float(spec["start"])), np.radians(float(spec["end"]))
        return ParametricCurve(lambda t: np.stack([c[0] + r * np.cos(t), c[1] + r * np.sin(t)], axis=-1),
                               min(a0, a1), max(a0, a1)) if a1 > a0 else \
            ParametricCurve(lambda t: np.stack([c[0] + r * np.cos(a0 + a1 - t), c[1] + r * np.sin(a0 + a1 - t)], axis=-1),
                            a1, a0)
    if kind == "parametric":
        t0, t1 = spec.get("t", [0.0, 1.0])
        coords = [_expression(spec[k], f"{where}.{k}") for k in ("x", "y", "z") if k in spec]
        if len(coords) < 2:
            raise InputError(f"{where}: a parametric side needs expressions x and y (and z for 3-D)")
        return ParametricCurve(lambda t: np.stack([f(t) for f in coords], axis=-1), float(t0), float(t1))
    raise InputError(f"{where}: unknown side type '{kind}' (line, polyline, spline, arc, parametric)")


def _side_points(spec: dict, n: int, where: str) -> np.ndarray:
    curve = _curve(spec, where)
    dist = dict(spec.get("distribution", {}))
    kind = dist.pop("kind", "uniform")
    s = named_distribution(n, kind, length=curve.length, **dist)
    return discretize(curve, distribution=s)


def _block(spec: dict, index: int) -> StructuredGrid:
    name = spec.get("name", f"block{index}")
    where = f"block '{name}'"
    method = spec.get("method", "tfi")
    if method == "example":
        kwargs = {k: v for k, v in spec.items() if k not in ("name", "method", "example")}
        example = spec.get("example")
        if example not in EXAMPLES:
            raise InputError(f"{where}: unknown example '{example}' (one of {', '.join(EXAMPLES)})")
        try:
            grid = EXAMPLES[example](**kwargs)
        except TypeError as err:
            raise InputError(f"{where}: {err}") from None
        grid.name = name
        return grid
    if method == "domain-vertex":
        return domain_vertex(spec["vertices"], spec["ni"], spec["nj"], spec.get("nk"), name=name)
    if method != "tfi":
        raise InputError(f"{where}: unknown method '{method}' (tfi, domain-vertex, example)")
    for key in ("ni", "nj"):
        if not isinstance(spec.get(key), int) or spec[key] < 2:
            raise InputError(f"{where}: {key} must be an integer >= 2")
    sides = []
    for side in _SIDES:
        if side not in spec:
            raise InputError(f"{where}: missing side [{side}] (need bottom, right, top, left)")
        n = spec["ni"] if side in ("bottom", "top") else spec["nj"]
        sides.append(_side_points(spec[side], n, f"{where}.{side}"))
    return tfi(*sides, parametrization=spec.get("parametrization", "arclength"),
               orthogonal=spec.get("orthogonal"), name=name)


def run_job(job: Job) -> MultiBlockGrid:
    """Build every block of the job and its connections (checked point for point)."""
    blocks = [_block(spec, n) for n, spec in enumerate(job.blocks)]
    names = [b.name for b in blocks]
    connections = []
    for spec in job.connections:
        try:
            a, b = (names.index(v) for v in spec["blocks"])
        except (KeyError, ValueError):
            raise InputError(f"connection {spec}: 'blocks' must name two blocks of {names}") from None
        fa, fb = spec.get("faces", ["imax", "imin"])
        connections.append(Connection(a, fa, b, fb, tuple(spec.get("transform", [1])), spec.get("name", "")))
    if job.connect == "auto":
        connections += find_connections(blocks)
    grid = MultiBlockGrid(blocks, connections)
    grid.check()
    return grid
