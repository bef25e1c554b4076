"""Start-up: each command imports only what it runs (issue 15; bench/startup.py has the times).

The checks run in fresh interpreters, since this process has imported everything already.
"""

import argparse
import subprocess
import sys

import pytest

from apacc import cli


def _modules_after(code: str) -> set[str]:
    """The module names a fresh interpreter has loaded after running `code`."""
    probe = code + "\nimport sys\nprint('\\n'.join(sorted(sys.modules)))\n"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True)
    return set(done.stdout.split())


def _loaded(modules: set[str], package: str) -> bool:
    return any(m == package or m.startswith(package + ".") for m in modules)


def test_command_table_matches_every_command_module():
    """COMMANDS gives each module's own help line, and every module in apacc.commands."""
    import importlib
    import pkgutil

    import apacc.commands

    names = {m.name for m in pkgutil.iter_modules(apacc.commands.__path__)}
    assert set(cli.COMMANDS) == names
    for name, help_line in cli.COMMANDS.items():
        parser = argparse.ArgumentParser()
        sub = parser.add_subparsers()
        importlib.import_module(f"apacc.commands.{name}").register(sub)
        (action,) = sub._choices_actions
        assert action.dest == name
        assert action.help == help_line


def test_help_lists_every_command_and_imports_no_numpy():
    done = subprocess.run([sys.executable, "-m", "apacc.cli", "--help"], capture_output=True,
                          text=True)
    assert done.returncode == 0
    for name, help_line in cli.COMMANDS.items():
        assert name in done.stdout
        assert help_line.split()[0] in done.stdout
    modules = _modules_after("from apacc import cli; cli.build_parser('')")
    assert not _loaded(modules, "numpy")
    assert not _loaded(modules, "apacc.api")


@pytest.mark.parametrize("command", ["sim", "disasm", "asm"])
def test_running_commands_import_nothing_of_the_compiler(command):
    modules = _modules_after(
        f"from apacc import cli\nimport apacc.commands.{command}\n"
        f"cli.build_parser({command!r})\n"
        "import apacc.sim, apacc.backend.container, apacc.backend.disasm, apacc.backend.asm")
    for heavy in ("networkx", "lark", "ortools", "pandas", "matplotlib", "apacc.frontend",
                  "apacc.ir", "apacc.sched", "apacc.compiler"):
        assert not _loaded(modules, heavy), heavy


def test_the_list_scheduler_imports_no_cpsat_scheduler():
    modules = _modules_after("import apacc.sched")
    assert "apacc.sched.cpsat" not in modules


def test_the_named_command_runs_and_unknown_ones_are_usage_errors(capsys):
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["sim", "--help"])
    assert exit_info.value.code == 0
    assert "--report" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["simulate", "x.bin"])
    assert exit_info.value.code == 2
    assert "invalid choice: 'simulate'" in capsys.readouterr().err


def test_package_attributes_load_the_notebook_api_on_first_use():
    import apacc

    assert apacc.compile is apacc.api.compile
    assert "simulate" in dir(apacc)
    with pytest.raises(AttributeError):
        apacc.no_such_name  # noqa: B018


def test_a_compile_whose_signs_need_no_negation_imports_no_solver():
    """The signs pass asks CP-SAT only while the local choice still needs a negation
    (a chain of multiply-adds needs none), so such a compile never imports OR-Tools."""
    modules = _modules_after(
        "from apacc.compiler import compile_text\n"
        "compile_text('input x, y\\noutput w\\na = x * y + x\\nw = a * y + x\\n')")
    assert not _loaded(modules, "ortools")
    assert not _loaded(modules, "pandas")


def test_the_compiler_loads_neither_the_loop_nor_the_dynamics():
    """apacc.servo and apacc.robots load their names on first use: the compiler needs only
    servo.sincos (on-chip sin/cos) and robots.embed (a generated source's description)."""
    modules = _modules_after("import apacc.compiler")
    for heavy in ("apacc.servo.closed_loop", "apacc.servo.plant", "apacc.dynamics",
                  "apacc.robots.description", "ortools"):
        assert not _loaded(modules, heavy), heavy
