"""The ``granwave`` command.

::

    granwave list     [--profile P]                       datasets and the state of their files
    granwave compute  NAME ...|all [--profile P] [--workers N | --scheduler ADDRESS]
                      [--connect-timeout S] [--recompute] [--no-progress]
                      [--set KEY=VALUE ...]               one dataset with your own parameters
    granwave params   NAME                                the parameters --set may change
    granwave claims   [--json | --check | --accept] [--profile P]   the thesis's claims vs
                                                          our values; --check / --accept
                                                          against tests/claims_values.json
    granwave verify   [NAME ...] [--profile P] [--n-check K] [--custom]   recompute fingerprints
    granwave figures  --out DIR [--profile P] [--only NAME ...] [--format png]
                      [--set DATASET.KEY=VALUE ...]       figures of custom datasets

``--set`` on ``claims`` and ``figures`` names the dataset (``ch5_fronts.n=1024``); on
``compute`` the dataset is the one NAME. Custom datasets live under
``<data root>/custom/ch<N>/<name>-<key>.nc``, keyed by their parameters.

Global options: ``--data-root DIR`` (else ``$GRANWAVE_DATA``), ``-v`` / ``-q``.
The profile defaults to ``$GRANWAVE_PROFILE`` or ``thesis``.

Where ``compute`` runs the blocks of an ensemble (the result is bit-identical in every case):

* default: in the ``granwave`` process; ``--workers N``: N local worker processes
  (``ProcessPoolExecutor``, spawn; they die with the parent; 0 = all CPUs);
* ``--scheduler tcp://host:port``: the workers of a running dask.distributed cluster;
* ``--scheduler local:N``: a dask ``LocalCluster`` of N single-threaded worker processes, started
  for this command and shut down after it.

A scheduler that cannot be reached (or a malformed address) is a usage error (exit 2) reported
before anything is computed or written.
Exit codes: 0 success, 1 failure (a verify mismatch, a moved claim value, a write error such
as a full disk), 2 usage error (bad option or value, one line, nothing written), 3 the dataset
is being computed by another process (its lock names the pid).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import os
import sys
from pathlib import Path

from granwave_core._format import fmt

__all__ = ["main", "build_parser"]

log = logging.getLogger("granwave")

EXIT_OK, EXIT_FAIL, EXIT_USAGE, EXIT_BUSY = 0, 1, 2, 3

#: commands that may write under the data root (compute, and claims / figures, which compute a
#: missing dataset)
_WRITERS = ("compute", "claims", "figures")

_SET_HELP = "override a parameter (repeatable; `granwave params NAME` lists them)"


class _UsageError(Exception):
    pass


def _profile(args) -> str:
    """``--profile``, else ``$GRANWAVE_PROFILE``, else thesis (datasets.resolve_profile)."""
    from granwave_core.datasets import PROFILES, resolve_profile

    if args.profile is not None and args.profile not in PROFILES:
        raise _UsageError(f"--profile must be one of {list(PROFILES)}, got {args.profile!r}")
    try:
        return resolve_profile(args.profile)
    except ValueError as exc:
        raise _UsageError(str(exc)) from None


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``granwave``."""
    p = argparse.ArgumentParser(
        prog="granwave",
        description="Datasets, claims and figures of the granwave thesis replication.")
    p.add_argument("--data-root", metavar="DIR", default=None,
                   help="data directory (default: $GRANWAVE_DATA or <repo>/data/computed)")
    p.add_argument("-v", "--verbose", action="count", default=0, help="more log output")
    p.add_argument("-q", "--quiet", action="count", default=0, help="less log output")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    def profile_opt(sp):
        sp.add_argument("--profile", choices=("quick", "thesis"), default=None,
                        help="parameter profile (default: $GRANWAVE_PROFILE or thesis)")

    sp = sub.add_parser("list", help="list datasets and the state of their files")
    profile_opt(sp)

    sp = sub.add_parser(
        "compute", help="compute (or load) datasets",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Compute (or load, if fresh) datasets into the data directory.",
        epilog=_COMPUTE_EPILOG)
    sp.add_argument("names", nargs="+", metavar="NAME", help="dataset names, or 'all'")
    profile_opt(sp)
    where = sp.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None,
                       help="local worker processes (0 = all CPUs; default 1: this process)")
    where.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help="run the blocks on dask: 'tcp://host:port' of a running "
                            "scheduler, or 'local:N' for a LocalCluster of N processes")
    sp.add_argument("--connect-timeout", type=float, default=10.0, metavar="S",
                    help="seconds to wait for the dask scheduler, and for a live worker "
                         "during a run (default 10)")
    sp.add_argument("--recompute", action="store_true", help="recompute even if fresh")
    sp.add_argument("--no-progress", action="store_true", help="no progress bars")
    sp.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help=_SET_HELP)

    sp = sub.add_parser("params", help="the parameters of a dataset that --set may change")
    sp.add_argument("name", metavar="NAME", help="dataset name")

    sp = sub.add_parser("claims", help="evaluate the thesis's quantitative claims")
    sp.add_argument("--json", action="store_true", help="print a JSON list of records")
    sp.add_argument("--check", action="store_true",
                    help="compare every claim's values with tests/claims_values.json; exit 1 "
                         "and print what moved if any value moved beyond round-off")
    sp.add_argument("--accept", action="store_true",
                    help="print what moved, then write the current values (thesis profile) to "
                         "tests/claims_values.json: the deliberate step that accepts a change")
    profile_opt(sp)
    sp.add_argument("--set", action="append", default=[], metavar="DATASET.KEY=VALUE",
                    help="judge the claims on a custom dataset (repeatable)")

    sp = sub.add_parser("verify", help="check stored data against recomputed realizations")
    sp.add_argument("names", nargs="*", metavar="NAME", help="dataset names (default: all)")
    profile_opt(sp)
    sp.add_argument("--n-check", type=int, default=3, help="realizations per dataset (3)")
    sp.add_argument("--custom", action="store_true",
                    help="also verify every custom dataset (data/computed/custom/)")

    sp = sub.add_parser("figures", help="render the registered thesis figures")
    sp.add_argument("--out", required=True, metavar="DIR", help="output directory")
    profile_opt(sp)
    sp.add_argument("--only", nargs="+", metavar="NAME", default=None, help="figure names")
    sp.add_argument("--format", default="png", choices=("png", "pdf", "svg"),
                    help="file format (default png)")
    sp.add_argument("--set", action="append", default=[], metavar="DATASET.KEY=VALUE",
                    help="draw the figures from a custom dataset (repeatable)")
    return p


_COMPUTE_EPILOG = """\
where the blocks run (the result is bit-identical in every case):
  (default)                    in this process
  --workers N                  N local worker processes (0 = all CPUs)
  --scheduler tcp://HOST:PORT  the workers of a running dask.distributed cluster
                               (started with `dask scheduler` and `dask worker tcp://HOST:PORT`)
  --scheduler local:N          a dask LocalCluster of N single-threaded worker processes,
                               started for this command

Each realization has its own random stream and blocks are reduced in a fixed order, so the
number and kind of workers do not change a single bit of the stored data. An unreachable or
malformed scheduler address is a usage error (exit 2), reported before anything is written.
"""


def _setup_logging(verbosity: int) -> None:
    level = {-1: logging.WARNING, 0: logging.INFO}.get(max(min(verbosity, 1), -1), logging.DEBUG)
    if verbosity < -1:
        level = logging.ERROR
    log.setLevel(level)
    if not any(getattr(h, "_granwave_cli", False) for h in log.handlers):
        h = logging.StreamHandler(sys.stderr)
        h.setFormatter(logging.Formatter("granwave: %(levelname)s: %(message)s"))
        h._granwave_cli = True
        log.addHandler(h)
        log.propagate = False


def _table(rows: list[list[str]], header: list[str]) -> str:
    cols = [header, *rows]
    widths = [max(len(str(r[i])) for r in cols) for i in range(len(header))]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(header, widths)).rstrip(),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------


def _cmd_list(args) -> int:
    from granwave_core import datasets

    profile = _profile(args)
    rows, notes = [], []
    for spec in datasets.specs():
        if profile in spec.profiles:
            state, why = datasets.status(spec.name, profile, root=args.data_root, reason=True)
            if state in ("damaged", "stale"):
                notes.append(f"{spec.name}: {state}: {why}")
        else:
            state = "n/a"
        rows.append([spec.name, str(spec.chapter), ", ".join(spec.figures), state])
    print(_table(rows, ["name", "chapter", "figures", f"{profile} file"]))
    custom = datasets.custom_files(args.data_root)
    if custom:
        print("\ncustom datasets (granwave compute NAME --set KEY=VALUE):")
        print(_table([[c.name, c.state, c.settings, str(c.path)] for c in custom],
                     ["name", "state", "settings", "file"]))
    for n in notes:
        print(n, file=sys.stderr)
    return EXIT_OK


def _cmd_compute(args) -> int:
    from granwave_core import datasets

    profile = _profile(args)
    workers = 1 if args.workers is None else args.workers
    if workers < 0:
        raise _UsageError(f"--workers must be >= 0, got {workers}")
    if workers == 0:
        workers = os.cpu_count() or 1
    settings = _settings(args.set)
    if settings and len(args.names) != 1 or settings and args.names == ["all"]:
        raise _UsageError(f"--set needs exactly one dataset NAME, got {args.names}")
    if settings:
        name = args.names[0]
        try:
            datasets.check_params(datasets.get_spec(name), settings, profile)
        except ValueError as exc:
            raise _UsageError(str(exc)) from None
    if args.names == ["all"]:
        names = [s.name for s in datasets.specs() if profile in s.profiles]
    else:
        if "all" in args.names:
            raise _UsageError("'all' cannot be combined with dataset names")
        names = list(args.names)
        for n in names:
            try:
                datasets.get_spec(n).params(profile)
            except ValueError as exc:
                raise _UsageError(str(exc)) from None
    with contextlib.ExitStack() as stack:
        try:
            run = datasets.Run(workers=workers, scheduler=_scheduler(args, stack),
                               progress=not args.no_progress, worker_timeout=args.connect_timeout)
        except ValueError as exc:
            raise _UsageError(f"--connect-timeout: {exc}") from None
        for n in names:
            params = settings or None
            _, action, reason = datasets.fetch(n, profile, run, recompute=args.recompute,
                                               root=args.data_root, params=params)
            path = datasets.data_path(n, profile, args.data_root, params=params)
            why = "" if action == "loaded" else f" ({reason})"
            print(f"{n}: {action} {path}{why}")
    return EXIT_OK


def _settings(items: list[str]) -> dict:
    """``--set KEY=VALUE`` items as a dict (values still strings; a repeated key is refused)."""
    from granwave_core import datasets

    out: dict = {}
    for item in items:
        try:
            k, v = datasets.parse_setting(item)
        except ValueError as exc:
            raise _UsageError(f"--set: {exc}") from None
        if k in out:
            raise _UsageError(f"--set {k} given twice (expected once, got {out[k]!r} and {v!r})")
        out[k] = v
    return out


def _dataset_settings(items: list[str]) -> dict:
    """``--set DATASET.KEY=VALUE`` items as ``{dataset: {key: value}}``."""
    from granwave_core import datasets

    out: dict = {}
    for k, v in _settings(items).items():
        name, dot, key = k.rpartition(".")
        if not dot or not name or not key:
            raise _UsageError(f"--set here needs DATASET.KEY=VALUE (e.g. ch5_fronts.n=1024), "
                              f"got {k}={v}")
        try:
            datasets.get_spec(name)
        except ValueError as exc:
            raise _UsageError(f"--set: {exc}") from None
        out.setdefault(name, {})[key] = v
    return out


def _cmd_params(args) -> int:
    from granwave_core import datasets

    try:
        spec = datasets.get_spec(args.name)
    except ValueError as exc:
        raise _UsageError(str(exc)) from None
    if not spec.parameters:
        print(f"{spec.name} has no settable parameters")
        return EXIT_OK
    import textwrap

    print(f"{spec.name}: {spec.description}\n")
    for k, prm in sorted(spec.parameters.items()):
        q, t = (datasets._setting_text(spec.profiles[p].get(k)) for p in ("quick", "thesis"))
        print(f"{k}  [{prm.units}]  quick: {q}  thesis: {t}")
        for line in textwrap.wrap(prm.meaning, 88):
            print(f"    {line}")
        print(f"    allowed: {prm.allowed()}")
    first = sorted(spec.parameters)[0]
    print(f"\nexample: granwave compute {spec.name} --profile thesis --set "
          f"{first}={datasets._setting_text(spec.profiles['thesis'].get(first))}")
    return EXIT_OK


def _scheduler(args, stack: contextlib.ExitStack):
    """The dask client of ``--scheduler``, closed by ``stack`` (None without the option);
    a malformed or unreachable address is a usage error, raised before anything is computed."""
    if args.scheduler is None:
        return None
    from granwave_core.ensemble import dask_client

    try:
        client = stack.enter_context(dask_client(args.scheduler, timeout=args.connect_timeout))
    except ValueError as exc:
        raise _UsageError(f"--scheduler: {exc}") from None
    log.info("running blocks on the dask scheduler %s (%d workers)", client.scheduler.address,
             len(client.scheduler_info().get("workers", {})))
    return client


def _cmd_claims(args) -> int:
    profile = _profile(args)
    from granwave_core import claims

    if (args.check or args.accept) and profile != "thesis":
        raise _UsageError(f"--check and --accept compare the thesis profile, got --profile "
                          f"{profile}")
    overrides = _dataset_settings(args.set)
    if overrides and (args.check or args.accept):
        raise _UsageError("--check and --accept compare the pinned thesis profile; they cannot "
                          "be combined with --set")
    from granwave_core import datasets

    with datasets.using(overrides):
        results = claims.evaluate(profile, root=args.data_root)
    if args.check or args.accept:
        moved = claims.moves(claims.read_pins(), claims.pin_records(results))
        print(claims.moves_table(moved))
        if args.accept:
            path = claims.write_pins(results)
            print(f"wrote {path} ({len(results)} claims)")
            return EXIT_OK
        return EXIT_FAIL if moved else EXIT_OK
    records = claims.to_records(results)
    if args.json:
        print(json.dumps(records, indent=2, default=_json_default))
        return EXIT_OK
    rows = []
    for r in records:
        ours = fmt(r.get("ours"), sig=True, missing="-")
        if r.get("uncertainty") is not None:
            ours = f"{ours} ± {fmt(r.get('uncertainty'), sig=True, missing='-')}"
        rows.append([str(r.get("id", "")), str(r.get("source", "")),
                     fmt(r.get("thesis"), sig=True, missing="-"),
                     ours, str(r.get("status", ""))])
    print(_table(rows, ["id", "source", "thesis", "ours ± unc", "status"]))
    counts: dict[str, int] = {}
    for r in records:
        counts[str(r.get("status"))] = counts.get(str(r.get("status")), 0) + 1
    print("\n" + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + f" ({profile})")
    return EXIT_OK


def _json_default(x):
    if hasattr(x, "tolist"):
        return x.tolist()
    return str(x)


def _cmd_verify(args) -> int:
    from granwave_core import datasets

    profile = _profile(args)
    if args.n_check < 1:
        raise _UsageError(f"--n-check must be >= 1, got {args.n_check}")
    names = list(args.names) or None
    if names:
        for n in names:
            try:
                datasets.get_spec(n).params(profile)
            except ValueError as exc:
                raise _UsageError(str(exc)) from None
    results = datasets.verify_all(profile, args.n_check, names=names, root=args.data_root)
    if args.custom:  # every custom dataset too, with the parameters it was made with
        for c in datasets.custom_files(args.data_root):
            if c.state == "fresh" and c.base:
                results.append(datasets.verify(c.name, c.base, args.n_check, root=args.data_root,
                                               params=c.overrides))
            else:
                results.append(datasets.VerifyResult(False, f"{c.state}: {c.path}", {},
                                                     name=c.name, profile=datasets.CUSTOM))
    rows = [[r.name, "skip" if r.skipped else ("ok" if r.ok else "FAIL"), r.message]
            for r in results]
    print(_table(rows, ["name", "result", "message"]))
    failed = [r for r in results if not r.ok]
    print(f"\n{len(results) - len(failed)} ok, {len(failed)} failed ({profile})")
    return EXIT_FAIL if failed else EXIT_OK


def _cmd_figures(args) -> int:
    profile = _profile(args)
    import matplotlib

    matplotlib.use("Agg")
    from granwave_core import figures

    table = figures.figures()
    names = args.only or sorted(table)
    unknown = [n for n in names if n not in table]
    if unknown:
        raise _UsageError(f"unknown figures {unknown}; known: {sorted(table)}")
    overrides = _dataset_settings(args.set)
    from granwave_core import datasets

    with datasets.using(overrides):
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        import matplotlib.pyplot as plt

        for n in names:
            fig = figures.render(n, profile, root=args.data_root)
            target = out / f"{n}.{args.format}"
            fig.savefig(target)
            plt.close(fig)
            print(f"{n}: {target}")
    return EXIT_OK


def _check_data_root(args) -> None:
    """``--data-root`` must be a directory (created if missing) and, for commands that may
    write, writable: checked before any work."""
    if args.data_root is None:
        return
    root = Path(args.data_root)
    if root.exists() and not root.is_dir():
        raise _UsageError(f"--data-root must be a directory, got the file {root}")
    if not root.exists():
        if args.command not in _WRITERS:
            raise _UsageError(f"--data-root must be an existing directory, got {root} "
                              "(it does not exist)")
        try:
            root.mkdir(parents=True)
        except OSError as exc:
            raise _UsageError(f"--data-root {root} cannot be created: {exc.strerror}") from None
    if args.command in _WRITERS and not os.access(root, os.W_OK | os.X_OK):
        raise _UsageError(f"--data-root must be writable, got {root} (not writable)")


_COMMANDS = {"list": _cmd_list, "compute": _cmd_compute, "claims": _cmd_claims,
             "verify": _cmd_verify, "figures": _cmd_figures, "params": _cmd_params}


def main(argv: list[str] | None = None) -> int:
    """Run ``granwave`` with ``argv`` (default ``sys.argv[1:]``); return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    _setup_logging(args.verbose - args.quiet)
    from granwave_core.datasets import DatasetBusyError
    from granwave_core.ensemble import signals_as_interrupt

    try:
        _check_data_root(args)
        with signals_as_interrupt():  # SIGTERM too stops workers, keeps checkpoints, cleans up
            return _COMMANDS[args.command](args)
    except (_UsageError, ValueError) as exc:  # bad input: one line, nothing computed or written
        print(f"granwave {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except DatasetBusyError as exc:
        print(f"granwave {args.command}: {exc}", file=sys.stderr)
        return EXIT_BUSY
    except OSError as exc:  # e.g. a full disk: the old file is intact, no temporary file is left
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        print(f"granwave {args.command}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM (ensemble.Interrupted says which)
        why = str(exc) or "interrupted"
        print(f"granwave {args.command}: {why} (finished blocks are kept as checkpoints; rerun "
              "to resume)", file=sys.stderr)
        return int(getattr(exc, "exit_code", 130))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
