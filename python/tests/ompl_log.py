"""A strict reader of OMPL's benchmark log format, written from the grammar in OMPL's documentation
("The benchmark logfile format", doc/markdown/benchmark.md): every line must be the production the grammar
expects next, or ParseError says which line and what was expected. It returns the experiment as plain data
(it does not fill a database: OMPL's own reader, ompl_benchmark_statistics, does that in test_ompl_log.py).

Beyond the grammar, the version number may be missing (Debian's OMPL 1.5.2 writes "OMPL version "), and
beyond the grammar's BOOLEAN | INTEGER | REAL, property types ENUM (OMPL's "status ENUM", with the enum lines
of the preamble) and STRING are accepted, as OMPL's Benchmark writes and its reader stores them."""

import re

NUM = r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf|nan)"
TYPES = ("BOOLEAN", "INTEGER", "REAL", "ENUM", "STRING")


class ParseError(ValueError):
    pass


class _Lines:
    def __init__(self, text):
        if not text.endswith("\n"):
            raise ParseError("the last line has no EOL")
        self.lines = text.split("\n")[:-1]
        self.i = 0

    def peek(self):
        return self.lines[self.i] if self.i < len(self.lines) else None

    def take(self, pattern, what):
        line = self.peek()
        m = re.fullmatch(pattern, line) if line is not None else None
        if not m:
            raise ParseError(f"line {self.i + 1}: expected {what}, got {line!r}")
        self.i += 1
        return m

    def optional(self, pattern):
        line = self.peek()
        m = re.fullmatch(pattern, line) if line is not None else None
        if m:
            self.i += 1
        return m

    def multi_line(self, what):
        self.take(r"<<<\|", f"'<<<|' opening the {what}")
        body = []
        while self.peek() is not None and not self.peek().startswith("|>>>"):
            body.append(self.peek())
            self.i += 1
        self.take(r"\|>>>", f"'|>>>' closing the {what}")
        return "\n".join(body)


def _data(value, ptype, where):
    if value in ("", "nan", "inf"):
        return None
    if not re.fullmatch(NUM, value) and ptype != "STRING":
        raise ParseError(f"{where}: {value!r} is not a number")
    if ptype == "BOOLEAN" and value not in ("0", "1"):
        raise ParseError(f"{where}: BOOLEAN {value!r}")
    if ptype in ("INTEGER", "ENUM"):
        if not re.fullmatch(r"[-+]?\d+", value):
            raise ParseError(f"{where}: {ptype} {value!r}")
        return int(value)
    if ptype == "STRING":
        return value
    return float(value) if ptype == "REAL" else int(value)


def parse(text):
    """The experiment of one log file: a dict with the preamble's fields and 'planners' (name, common,
    properties [(name, type)], runs [dict name -> value], progress)."""
    L = _Lines(text)
    exp = {}
    # Debian's OMPL 1.5.2 writes "OMPL version " without the number; its reader takes that too.
    m = L.optional(r"(\S+) version ?(\S*)")
    exp["library"], exp["version"] = (m.group(1), m.group(2) or None) if m else ("OMPL", None)
    exp["name"] = L.take(r"Experiment (.+)", "'Experiment <name>'").group(1)
    exp["properties"] = {}
    m = L.optional(r"(\d+) experiment properties")
    for _ in range(int(m.group(1)) if m else 0):
        p = L.take(rf"(.+) ({'|'.join(TYPES)}) = ({NUM}|\S*)", "'<name> <type> = <value>'")
        exp["properties"][p.group(1)] = (p.group(2), p.group(3))
    exp["host"] = L.take(r"Running on (.+)", "'Running on <host>'").group(1)
    exp["date"] = L.take(r"Starting at (.+)", "'Starting at <date>'").group(1)
    exp["setup"] = L.multi_line("setup")
    exp["cpuinfo"] = L.multi_line("cpuinfo") if L.peek() == "<<<|" else None
    exp["seed"] = int(L.take(r"(\d+) is the random seed", "'<int> is the random seed'").group(1))
    exp["time_limit"] = float(L.take(rf"({NUM}) seconds per run", "'<float> seconds per run'").group(1))
    exp["memory_limit"] = float(L.take(rf"({NUM}) MB per run", "'<float> MB per run'").group(1))
    m = L.optional(r"(\d+) runs per planner")
    exp["runs_per_planner"] = int(m.group(1)) if m else None
    exp["total_time"] = float(
        L.take(rf"({NUM}) seconds spent to collect the data", "'<float> seconds spent to collect the data'").group(1)
    )
    exp["enums"] = {}
    m = L.optional(r"(\d+) enum types?")
    for _ in range(int(m.group(1)) if m else 0):
        e = L.take(r"([^|\s]+)((?:\|[^|]*)+)", "'<enum>|<value>|...'")
        exp["enums"][e.group(1)] = e.group(2).split("|")[1:]
    n = int(L.take(r"(\d+) planners", "'<int> planners'").group(1))
    exp["planners"] = []
    for k in range(n):
        p = {"name": L.take(r"(\S.*)", f"planner {k + 1}'s name").group(1)}
        c = int(L.take(r"(\d+) common properties", "'<int> common properties'").group(1))
        p["common"] = dict(
            L.take(r"(.+?) = (.*)", "'<property> = <value>'").groups() for _ in range(c)
        )
        np_ = int(L.take(r"(\d+) properties for each run", "'<int> properties for each run'").group(1))
        props = [L.take(rf"(.+) ({'|'.join(TYPES)})", "'<property name> <TYPE>'").groups() for _ in range(np_)]
        p["properties"] = props
        nr = int(L.take(r"(\d+) runs", "'<int> runs'").group(1))
        p["runs"] = []
        for r in range(nr):
            line = L.take(r"(?:[^;]*; )*", f"run {r + 1}: '<data>; ' for each property").group(0)
            values = line.split("; ")[:-1]
            if len(values) != np_:
                raise ParseError(f"line {L.i}: {len(values)} values for {np_} properties")
            where = f"line {L.i}"
            p["runs"].append({name: _data(v, t, where) for (name, t), v in zip(props, values)})
        p["progress"] = None
        m = L.optional(r"(\d+) progress properties for each run")
        if m:
            pp = [L.take(rf"(.+) ({'|'.join(TYPES)})", "'<progress property> <TYPE>'").groups() for _ in range(int(m.group(1)))]
            pr = int(L.take(r"(\d+) runs", "'<int> runs' of progress").group(1))
            series = []
            for _ in range(pr):
                line = L.take(r"(?:(?:[^,;]*,)+;)*", "'<data>,...;' progress samples").group(0)
                series.append([[s for s in sample.split(",")[:-1]] for sample in line.split(";")[:-1]])
            p["progress"] = {"properties": pp, "runs": series}
        L.take(r"\.", "'.' closing the planner")
        exp["planners"].append(p)
    if L.peek() is not None:
        raise ParseError(f"line {L.i + 1}: text after the last planner: {L.peek()!r}")
    return exp
