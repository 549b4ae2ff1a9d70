"""The pip build backend (python/build_backend/mavmpc_build.py): its checks of the interpreter,
the wheel's tag and metadata, and a wheel file that pip's rules accept (RECORD hashes checked
here with hashlib, independently of the writer)."""

import base64
import builtins
import csv
import hashlib
import importlib.util
import io
import re
import sys
import sysconfig
import zipfile

import pytest

from conftest import SOURCE_DIR


@pytest.fixture(scope="module")
def backend():
    path = SOURCE_DIR / "python" / "build_backend" / "mavmpc_build.py"
    spec = importlib.util.spec_from_file_location("mavmpc_build", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_missing_headers_name_the_debian_package(backend, monkeypatch, tmp_path):
    real = sysconfig.get_path
    monkeypatch.setattr(sysconfig, "get_path",
                        lambda name, *a, **k: str(tmp_path) if name == "include" else real(name))
    monkeypatch.setattr(backend, "_debian_python", lambda: True)
    with pytest.raises(backend.BuildError) as e:
        backend.check_interpreter()
    message = str(e.value)
    assert f"{tmp_path}/Python.h is missing" in message and sys.executable in message
    assert "apt install python3-dev" in message


def test_missing_numpy_names_the_debian_package(backend, monkeypatch):
    real_import = builtins.__import__

    def no_numpy(name, *args, **kwargs):
        if name == "numpy":
            raise ImportError("no numpy here")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_numpy)
    monkeypatch.setattr(backend, "_debian_python", lambda: True)
    with pytest.raises(backend.BuildError, match="cannot import numpy.*apt install python3-numpy"):
        backend.check_interpreter()
    monkeypatch.setattr(backend, "_debian_python", lambda: False)
    with pytest.raises(backend.BuildError, match=re.escape(f"{sys.executable} -m pip install")):
        backend.check_interpreter()


def test_tag_is_this_interpreters_extension_abi(backend):
    python, abi, platform = backend.wheel_tag().split("-")
    suffix = sysconfig.get_config_var("EXT_SUFFIX")  # e.g. .cpython-311-x86_64-linux-gnu.so
    assert python == f"cp{sys.version_info.major}{sys.version_info.minor}"
    assert abi == python + sys.abiflags and suffix.startswith(f".cpython-{abi[2:]}-")
    assert platform == sysconfig.get_platform().replace("-", "_").replace(".", "_")


def test_metadata_has_cmakes_version_and_numpy(backend, tmp_path):
    version = re.search(r"project\(mavmpc VERSION (\S+)",
                        (SOURCE_DIR / "CMakeLists.txt").read_text()).group(1)
    name = backend.prepare_metadata_for_build_wheel(str(tmp_path))
    assert name == f"mavmpc-{version}.dist-info"
    metadata = (tmp_path / name / "METADATA").read_text().splitlines()
    assert "Name: mavmpc" in metadata and f"Version: {version}" in metadata
    assert "Requires-Dist: numpy" in metadata


def test_wheel_record_lists_every_file_with_its_hash(backend, tmp_path):
    files = {"mavmpc/__init__.py": b"x = 1\n", "mavmpc/data/scenarios/a.yaml": b"a: 1\n"}
    name = backend._write_wheel(str(tmp_path), files, "cp311-cp311-linux_x86_64")
    assert re.fullmatch(r"mavmpc-[0-9.]+-cp311-cp311-linux_x86_64\.whl", name)
    with zipfile.ZipFile(tmp_path / name) as whl:
        names = whl.namelist()
        dist_info = next(n.split("/")[0] for n in names if n.endswith(".dist-info/RECORD"))
        record = list(csv.reader(io.StringIO(whl.read(f"{dist_info}/RECORD").decode())))
        assert {r[0] for r in record} == set(names)
        for path, digest, size in record:
            if path.endswith("RECORD"):
                assert digest == size == ""
                continue
            data = whl.read(path)
            expected = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
            assert digest == "sha256=" + expected.decode() and int(size) == len(data), path
        wheel = whl.read(f"{dist_info}/WHEEL").decode()
        assert "Root-Is-Purelib: false" in wheel and "Tag: cp311-cp311-linux_x86_64" in wheel
        assert whl.read("mavmpc/data/scenarios/a.yaml") == b"a: 1\n"
