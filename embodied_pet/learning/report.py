"""The mining report: ``mine.md``, ``mine.html`` and ``mine.csv``, every step of the library with
its evidence counts, per body, so a reader can check each verdict by hand."""

from __future__ import annotations

import csv
import html
import io
from pathlib import Path
from typing import Any

from embodied_pet.learning.mining import CONFIRMED_AT, VERDICTS, Evidence, Mined

HEADER = ["step", "goal", "condition", "checked by", "verdict", "confidence", "held / checks",
          "checked in / reached runs", "failed runs: held / checks", "lead (ticks)"]
EXPLAINED = (
    f"*confidence*: the share of a condition's checks that held in the step's runs that reached "
    f"its goal; *confirmed* at {CONFIRMED_AT:g} or more unless it held as often in the runs that "
    "failed (a condition that never broke, such as `p7 is ANYTHING`, is no evidence either "
    "way); *weak* otherwise; *proposed*: a condition a direct child checks that the step does "
    "not declare, checked in at least half the reached runs, that would be confirmed; *no "
    "evidence*: no run of the step reached its goal and checked it. *lead*: the median ticks "
    "from its last holding check to the goal. Maintenance runs (the goal held already) and "
    "preempted runs (the arbiter ended them) are left out.")


def _cells(e: Evidence) -> list[Any]:
    failed = "-" if e.when_failed is None else f"{e.failed_held} / {e.failed_checks}"
    return [e.step, e.goal, e.condition, e.checked_by, e.verdict or "-",
            f"{e.confidence:.3f}" if e.checks else "-", f"{e.held} / {e.checks}",
            f"{e.support} / {e.reached}", failed, "-" if e.lead is None else f"{e.lead:g}"]


def rows(mined: Mined, body: str) -> list[list[Any]]:
    """The table of one body: every step, its declared anticipations, then its proposals (an
    undeclared condition that is no proposal is left out); a step memory never ran says so."""
    out: list[list[Any]] = []
    for step, goal in mined.steps.items():
        shown = [e for e in mined.of(body, step) if e.declared or e.verdict]
        if not shown:  # a step without anticipations, or one whose runs checked nothing
            out.append([step, goal, "-", "-", "no evidence", "-", "-", "-", "-", "-"])
        out.extend(_cells(e) for e in shown)
    return out


def counts(mined: Mined, body: str) -> dict[str, int]:
    """How many rows of a body have each verdict."""
    found = [e.verdict for e in mined.evidence if e.body == body]
    return {v: found.count(v) for v in VERDICTS}


def summary_lines(mined: Mined) -> list[str]:
    """The command line's summary: per body, the episodes and the verdicts' counts."""
    return [line[2:].replace("**", "") for line in _summary(mined)]


def _summary(mined: Mined) -> list[str]:
    lines = []
    for body in mined.bodies:
        c = counts(mined, body)
        lines.append(f"- **{body}** ({mined.episodes[body]} episodes): "
                     + ", ".join(f"{c[v]} {v}" for v in VERDICTS if c[v] or v != VERDICTS[-1]))
    if mined.unknown:
        lines.append(f"- steps the library does not have (not mined): {', '.join(mined.unknown)}")
    return lines


def markdown(mined: Mined) -> str:
    """``mine.md``."""
    out = [f"# Mined anticipations: {mined.library}", "", *_summary(mined), "", EXPLAINED]
    for body in mined.bodies:
        out += ["", f"## {body}", "", "| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
        out += ["| " + " | ".join(str(v).replace("|", "\\|") for v in r) + " |"
                for r in rows(mined, body)]
        out += ["", "Evidence:", ""]
        out += [f"- {e.step} `{e.condition}` ({e.verdict}): {e.why}"
                for e in mined.evidence if e.body == body and (e.declared or e.verdict)]
    return "\n".join(out) + "\n"


def html_page(mined: Mined) -> str:
    """``mine.html``: the same tables, weak rows marked."""
    style = ("body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 6px}tr.weak{background:#fdd}"
             "tr.proposed{background:#def}")
    out = [(f"<!doctype html><html><head><meta charset='utf-8'><title>Mined anticipations: "
            f"{html.escape(mined.library)}</title><style>{style}</style></head><body>"),
           f"<h1>Mined anticipations: {html.escape(mined.library)}</h1><ul>"]
    out += [f"<li>{html.escape(line)}</li>" for line in summary_lines(mined)]
    out.append(f"</ul><p>{html.escape(EXPLAINED).replace('*', '')}</p>")
    for body in mined.bodies:
        out.append(f"<h2>{html.escape(body)}</h2><table><tr>"
                   + "".join(f"<th>{html.escape(h)}</th>" for h in HEADER) + "</tr>")
        for r in rows(mined, body):
            out.append(f"<tr class='{r[4]}'>" + "".join(f"<td>{html.escape(str(v))}</td>"
                                                        for v in r) + "</tr>")
        out.append("</table>")
    return "\n".join(out) + "</body></html>\n"


def csv_text(mined: Mined) -> str:
    """``mine.csv``: one row per body, step and condition, the raw counts."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["body", "step", "goal", "condition", "checked_by", "declared", "verdict",
                "confidence", "held", "checks", "support", "reached", "failed_held",
                "failed_checks", "failed", "lead_ticks"])
    for e in mined.evidence:
        w.writerow([e.body, e.step, e.goal, e.condition, e.checked_by, int(e.declared),
                    e.verdict, round(e.confidence, 6), e.held, e.checks, e.support, e.reached,
                    e.failed_held, e.failed_checks, e.failed,
                    "" if e.lead is None else e.lead])
    return buf.getvalue()


def write(mined: Mined, folder: Any) -> list[Path]:
    """Write the three files into ``folder`` (a RunFolder, or anything with ``write_text``)."""
    return [folder.write_text("mine.md", markdown(mined)),
            folder.write_text("mine.html", html_page(mined)),
            folder.write_text("mine.csv", csv_text(mined))]
