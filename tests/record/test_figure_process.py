"""The figure process: the same figures as drawn in-process, its failures raised in the parent
as they would have been there, and no process left behind."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from pathlib import Path

from embodied_pet.runner.figure_process import FigureJob, FigureProcess, draw

PROCESSES = [("hunger", "hunger", "eating"), ("play", "play", "playing")]


def _episode(path: Path) -> Path:
    rows = ["tick,hunger,play,hunger_active,play_active,x,y,activity"]
    for t in range(60):
        rows.append(f"{t},{t / 60:.3f},{1 - t / 60:.3f},{int(t > 30)},{int(t <= 30)},"
                    f"{t % 5 * 0.25},{t % 3 * 0.25},{'eating' if t % 4 else 'playing'}")
    path.write_text("\n".join(rows) + "\n")
    return path


def _job(folder: Path, episode: Path, **changes: object) -> FigureJob:
    job = FigureJob(episode=episode, processes=PROCESSES, cell=0.25,
                    thresholds={"hunger": [0.2, 0.7]}, food=[(1.0, 1.0)],
                    extent=(-2.0, 2.0, -2.0, 2.0), walls=[(-1.0, -0.6, 1.2, 0.1)],
                    fig4=folder / "fig4.png", fig5=folder / "fig5.png", body="mujoco", seed=3)
    return job._replace(**changes)


_CHILD = r"""
import json, os, signal, sys, multiprocessing
from pathlib import Path
sys.path.insert(0, sys.argv[1])
from test_figure_process import _job
from embodied_pet.runner.figure_process import FigureProcess

tmp = Path(sys.argv[2])
out = {}
for case, changes in (("ok", {}), ("missing", {"fig5": tmp / "no" / "such" / "fig5.png"}),
                      ("bug", {"processes": [("thirst", "thirst", "drinking")]})):
    folder = tmp / case
    folder.mkdir()
    figures = FigureProcess()
    out[case] = {"forked": figures._proc is not None}
    try:
        figures.draw(_job(folder, tmp / "episode.csv", **changes))
        out[case]["raised"] = None
    except OSError as exc:
        out[case]["raised"] = ["OSError", exc.errno, str(exc.filename)]
    except RuntimeError as exc:
        out[case]["raised"] = ["RuntimeError", str(exc)]
    figures.close()
    out[case]["children"] = len(multiprocessing.active_children())
folder = tmp / "died"
folder.mkdir()
figures = FigureProcess()  # its child killed (for memory, say): the figures are drawn here
os.kill(figures._proc.pid, signal.SIGKILL)
figures._proc.join()
figures.draw(_job(folder, tmp / "episode.csv"))
figures.close()
out["died"] = {"drawn": sorted(p.name for p in folder.iterdir()),
               "children": len(multiprocessing.active_children())}
figures = FigureProcess()  # sent nothing: closing it ends it
out["unsent"] = {"forked": figures._proc is not None, "raised": None}
figures.close()
out["unsent"]["children"] = len(multiprocessing.active_children())
print(json.dumps(out))
"""


def test_the_child_draws_what_this_process_draws_and_its_failures_come_back(tmp_path):
    """In a fresh process (one thread, as the CLI's): the forked child's figures are byte for
    byte the in-process ones; a missing folder comes back as the OSError naming the file; a
    bug in the drawing as a RuntimeError carrying the child's traceback; a child that died
    leaves the figures to this process; no child is left, nor by a figure process sent
    nothing."""
    _episode(tmp_path / "episode.csv")
    here = tmp_path / "here"
    here.mkdir()
    draw(_job(here, tmp_path / "episode.csv"))
    res = subprocess.run([sys.executable, "-c", _CHILD, str(Path(__file__).parent), str(tmp_path)],
                         capture_output=True, text=True, check=False, timeout=120)
    assert res.returncode == 0 and res.stderr == "", res.stderr
    out = json.loads(res.stdout)
    died = out.pop("died")
    assert died == {"drawn": ["fig4.png", "fig5.png"], "children": 0}, died
    assert all(case["forked"] and case["children"] == 0 for case in out.values()), out
    assert out["ok"]["raised"] is None
    for name in ("fig4.png", "fig5.png"):
        assert (tmp_path / "ok" / name).read_bytes() == (here / name).read_bytes(), name
    assert out["missing"]["raised"][:2] == ["OSError", 2]
    assert out["missing"]["raised"][2].endswith("no/such/fig5.png")
    assert (tmp_path / "missing" / "fig4.png").exists()  # the other figure was drawn all the same
    kind, message = out["bug"]["raised"]
    assert kind == "RuntimeError" and "ValueError" in message and "thirst" in message, message


def test_with_another_thread_running_the_figures_are_drawn_here(tmp_path):
    """A fork copies only the calling thread (a lock another thread holds stays held in the
    child), so with a second thread running no child is forked, and the figures still come."""
    episode = _episode(tmp_path / "episode.csv")
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        with FigureProcess() as figures:
            assert figures._proc is None
            figures.draw(_job(tmp_path, episode))
    finally:
        stop.set()
        other.join()
    assert (tmp_path / "fig4.png").stat().st_size > 0 and (tmp_path / "fig5.png").stat().st_size > 0


_CLOSED_EARLY = r"""
import importlib.abc, importlib.util, json, sys, time
from embodied_pet.runner.figure_process import FigureProcess


class SlowFigures(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    # embodied_pet.runner.figures as a compiled module's start would meet a signal: any
    # exception in it comes back as an ImportError (as pybind11 makes it), and matplotlib warns
    def find_spec(self, name, path, target=None):
        if name == "embodied_pet.runner.figures":
            return importlib.util.spec_from_loader(name, self)
        return None

    def create_module(self, spec):
        return None

    def exec_module(self, module):
        try:
            time.sleep(0.6)
        except BaseException as exc:
            print(f"the import was cut short by {type(exc).__name__}", file=sys.stderr)
            raise ImportError("initialization failed") from exc


sys.meta_path.insert(0, SlowFigures())
figures = FigureProcess()
time.sleep(0.25)  # the child is in its import
proc = figures._proc
proc.close = lambda: None  # keep its exit code readable after close()
figures.close()
print(json.dumps(proc.exitcode))
"""


def test_a_child_closed_while_it_imports_ends_by_the_signal_after_the_import():
    """The parent's SIGTERM waits for the child's import (an exception inside a compiled
    module's start comes back as an ImportError, and matplotlib warned of it on the terminal),
    then ends the child: its code is SIGTERM's, and it wrote nothing."""
    res = subprocess.run([sys.executable, "-c", _CLOSED_EARLY], capture_output=True, text=True,
                         check=False, timeout=120)
    assert res.returncode == 0 and res.stderr == "", res.stderr
    assert json.loads(res.stdout) == 143
