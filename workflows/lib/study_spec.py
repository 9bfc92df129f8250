"""A design study: its YAML file read, checked and expanded into runs of `voussoir run`.

    sys.path.insert(0, "<root>/workflows/lib")
    import study_spec
    study = study_spec.load("workflows/fig12.yaml", voussoir="build/tools/voussoir")
    for run in study.runs: run.id, run.axes, run.args, run.inputs, run.threads, run.mem_mb ...

The schema is docs/studies.md's: `name`, `surfaces`, `tilings`, `merges`, `args`, `resources`,
a `product` of axes and explicit `runs`. Every problem (an unknown key, a missing field, a bad
value, a file that is not there) raises StudyError naming the file and where in it, before
anything runs. Paths may hold {data} (the authors' data), {upstream_run} (their code's runs
here) and {study} (the YAML file's folder); a relative path is taken from the YAML's folder; a
list of paths means the first that exists. Used by workflows/Snakefile and scripts/study.
"""

import fnmatch
import glob
import itertools
import math
import os
import re
import subprocess
from typing import Dict, List, NamedTuple

import yaml

import study_sizes
import voussoir_scripts  # (on the path through study_sizes)
from study_sizes import number_text, surface_command  # noqa: F401 (for the Snakefile)

TOP_KEYS = ("name", "description", "surfaces", "tilings", "merges", "args", "resources",
            "product", "runs")
SURFACE_KEYS = ("name", "builtin", "file", "base_mesh", "surface")
TILING_KEYS = ("name", "archimedean", "file", "files", "repeat")
MERGE_KEYS = ("join_shapes", "exhaustive", "merge_polygons", "trial_budget", "args")
PRODUCT_KEYS = ("surfaces", "tilings", "scales", "edges", "rotations", "offsets", "thicknesses",
                "clusters", "merges")
RUN_KEYS = ("id", "surface", "tiling", "scale", "edge", "rotate", "offset", "thickness",
            "clusters", "merge", "args", "resources", "optional")
RESOURCE_KEYS = ("threads", "mem_mb", "runtime")
# Options the study sets itself, which `args` may not give.
RESERVED_ARGS = ("--out", "--surface", "--tiling", "--tiling-file", "--repeat", "--base-mesh",
                 "--scale", "--rotate", "--offset", "--thickness", "--ke", "--kd", "--threads")
NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._^+-]*$")
SURFACES_DIR = "inputs/surfaces"  # built-in surfaces, relative to the study's output directory


class StudyError(Exception):
    """A problem with a study file, as "FILE: where: what"."""


class Run(NamedTuple):
    id: str
    axes: Dict[str, object]      # surface, tiling, scale, edge, rotate, offset, thickness, ...
    args: List[str]              # `voussoir run` arguments, without --out and --threads
    inputs: Dict[str, str]       # the files it reads (Snakemake's input)
    size: int                    # N, the base mesh's faces (estimated when remeshing)
    size_source: str             # "faces of the base mesh" or "estimated from areas"
    threads: int
    mem_mb: int
    runtime: int                 # minutes


class Study(NamedTuple):
    name: str
    path: str
    description: str
    surfaces: Dict[str, dict]    # name -> the checked surface entry
    runs: List[Run]              # sorted by id
    dropped: List[str]           # optional runs left out for lack of input, with why


def load(path, voussoir, data_dir=None, upstream_run_dir=None):
    """The study of a YAML file, checked and expanded (StudyError on any problem). voussoir:
    the binary (it lists the built-in surfaces and tilings, and writes them to be measured);
    data_dir: {data} (default: voussoir_scripts.data_dir()); upstream_run_dir: {upstream_run}
    (default: $VOUSSOIR_UPSTREAM_RUN_DIR, else {data}/../upstream-run)."""
    path = os.path.abspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise StudyError(f"{path}: cannot be read: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise StudyError(f"{path}: not valid YAML: {e}") from None
    c = Checker(path, voussoir, data_dir, upstream_run_dir)
    return c.study(doc)


class Checker:
    """Reads one study document, raising StudyError with the file and the place of a problem."""

    def __init__(self, path, voussoir, data_dir, upstream_run_dir):
        self.path = path
        self.voussoir = voussoir
        data_dir = data_dir or voussoir_scripts.data_dir()
        self.placeholders = {
            "data": data_dir,
            "upstream_run": upstream_run_dir or voussoir_scripts.upstream_run_dir(data_dir),
            "study": os.path.dirname(path)}
        self._catalogue = None
        self._sizes = study_sizes.Sizes(voussoir)

    def fail(self, where, what):
        raise StudyError(f"{self.path}: {where}: {what}")

    # --- generic checks -------------------------------------------------------------------

    def mapping(self, value, where, keys, required=()):
        if not isinstance(value, dict):
            self.fail(where, f"expected a mapping with keys {', '.join(keys)}")
        for k in value:
            if k not in keys:
                self.fail(where, f"unknown key '{k}' (known: {', '.join(keys)})")
        for k in required:
            if k not in value:
                self.fail(where, f"missing '{k}'")
        return value

    def items(self, value, where):
        if not isinstance(value, list) or not value:
            self.fail(where, "expected a non-empty list")
        return value

    def number(self, value, where, positive=True):
        if (isinstance(value, bool) or not isinstance(value, (int, float))
                or not math.isfinite(value)):
            self.fail(where, f"expected a number, not {value!r}")
        if positive and not value > 0:
            self.fail(where, f"expected a positive number, not {value!r}")
        return value

    def integer(self, value, where):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            self.fail(where, f"expected a positive integer, not {value!r}")
        return value

    def boolean(self, value, where):
        if not isinstance(value, bool):
            self.fail(where, f"expected true or false, not {value!r}")
        return value

    def name(self, value, where):
        if not isinstance(value, str) or not NAME_PATTERN.match(value):
            self.fail(where, f"bad name {value!r} (letters, digits and . _ ^ + -)")
        return value

    def arguments(self, value, where):
        if isinstance(value, str):
            value = value.split()
        if not isinstance(value, list) or not all(isinstance(a, (str, int, float)) for a in value):
            self.fail(where, "expected a list of `voussoir run` arguments")
        value = [str(a) for a in value]
        for a in value:
            if a.split("=")[0] in RESERVED_ARGS:
                self.fail(where, f"{a} is set by the study itself (surfaces, tilings, product)")
        return value

    def file(self, value, where, pattern=False):
        """An absolute path: placeholders replaced, relative to the study; a list: the first
        that exists."""
        options = value if isinstance(value, list) else [value]
        if not options or not all(isinstance(v, str) for v in options):
            self.fail(where, f"expected a path or a list of paths, not {value!r}")
        resolved = [self.expand(v, where) for v in options]
        if pattern:
            return resolved[0]
        for p in resolved:
            if os.path.isfile(p):
                return p
        raise MissingInput(f"{self.path}: {where}: not found: {' nor '.join(resolved)}",
                           " nor ".join(options))

    def expand(self, text, where):
        try:
            text = text.format(**self.placeholders)
        except (KeyError, IndexError, ValueError) as e:
            self.fail(where, f"bad placeholder in {text!r} ({e}; known: {{data}}, "
                             "{upstream_run}, {study})")
        return os.path.normpath(os.path.join(os.path.dirname(self.path), text))

    # --- the document ---------------------------------------------------------------------

    def study(self, doc):
        doc = self.mapping(doc, "top level", TOP_KEYS, required=("name",))
        name = self.name(doc["name"], "name")
        if "product" not in doc and "runs" not in doc:
            self.fail("top level", "give a 'product' of axes, explicit 'runs', or both")
        surfaces = self.surfaces(doc.get("surfaces"))
        tilings = self.tilings(doc.get("tilings", []))
        merges = self.merges(doc.get("merges", {"default": {}}))
        common = self.arguments(doc.get("args", []), "args")
        resources = self.resources(doc.get("resources", {}), "resources")
        specs = []
        if "product" in doc:
            specs += self.product(doc["product"], surfaces, tilings, merges)
        explicit = self.items(doc["runs"], "runs") if "runs" in doc else []
        for k, r in enumerate(explicit):
            specs.append(self.explicit_run(r, f"runs[{k}]", surfaces, tilings, merges))
        runs, dropped, seen = [], [], {}
        for spec in specs:
            try:
                run = self.make_run(spec, surfaces, tilings, merges, common, resources)
            except MissingInput as e:
                if spec.get("optional"):
                    label = spec.get("id", spec["surface"])
                    dropped.append(f"{spec['where']} ({label}): left out, not found: {e.given}")
                    continue
                raise StudyError(str(e)) from None
            except (ValueError, OSError, subprocess.CalledProcessError) as e:
                self.fail(spec["where"], f"cannot measure its input: {e}")
            if run.id in seen:
                self.fail(spec["where"], f"run id '{run.id}' already made by {seen[run.id]}")
            seen[run.id] = spec["where"]
            runs.append(run)
        if not runs:
            self.fail("top level", "the study has no runs")
        return Study(name, self.path, str(doc.get("description", "")), surfaces,
                     sorted(runs, key=lambda r: r.id), dropped)

    def surfaces(self, value):
        out = {}
        for k, s in enumerate(self.items(value, "surfaces")):
            where = f"surfaces[{k}]"
            if not isinstance(s, dict):
                self.fail(where, "expected a mapping (builtin, file or base_mesh)")
            kinds = [key for key in ("builtin", "file", "base_mesh") if key in s]
            if len(kinds) != 1:
                self.fail(where, "give exactly one of builtin, file, base_mesh")
            kind = kinds[0]
            entry = {"kind": kind}
            if kind == "builtin":
                entry.update(self.builtin(s, where))
                default_name = s["builtin"]
            else:
                self.mapping(s, where, SURFACE_KEYS)
                if "surface" in s and kind != "base_mesh":
                    self.fail(where, "'surface' goes with base_mesh only")
                entry["path"] = s[kind]
                if "surface" in s:
                    entry["surface"] = s["surface"]
                default_name = os.path.splitext(os.path.basename(str(self.first(s[kind]))))[0]
            entry["name"] = self.name(s.get("name", default_name), f"{where}.name")
            if entry["name"] in out:
                self.fail(where, f"a second surface named '{entry['name']}'")
            out[entry["name"]] = entry
        return out

    @staticmethod
    def first(value):
        return value[0] if isinstance(value, list) and value else value

    def builtin(self, s, where):
        kinds = self.catalogue()["surfaces"]
        kind = s["builtin"]
        if kind not in kinds:
            self.fail(f"{where}.builtin", f"unknown surface {kind!r} (known: {', '.join(kinds)})")
        params = {}
        for key, value in s.items():
            if key in ("name", "builtin"):
                continue
            if key not in kinds[kind]:
                self.fail(where, f"unknown key '{key}' (parameters of {kind}: "
                                 f"{', '.join(kinds[kind])}; or name)")
            params[key] = self.number(value, f"{where}.{key}")
        return {"builtin": kind, "parameters": params}

    def tilings(self, value):
        out = {}
        if value == []:
            return out
        for k, t in enumerate(self.items(value, "tilings")):
            where = f"tilings[{k}]"
            t = self.mapping(t, where, TILING_KEYS)
            kinds = [key for key in ("archimedean", "file", "files") if key in t]
            if len(kinds) != 1:
                self.fail(where, "give exactly one of archimedean, file, files")
            for entry in self.tiling_entries(t, kinds[0], where):
                if entry["name"] in out:
                    self.fail(where, f"a second tiling named '{entry['name']}'")
                out[entry["name"]] = entry
        return out

    def tiling_entries(self, t, kind, where):
        if "name" in t and (kind == "files" or t.get("archimedean") == "all"):
            self.fail(where, "'name' names one tiling; each of several is named by itself")
        repeat = t.get("repeat")
        if repeat is not None and (kind == "archimedean" or not isinstance(repeat, str)):
            self.fail(f"{where}.repeat", "'auto' or 'X1,Y1,X2,Y2', with file or files only")
        if kind == "archimedean":
            known = self.catalogue()["tilings"]
            names = known if t["archimedean"] == "all" else [t["archimedean"]]
            if names[0] not in known:
                self.fail(f"{where}.archimedean", f"unknown tiling {names[0]!r} (known: "
                                                  f"{', '.join(known)}, or all)")
            return [{"name": self.name(t.get("name", n), where), "archimedean": n} for n in names]
        if kind == "file":
            path = self.file(t["file"], f"{where}.file")
            name = t.get("name", os.path.splitext(os.path.basename(path))[0])
            return [{"name": self.name(name, where), "file": path, "repeat": repeat}]
        pattern = self.file(t["files"], f"{where}.files", pattern=True)
        paths = sorted(glob.glob(pattern))
        if not paths:
            raise StudyError(f"{self.path}: {where}.files: no file matches {pattern}")
        return [{"name": self.name(os.path.splitext(os.path.basename(p))[0], where), "file": p,
                 "repeat": repeat} for p in paths]

    def merges(self, value):
        if not isinstance(value, dict) or not value:
            self.fail("merges", "expected a mapping of names to merge options")
        out = {}
        for name, m in value.items():
            where = f"merges.{name}"
            self.name(name, where)
            m = self.mapping(m or {}, where, MERGE_KEYS)
            args = []
            if "join_shapes" in m and not self.boolean(m["join_shapes"], f"{where}.join_shapes"):
                args.append("--no-join-shapes")
            if m.get("exhaustive") and self.boolean(m["exhaustive"], f"{where}.exhaustive"):
                args.append("--exhaustive")
            if m.get("merge_polygons") and self.boolean(m["merge_polygons"], where):
                args.append("--merge-polygons")
            if "trial_budget" in m:
                args += ["--trial-budget", str(self.integer(m["trial_budget"], where))]
            out[name] = args + self.arguments(m.get("args", []), f"{where}.args")
        return out

    def resources(self, value, where):
        value = self.mapping(value, where, RESOURCE_KEYS)
        return {k: self.integer(v, f"{where}.{k}") for k, v in value.items()}

    def clusters(self, value, where):
        if value == "outer":
            return "outer"
        if (isinstance(value, list) and len(value) == 2
                and all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in value)):
            return tuple(value)
        self.fail(where, f"expected [K_E, K_D] (positive integers) or outer, not {value!r}")

    def offset(self, value, where):
        if (isinstance(value, list) and len(value) == 2
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
            return tuple(float(v) for v in value)
        self.fail(where, f"expected [X, Y], not {value!r}")

    def product(self, p, surfaces, tilings, merges):
        p = self.mapping(p, "product", PRODUCT_KEYS, required=("thicknesses",))
        if "scales" in p and "edges" in p:
            self.fail("product", "give scales or edges, not both")

        def axis(key, default, check):
            if key not in p:
                return default
            values = self.items(p[key], f"product.{key}")
            return [check(v, f"product.{key}[{i}]") for i, v in enumerate(values)]

        names = axis("surfaces", list(surfaces), lambda v, w: self.known(v, surfaces, w))
        tiling_names = axis("tilings", list(tilings), lambda v, w: self.known(v, tilings, w))
        sizes = axis("scales", [], self.number)
        edges = axis("edges", [], self.number)
        rotations = axis("rotations", [0], lambda v, w: self.number(v, w, positive=False))
        offsets = axis("offsets", [None], self.offset)
        thicknesses = axis("thicknesses", [], self.number)
        clusters = axis("clusters", ["outer"], self.clusters)
        merge_names = axis("merges", list(merges), lambda v, w: self.known(v, merges, w))
        specs = []
        for s in names:
            if surfaces[s]["kind"] == "base_mesh":
                placements = [{}]
            else:
                if not tiling_names:
                    self.fail("product", f"surface '{s}' needs tilings")
                if not sizes and not edges:
                    self.fail("product", f"surface '{s}' needs scales or edges")
                both = [{"scale": x} for x in sizes] + [{"edge": x} for x in edges]
                placements = [{"tiling": t, **size, "rotate": r, "offset": o}
                              for t in tiling_names for size in both
                              for r in rotations for o in offsets]
            for place, t, c, m in itertools.product(placements, thicknesses, clusters, merge_names):
                specs.append({"where": "product", "surface": s, **place, "thickness": t,
                              "clusters": c, "merge": m, "args": [], "resources": {}})
        return specs

    def known(self, value, table, where):
        if value not in table:
            self.fail(where, f"no such name {value!r} (known: {', '.join(table)})")
        return value

    def explicit_run(self, r, where, surfaces, tilings, merges):
        r = self.mapping(r, where, RUN_KEYS, required=("surface", "thickness"))
        spec = {"where": where, "surface": self.known(r["surface"], surfaces, f"{where}.surface"),
                "thickness": self.number(r["thickness"], f"{where}.thickness"),
                "clusters": self.clusters(r.get("clusters", "outer"), f"{where}.clusters"),
                "merge": self.known(r.get("merge", next(iter(merges))), merges, f"{where}.merge"),
                "args": self.arguments(r.get("args", []), f"{where}.args"),
                "resources": self.resources(r.get("resources", {}), f"{where}.resources"),
                "optional": self.boolean(r.get("optional", False), f"{where}.optional")}
        if "id" in r:
            spec["id"] = self.name(r["id"], f"{where}.id")
        remeshed = surfaces[spec["surface"]]["kind"] != "base_mesh"
        placement = [k for k in ("tiling", "scale", "edge", "rotate", "offset") if k in r]
        if not remeshed:
            if placement:
                self.fail(where, f"'{placement[0]}' does not go with a base mesh")
            return spec
        if "tiling" not in r or ("scale" in r) == ("edge" in r):
            self.fail(where, "a surface to remesh needs a tiling and one of scale, edge")
        spec["tiling"] = self.known(r["tiling"], tilings, f"{where}.tiling")
        size = "scale" if "scale" in r else "edge"
        spec[size] = self.number(r[size], f"{where}.{size}")
        spec["rotate"] = self.number(r.get("rotate", 0), f"{where}.rotate", positive=False)
        spec["offset"] = self.offset(r["offset"], f"{where}.offset") if "offset" in r else None
        return spec

    # --- a run ------------------------------------------------------------------------------

    def make_run(self, spec, surfaces, tilings, merges, common, resources):
        surface = surfaces[spec["surface"]]
        args, inputs, axes = [], {}, {"surface": spec["surface"]}
        if surface["kind"] == "builtin":
            inputs["surface"] = f"{SURFACES_DIR}/{surface['name']}.obj"
            args += ["--surface", inputs["surface"]]
            area = self._sizes.builtin_area(surface["builtin"], surface["parameters"])
        elif surface["kind"] == "file":
            inputs["surface"] = self.file(surface["path"], f"surface {surface['name']}")
            args += ["--surface", inputs["surface"]]
            area = self._sizes.file_area(inputs["surface"])
        else:
            inputs["base_mesh"] = self.file(surface["path"], f"surface {surface['name']}")
            args += ["--base-mesh", inputs["base_mesh"]]
            if "surface" in surface:
                inputs["surface"] = self.file(surface["surface"], f"surface {surface['name']}")
                args += ["--surface", inputs["surface"]]
        if surface["kind"] == "base_mesh":
            size, source = self._sizes.faces(inputs["base_mesh"]), "faces of the base mesh"
        else:
            more_args, more_inputs, more_axes, tile_area = self.placement(
                spec, tilings[spec["tiling"]])
            args += more_args
            inputs.update(more_inputs)
            axes.update(more_axes)
            size, source = max(1, round(area / tile_area)), "estimated from areas"
        axes["thickness"] = spec["thickness"]
        args += ["--thickness", number_text(spec["thickness"])]
        clusters = spec["clusters"]
        axes["clusters"] = "outer" if clusters == "outer" else f"{clusters[0]},{clusters[1]}"
        if clusters != "outer":
            args += ["--ke", str(clusters[0]), "--kd", str(clusters[1])]
        axes["merge"] = spec["merge"]
        args += merges[spec["merge"]] + common + spec["args"]
        run_id = spec.get("id") or make_id(axes)
        estimate = study_sizes.resources_for(size)
        estimate.update(resources)
        estimate.update(spec["resources"])
        return Run(run_id, axes, args, inputs, size, source, estimate["threads"],
                   estimate["mem_mb"], estimate["runtime"])

    def placement(self, spec, tiling):
        """The tiling's arguments, inputs and axes, and its mean tile area on the surface."""
        args, inputs = [], {}
        axes = {"tiling": tiling["name"]}
        if "archimedean" in tiling:
            args += ["--tiling", tiling["archimedean"]]
            edge, tile = self._sizes.archimedean(tiling["archimedean"])
        else:
            inputs["tiling"] = tiling["file"]
            args += ["--tiling-file", tiling["file"]]
            if tiling["repeat"]:
                args += ["--repeat", tiling["repeat"]]
            edge, tile = self._sizes.tiling_file(tiling["file"])
        if "edge" in spec:  # as scripts/fig12: the scale that gives this mean edge length
            scale_text = f"{spec['edge'] / edge:.6g}"
            axes["edge"] = spec["edge"]
        else:
            scale_text = number_text(spec["scale"])
        axes["scale"] = float(scale_text)
        args += ["--scale", scale_text]
        if spec["rotate"]:
            axes["rotate"] = spec["rotate"]
            args += ["--rotate", number_text(spec["rotate"])]
        if spec["offset"] is not None and spec["offset"] != (0.0, 0.0):
            axes["offset"] = f"{number_text(spec['offset'][0])},{number_text(spec['offset'][1])}"
            args += ["--offset", axes["offset"]]
        return args, inputs, axes, tile * float(scale_text) ** 2

    def catalogue(self):
        """The built-in surfaces with their parameters and the Archimedean tilings, as the
        voussoir binary lists them."""
        if self._catalogue is None:
            self._catalogue = {"surfaces": listed_surfaces(self.voussoir),
                               "tilings": listed_tilings(self.voussoir)}
        return self._catalogue


class MissingInput(StudyError):
    """A file a run needs is not there (an optional run is then left out); `given` is the
    path as the study file gives it."""

    def __init__(self, message, given):
        super().__init__(message)
        self.given = given


def make_id(axes):
    """The run's directory name from its axes: surface, tiling, scale (or edge), rotation and
    offset when given, thickness, clusters, merge; characters other than letters, digits and
    . _ ^ + - become '-'."""
    parts = [axes["surface"]]
    if "tiling" in axes:
        parts.append(axes["tiling"])
        parts.append(f"e{number_text(axes['edge'])}" if "edge" in axes
                     else f"s{number_text(axes['scale'])}")
        if "rotate" in axes:
            parts.append(f"r{number_text(axes['rotate'])}")
        if "offset" in axes:
            parts.append(f"o{axes['offset']}")
    parts.append(f"t{number_text(axes['thickness'])}")
    clusters = axes["clusters"]
    parts.append("outer" if clusters == "outer" else "k" + clusters.replace(",", "-"))
    parts.append(axes["merge"])
    return re.sub(r"[^A-Za-z0-9._^+-]", "-", "_".join(parts))


def listed_surfaces(voussoir):
    """{kind: [parameter, ...]} from `voussoir surface --list`."""
    text = run_listing([voussoir, "surface", "--list"])
    out, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^([a-z][a-z0-9-]*)\s", line)
        if m:
            current = out.setdefault(m.group(1), [])
            continue
        m = re.match(r"^\s+--([a-z][a-z-]*)\s", line)
        if m and current is not None:
            current.append(m.group(1))
    if not out:
        raise StudyError(f"{voussoir} surface --list gave no surfaces")
    return out


def listed_tilings(voussoir):
    """The Archimedean tilings' names, as `voussoir tiling --list` gives them (in its order)."""
    text = run_listing([voussoir, "tiling", "--list"])
    return [line.split()[0] for line in text.splitlines() if line.strip()]


def run_listing(cmd):
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        raise StudyError(f"cannot run {' '.join(cmd)}: {e}") from None
    return done.stdout


def select(study, patterns):
    """The study with only the runs whose id matches one of the comma-separated shell
    patterns (fnmatch: * ? [...]); StudyError for a pattern that matches none."""
    if not patterns:
        return study
    chosen = set()
    for pattern in (p.strip() for p in patterns.split(",")):
        if not pattern:
            continue
        ids = {r.id for r in study.runs if fnmatch.fnmatchcase(r.id, pattern)}
        if not ids:
            raise StudyError(f"{study.path}: --runs: '{pattern}' matches no run id")
        chosen |= ids
    return study._replace(runs=[r for r in study.runs if r.id in chosen])
