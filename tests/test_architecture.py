"""The import graph, read from the package's own source: no cycle between modules or between components, and
every arrow between components points down the declared layers (docs: README "Layout"); and no function of the
layers that run the models longer than 80 lines."""

import ast
from pathlib import Path

import wheelrail

SRC = Path(wheelrail.__file__).parent

#: components from the ground up; a component may import only from its own layer or a lower one
LAYERS = [
    {
        "errors",
        "citations",
        "constants",
        "_validate",
        "registry",
        "_io",
        "units",
        "_version",
        "_aot",
        "provenance",
        "_netcdf",
        "_progress",
    },
    {"materials", "profiles", "analysis", "plotting", "lubrication"},
    {"geometry", "kalker", "thermal", "parameters"},
    {"normal"},
    {"tangential"},
    {"simulation"},
    {"dynamics"},
    {"inputs", "calibration"},
    {"studies", "paper", "fmu"},
    {"cli", "_build_kernels"},
]
LAYER = {c: i for i, layer in enumerate(LAYERS) for c in layer}


def _module_name(path: Path, src: Path = SRC) -> str:
    rel = path.relative_to(src.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(src: Path = SRC):
    """module -> set of wheelrail modules it imports (module level and inside functions; ``importlib.import_module``
    with a literal name too)."""
    graph = {}
    for path in src.rglob("*.py"):
        if "__pycache__" in path.parts:
            continue
        mod = _module_name(path, src)
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                deps.update(a.name for a in node.names if a.name.startswith("wheelrail"))
            elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("wheelrail"):
                deps.add(node.module)
                for a in node.names:  # `from wheelrail.x import y` where y is a submodule
                    if (src.parent / (node.module + "." + a.name).replace(".", "/")).with_suffix(".py").exists():
                        deps.add(f"{node.module}.{a.name}")
            elif (  # importlib.import_module("wheelrail.…") is an import too (the test would not see it otherwise)
                isinstance(node, ast.Call)
                and getattr(node.func, "attr", getattr(node.func, "id", None)) == "import_module"
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
                and node.args[0].value.startswith("wheelrail")
            ):
                deps.add(node.args[0].value)
        graph[mod] = deps - {mod}
    return graph


def _component(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else ""


def test_an_importlib_import_is_seen(tmp_path):
    # the review's blind spot: importlib.import_module("wheelrail.simulation.setup") in normal/hertz.py passed the
    # test; read from a scratch package, it is an arrow up
    pkg = tmp_path / "wheelrail"
    (pkg / "normal").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "normal" / "__init__.py").write_text("")
    (pkg / "normal" / "hertz.py").write_text(
        "import importlib\n\n\ndef f():\n    return importlib.import_module('wheelrail.simulation.setup')\n"
    )
    graph = _imports(pkg)
    assert "wheelrail.simulation.setup" in graph["wheelrail.normal.hertz"]
    assert LAYER["simulation"] > LAYER["normal"]  # ... which test_no_arrow_points_up refuses
    # and the kernels' loader on the ground floor names no module above it
    assert not [d for d in _imports()["wheelrail._aot"] if d.split(".")[1] not in LAYERS[0] | {"_aot"}]


def test_every_component_has_a_layer():
    comps = {_component(m) for m in _imports()} - {""}
    assert comps <= set(LAYER), comps - set(LAYER)


def test_no_arrow_points_up():
    upward = []
    for mod, deps in _imports().items():
        a = _component(mod)
        if not a:  # the package face re-exports lazily
            continue
        for d in deps:
            b = _component(d)
            if b and LAYER[b] > LAYER[a]:
                upward.append(f"{mod} -> {d}")
    assert not upward, upward


def test_no_cycles():
    graph = _imports()
    seen, stack, cycles = set(), [], []

    def visit(m):
        if m in stack:
            cycles.append(stack[stack.index(m) :] + [m])
            return
        if m in seen:
            return
        seen.add(m)
        stack.append(m)
        for d in sorted(graph.get(m, ())):
            if d != "wheelrail":
                visit(d)
        stack.pop()

    for m in sorted(graph):
        visit(m)
    assert not cycles, cycles[:3]
    # and between components
    comp = {}
    for m, deps in graph.items():
        comp.setdefault(_component(m), set()).update(_component(d) for d in deps)
    for a, bs in comp.items():
        for b in bs:
            if a and b and a != b:
                assert a not in comp.get(b, set()), f"components {a} and {b} import each other"


def test_front_door():
    import wheelrail as wr

    for name in ("BrakingSimulation", "BrakingScenario", "ContactSetup", "ModelSetup", "creep_curve", "solve_contact"):
        assert name in dir(wr) and getattr(wr, name) is not None
    for sub in ("normal", "tangential", "thermal", "simulation", "studies", "paper"):
        assert getattr(wr, sub).__name__ == f"wheelrail.{sub}"
    assert (SRC / "py.typed").exists()


#: the layers that run the models (set-ups, simulations, the closed loop, studies, calibration, the CLI, the
#: paper's cases, the FMU): no function there is longer than this, its docstring not counted
MAX_FUNCTION_LINES = 80
#: compiled hot loops kept whole: splitting advance/integrate_period into inlined helpers cost 20 % of the closed
#: loop's speed (stop_realtime_2ms 265x -> 212x real time, measured on this machine), so they stay one function each
COMPILED_LOOPS = {"wheelrail/dynamics/_kernels.py": {"advance", "integrate_period"}}


def test_no_function_in_the_layers_that_run_the_models_is_over_80_lines():
    long = []
    for sub in ("simulation", "dynamics", "studies", "calibration", "cli", "paper", "fmu"):
        for path in sorted((SRC / sub).rglob("*.py")):
            rel = str(path.relative_to(SRC.parent))
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    continue
                first = node.body[0]
                doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
                start = first.end_lineno + 1 if doc and isinstance(first.value.value, str) else node.lineno
                n = node.end_lineno - start + 1
                if n > MAX_FUNCTION_LINES and node.name not in COMPILED_LOOPS.get(rel, ()):
                    long.append(f"{rel}:{node.lineno} {node.name}: {n} lines")
    assert not long, "\n".join(long)
