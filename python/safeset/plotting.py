"""Matplotlib helpers for safeset result dicts (matplotlib is imported only by the caller's Axes).

draw_filter_inputs(ax, result, input_index=0): desired vs applied input of a `filter_run(...,
trajectory=True)` result, as Fig. 5.3 of the dissertation: the desired input dashed, the applied
input solid, the steps where the filter changed the input marked, model update installations as
vertical lines.
"""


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
