"""Reading `voussoir run`'s run.json in the scripts: the final row's fidelity (the optimized
base mesh's distance to the surface and planarity, in mean edge lengths h), in this format or
an older one, whose attempts had only their largest distance ("surface_distance_h")."""

KEYS = ["max_distance_h", "mean_distance_h", "worst_planarity_h", "mean_planarity_h"]


def fidelity(run):
    """The four fidelity numbers of the result of a parsed run.json (None where unknown)."""
    f = run.get("result", {}).get("fidelity")
    if f:
        return {k: f.get(k) for k in KEYS}
    attempts = run.get("attempts", [])
    k = run.get("result_attempt", len(attempts))
    old = attempts[k - 1].get("surface_distance_h") if 0 < k <= len(attempts) else None
    return {"max_distance_h": old, "mean_distance_h": None, "worst_planarity_h": None,
            "mean_planarity_h": None}


def cells(f):
    """("0.12 / 0.45", "0.004 / 0.018"): mean / max distance and planarity, '–' where unknown."""
    def pair(mean, worst, digits):
        if worst is None:
            return "–"
        return (f"{mean:.{digits}f} / " if mean is not None else "") + f"{worst:.{digits}f}"
    return (pair(f["mean_distance_h"], f["max_distance_h"], 2),
            pair(f["mean_planarity_h"], f["worst_planarity_h"], 3))
