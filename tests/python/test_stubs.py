"""The type stubs (__init__.pyi) name what the package has, so an editor completes every public name."""

import ast
import os

import sea_toolchain as sea


def stub_tree():
    path = os.path.join(os.path.dirname(sea.__file__), "__init__.pyi")
    assert os.path.exists(os.path.join(os.path.dirname(sea.__file__), "py.typed"))
    with open(path, encoding="utf-8") as f:
        return ast.parse(f.read())


def test_the_stubs_declare_every_public_name_and_member():
    tree = stub_tree()
    declared = {n.name: n for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert set(sea.__all__) <= set(declared)
    for name in ("Model", "Design", "Device"):
        members = {n.name for n in declared[name].body if isinstance(n, ast.FunctionDef)}
        public = {m for m in dir(getattr(sea, name)) if not m.startswith("_")}
        assert public <= members, f"{name}: {sorted(public - members)} not in the stubs"


def test_every_public_function_and_class_explains_itself():
    for name in sea.__all__:
        doc = getattr(sea, name).__doc__
        assert doc and len(doc) > 40, name
    assert "sea-identify's flags" in sea.identify.__doc__
