"""The house rules, checked on the source: no import cycles, no private names across modules.

Both are read from the package's syntax trees (``ast``), so a lazy import inside a
function counts as much as one at the top of a module.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "cascade_theory"


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    """The absolute module an ``ImportFrom`` names (relative imports resolved)."""
    if node.level == 0:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports():
    """Yield (importer, imported module, imported name or None) for every import in the package."""
    for path in sorted(PACKAGE.rglob("*.py")):
        module = module_name(path)
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                target = resolve(module, path.name == "__init__.py", node)
                for alias in node.names:
                    yield module, target, alias.name
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    yield module, alias.name, None


MODULES = {module_name(p) for p in PACKAGE.rglob("*.py")}


def graph() -> dict[str, set[str]]:
    edges: dict[str, set[str]] = {m: set() for m in MODULES}
    for importer, target, name in imports():
        candidates = [f"{target}.{name}"] if name else []
        candidates.append(target)
        for dest in candidates:
            if dest in MODULES and dest != importer:
                # importing a package's submodule runs the package's __init__ as well, but
                # that is Python's doing, not a dependency the code chose: count the module
                edges[importer].add(dest)
                break
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def package_init_edges(edges):
    """Drop the edges a package's ``__init__`` has to its own submodules (re-exports)."""
    return {
        m: {
            d
            for d in ds
            if not (
                d.startswith(m + ".")
                and (PACKAGE.parent / Path(*m.split(".")) / "__init__.py").exists()
            )
        }
        for m, ds in edges.items()
    }


def test_no_import_cycles():
    found = cycles(package_init_edges(graph()))
    assert found == [], f"import cycles: {found}"


def test_no_private_names_across_modules():
    bad = []
    for importer, target, name in imports():
        if not target.startswith("cascade_theory") or name is None:
            continue
        if name.startswith("_") and not name.startswith("__") and target != importer:
            bad.append(f"{importer} imports {target}.{name}")
    assert bad == []


def test_the_checker_has_power():
    # a two-module cycle and a private import, built by hand, must be found
    edges = {"a": {"b"}, "b": {"a"}, "c": set()}
    assert cycles(edges) == [["a", "b"]]
    node = ast.parse("from .x import _hidden").body[0]
    assert resolve("cascade_theory.sim.gas", False, node) == "cascade_theory.sim.x"
    assert node.names[0].name.startswith("_")


@pytest.mark.parametrize("module", sorted(MODULES))
def test_every_module_declares_all(module):
    path = PACKAGE.parent / Path(*module.split("."))
    path = path / "__init__.py" if path.is_dir() else path.with_suffix(".py")
    if path.name == "__main__.py":
        pytest.skip("the entry point exports nothing")
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = {
        t.id
        for n in tree.body
        if isinstance(n, ast.Assign)
        for t in n.targets
        if isinstance(t, ast.Name)
    }
    names |= {
        n.target.id
        for n in tree.body
        if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
    }
    assert "__all__" in names, module


def code_length(fn: ast.FunctionDef) -> int:
    """Lines of a function after its docstring."""
    body = fn.body
    first = body[0]
    has_doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
    start = first.end_lineno + 1 if has_doc and isinstance(first.value.value, str) else fn.lineno
    return fn.end_lineno - start + 1


def test_no_function_over_60_lines_unless_a_numba_kernel_says_why():
    long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        lines = text.splitlines()
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and code_length(node) > 60:
                # the justification: a comment on the kernel (above it or in its first lines)
                first = node.decorator_list[0].lineno if node.decorator_list else node.lineno
                near = "\n".join(lines[max(0, first - 4) : node.body[0].end_lineno + 2])
                if not ("numba" in near and "60 lines" in near):
                    long.append(f"{path.name}:{node.name} ({code_length(node)} lines)")
    assert long == []


# ---------------------------------------------------------------- layers ----
LAYERS = ("core", "collision", "driven", "cooling", "sim", "claims", "outputs", "cost", "cli")
"""The folders from the ground up: a folder imports only from the folders before it.

core (parameters, precision, double-precision starts, atomic writes, figure files) stands
on nothing; the collision models on the core; the driven state (Eq. (main)'s solver, its
proofs) on the models; the cooling state on the driven one (phi_d needs sigma); the
simulations on the theory they are measured against; the claims on all of that; the
outputs (tables, figures, notebook displays, the explorer) on what they show; the cost
model and its benchmarks on what they time; the command line on everything."""
DISPLAY_HOOKS = {"_repr_html_", "_repr_latex_", "_repr_png_", "to_pandas"}
"""Jupyter's display protocol: an object of a lower folder may render itself through the
outputs (cascade_theory.outputs.notebook), lazily, inside these methods only."""
COST_SERVICE = "cascade_theory.cost.prediction"
"""Every door asks the cost model before any work (``--max-seconds``, ``method="auto"``, a
result's ``predicted_seconds``): a lower folder may ask it, lazily, inside a function (the
cost model imports the routines it times lazily too, so no module-level circle forms)."""


def layer(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in LAYERS else None


def located_imports():
    """Yield (importer, imported module, enclosing function or None) for the package."""
    for path in sorted(PACKAGE.rglob("*.py")):
        module = module_name(path)
        tree = ast.parse(path.read_text(encoding="utf-8"))
        stack: list[str] = []

        def visit(node, module=module, path=path, stack=stack):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                stack.append(node.name)
            if isinstance(node, ast.ImportFrom):
                target = resolve(module, path.name == "__init__.py", node)
                for alias in node.names:
                    name = f"{target}.{alias.name}"
                    yield module, name if name in MODULES else target, stack[-1] if stack else None
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    yield module, alias.name, stack[-1] if stack else None
            for child in ast.iter_child_nodes(node):
                yield from visit(child)
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                stack.pop()

        yield from visit(tree)


def layer_violations(rows) -> list[str]:
    bad = []
    for importer, target, function in rows:
        a, b = layer(importer), layer(target)
        if a is None or b is None or a == b or not target.startswith("cascade_theory"):
            continue
        if LAYERS.index(b) < LAYERS.index(a):
            continue
        if b == "outputs" and function in DISPLAY_HOOKS:
            continue
        if target == COST_SERVICE and function is not None:
            continue
        bad.append(f"{importer} ({a}) imports {target} ({b}) in {function or 'the module'}")
    return bad


def test_folders_import_only_the_folders_below():
    assert layer_violations(located_imports()) == []


def test_the_layer_rule_has_power():
    # an upward import, a display hook and a lawful downward import, built by hand
    rows = [
        ("cascade_theory.driven.exponent", "cascade_theory.sim.run", "sigma"),
        ("cascade_theory.driven.exponent", "cascade_theory.outputs.notebook", "_repr_html_"),
        ("cascade_theory.driven.exponent", "cascade_theory.outputs.notebook", "sigma"),
        ("cascade_theory.sim.run", "cascade_theory.driven.exponent", None),
    ]
    rows += [
        ("cascade_theory.cooling.method", "cascade_theory.cost.prediction", "phi_method"),
        ("cascade_theory.cooling.method", "cascade_theory.cost.prediction", None),
        ("cascade_theory.cooling.method", "cascade_theory.cost.bench", "phi_method"),
    ]
    assert len(layer_violations(rows)) == 4
    assert sum(1 for row in located_imports() if layer(row[0]) == "cli") > 10


def test_every_module_lives_in_a_folder():
    """Only the package's face and its entry point stand at the top: the rest is in folders."""
    top = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert top == ["__init__.py", "__main__.py"]
    folders = {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert folders == set(LAYERS)
