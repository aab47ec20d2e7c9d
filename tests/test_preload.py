"""preload imports a module in a background thread; a failing import says nothing there (the
import that uses the module reports it)."""

import sys
import threading

from embodied_pet.preload import preload


def _join(module: str) -> None:
    for thread in threading.enumerate():
        if thread.name == f"preload-{module}":
            thread.join(timeout=30)


def test_a_preloaded_module_is_imported_by_its_thread(tmp_path, monkeypatch):
    (tmp_path / "preloaded_example.py").write_text("VALUE = 42\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "preloaded_example", raising=False)
    preload("preloaded_example")
    _join("preloaded_example")
    assert sys.modules["preloaded_example"].VALUE == 42


def test_a_failing_preload_prints_nothing(tmp_path, monkeypatch, capfd):
    (tmp_path / "broken_example.py").write_text("raise RuntimeError('broken on import')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    preload("broken_example")
    preload("no_such_module_anywhere")
    _join("broken_example")
    _join("no_such_module_anywhere")
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert "broken_example" not in sys.modules
