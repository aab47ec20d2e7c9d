"""The outcome of a sweep: its rows, the criteria it broke, the parity of each step across bodies.

:class:`Report` is what :func:`embodied_pet.validate.validate` returns; :meth:`Report.write` puts
``episodes.csv``, ``steps.csv``, ``anticipations.csv``, ``timings.csv``, ``report.md`` and
``report.html`` into a folder. Wall times go to ``timings.csv`` only, so that the other CSVs are
byte-identical for any number of workers.
"""

from __future__ import annotations

import csv
import io
import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from embodied_pet.metrics import PREEMPTIONS
from embodied_pet.validate.criteria import Criterion, step_columns
from embodied_pet.validate.criteria import broken as broken_by
from embodied_pet.validate.jobs import Job

KEYS = ("body", "room", "seed")


@dataclass(frozen=True)
class Failure:
    """A criterion some episodes broke: (episode name, metric, value) for each."""

    criterion: Criterion
    episodes: tuple[tuple[str, str, Any], ...]

    def describe(self) -> str:
        shown = ", ".join(f"{name} ({metric} = {_fmt(value)})"
                          for name, metric, value in self.episodes[:6])
        more = f" and {len(self.episodes) - 6} more" if len(self.episodes) > 6 else ""
        return f"{self.criterion.text} [{self.criterion.scope}] fails on {shown}{more}"


MIN_ATTEMPTS = 5
"""A rate over fewer attempts than this says too little to compare bodies: it is NaN."""


@dataclass
class Report:
    """A sweep's results.

    Attributes:
        library: the step library's name (``module:attr``).
        jobs: the episodes, in sweep order.
        results: one result per job (see :func:`~embodied_pet.validate.jobs.run_job`).
        criteria: the criteria that were checked.
        parity_margin: a body whose success or reach rate on a step is more than this below
            the best body's is flagged in the parity table.
        parity_gate: a flagged step fails the sweep (``--parity fail``); else it is reported.
        videos: names of the videos written for the worst episodes.
    """

    library: str
    jobs: list[Job]
    results: list[dict[str, Any]]
    criteria: tuple[Criterion, ...]
    parity_margin: float = 0.1
    parity_gate: bool = False
    min_attempts: ClassVar[int] = MIN_ATTEMPTS
    videos: list[str] = field(default_factory=list)

    # -- rows ---------------------------------------------------------------------------------
    @property
    def episodes(self) -> list[dict[str, Any]]:
        """episodes.csv: one row per episode; a failed episode has ``status`` error."""
        rows = []
        for job, res in zip(self.jobs, self.results, strict=True):
            row: dict[str, Any] = {"body": job.body, "room": job.room, "seed": job.seed}
            if "error" in res:
                row.update(status="error", error=res["error"], ticks=job.config["ticks"])
            else:
                row.update(status="ok", error="", **res["episode"])
            rows.append(row)
        return rows

    @property
    def steps(self) -> list[dict[str, Any]]:
        """steps.csv: one row per (episode, step)."""
        return [{"body": j.body, "room": j.room, "seed": j.seed, **s}
                for j, r in zip(self.jobs, self.results, strict=True) for s in r.get("steps", ())]

    @property
    def anticipations(self) -> list[dict[str, Any]]:
        """anticipations.csv: one row per (episode, step, anticipation)."""
        return [{"body": j.body, "room": j.room, "seed": j.seed, **a}
                for j, r in zip(self.jobs, self.results, strict=True)
                for a in r.get("anticipations", ())]

    @property
    def timings(self) -> list[dict[str, Any]]:
        """timings.csv: the wall time of each episode (the only figure that varies by run)."""
        return [{"body": j.body, "room": j.room, "seed": j.seed, "wall_s": round(r["wall_s"], 3)}
                for j, r in zip(self.jobs, self.results, strict=True)]

    # -- verdicts -----------------------------------------------------------------------------
    @property
    def failures(self) -> list[Failure]:
        """Each broken criterion with the episodes that broke it; failed episodes first."""
        broken: dict[Criterion, list[tuple[str, str, Any]]] = defaultdict(list)
        errors = []
        for job, row in zip(self.jobs, self.episodes, strict=True):
            if row["status"] == "error":
                errors.append((job.name, "error", row["error"]))
                continue
            judged = {**row, **step_columns(self._steps_of(job), self.step_names)}
            for c, metric, value in broken_by(self.criteria, job.body, job.room, judged):
                broken[c].append((job.name, metric, value))
        out = [Failure(Criterion("episode runs", "==", 1), tuple(errors))] if errors else []
        order = {c: i for i, c in enumerate(self.criteria)}
        out += [Failure(c, tuple(v)) for c, v in sorted(broken.items(), key=lambda kv: order[kv[0]])]
        return out

    @property
    def step_names(self) -> tuple[str, ...]:
        """Every step of the library (the step-level metrics' names)."""
        from embodied_pet.libraries import load_library

        return tuple(s.name for s in load_library(self.library).steps())

    def _steps_of(self, job: Job) -> list[dict[str, Any]]:
        return list(self.results[job.index].get("steps", ()))

    @property
    def passed(self) -> bool:
        """Whether every episode ran and met every criterion (and, with the parity gate, no
        step's parity is flagged)."""
        return not self.failures and not (self.parity_gate and self.parity_gaps)

    def parity(self) -> list[dict[str, Any]]:
        """Per step and body, pooled over the body's episodes: attempts, the preempted ones by
        reason, success rate (done / (done + failed)), reach rate (done / the attempts not
        preempted) and median ticks-to-goal (the median of its episodes' medians). A rate over
        fewer than :data:`MIN_ATTEMPTS` attempts is NaN (``too few`` in the report); a body
        whose rate falls short of the best body's by more than :attr:`parity_margin` is
        flagged."""
        pooled: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
        for s in self.steps:
            p = pooled[s["step"]]
            for key in ("entered", "done", "failed", "preempted",
                        *(f"preempted.{r}" for r in PREEMPTIONS)):
                p[f"{s['body']}.{key}"].append(s.get(key, 0))
            if not math.isnan(s["ticks_median"]):
                p[f"{s['body']}.ticks"].append(s["ticks_median"])
        bodies = list(dict.fromkeys(j.body for j in self.jobs))
        rows = []
        for step, p in pooled.items():
            row: dict[str, Any] = {"step": step}
            rates: dict[str, dict[str, float]] = {"success": {}, "reach": {}}
            for b in bodies:
                done, failed, entered, preempted = (sum(p[f"{b}.{k}"]) for k in (
                    "done", "failed", "entered", "preempted"))
                rates["success"][b] = _rate(done, done + failed)
                rates["reach"][b] = _rate(done, entered - preempted)
                row[f"{b}.attempts"] = int(entered)
                row[f"{b}.preempted"] = ", ".join(
                    f"{int(n)} {r}" for r in PREEMPTIONS if (n := sum(p[f"{b}.preempted.{r}"])))
                for kind in rates:
                    row[f"{b}.{kind}"] = _round(rates[kind][b])
                ticks = p[f"{b}.ticks"]
                row[f"{b}.ticks_median"] = statistics.median(ticks) if ticks else math.nan
            flags = []
            for kind, per_body in rates.items():
                best = max((r for r in per_body.values() if not math.isnan(r)), default=math.nan)
                flags += [f"{b} {kind} {r:.2f} < best {best:.2f}"
                          for b, r in per_body.items()
                          if not math.isnan(r) and best - r > self.parity_margin]
            row["flag"] = "; ".join(flags)
            rows.append(row)
        return rows

    @property
    def parity_gaps(self) -> list[str]:
        """The parity table's flags, ``step: flag`` (what ``--parity fail`` fails on)."""
        return [f"{r['step']}: {r['flag']}" for r in self.parity() if r["flag"]]

    # -- text ---------------------------------------------------------------------------------
    def summary(self) -> str:
        """A plain-text table per (body, room), then the verdict."""
        from embodied_pet.validate.render import summary_table

        return summary_table(self)

    def write(self, folder: Any) -> None:
        """Write the CSVs and the reports into ``folder`` (a RunFolder, or anything with
        ``file(name) -> Path``)."""
        from embodied_pet.validate.plots import write_all
        from embodied_pet.validate.render import write_html, write_markdown

        for name, rows in (("episodes.csv", self.episodes), ("steps.csv", self.steps),
                           ("anticipations.csv", self.anticipations),
                           ("timings.csv", self.timings)):
            Path(folder.file(name)).write_text(to_csv(rows))
        figures = write_all(self, Path(folder.file("figures")))
        write_markdown(self, Path(folder.file("report.md")), figures)
        write_html(self, Path(folder.file("report.html")), figures)


def _rate(part: float, whole: float) -> float:
    return part / whole if whole >= MIN_ATTEMPTS else math.nan


def _round(value: float) -> float:
    return value if math.isnan(value) else round(value, 4)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(round(value, 6))  # nan: no ticks to count
    return str(value)


def to_csv(rows: Sequence[dict[str, Any]]) -> str:
    """CSV text with the union of the rows' keys as columns (first-seen order)."""
    columns = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow([_fmt(r.get(c, "")) for c in columns])
    return buf.getvalue()
