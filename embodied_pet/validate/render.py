"""A sweep's report as text: a terminal summary, ``report.md`` and a self-contained ``report.html``.

The HTML file embeds its figures as PNG data URIs and its style inline, needs no script and links
nothing; the Markdown file holds the same tables and refers to the figures in ``figures/``.
"""

from __future__ import annotations

import base64
import html
import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

Table = tuple[list[str], list[list[Any]]]


def _num(value: Any, digits: int = 2) -> str:
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "-" if math.isnan(value) else f"{value:.{digits}f}"
    return str(value)


def _median(values: Sequence[float]) -> float:
    clean = [v for v in values if isinstance(v, (int, float)) and not math.isnan(v)]
    return statistics.median(clean) if clean else math.nan


def _processes(report: Any) -> list[tuple[str, str, str]]:
    from embodied_pet.libraries import load_library

    return [(p.name, p.need, p.activity) for p in load_library(report.library).processes]


def summary(report: Any) -> Table:
    """Per (body, room): episodes, each process's median efficiency and activations, the
    highest level of each need, the longest stretch with no process active, broken criteria."""
    processes = _processes(report)
    needs = list(dict.fromkeys(n for _, n, _ in processes))
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for episode in report.episodes:
        groups[(episode["body"], episode["room"])].append(episode)
    failing: dict[tuple[str, str], set[int]] = defaultdict(set)
    for f in report.failures:
        for name, _, _ in f.episodes:
            body, room, seed = _split(name)
            failing[(body, room)].add(seed)
    header = ["body", "room", "episodes"]
    header += [f"{p} eff." for p, _, a in processes if a]
    header += [f"{p} on" for p, _, _ in processes] + [f"{n} max" for n in needs]
    header += ["longest idle", "failing"]
    rows = []
    for (body, room), eps in groups.items():
        ok = [e for e in eps if e["status"] == "ok"]
        row: list[Any] = [body, room, f"{len(ok)}/{len(eps)}"]
        row += [_median([e.get(f"{p}.efficiency", math.nan) for e in ok])
                for p, _, a in processes if a]
        row += [_median([e.get(f"{p}.activations", math.nan) for e in ok]) for p, _, _ in processes]
        row += [max((e.get(f"{n}.max", math.nan) for e in ok), default=math.nan) for n in needs]
        row += [max((e.get("longest_idle", 0) for e in ok), default=math.nan),
                len(failing[(body, room)])]
        rows.append(row)
    return header, rows


def _split(name: str) -> tuple[str, str, int]:
    body, rest = name.split("-", 1)
    room, seed = rest.rsplit("-seed", 1)
    return body, room, int(seed)


def criteria_table(report: Any) -> Table:
    broken = {f.criterion: f for f in report.failures}
    rows = []
    for f in report.failures:
        if f.criterion not in report.criteria:  # episodes that did not run
            rows.append([f.criterion.text, "all", "FAIL",
                         "; ".join(f"{n}: {v}" for n, _, v in f.episodes)])
    for c in report.criteria:
        f = broken.get(c)
        rows.append([c.text, c.scope, "FAIL" if f else "ok",
                     ", ".join(n for n, _, _ in f.episodes) if f else ""])
    return ["criterion", "scope", "verdict", "failing episodes"], rows


def parity_table(report: Any) -> Table:
    rows = report.parity()
    bodies = list(dict.fromkeys(j.body for j in report.jobs))
    kinds = ("attempts", "preempted", "success", "reach", "ticks_median")
    header = ["step"] + [f"{b} {k.split('_')[0]}" for b in bodies for k in kinds] + ["flag"]

    def cell(r: dict[str, Any], b: str, k: str) -> Any:
        value = r[f"{b}.{k}"]
        if k in ("success", "reach") and isinstance(value, float) and math.isnan(value):
            return "too few attempts" if r[f"{b}.attempts"] else ""
        return value

    return header, [[r["step"]] + [cell(r, b, k) for b in bodies for k in kinds] + [r["flag"]]
                    for r in rows]


def steps_table(report: Any) -> Table:
    """Per body and step, pooled over its episodes."""
    pooled: dict[tuple[str, str], dict[str, Any]] = {}
    for s in report.steps:
        p = pooled.setdefault((s["body"], s["step"]), defaultdict(float, ticks=[], p90=[]))
        for k in ("entered", "done", "failed", "preempted", "maintenance", "conflicts"):
            p[k] += s[k]
        p["ticks"].append(s["ticks_median"])
        p["p90"].append(s["ticks_p90"])
    rows = []
    for (body, step), p in pooled.items():
        finished = p["done"] + p["failed"]
        entries = p["entered"] + p["maintenance"]
        rows.append([body, step, int(p["entered"]), int(p["done"]), int(p["failed"]),
                     int(p["preempted"]), int(p["maintenance"]),
                     p["done"] / finished if finished else math.nan,
                     p["done"] / p["entered"] if p["entered"] else math.nan, _median(p["ticks"]),
                     _median(p["p90"]), p["conflicts"] / entries if entries else math.nan])
    return (["body", "step", "attempts", "done", "failed", "preempted", "maintenance", "success",
             "reach", "ticks median", "ticks p90", "conflicts/entry"], rows)


def anticipations_table(report: Any) -> Table:
    pooled: dict[tuple[str, str, str], list[int]] = {}
    for a in report.anticipations:
        c = pooled.setdefault((a["body"], a["step"], a["anticipation"]), [0, 0])
        c[0] += a["checked"]
        c[1] += a["matched"]
    return (["body", "step", "anticipation", "checked", "match rate"],
            [[b, s, cond, n, m / n if n else math.nan] for (b, s, cond), (n, m) in pooled.items()])


EPISODE_COLUMNS = ("status", "longest_idle", "conflicts_per_100", "step_failures")


def episodes_table(report: Any) -> Table:
    processes = _processes(report)
    cols = [f"{p}.efficiency" for p, _, a in processes if a]
    cols += [f"{p}.activations" for p, _, _ in processes]
    cols += [f"{n}.max" for n in dict.fromkeys(n for _, n, _ in processes)]
    cols += list(EPISODE_COLUMNS)
    failing = {name for f in report.failures for name, _, _ in f.episodes}
    rows = []
    for job, e in zip(report.jobs, report.episodes, strict=True):
        rows.append([job.body, job.room, job.seed] + [e.get(c, "") for c in cols]
                    + ["FAIL" if job.name in failing else "ok"])
    return ["body", "room", "seed", *cols, "criteria"], rows


def verdict(report: Any) -> str:
    fails = report.failures
    gaps = report.parity_gaps if report.parity_gate else []
    if not fails and not gaps:
        return f"PASSED: every criterion holds on all {len(report.jobs)} episodes"
    broken = [f"{len(fails)} criteria broken"] if fails else []
    broken += [f"{len(gaps)} steps short of parity"] if gaps else []
    return "FAILED: " + ", ".join(broken)


def _text(table: Table) -> str:
    header, rows = table
    cells = [header] + [[_num(v) for v in r] for r in rows]
    widths = [max(len(str(r[i])) for r in cells) for i in range(len(header))]
    lines = ["  ".join(str(v).ljust(w) for v, w in zip(r, widths, strict=True)).rstrip()
             for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def summary_table(report: Any) -> str:
    """The terminal summary: the per-(body, room) table, the verdict and each failure."""
    lines = [_text(summary(report)), "", verdict(report)]
    lines += [f"  - {f.describe()}" for f in report.failures]
    lines += [f"  - parity {g}" for g in (report.parity_gaps if report.parity_gate else ())]
    return "\n".join(lines)


def _md(table: Table) -> str:
    header, rows = table
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(_num(v).replace("|", "\\|") for v in r) + " |" for r in rows]
    return "\n".join(out)


def _sections(report: Any) -> list[tuple[str, str, Table]]:
    return [
        ("Criteria", "Each criterion and the episodes that break it.", criteria_table(report)),
        ("Summary per body and room", "Medians over the episodes; the highest need level.",
         summary(report)),
        ("Parity of steps across bodies",
         (f"Attempts (the preempted ones by reason: the arbiter switched the process off as its "
          f"need was satisfied, a higher process preempted it or it yielded, or the episode "
          f"ended), success rate (done / (done + failed)) and reach rate (done / the attempts "
          f"not preempted), pooled over a body's episodes, and median ticks to the goal; a rate "
          f"over fewer than {report.min_attempts} attempts (success: finished ones; reach: ones "
          f"not preempted) says too little. Flagged where a body's "
          f"success or reach rate is more than {report.parity_margin:g} below the best body's"
          + (" (a flag fails the sweep: --parity fail)." if report.parity_gate else ".")),
         parity_table(report)),
        ("Steps", ("Per body, pooled over its episodes. Attempts exclude maintenance runs of a "
                   "completed path."), steps_table(report)),
        ("Anticipations", "Per body: how often each anticipation matched.",
         anticipations_table(report)),
        ("Episodes", "One row per episode.", episodes_table(report)),
    ]


def _title(report: Any) -> str:
    ticks = report.jobs[0].config["ticks"] if report.jobs else 0
    return f"Validation of {report.library}: {len(report.jobs)} episodes of {ticks} ticks"


Figures = list[tuple[str, Path]]


def write_markdown(report: Any, path: Path, figures: Figures) -> None:
    """report.md: the tables, and the figures in ``figures/``."""
    parts = [f"# {_title(report)}", "", f"**{verdict(report)}**", ""]
    parts += [f"- {f.describe()}" for f in report.failures]
    for title, note, table in _sections(report):
        parts += ["", f"## {title}", "", note, "", _md(table)]
    if figures:
        parts += ["", "## Figures", ""]
        parts += [f"![{name}](figures/{p.name})" for name, p in figures]
    if report.videos:
        parts += ["", "## Videos of the worst episodes", ""]
        parts += [f"- [{v}]({v})" for v in report.videos]
    path.write_text("\n".join(parts) + "\n")


STYLE = """
body{font:14px/1.4 system-ui,sans-serif;margin:2em;color:#222;max-width:1400px}
h1{font-size:1.5em} h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;font-size:12px;margin:.5em 0}
td,th{border:1px solid #ddd;padding:3px 7px;text-align:right} th{background:#f3f3f3}
td:first-child,th:first-child{text-align:left}
.pass{color:#1a7f37;font-weight:bold} .fail{color:#c62828;font-weight:bold}
tr.bad td{background:#fdecea} .note{color:#666} figure{display:inline-block;margin:.5em}
img{max-width:640px;border:1px solid #eee}
"""


def _html_table(table: Table) -> str:
    header, rows = table
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"]
    for r in rows:
        bad = any(v in ("FAIL", "error") for v in r) or (r and isinstance(r[-1], str)
                                                         and " < best " in r[-1])
        cls = ' class="bad"' if bad else ""
        out.append(f"<tr{cls}>" + "".join(f"<td>{html.escape(_num(v))}</td>" for v in r)
                   + "</tr>")
    return "\n".join(out) + "</table>"


def write_html(report: Any, path: Path, figures: Figures) -> None:
    """One file: inline style, PNG figures as data URIs, no script, no links to other files."""
    cls = "pass" if report.passed else "fail"
    parts = [(f"<!doctype html><html><head><meta charset='utf-8'><title>"
              f"{html.escape(_title(report))}</title><style>{STYLE}</style></head><body>"),
             f"<h1>{html.escape(_title(report))}</h1>",
             f"<p class='{cls}'>{html.escape(verdict(report))}</p>"]
    if report.failures:
        parts.append("<ul>" + "".join(f"<li>{html.escape(f.describe())}</li>"
                                      for f in report.failures) + "</ul>")
    sections = _sections(report)
    parts += [f"<h2>{t}</h2><p class='note'>{html.escape(n)}</p>{_html_table(tb)}"
              for t, n, tb in sections[:3]]
    if figures:
        parts.append("<h2>Figures</h2>")
        for name, p in figures:
            data = base64.b64encode(p.read_bytes()).decode()
            parts.append(f"<figure><img alt='{html.escape(name)}' "
                         f"src='data:image/png;base64,{data}'><figcaption>{html.escape(name)}"
                         "</figcaption></figure>")
    parts += [f"<h2>{t}</h2><p class='note'>{html.escape(n)}</p>{_html_table(tb)}"
              for t, n, tb in sections[3:]]
    if report.videos:
        parts.append("<h2>Videos of the worst episodes</h2><p class='note'>Beside this file: "
                     + ", ".join(html.escape(v) for v in report.videos) + "</p>")
    parts.append("</body></html>")
    path.write_text("\n".join(parts) + "\n")
