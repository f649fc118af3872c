"""The modules of pfman and sim import each other without cycles, and the layers
point one way: sim never imports pfman, nothing in pfman imports the command line.
Imports inside functions count (a late import hides a cycle; it does not remove it)."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("pfman", "sim")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict:
    return {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}


def _imports(name: str, path: Path, known: set) -> set:
    """Modules of `known` that module `name` imports, anywhere in its body."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            # `from pkg import sub` needs the submodule when there is one,
            # else a name defined by pkg itself
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base
                       for a in node.names]
        else:
            continue
        for target in targets:
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target and target != name:
                out.add(target)
    return out


def _graph() -> dict:
    modules = _modules()
    known = set(modules)
    return {name: _imports(name, path, known) for name, path in modules.items()}


def _cycle(graph: dict):
    """One import cycle as a list of module names, or None."""
    state: dict = {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt, stack)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node, [])
            if found:
                return found
    return None


def test_no_import_cycles_in_pfman_or_sim():
    assert _cycle(_graph()) is None


#: sim's two layers: the SIMD array the compiler targets (below pfman: never imports it) and
#: the machine around it (sim.gl, rendering nodes, composition, shading nodes, frame buffer),
#: which compiles and runs shaders with pfman (above it: pfman never imports the machine)
ARRAY = {"sim", "sim.isa", "sim.memory", "sim.execute", "sim.vector", "sim.mathcalls",
         "sim.externals"}


def test_layers_point_one_way():
    graph = _graph()
    for name, targets in graph.items():
        if name in ARRAY:
            assert not any(t.startswith("pfman") for t in targets), (name, targets)
        if name.startswith("pfman") and name != "pfman.render_cli":   # the CLI is on top
            assert not any(t.startswith("sim") and t not in ARRAY for t in targets), \
                (name, targets)
        if name != "pfman.__main__":
            assert "pfman.cli" not in targets or name == "pfman.cli", (name, targets)
    assert not any(t.startswith("sim.execute") for t in graph["sim.isa"])
    assert "sim.execute" not in graph["sim.vector"]


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None
