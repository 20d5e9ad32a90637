"""The shipped type stubs (.pyi) describe the runtime API: every public class, function, method and
property of the module appears in the stubs and every name in the stubs exists at runtime."""

import ast
import inspect
from pathlib import Path

import pytest

import graspq
from graspq import quality


def stub_names(path):
    tree = ast.parse(Path(path).read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        if isinstance(node, ast.ClassDef):
            names = set()
            for b in node.body:
                if isinstance(b, ast.FunctionDef):
                    names.add(b.name)
                elif isinstance(b, ast.AnnAssign):
                    names.add(b.target.id)
            members[node.name] = names - {"__init__"}
    return top, members


@pytest.mark.parametrize("module, pyi", [(graspq, "__init__.pyi"), (quality, "quality.pyi")])
def test_stubs_match_runtime(module, pyi):
    path = Path(graspq.__file__).parent / pyi
    top, members = stub_names(path)
    public = {n for n in getattr(module, "__all__") if n not in ("quality", "__version__")}
    assert public - top == set(), f"missing from {pyi}: {public - top}"
    for name in top - {"ArrayLike"}:
        assert hasattr(module, name), f"{pyi}: {name} does not exist"
    for cls, names in members.items():
        runtime = getattr(module, cls)
        if issubclass(runtime, Exception):
            continue
        public_members = {n for n, _ in inspect.getmembers(runtime) if not n.startswith("_")}
        assert names == public_members, f"{cls}: stubs {sorted(names ^ public_members)} differ"
