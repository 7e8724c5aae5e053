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
