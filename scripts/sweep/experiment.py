"""An experiment file (YAML): reading it, checking it against the program, and its runs.

    name: robots-vs-failures
    command: swarm              # any run command of swarmbuild
    seeds: 5                    # seeds 1..5, or a list: [1, 7, 9]
    fixed: {shape: hand}        # flags for every run, without the leading --
    grid:                       # every combination of these values is a condition
      robots: [10, 30, 100]
      robot-failure-rate: [0, 0.5, 2]
    results: [total_time]       # optional: the results to plot (summary.json keys)
    require: {dead_states: 0}   # optional: what every run's summary.json must say

The keys are checked against `swarmbuild flags COMMAND --json` (the flags the program generates
from its field lists), the values by `swarmbuild COMMAND ... --validate-only`: the sweep holds
no copy of the program's checks. Any problem is an ExperimentError naming the file and the key.
"""
import difflib
import hashlib
import itertools
import json
import re
import subprocess
from pathlib import Path

import yaml

TOP_KEYS = ("name", "command", "seeds", "fixed", "grid", "results", "require")
# Flags the sweep sets itself for every run.
OWNED_FLAGS = {"out": "each run's directory is chosen by the sweep (--out of sweep.sh)",
               "seed": "seeds come from the `seeds` key",
               "quiet": "runs are always quiet",
               "force": "the sweep clears a half-written run itself",
               "validate-only": "the sweep validates every condition before it runs",
               "threads": "sampling threads are sweep.sh --threads (the jobs' CPUs)",
               "help": "not a run flag"}


class ExperimentError(Exception):
    """One line: FILE: KEY: what is wrong and what is allowed."""


def _fail(path, key, message):
    raise ExperimentError(f"{path}: {key}: {message}" if key else f"{path}: {message}")


def _scalar_text(value):
    """A YAML scalar as the program reads it on its command line."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return repr(value)
    return str(value)


def program_flags(binary, command, path):
    """The flags `command` takes, by name (the program's own list)."""
    try:
        proc = subprocess.run([binary, "flags", command, "--json"], capture_output=True,
                              text=True)
    except OSError as e:
        raise ExperimentError(f"{path}: cannot run {binary}: {e.strerror}") from None
    if proc.returncode == 2:
        # "swarmbuild: error: flags X: unknown command: expected one of a, b, c"
        text = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else ""
        allowed = text.split("expected one of", 1)[-1].strip() if "expected" in text else "?"
        _fail(path, "command", f"unknown command {command!r}: expected one of {allowed}")
    if proc.returncode != 0:
        raise ExperimentError(f"{path}: {binary} flags {command} failed "
                              f"(exit {proc.returncode}): {proc.stderr.strip()}")
    return {f["name"]: f for f in json.loads(proc.stdout)["flags"]}


def _check_key(path, where, key, flags, command):
    if not isinstance(key, str):
        _fail(path, where, f"key {key!r} is not a flag name")
    if key.startswith("-"):
        _fail(path, f"{where}.{key}", "write flag names without the leading --")
    if key in OWNED_FLAGS:
        _fail(path, f"{where}.{key}", f"set by the sweep, not the file: {OWNED_FLAGS[key]}")
    if key not in flags:
        allowed = sorted(k for k in flags if k not in OWNED_FLAGS)
        close = difflib.get_close_matches(key, allowed, n=1)
        hint = f" (did you mean {close[0]}?)" if close else ""
        _fail(path, f"{where}.{key}",
              f"unknown flag of `swarmbuild {command}`{hint}: expected one of "
              f"{', '.join(allowed)}")


def _check_value(path, where, key, value, flag):
    repeatable = flag.get("repeatable", False)
    if isinstance(value, list) and repeatable:
        for v in value:
            _check_value(path, where, key, v, dict(flag, repeatable=False))
        return
    if isinstance(value, (list, dict)) or value is None:
        _fail(path, f"{where}.{key}", f"expected one value ({flag['type']}), not {value!r}")
    if flag["type"] == "switch" and not isinstance(value, bool):
        _fail(path, f"{where}.{key}", f"expected true or false, not {value!r}")


def flag_words(key, value, flag):
    """The command-line words of one key and value."""
    if flag["type"] == "switch":
        return [f"--{key}"] if value else [f"--{key}=false"]
    if isinstance(value, list):
        words = []
        for v in value:
            words += [f"--{key}", _scalar_text(v)]
        return words
    return [f"--{key}", _scalar_text(value)]


def condition_id(command, flags):
    """A directory name for a condition: readable, plus a hash of the command and every flag,
    so that a changed fixed value makes new conditions instead of reusing old runs."""
    text = json.dumps([command, sorted((k, _scalar_text(v)) for k, v in flags.items())])
    digest = hashlib.sha256(text.encode()).hexdigest()[:8]
    return digest


def _slug(grid_values):
    parts = [f"{k}-{_scalar_text(v)}" for k, v in grid_values.items()]
    slug = re.sub(r"[^A-Za-z0-9._=-]+", "_", "_".join(parts)) or "all"
    return slug[:120]


def load(path, binary):
    """Reads and checks the experiment at `path`; returns it as a dict with its conditions."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as e:
        raise ExperimentError(f"{path}: cannot read the file: {e.strerror}") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark else ""
        problem = getattr(e, "problem", None) or str(e)
        raise ExperimentError(f"{path}: {where}not valid YAML: {problem}") from None
    if not isinstance(doc, dict):
        _fail(path, None, "expected a mapping with keys " + ", ".join(TOP_KEYS))
    for key in doc:
        if key not in TOP_KEYS:
            _fail(path, key, f"unknown key: expected one of {', '.join(TOP_KEYS)}")
    for key in ("name", "command", "seeds"):
        if key not in doc:
            _fail(path, key, "missing")
    name, command = doc["name"], doc["command"]
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9._-]+", name):
        _fail(path, "name", f"{name!r}: expected letters, digits, '.', '_' or '-'")
    if not isinstance(command, str) or not command:
        _fail(path, "command", f"{command!r}: expected a command name, e.g. swarm")
    seeds = doc["seeds"]
    if isinstance(seeds, bool) or not (
            (isinstance(seeds, int) and seeds >= 1) or
            (isinstance(seeds, list) and seeds and
             all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds))):
        _fail(path, "seeds", f"{seeds!r}: expected a count >= 1 (seeds 1..N) or a list of "
                             "whole numbers >= 0")
    seeds = list(range(1, seeds + 1)) if isinstance(seeds, int) else list(seeds)
    if len(set(seeds)) != len(seeds):
        _fail(path, "seeds", f"{seeds}: a seed is listed twice")
    fixed = doc.get("fixed") or {}
    grid = doc.get("grid") or {}
    if not isinstance(fixed, dict):
        _fail(path, "fixed", "expected a mapping of flag names to values")
    if not isinstance(grid, dict):
        _fail(path, "grid", "expected a mapping of flag names to lists of values")
    results = doc.get("results") or []
    if not isinstance(results, list) or not all(isinstance(r, str) for r in results):
        _fail(path, "results", "expected a list of summary.json keys")

    require = doc.get("require") or {}
    if not isinstance(require, dict):
        _fail(path, "require", "expected a mapping of summary.json keys to values")
    for key, value in require.items():
        if not isinstance(key, str) or isinstance(value, (list, dict)) or value is None:
            _fail(path, f"require.{key}", f"{value!r}: expected one value (a number, true, "
                                          "false or a text)")

    flags = program_flags(binary, command, path)
    for key, value in fixed.items():
        _check_key(path, "fixed", key, flags, command)
        _check_value(path, "fixed", key, value, flags[key])
    for key, values in grid.items():
        _check_key(path, "grid", key, flags, command)
        if key in fixed:
            _fail(path, f"grid.{key}", "also in fixed: a key is fixed or varied, not both")
        if not isinstance(values, list) or not values:
            _fail(path, f"grid.{key}", f"{values!r}: expected a non-empty list of values")
        if len({_scalar_text(v) for v in values}) != len(values):
            _fail(path, f"grid.{key}", f"{values}: a value is listed twice")
        for v in values:
            _check_value(path, "grid", key, v, flags[key])

    conditions = []
    for combo in itertools.product(*grid.values()) if grid else [()]:
        grid_values = dict(zip(grid.keys(), combo))
        all_flags = {**fixed, **grid_values}
        words = []
        for key, value in all_flags.items():
            words += flag_words(key, value, flags[key])
        cid = f"{_slug(grid_values)}-{condition_id(command, all_flags)}"
        conditions.append({"id": cid, "grid": grid_values, "flags": all_flags, "words": words})
    _validate_with_program(path, binary, command, fixed, grid, conditions, seeds[0])
    return {"name": name, "command": command, "seeds": seeds, "fixed": fixed, "grid": grid,
            "results": results, "require": require, "conditions": conditions,
            "file": str(path)}


def _validate_with_program(path, binary, command, fixed, grid, conditions, seed):
    """Asks the program whether each condition's flags are valid; it writes nothing."""
    for c in conditions:
        argv = [binary, command] + c["words"] + ["--seed", str(seed), "--quiet",
                                                 "--validate-only"]
        proc = subprocess.run(argv, capture_output=True, text=True)
        if proc.returncode == 0:
            continue
        lines = proc.stderr.strip().splitlines()
        text = lines[-1] if lines else f"exit {proc.returncode}"
        text = re.sub(r"^swarmbuild: error: ", "", text)
        # The program names the flag ("--robots 0: expected ..."): say which key gave it.
        named = re.findall(r"--([a-z0-9][a-z0-9-]*)", text)
        key = next((f"grid.{k}" for k in named if k in grid), None) or \
            next((f"fixed.{k}" for k in named if k in fixed), None)
        if key is None:  # else the key whose value the message quotes
            key = next((f"grid.{k}" for k, v in c["grid"].items() if _scalar_text(v) in text),
                       None) or next((f"fixed.{k}" for k, v in fixed.items()
                                      if _scalar_text(v) in text), None)
        if key is None:
            key = "grid" if grid else "fixed"
        where = ", ".join(f"{k}={_scalar_text(v)}" for k, v in c["grid"].items())
        _fail(path, key, f"{text}" + (f" (in the condition {where})" if where else ""))
