"""Every class of hostile input of issue 14, run as the real command in a fresh process
under a 1 GiB address-space limit; prints one row per case with its exit code, wall time,
peak memory and the first line of its error, and whether it meets the issue's bound
(the documented exit code, no traceback, under 5 s and 1 GiB).

The cases are the issue's list: text that is not UTF-8, deep nesting, huge integers,
special files, out-of-range options, programs that compute nothing or overflow, sources
and files large enough to hang a naive tool, memory bombs, and ordinary sources that are
merely large (those must compile).  tests/fuzz/test_hostile.py holds one test per class;
this script times all of them in one table.

    python bench/hostile.py [--only NAME,...]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

from scale import chain, straight  # noqa: E402

SECONDS = 5.0
MEMORY = 1 << 30
OK = "input a\noutput y\ny = a * 2\n"
EXAMPLE = ROOT / "examples" / "ne_dynamics.apl"
SERVO = ROOT / "examples" / "ne_servo.apl"


@dataclass(frozen=True)
class Case:
    name: str
    argv: list[str]
    exits: tuple[int, ...]
    files: Callable[[Path], None] = lambda d: None


def write(name: str, data: bytes | str) -> Callable[[Path], None]:
    def make(d: Path) -> None:
        (d / name).write_bytes(data.encode() if isinstance(data, str) else data)
    return make


def both(*makers: Callable[[Path], None]) -> Callable[[Path], None]:
    def make(d: Path) -> None:
        for m in makers:
            m(d)
    return make


def compiled(source: Path, name: str) -> Callable[[Path], None]:
    """A .bin compiled once per run (in the parent, outside the timed case)."""
    def make(d: Path) -> None:
        cache = CACHE / name
        if not cache.exists():
            subprocess.run([sys.executable, "-m", "apacc.cli", "compile", str(source), "-o",
                            str(cache)], check=True, capture_output=True)
        (d / name).write_bytes(cache.read_bytes())
    return make


def with_metadata(name: str, base: str, edit: Callable[[bytes], bytes]) -> Callable[[Path], None]:
    """A copy of the .bin `base` whose metadata JSON is rewritten by `edit` (its length
    field and CRC fixed, as a hand edit would)."""
    def make(d: Path) -> None:
        raw = (d / base).read_bytes()
        start = raw.index(b'{"')
        end = raw.rindex(b"}", 0, len(raw) - 4) + 1
        meta = edit(raw[start:end])
        body = bytearray(raw[:start] + meta + raw[end:-4])
        struct.pack_into("<I", body, 22, struct.unpack_from("<I", body, 22)[0]
                         + len(meta) - (end - start))
        (d / name).write_bytes(bytes(body) + struct.pack("<I", zlib.crc32(body)))
    return make


def huge_repeat(meta: bytes) -> bytes:
    m = json.loads(meta)
    m["blocks"][-1]["repeat"] = 10 ** 12
    return json.dumps(m, sort_keys=True, separators=(",", ":")).encode()


def big_integer(meta: bytes) -> bytes:
    return meta.replace(b'"source":', b'"n":' + b"9" * 5000 + b',"source":', 1)


CACHE = Path(tempfile.mkdtemp(prefix="apacc-hostile-"))


def bad_rows(program: str, name: str, rows: int) -> Callable[[Path], None]:
    """A CSV with every input column of `program` and `rows` rows that are not numbers."""
    def make(d: Path) -> None:
        from apacc.backend.container import unpack

        columns = unpack((d / program).read_bytes()).inputs
        (d / name).write_text(",".join(columns) + "\n"
                              + (",".join("x" * len(columns)) + "\n") * rows)
    return make

CASES = [
    # text that is not UTF-8 (tracebacks before)
    Case("source: binary file", ["compile", "p.apl"], (1,), write("p.apl", bytes(range(256)) * 64)),
    Case("source: Latin-1 comment", ["compile", "p.apl"], (1,),
         write("p.apl", b"input a\n# caf\xe9\noutput y\ny = a * 2\n")),
    Case("source: lone surrogate", ["compile", "p.apl"], (1,),
         write("p.apl", b"input a\noutput y\ny = a * 2 # \xed\xa0\x80\n")),
    Case("csv: Latin-1", ["sim", "ne.bin", "--inputs", "in.csv"], (1,),
         both(compiled(EXAMPLE, "ne.bin"), write("in.csv", b"q\xe9[1]\n1\n"))),
    Case("ib words: not UTF-8", ["sim", "ne.bin", "--ib-words", "w.txt"], (1,),
         both(compiled(EXAMPLE, "ne.bin"), write("w.txt", b"\xff\xfe0x1\n"))),
    Case("asm: not UTF-8", ["asm", "p.s"], (1,), write("p.s", b"halt \x91\n")),
    Case("source: BOM and CRLF (accepted)", ["compile", "p.apl", "-o", "p.bin"], (0,),
         write("p.apl", b"\xef\xbb\xbf" + OK.replace("\n", "\r\n").encode())),
    # nesting and long expressions
    Case("source: 5,000 unary minus", ["compile", "p.apl"], (1,),
         write("p.apl", "input a\noutput y\ny = " + "-" * 5000 + "a\n")),
    Case("source: 5,000 parentheses", ["compile", "p.apl"], (1,),
         write("p.apl", "input a\noutput y\ny = " + "(" * 5000 + "a" + ")" * 5000 + "\n")),
    Case("source: sum of 100,000 terms", ["compile", "p.apl"], (1,),
         write("p.apl", "input a\noutput y\ny = " + " + ".join(["a"] * 100_000) + "\n")),
    Case("source: sum of 251 terms (compiles)", ["compile", "p.apl", "-o", "p.bin"], (0,),
         write("p.apl", "input " + ", ".join(f"x{i}" for i in range(251)) + "\noutput y\ny = "
               + " + ".join(f"x{i}" for i in range(251)) + "\n")),
    # huge integers
    Case("asm: 5,000-digit register", ["asm", "p.s"], (1,),
         write("p.s", "r" + "9" * 5000 + " = ib\n")),
    Case("asm: 5,000-digit lc", ["asm", "p.s"], (1,),
         write("p.s", "lc = " + "9" * 5000 + "\nhalt\n")),
    Case("asm: 5,000-digit goto", ["asm", "p.s"], (1,),
         write("p.s", "goto " + "9" * 5000 + "\n")),
    Case("bin: 5,000-digit metadata integer", ["disasm", "m.bin"], (1,),
         both(compiled(EXAMPLE, "ne.bin"), with_metadata("m.bin", "ne.bin", big_integer))),
    # special files
    Case("source: /dev/zero", ["compile", "/dev/zero"], (1,)),
    Case("csv: /dev/zero", ["sim", "ne.bin", "--inputs", "/dev/zero"], (1,),
         compiled(EXAMPLE, "ne.bin")),
    Case("ib words: /dev/zero", ["sim", "ne.bin", "--ib-words", "/dev/zero"], (1,),
         compiled(EXAMPLE, "ne.bin")),
    Case("bin: /dev/zero", ["sim", "/dev/zero"], (1,)),
    Case("source: a directory", ["compile", "."], (1,)),
    Case("source: 70 MB file", ["compile", "big.apl"], (1,),
         write("big.apl", b"# " + b"x" * (70 << 20) + b"\n")),
    # option values
    Case("sim --setpoints 10**9", ["sim", "ne.bin", "--setpoints", str(10 ** 9)], (2,),
         compiled(EXAMPLE, "ne.bin")),
    Case("verify --samples 10**8", ["verify", "p.apl", "--samples", str(10 ** 8)], (2,),
         write("p.apl", OK)),
    Case("sim --seed -1", ["sim", "ne.bin", "--seed", "-1"], (2,), compiled(EXAMPLE, "ne.bin")),
    Case("compile -D a[99999...]=1", ["compile", "p.apl", "-D", "a[" + "9" * 50 + "]=1"], (2,),
         write("p.apl", OK)),
    Case("compile --time-limit -5", ["compile", "p.apl", "--time-limit", "-5"], (2,),
         write("p.apl", OK)),
    Case("compile --time-limit nan", ["compile", "p.apl", "--time-limit", "nan"], (2,),
         write("p.apl", OK)),
    Case("loop --torque-limit 1,2", ["loop", "--torque-limit", "1,2"], (2,)),
    Case("sim --host-rate 1e-9", ["sim", "ne.bin", "--host-rate", "1e-9"], (2,),
         compiled(EXAMPLE, "ne.bin")),
    # programs that compute nothing, or overflow (wrong results with exit 0 before)
    Case("source: empty file", ["compile", "p.apl", "-o", "p.bin"], (1,), write("p.apl", "")),
    Case("source: comments only", ["compile", "p.apl", "-o", "p.bin"], (1,),
         write("p.apl", "# nothing\n\n   \n")),
    Case("source: no outputs", ["compile", "p.apl", "-o", "p.bin"], (1,),
         write("p.apl", "input a\nx = a * 2\n")),
    Case("source: const x = 1e400", ["compile", "p.apl"], (1,),
         write("p.apl", "const x = 1e400\ninput a\noutput y\ny = a * x\n")),
    Case("source: literal 1e39", ["compile", "p.apl"], (1,),
         write("p.apl", "input a\noutput y\ny = a * 1e39\n")),
    Case("source: 1e38 * 1e38", ["compile", "p.apl"], (1,),
         write("p.apl", "input a\noutput y\ny = a + 1e38 * 1e38\n")),
    # sizes that hung before
    Case("source: 5,000 outputs", ["compile", "o.apl"], (1,),
         write("o.apl", "input a\noutput y[1..5000]\nfor i in 1..5000:\n    y[i] = a * i\n")),
    Case("source: 600,000 dead statements", ["compile", "d.apl"], (1,),
         write("d.apl", OK + "".join(f"d{i} = a * {i}\n" for i in range(600_000)))),
    Case("source: a 10 MB line", ["compile", "l.apl"], (1,),
         write("l.apl", "input a\noutput y\ny = a" + " + a" * 2_500_000 + "\n")),
    Case("asm: 200,000 bad lines", ["asm", "p.s"], (1,), write("p.s", "bad line\n" * 200_000)),
    Case("asm: 16 MB line of bars", ["asm", "p.s"], (1,), write("p.s", "|" * (16 << 20) + "\n")),
    Case("csv: 100,000 bad rows", ["sim", "ne.bin", "--inputs", "in.csv"], (1,),
         both(compiled(EXAMPLE, "ne.bin"), bad_rows("ne.bin", "in.csv", 100_000))),
    Case("ib words: 100,000 bad rows", ["sim", "ne.bin", "--ib-words", "w.txt"], (1,),
         both(compiled(EXAMPLE, "ne.bin"), write("w.txt", "zz\n" * 100_000))),
    Case("sim: a program that never stops", ["sim", "f.bin"], (3,),
         both(write("f.s", "top: goto top\n"),
              lambda d: subprocess.run([sys.executable, "-m", "apacc.cli", "asm", str(d / "f.s"),
                                        "-o", str(d / "f.bin")], check=True))),
    # memory
    Case("sim --vcd of 100,000 cycles (streamed)", ["sim", "f.bin", "--max-cycles", "100000",
                                                  "--vcd", "f.vcd"], (3,),
         both(write("f.s", "top: goto top\n"),
              lambda d: subprocess.run([sys.executable, "-m", "apacc.cli", "asm", str(d / "f.s"),
                                        "-o", str(d / "f.bin")], check=True))),
    Case("loop: a block that repeats 10**12 times", ["loop", "r.bin", "--ticks", "2"], (1,),
         both(compiled(SERVO, "servo.bin"), with_metadata("r.bin", "servo.bin", huge_repeat))),
    # outputs that would destroy inputs
    Case("compile -o onto its source", ["compile", "p.apl", "-o", "p.apl"], (1, 2),
         write("p.apl", OK)),
    # merely large ordinary sources: these must compile
    Case("source: straight 1,000 statements (compiles)", ["compile", "s.apl", "-o", "s.bin"],
         (0,), write("s.apl", straight(1000))),
    Case("source: chain of 600 locals (over the PM)", ["compile", "c.apl", "-o", "c.bin"],
         (1,), write("c.apl", chain(600))),  # 600 dependent multiply-adds: 5993 cycles
    Case("source: chain of 100 locals (compiles)", ["compile", "c.apl", "-o", "c.bin"], (0,),
         write("c.apl", chain(100))),
]


def _limited() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def run_case(case: Case) -> dict:
    with tempfile.TemporaryDirectory(prefix="apacc-case-") as tmp:
        d = Path(tmp)
        case.files(d)
        before = (d / "p.apl").read_bytes() if (d / "p.apl").exists() else None
        start = time.perf_counter()
        rss = d / ".peak-rss"
        proc = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", str(rss), sys.executable,
                                 "-m", "apacc.cli", *case.argv], cwd=d,
                                preexec_fn=_limited, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE)
        try:
            _, err = proc.communicate(timeout=60)
            timed_out = False
        except subprocess.TimeoutExpired:
            proc.kill()
            _, err = proc.communicate()
            timed_out = True
        seconds = time.perf_counter() - start
        report = rss.read_text().split() if rss.exists() else []
        peak_kb = int(report[-1]) if report and report[-1].isdigit() else 0
        text = err.decode(errors="replace")
        kept = before is None or (d / "p.apl").read_bytes() == before
    first = next((line for line in text.splitlines() if line.strip()), "")
    return {"case": case.name, "exit": proc.returncode, "seconds": seconds,
            "peak_mb": peak_kb / 1024, "timed_out": timed_out,
            "traceback": "Traceback" in text, "kept_input": kept, "first": first,
            "ok": (proc.returncode in case.exits and not timed_out and seconds < SECONDS
                   and peak_kb < MEMORY // 1024 and "Traceback" not in text and kept)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help="comma-separated case names (substrings)")
    args = parser.parse_args()
    cases = CASES
    if args.only:
        wanted = args.only.split(",")
        cases = [c for c in CASES if any(w in c.name for w in wanted)]
    print(f"{'case':<44} {'exit':>4} {'s':>6} {'peak MB':>8}  ok  first line of stderr")
    failures = 0
    peak = 0.0
    for case in cases:
        r = run_case(case)
        peak = max(peak, r["peak_mb"])
        failures += not r["ok"]
        print(f"{r['case']:<44} {r['exit']:>4} {r['seconds']:>6.2f} {r['peak_mb']:>8.0f}  "
              f"{'yes' if r['ok'] else 'NO ':<3} {r['first'][:90]}")
    load = os.getloadavg()
    print(f"\n{len(cases) - failures} of {len(cases)} cases within the bound (exit as "
          f"documented, no traceback, under {SECONDS:.0f} s, address space capped at 1 GiB; "
          f"the largest peak RSS {peak:.0f} MB, by GNU time)")
    print(f"load average {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} on {os.cpu_count()} "
          "cores")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
