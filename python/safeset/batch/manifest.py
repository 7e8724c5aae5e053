"""The batch manifest: a YAML (or JSON) file listing the jobs of `safeset batch`.

::

    jobs:
      - command: traffic                     # any command of the `safeset` binary but batch
        glob: ../data/commonroad/*/*.xml     # one job per matching file (sorted) ...
        options: {horizon: 17, algorithm: both}
      - command: synth
        spec: ../examples/platoon/alg3.3.yaml   # ... or one input: spec, scenario or data
      - command: simulate
        spec: ../examples/double_integrator_ct/alg3.3.yaml
        result: di_alg3.3.json               # the second positional argument of simulate
        options: {runs: 100, steps: 50}
        name: di-sim                         # optional: the prefix of the job id

Top-level keys starting with ``x-`` are ignored (a place for YAML anchors of shared options:
``x-traffic: &t {steps: 10}`` ... ``options: *t`` or ``options: {<<: *t, trajectory: a.csv}``).
Relative paths (inputs, globs, and paths inside options) are relative to the manifest's folder;
each job runs with that folder as its working directory. ``options`` become command-line
options: ``{ego_speed: 10}`` -> ``--ego-speed 10``, ``true`` -> a flag, ``false`` -> omitted,
a list -> the option repeated. ``out`` is set by the batch (one result file per job).
``inputs: [A, B]`` gives positional arguments for commands with other shapes.
"""
import glob as globbing
import hashlib
import json
import os
import pathlib
import re

import yaml

from ..errors import InvalidInputError, IoError

#: The manifest keys of one job entry.
JOB_KEYS = ("command", "spec", "scenario", "data", "inputs", "glob", "result", "options", "name")
#: Keys naming the first positional argument (at most one of them, or `inputs`, or `glob`).
FIRST_INPUT_KEYS = ("spec", "scenario", "data", "glob", "inputs")
#: Commands whose result file is not JSON, by the suffix of their --out file.
OUT_SUFFIX = {"identify": ".yaml", "plot": ".svg"}
#: Options the batch sets itself.
RESERVED_OPTIONS = ("out", "o")

_OPTION_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]*$")


class ManifestError(InvalidInputError):
    """A malformed manifest (exit code 2); the message names the file and the entry."""


class MissingFileError(IoError):
    """The manifest, or a file it names, does not exist or cannot be read (exit code 6)."""


class Job:
    """One CLI run: ``safeset COMMAND ARGS.. --out RESULT`` in the folder ``cwd``."""

    def __init__(self, command, positional, options, cwd, name):
        self.command = command
        self.positional = list(positional)  # absolute paths
        self.options = dict(options)
        self.cwd = cwd
        digest = hashlib.sha256(
            json.dumps([command, self.positional, self.options], sort_keys=True).encode()
        ).hexdigest()[:10]
        self.id = f"{name}-{digest}"

    @property
    def out_suffix(self):
        return OUT_SUFFIX.get(self.command, ".json")

    @property
    def input(self):
        """The first positional argument (the spec, scenario or data file), for tables."""
        return self.positional[0] if self.positional else ""

    def arguments(self):
        """The command line after the binary, without --out."""
        args = [self.command, *self.positional]
        for key, value in self.options.items():
            flag = ("-" if len(key) == 1 else "--") + key.replace("_", "-")
            values = value if isinstance(value, list) else [value]
            for v in values:
                if v is True:
                    args.append(flag)
                elif v is not False:
                    args.extend([flag, str(v)])
        return args

    def to_dict(self):
        """What a worker needs to run the job (plain data, picklable and JSON-able)."""
        return {"id": self.id, "command": self.command, "arguments": self.arguments(), "cwd": self.cwd,
                "out_suffix": self.out_suffix}


def _slug(path):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", pathlib.Path(path).stem) or "job"


def load_manifest(path):
    """Parses and checks a manifest; returns the list of :class:`Job` in manifest order.

    Raises :class:`ManifestError` (exit 2) for a malformed manifest, an unknown key, a glob
    that matches nothing or two jobs that are the same, and :class:`MissingFileError` (exit 6)
    if the manifest or a file it names does not exist. Command names are checked against the
    binary by :func:`safeset.batch.check_commands`.
    """
    path = pathlib.Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MissingFileError(f"{path}: no such manifest file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise MissingFileError(f"{path}: cannot read the manifest ({e})") from None
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        raise ManifestError(f"{path}: not valid YAML{where}: {getattr(e, 'problem', e)}") from None
    if not isinstance(document, dict) or "jobs" not in document:
        raise ManifestError(f"{path}: expected a map with the key 'jobs' (a list of jobs)")
    unknown = sorted(k for k in document if k != "jobs" and not (isinstance(k, str) and k.startswith("x-")))
    if unknown:
        raise ManifestError(f"{path}: unknown key '{unknown[0]}' (accepted: jobs, and x-... for YAML anchors)")
    entries = document["jobs"]
    if not isinstance(entries, list) or not entries:
        raise ManifestError(f"{path}: jobs: expected a non-empty list")
    base = path.resolve().parent
    jobs, seen = [], {}
    for index, entry in enumerate(entries):
        for job in _expand(entry, f"{path}: jobs[{index}]", base):
            if job.id in seen:
                raise ManifestError(f"{path}: jobs[{index}]: the same job as {seen[job.id]} ({job.command} {job.input})")
            seen[job.id] = f"jobs[{index}]"
            jobs.append(job)
    return jobs


def _expand(entry, where, base):
    if not isinstance(entry, dict):
        raise ManifestError(f"{where}: expected a map with 'command' and an input")
    unknown = sorted(set(entry) - set(JOB_KEYS))
    if unknown:
        raise ManifestError(f"{where}: unknown key '{unknown[0]}' (accepted: {', '.join(JOB_KEYS)})")
    command = entry.get("command")
    if not isinstance(command, str) or not re.match(r"^[a-z][a-z0-9_-]*$", command):
        raise ManifestError(f"{where}: command: expected a command name such as synth or traffic")
    if command == "batch":
        raise ManifestError(f"{where}: command: a batch cannot run 'batch'")
    given = [k for k in FIRST_INPUT_KEYS if k in entry]
    if len(given) > 1:
        raise ManifestError(f"{where}: give one of {', '.join(FIRST_INPUT_KEYS)}, not {' and '.join(given)}")
    options = entry.get("options", {}) or {}
    if not isinstance(options, dict):
        raise ManifestError(f"{where}: options: expected a map of option names to values")
    for key, value in options.items():
        if not isinstance(key, str) or not _OPTION_NAME.match(key):
            raise ManifestError(f"{where}: options: '{key}' is not an option name")
        if key.replace("-", "_") in RESERVED_OPTIONS:
            raise ManifestError(f"{where}: options.{key}: set by the batch (one result file per job under --out)")
        for v in value if isinstance(value, list) else [value]:
            if isinstance(v, (dict, list)) or v is None:
                raise ManifestError(f"{where}: options.{key}: expected a number, a string, a bool or a list of them")
    name = entry.get("name")
    if name is not None and (not isinstance(name, str) or not re.match(r"^[A-Za-z0-9_.-]+$", name)):
        raise ManifestError(f"{where}: name: expected letters, digits, '_', '.' or '-'")

    def existing(value, key):
        if not isinstance(value, str) or not value:
            raise ManifestError(f"{where}: {key}: expected a path")
        file = (base / value).resolve()
        if not file.exists():
            raise MissingFileError(f"{where}: {key}: {value}: no such file (relative to {base})")
        return str(file)

    result = [existing(entry["result"], "result")] if "result" in entry else []
    if "glob" in entry:
        pattern = entry["glob"]
        if not isinstance(pattern, str) or not pattern:
            raise ManifestError(f"{where}: glob: expected a pattern such as data/commonroad/*/*.xml")
        matches = sorted(m for m in globbing.glob(str(base / pattern), recursive=True) if os.path.isfile(m))
        if not matches:
            raise ManifestError(f"{where}: glob: {pattern}: matches no file (relative to {base})")
        firsts = [[str(pathlib.Path(m).resolve())] for m in matches]
    elif "inputs" in entry:
        inputs = entry["inputs"]
        if not isinstance(inputs, list):
            raise ManifestError(f"{where}: inputs: expected a list of paths")
        firsts = [[existing(v, f"inputs[{i}]") for i, v in enumerate(inputs)]]
    elif given:
        firsts = [[existing(entry[given[0]], given[0])]]
    else:
        firsts = [[]]
    jobs = []
    for first in firsts:
        parts = [name] if name else [command]
        if first and (not name or len(firsts) > 1):
            parts.append(_slug(first[0]))
        jobs.append(Job(command, first + result, options, str(base), "-".join(parts)))
    return jobs
