"""The type stubs of the extension (mavmpc/_mavmpc.pyi, hand-written) match the module: the same
names at module level and in every class, each of the same kind (writable attribute, read-only
property, method, static method, class attribute), and every function and method with the
parameter names of its pybind11 signature(s)."""

import ast
import functools
import inspect
import pathlib
import re

import mavmpc
import mavmpc._mavmpc as ext

STUB = pathlib.Path(mavmpc.__file__).parent / "_mavmpc.pyi"
# Dunders that are part of a class's API; pybind11 adds the others to every class or enum.
API_DUNDERS = {"__init__", "__len__", "__getitem__", "__setitem__", "__iter__", "__call__",
               "__contains__"}


@functools.lru_cache(maxsize=None)
def stub_tree():
    return ast.parse(STUB.read_text(), str(STUB))


def defined_names(body):
    names = set()
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def is_api_name(name):
    return not name.startswith("__") or name in API_DUNDERS


def has_constructor(cls):
    init = vars(cls).get("__init__")  # pybind11's class without py::init: object's slot wrapper
    return init is not None and type(init).__name__ != "wrapper_descriptor"


def runtime_members(cls):
    return {n for n in vars(cls) if is_api_name(n) and (n != "__init__" or has_constructor(cls))}


def test_module_level_names_match():
    runtime = {n for n in vars(ext) if not n.startswith("__")}
    stub = {n for n in defined_names(stub_tree().body) if not n.startswith("__")}
    private_aliases = {n for n in stub if n.startswith("_") and n not in runtime}
    assert all(n[1:2].isupper() for n in private_aliases), private_aliases  # e.g. _Vec3
    assert sorted(runtime - stub) == [], "bound but not in the stub"
    assert sorted(stub - runtime - private_aliases) == [], "in the stub but not bound"


def test_every_class_has_the_same_members():
    stub_classes = {n.name: n for n in stub_tree().body
                    if isinstance(n, ast.ClassDef) and not n.name.startswith("_")}
    runtime_classes = {n: c for n, c in vars(ext).items() if inspect.isclass(c)}
    assert set(stub_classes) == set(runtime_classes)
    for name, cls in runtime_classes.items():
        stub = {n for n in defined_names(class_body(stub_classes[name])) if is_api_name(n)}
        if issubclass(cls, BaseException):
            continue  # ConfigError: a plain ValueError
        assert stub == runtime_members(cls), name


def stub_kind(node, setters):
    if isinstance(node, ast.AnnAssign):
        return "classvar" if "ClassVar" in ast.unparse(node.annotation) else "attribute"
    decorators = {ast.unparse(d) for d in node.decorator_list}
    if "property" in decorators:
        return "attribute" if node.name in setters else "readonly"
    return "static" if "staticmethod" in decorators else "method"


def runtime_kind(cls, value):
    if isinstance(value, cls) or type(value).__name__ == "pybind11_static_property":
        return "classvar"  # an enum's values; a settings class's `fields`
    if isinstance(value, property):
        return "readonly" if value.fset is None else "attribute"
    return "static" if isinstance(value, staticmethod) else "method"


def private_bases(class_node):
    """The stub-only bases of a stub class (e.g. _Enum: what pybind11 puts in every enum)."""
    classes = {n.name: n for n in stub_tree().body if isinstance(n, ast.ClassDef)}
    return [classes[b.id] for b in class_node.bases
            if isinstance(b, ast.Name) and b.id.startswith("_")]


def class_body(class_node):
    return [n for base in private_bases(class_node) for n in class_body(base)] + class_node.body


def stub_members(class_node):
    """{name: (kind, [parameter names of each overload])} of a stub class, with what it takes
    from its stub-only bases."""
    body = class_body(class_node)
    setters = {ast.unparse(d).split(".")[0] for n in body
               if isinstance(n, ast.FunctionDef) for d in n.decorator_list
               if ast.unparse(d).endswith(".setter")}
    out = {}
    for node in body:
        if isinstance(node, ast.AnnAssign):
            out[node.target.id] = (stub_kind(node, setters), [])
        elif isinstance(node, ast.FunctionDef):
            if any(ast.unparse(d).endswith(".setter") for d in node.decorator_list):
                continue
            kind, params = out.get(node.name, (stub_kind(node, setters), []))
            params.append(parameter_names(node))
            out[node.name] = (kind, params)
    return out


def parameter_names(function_node):
    a = function_node.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    return [n for n in names if n != "self"]


def split_top_level(text):
    parts, depth, current = [], 0, ""
    for ch in text:
        depth += ch in "[(" 
        depth -= ch in "])"
        if ch == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += ch
    return parts + [current] if current.strip() else parts


def runtime_signatures(function, name):
    """Parameter names of each overload in a pybind11 docstring ('name(a: T, b: U = x) -> R')."""
    doc = function.__doc__ or ""
    out = []
    for match in re.finditer(rf"^(?:\d+\. )?{re.escape(name)}\((.*)\) ->", doc, re.M):
        names = [p.split(":")[0].split("=")[0].strip() for p in split_top_level(match.group(1))]
        out.append([n for n in names if n not in ("self", "")])
    return out


def public_stub_classes():
    return {n.name: n for n in stub_tree().body
            if isinstance(n, ast.ClassDef) and not n.name.startswith("_")}


def test_every_member_has_the_runtime_kind_and_parameters():
    stub_classes = public_stub_classes()
    checked = 0
    for name, node in stub_classes.items():
        cls = getattr(ext, name)
        if issubclass(cls, BaseException):
            continue
        for member, (kind, overloads) in stub_members(node).items():
            if not is_api_name(member):
                continue
            value = vars(cls)[member]
            assert kind == runtime_kind(cls, value), f"{name}.{member}"
            if kind in ("method", "static") and member != "__init__" or (
                    member == "__init__" and "**kwargs" not in (value.__doc__ or "")):
                assert overloads == runtime_signatures(getattr(cls, member), member), \
                    f"{name}.{member}"
                checked += 1
    functions = {n.name: n for n in stub_tree().body if isinstance(n, ast.FunctionDef)}
    for name, node in functions.items():
        assert [parameter_names(node)] == runtime_signatures(getattr(ext, name), name), name
    assert checked > 50


def test_classes_without_a_constructor_have_none_in_the_stub():
    stub_classes = public_stub_classes()
    for name, node in stub_classes.items():
        if name != "ConfigError":
            assert ("__init__" in stub_members(node)) == has_constructor(getattr(ext, name)), name

