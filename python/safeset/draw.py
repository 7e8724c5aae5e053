"""Drawing on a matplotlib Axes: sets, reachable sets, trajectories and the MPC figures.

The SVG writer (:func:`safeset.plot`, ``safeset plot``) draws whole result files; these helpers
draw the same things on an ``Axes`` the caller owns, so that figures can be composed and styled
with matplotlib. matplotlib is imported only when a helper runs (``python3-matplotlib``).

Sets are :class:`safeset.Zonotope`, :class:`safeset.Interval`, :class:`safeset.HPolytope` or
their dicts as in the result files (``{"center", "generators"}`` with one generator per list
entry, ``{"lower", "upper"}``, ``{"H", "h"}``). ``dims`` are 0-based state indices, as in numpy.
Projections: a zonotope's is exact (its 2-D zonogon), an interval's is exact; a polytope's is
exact in two dimensions and its interval hull in more (``HPolytope.box_enclosure``, one LP per
bound; the constraint sets of the examples are boxes, for which that is exact).

- :func:`set_polygon`, :func:`draw_set`, :func:`draw_sets`: one or many sets;
- :func:`draw_trajectories`: 2-D paths;
- :func:`draw_mpc_result`: Fig. 4.4 of the dissertation from a ``safeset.mpc`` result (terminal
  set, reachable sets of the initial plan, x and x̂ of the kept runs);
- :func:`draw_mpc_time_series`: Fig. 4.5 (states and estimates, inputs over time) of one run;
- :func:`draw_filter_inputs`: Fig. 5.3 (desired vs applied input) of a ``safeset.filter_run(...,
  trajectory=True)`` result; :func:`draw_filter_updates`: Figs. 5.5/5.6 (the bounds of W_D over
  the update steps) of a ``filter_run`` result.
"""

import numpy as np

from ._safeset import HPolytope, Interval, Zonotope

__all__ = [
    "draw_filter_inputs",
    "draw_filter_updates",
    "draw_mpc_result",
    "draw_mpc_time_series",
    "draw_set",
    "draw_sets",
    "draw_trajectories",
    "set_polygon",
]


def _check_dims(dims, n):
    i, j = (int(d) for d in dims)
    if not (0 <= i < n and 0 <= j < n) or i == j:
        raise ValueError(f"dims {tuple(dims)}: need two different state indices in 0..{n - 1} (0-based)")
    return i, j


def _zonogon(center, generators):
    """Vertices (k × 2, counter-clockwise) of the 2-D zonotope <center, generators>."""
    g = generators[:, np.abs(generators).max(axis=0) > 0.0] if generators.size else generators.reshape(2, 0)
    if g.shape[1] == 0:
        return center.reshape(1, 2)
    # Each generator pointing into the upper half plane (or along +x), sorted by angle: the
    # boundary walks them once forward from the lowest vertex and once backward.
    flip = (g[1] < 0.0) | ((g[1] == 0.0) & (g[0] < 0.0))
    g = np.where(flip, -g, g)
    g = g[:, np.argsort(np.arctan2(g[1], g[0]), kind="stable")]
    start = center - g.sum(axis=1)
    edges = np.concatenate([2.0 * g, -2.0 * g], axis=1).T
    return start + np.vstack([np.zeros(2), np.cumsum(edges[:-1], axis=0)])


def _polygon_2d(H, h):
    """Vertices of the bounded 2-D polytope {x : H x <= h}, counter-clockwise (empty: none)."""
    points = []
    scale = 1.0 + np.abs(h).max(initial=0.0)
    for a in range(len(h)):
        for b in range(a + 1, len(h)):
            M = H[[a, b]]
            if abs(np.linalg.det(M)) <= 1e-12 * np.abs(M).max() ** 2:
                continue
            x = np.linalg.solve(M, h[[a, b]])
            if np.all(H @ x <= h + 1e-9 * scale):
                points.append(x)
    if not points:
        return np.zeros((0, 2))
    p = np.unique(np.round(np.array(points), 12), axis=0)
    c = p.mean(axis=0)
    return p[np.argsort(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]))]


def _as_set(s):
    if isinstance(s, (Zonotope, Interval, HPolytope)):
        return s
    if isinstance(s, dict):
        if "center" in s and "generators" in s:
            c = np.asarray(s["center"], dtype=float)
            G = np.asarray(s["generators"], dtype=float).reshape(-1, c.size).T
            return Zonotope(c, G)
        if "lower" in s and "upper" in s:
            return Interval(np.asarray(s["lower"], dtype=float), np.asarray(s["upper"], dtype=float))
        if "H" in s and "h" in s:
            return HPolytope(np.asarray(s["H"], dtype=float), np.asarray(s["h"], dtype=float))
    raise TypeError("expected a Zonotope, Interval, HPolytope or its dict ({center, generators}, {lower, upper}, {H, h})")


def set_polygon(s, dims=(0, 1)):
    """The projection of set ``s`` onto ``dims`` as polygon vertices (k × 2, counter-clockwise)."""
    s = _as_set(s)
    i, j = _check_dims(dims, s.dim)
    if isinstance(s, Zonotope):
        return _zonogon(np.asarray(s.center)[[i, j]], np.asarray(s.generators)[[i, j]])
    if isinstance(s, HPolytope) and s.dim == 2:
        H, h = np.asarray(s.H), np.asarray(s.h)
        return _polygon_2d(H if (i, j) == (0, 1) else H[:, [1, 0]], h)
    box = s if isinstance(s, Interval) else s.box_enclosure()
    lo, hi = np.asarray(box.lower)[[i, j]], np.asarray(box.upper)[[i, j]]
    return np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])


def draw_set(ax, s, dims=(0, 1), **style):
    """Adds the projection of ``s`` to ``ax`` as a ``matplotlib.patches.Polygon`` (returned).

    ``style`` goes to the patch (default: light blue fill with an outline); the data limits
    are updated (``ax.autoscale_view()`` is called)."""
    from matplotlib.patches import Polygon

    options = {"facecolor": "#9ecae1", "edgecolor": "#3182bd", "alpha": 0.6, "linewidth": 1.0}
    options.update(style)
    patch = Polygon(set_polygon(s, dims), closed=True, **options)
    ax.add_patch(patch)
    ax.autoscale_view()
    return patch


def draw_sets(ax, sets, dims=(0, 1), label=None, **style):
    """Draws a sequence of sets (e.g. a reach result's ``time_point`` list) with one style and
    one legend entry (``label``, on the first patch); returns the patches."""
    options = {"facecolor": "none", "edgecolor": "#636363", "alpha": 1.0, "linewidth": 0.8}
    options.update(style)
    patches = []
    for n, s in enumerate(sets):
        patches.append(draw_set(ax, s, dims, label=label if n == 0 else None, **options))
    return patches


def draw_trajectories(ax, trajectories, dims=(0, 1), label=None, start_marker=True, **style):
    """Draws paths (each a sequence of states, e.g. a simulate report's or an mpc result's
    ``trajectories[r]["states"]``) as lines with a dot at the first state; returns the lines."""
    options = {"color": "#31a354", "linewidth": 0.8, "alpha": 0.8}
    options.update(style)
    lines = []
    for n, path in enumerate(trajectories):
        p = np.asarray(path, dtype=float)
        if p.ndim != 2 or p.shape[0] == 0:
            raise ValueError(f"trajectory {n}: expected a non-empty list of states")
        i, j = _check_dims(dims, p.shape[1])
        (line,) = ax.plot(p[:, i], p[:, j], label=label if n == 0 else None, **options)
        lines.append(line)
        if start_marker:
            ax.plot(p[0, i], p[0, j], "o", color=line.get_color(), markersize=3)
    return lines


def _state_name(result, spec_names, i):
    if spec_names and i < len(spec_names) and spec_names[i]:
        return spec_names[i]
    return f"x{i + 1}"


def draw_mpc_result(ax, result, dims=(0, 1), max_runs=None, names=None):
    """Fig. 4.4 from a ``safeset.mpc`` result dict (run with ``trajectories`` > 0): the terminal
    set Z*(t_N), the reachable sets Π_x R~(t_i|t_0), i = 0..N, of the first kept run's initial
    plan (interval hulls, ``trajectories[0]["initial_plan"]``), and x (solid) and x̂ (dashed) of
    the kept runs at the sampling times. ``names``: state names for the axis labels."""
    if result.get("command") != "mpc":
        raise ValueError("expected a safeset.mpc result (command 'mpc')")
    draw_set(ax, result["design"]["terminal_set"], dims, label="terminal set Z*(t_N)")
    runs = result.get("trajectories", [])
    if max_runs is not None:
        runs = runs[:max_runs]
    if runs and "initial_plan" in runs[0]:
        draw_sets(ax, runs[0]["initial_plan"]["reachable_sets"], dims,
                  label="reachable sets of the initial plan (run 0)")
    if runs:
        draw_trajectories(ax, [r["states"] for r in runs], dims, label=f"{len(runs)} runs: x(t_k)")
        draw_trajectories(ax, [r["estimates"] for r in runs], dims, label="x̂(t_k)", start_marker=False,
                          color="#e6550d", linestyle="--")
    i, j = dims
    ax.set_xlabel(_state_name(result, names, i))
    ax.set_ylabel(_state_name(result, names, j))
    ax.legend(loc="best", fontsize="small")
    return ax


def draw_mpc_time_series(axes, result, run=0, states=None, names=None, input_names=None):
    """Fig. 4.5 for kept run ``run`` of a ``safeset.mpc`` result: one Axes per state of
    ``states`` (default all) with x(t_k) solid and x̂(t_k) dashed, then one Axes with every input
    u(t_k) as steps; a dotted vertical line where mode 2 began (``runs[run]["switch_step"]``).
    ``axes``: a sequence of at least len(states) + 1 Axes (e.g.
    ``plt.subplots(len(states) + 1, 1, sharex=True)[1]``). The time axis is t_k = k dt."""
    runs = result.get("trajectories", [])
    if not 0 <= run < len(runs):
        raise ValueError(f"run {run}: the result keeps {len(runs)} runs (run safeset.mpc with trajectories > {run})")
    r = runs[run]
    x = np.asarray(r["states"], dtype=float)
    xhat = np.asarray(r["estimates"], dtype=float)
    u = np.asarray(r["inputs"], dtype=float)
    dt = float(result["design"]["dt"])
    states = list(range(x.shape[1])) if states is None else list(states)
    axes = list(np.ravel(axes))
    if len(axes) < len(states) + 1:
        raise ValueError(f"need {len(states) + 1} Axes (one per state and one for the inputs), got {len(axes)}")
    for ax, i in zip(axes, states):
        ax.plot(dt * np.arange(len(x)), x[:, i], color="#31a354", label="x")
        ax.plot(dt * np.arange(len(xhat)), xhat[:, i], color="#e6550d", linestyle="--", label="x̂")
        ax.set_ylabel(_state_name(result, names, i))
    axes[0].legend(loc="best", fontsize="small")
    ax = axes[len(states)]
    for m in range(u.shape[1] if u.ndim == 2 else 0):
        label = input_names[m] if input_names and m < len(input_names) else f"u{m + 1}"
        ax.step(dt * np.arange(len(u)), u[:, m], where="post", label=label)
    ax.set_ylabel("u")
    ax.set_xlabel("t [s]")
    summaries = result.get("runs", [])
    switch = summaries[run].get("switch_step") if run < len(summaries) else None
    if switch is not None:
        for n, a in enumerate(axes[: len(states) + 1]):
            a.axvline(dt * switch, color="#756bb1", linestyle=":", linewidth=1.0,
                      label=f"mode 2 (k = {switch})" if n == len(states) else None)
    ax.legend(loc="best", fontsize="small")
    return axes


def draw_filter_inputs(ax, result, input_index=0, dt=None):
    """Draws on the matplotlib Axes `ax`; returns `ax`. dt: the sampling period (default: time in
    steps). Raises ValueError for a result without a trajectory."""
    trajectory = result.get("trajectory") if isinstance(result, dict) else None
    if not trajectory:
        raise ValueError("result has no 'trajectory' (run filter_run(..., trajectory=True))")
    desired = [u[input_index] for u in trajectory["desired"]]
    applied = [u[input_index] for u in trajectory["applied"]]
    scale = 1.0 if dt is None else float(dt)
    t = [k * scale for k in range(len(applied))]
    ax.plot(t, desired, "--", color="tab:orange", label="desired input")
    ax.plot(t, applied, "-", color="black", label="applied input")
    changed = [k for k in range(1, len(applied)) if applied[k] != desired[k]]
    if changed:
        ax.plot([t[k] for k in changed], [applied[k] for k in changed], "o", color="tab:red", markersize=3,
                label="intervention")
    for i, update in enumerate(result.get("updates", [])):
        step = update.get("installed_step", -1)
        if step is not None and step >= 0:
            ax.axvline(step * scale, color="tab:purple", linewidth=0.6, label="model update" if i == 0 else None)
    ax.set_xlabel("t [s]" if dt is not None else "k")
    ax.set_ylabel("u_%d" % (input_index + 1))
    ax.legend(loc="best")
    return ax


def draw_filter_updates(ax, result, log_time=True):
    """Figs. 5.5/5.6 of the dissertation for a `filter_run` result: the bounds of W_D (one line per
    bound and state, a step function over the steps at which updates started) on the Axes `ax`,
    with the identified bounds at k = 0; log_time: a logarithmic step axis (as Fig. 5.5). Returns
    `ax`. Raises ValueError for a result without an identification."""
    if not isinstance(result, dict) or "identification" not in result:
        raise ValueError("not a filter result (no 'identification')")
    initial = result["identification"]["W_D"]
    updates = [u for u in result.get("updates", []) if u.get("succeeded")]
    steps = [1] + [max(u["start_step"], 1) for u in updates]
    end = max(result.get("steps", steps[-1]), steps[-1])
    for side, style in (("lower", "--"), ("upper", "-")):
        for i in range(len(initial[side])):
            values = [initial[side][i]] + [u["W_D"][side][i] for u in updates]
            ax.step(steps + [end], values + [values[-1]], style, where="post",
                    label="W_D %s bound, x_%d" % (side, i + 1))
    for u in updates:
        ax.axvline(max(u["start_step"], 1), color="0.8", linewidth=0.5, zorder=0)
    if log_time:
        ax.set_xscale("log")
    ax.set_xlabel("k (update steps marked)")
    ax.set_ylabel("bounds of W_D")
    ax.legend(loc="best", fontsize="small")
    return ax
