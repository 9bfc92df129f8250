"""Reading Google Benchmark JSON (--benchmark_out) in the scripts: entries by run name, as
scripts/merge-bench-table and scripts/optimize-mesh-bench-table read them. Standard library
only."""

from collections import OrderedDict


def base_name(entry):
    """The benchmark's name without the parts Google Benchmark appends (/manual_time,
    /iterations:1, /repeats:1, ...)."""
    name = entry.get("run_name") or entry["name"]
    parts = [p for p in name.split("/")
             if p not in ("manual_time", "real_time", "process_time")
             and p.split(":")[0] not in ("iterations", "repeats", "min_time", "threads")]
    return "/".join(parts)


def group_runs(benchmarks):
    """Google Benchmark entries by run name: the median aggregate (when repeated), the single
    runs in their order, and the error message of each failed run."""
    medians, singles, errors = {}, OrderedDict(), OrderedDict()
    for b in benchmarks:
        name = base_name(b)
        if b.get("error_occurred"):
            errors[name] = b.get("error_message", "")
        elif b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = b
        else:
            singles.setdefault(name, []).append(b)
    return medians, singles, errors
