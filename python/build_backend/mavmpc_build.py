"""PEP 517 / PEP 660 build backend of the mavmpc Python package (pyproject.toml).

It drives the project's own CMake build for the interpreter that runs it (pip's), so the
extension always matches that interpreter, a venv's included, and writes the wheel itself with
the standard library only: it works offline with Debian 12's pip 23.0 and needs no setuptools,
wheel or scikit-build. Steps of build_wheel:

  1. check the interpreter has its C headers (Python.h) and numpy, and CMake is there;
  2. configure the project with pyproject.toml's [tool.mavmpc-build] cmake-args (the library and
     the module only, Release), the interpreter as Python3_EXECUTABLE, Ninja and ccache when on
     PATH, plus `--config-settings=cmake-args=...`;
  3. build the target mavmpc_python and `cmake --install` its component `python` (the package:
     the extension, the .py, the type stubs and the shipped configs as package data) into a
     staging folder;
  4. zip that folder into a wheel with a dist-info (METADATA, WHEEL, RECORD).

The CMake build folder is kept, build/wheel-<tag>-<hash> (per interpreter), so a second
`pip install` only relinks; `--config-settings=build-dir=PATH` puts it elsewhere.

build_editable (`pip install -e .`) builds the same way, copies the extension into the source
package (python/mavmpc/, as setuptools' in-place builds do), links the configs there as
python/mavmpc/data, and installs a .pth file that puts python/ on sys.path: edits to the .py files
are live; after a change to C++ run `pip install -e .` again.
"""

import base64
import hashlib
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import zipfile

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = "mavmpc"


class BuildError(RuntimeError):
    """A build precondition is not met; the message says what to install."""


# ---------------------------------------------------------------------------------------------
# Project metadata (pyproject.toml's [project], the version from CMakeLists.txt)


def _load_toml(path):
    try:
        import tomllib
    except ModuleNotFoundError:  # Python < 3.11
        try:
            import tomli as tomllib
        except ModuleNotFoundError:
            raise BuildError(f"reading {path} needs Python >= 3.11 (tomllib) or the package "
                             f"tomli (Debian: python3-tomli)") from None
    with open(path, "rb") as f:
        return tomllib.load(f)


def _pyproject():
    return _load_toml(SOURCE_DIR / "pyproject.toml")


def project_version():
    """The version of CMakeLists.txt's project() (the one source of the version)."""
    text = (SOURCE_DIR / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*mavmpc\s+VERSION\s+([0-9][0-9.]*)", text)
    if not match:
        raise BuildError("CMakeLists.txt: no `project(mavmpc VERSION x.y.z ...)`")
    return match.group(1)


def _metadata_text():
    project = _pyproject()["project"]
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}",
             f"Version: {project_version()}", f"Summary: {project['description']}"]
    if "requires-python" in project:
        lines.append(f"Requires-Python: {project['requires-python']}")
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    return "\n".join(lines) + "\n"


def _dist_info_name():
    return f"{PACKAGE}-{project_version()}.dist-info"


# ---------------------------------------------------------------------------------------------
# The interpreter: its wheel tag and the checks that it can build and run the module


def wheel_tag():
    """python-abi-platform tag of this interpreter's extension modules (no manylinux claim: the
    wheel links the build machine's system libraries)."""
    impl = {"cpython": "cp", "pypy": "pp"}.get(sys.implementation.name)
    if impl is None:
        raise BuildError(f"unsupported Python implementation {sys.implementation.name!r}")
    version = f"{sys.version_info.major}{sys.version_info.minor}"
    abi = f"{impl}{version}{getattr(sys, 'abiflags', '')}"
    if impl == "pp":
        abi = sysconfig.get_config_var("SOABI").split("-")[0].replace(".", "_")
    platform = re.sub(r"[-.]", "_", sysconfig.get_platform())
    return f"{impl}{version}-{abi}-{platform}"


def _debian_python():
    return sys.base_prefix == "/usr"


def check_interpreter():
    """Raises BuildError naming what to install when the interpreter lacks what the module
    needs: its C headers (to compile against) and numpy (the module's arrays)."""
    version = f"{sys.version_info.major}.{sys.version_info.minor}"
    include = pathlib.Path(sysconfig.get_path("include"))
    if not (include / "Python.h").is_file():
        hint = (f"on Debian: apt install python3-dev (python{version}-dev)" if _debian_python()
                else "install this interpreter's development headers")
        raise BuildError(f"{sys.executable} (Python {version}) has no C headers: {include}/"
                         f"Python.h is missing; {hint}")
    try:
        import numpy  # noqa: F401
    except ImportError:
        hint = ("on Debian: apt install python3-numpy (a venv sees it when made with "
                "`python3 -m venv --system-site-packages`)" if _debian_python()
                else f"install it: `{sys.executable} -m pip install numpy`")
        raise BuildError(
            f"{sys.executable} (Python {version}) cannot import numpy, which the module needs "
            f"at run time; {hint}. (Under pip's build isolation the build sees only what pip "
            f"installed for it; offline, build with `pip install --no-build-isolation .`)"
        ) from None
    if shutil.which("cmake") is None:
        raise BuildError("cmake is not on PATH; on Debian: apt install cmake")


# ---------------------------------------------------------------------------------------------
# The CMake build


def _setting(config_settings, key):
    value = (config_settings or {}).get(key)
    if isinstance(value, list):  # given more than once
        return value
    return [] if value is None else [value]


def _build_dir(config_settings):
    given = _setting(config_settings, "build-dir")
    if given:
        return pathlib.Path(given[-1]).resolve()
    # One folder per interpreter ABI and base installation; venvs of one interpreter share it.
    # Beside the presets' folders (build/<name>), so the compiler sees the same relative paths
    # and ccache serves a preset's objects (the release preset's flags are the wheel's).
    key = hashlib.sha256(f"{sys.base_prefix}|{sys.version}".encode()).hexdigest()[:8]
    return SOURCE_DIR / "build" / f"wheel-{wheel_tag()}-{key}"


def _cmake_args(build_dir, config_settings):
    args = ["cmake", "-S", str(SOURCE_DIR), "-B", str(build_dir)]
    cache = build_dir / "CMakeCache.txt"
    generator = re.search(r"^CMAKE_GENERATOR:INTERNAL=(.*)$",
                          cache.read_text(), re.M) if cache.is_file() else None
    if generator is None and shutil.which("ninja"):
        args += ["-G", "Ninja"]
    args += _pyproject().get("tool", {}).get("mavmpc-build", {}).get("cmake-args", [])
    args.append(f"-DPython3_EXECUTABLE={sys.executable}")
    if shutil.which("ccache") and "CMAKE_CXX_COMPILER_LAUNCHER" not in os.environ:
        args.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    for extra in _setting(config_settings, "cmake-args"):
        args += shlex.split(extra)
    return args


def _run(command):
    print("mavmpc_build: " + " ".join(shlex.quote(c) for c in command), flush=True)
    # pip shows this output with -v, or when the build fails.
    subprocess.run(command, check=True, stdout=sys.stdout, stderr=sys.stderr)


def build_package(config_settings, stage_dir):
    """Builds the module for this interpreter and installs the package into stage_dir/mavmpc."""
    check_interpreter()
    build_dir = _build_dir(config_settings)
    build_dir.mkdir(parents=True, exist_ok=True)
    _run(_cmake_args(build_dir, config_settings))
    jobs = _setting(config_settings, "jobs") or [os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL")
                                                 or str(os.cpu_count() or 1)]
    _run(["cmake", "--build", str(build_dir), "--target", "mavmpc_python", "-j", jobs[-1]])
    _run(["cmake", "--install", str(build_dir), "--component", "python", "--prefix",
          str(stage_dir)])
    return stage_dir / PACKAGE


# ---------------------------------------------------------------------------------------------
# The wheel file


def _record_hash(data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
    return "sha256=" + digest.decode()


def _write_wheel(wheel_directory, files, tag):
    """Zips files ({archive name: bytes}) with a dist-info into wheel_directory; returns the
    wheel's file name."""
    dist_info = _dist_info_name()
    files = dict(files)
    files[f"{dist_info}/METADATA"] = _metadata_text().encode()
    files[f"{dist_info}/WHEEL"] = ("Wheel-Version: 1.0\nGenerator: mavmpc_build\n"
                                   "Root-Is-Purelib: false\n" f"Tag: {tag}\n").encode()
    record_name = f"{dist_info}/RECORD"
    record = [f"{name},{_record_hash(data)},{len(data)}" for name, data in sorted(files.items())]
    files[record_name] = ("\n".join(record + [f"{record_name},,"]) + "\n").encode()
    name = f"{PACKAGE}-{project_version()}-{tag}.whl"
    with zipfile.ZipFile(pathlib.Path(wheel_directory) / name, "w",
                         zipfile.ZIP_DEFLATED) as whl:
        for archive_name in sorted(files):
            info = zipfile.ZipInfo(archive_name, date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            whl.writestr(info, files[archive_name])
    return name


def _tree_files(root, prefix):
    out = {}
    for path in sorted(pathlib.Path(root).rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            out[f"{prefix}/{path.relative_to(root).as_posix()}"] = path.read_bytes()
    return out


def _write_metadata_dir(metadata_directory):
    dist_info = pathlib.Path(metadata_directory) / _dist_info_name()
    dist_info.mkdir(parents=True, exist_ok=True)
    (dist_info / "METADATA").write_text(_metadata_text())
    return dist_info.name


# ---------------------------------------------------------------------------------------------
# PEP 517 hooks


def _fail(error):
    """A precondition error as one clear line (pip prints it under the build's output)."""
    print(f"\nmavmpc_build: error: {error}\n", file=sys.stderr, flush=True)
    raise SystemExit(1)


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _write_metadata_dir(metadata_directory)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    try:
        with tempfile.TemporaryDirectory(prefix="mavmpc-wheel-") as stage:
            package = build_package(config_settings, pathlib.Path(stage))
            return _write_wheel(wheel_directory, _tree_files(package, PACKAGE), wheel_tag())
    except (BuildError, subprocess.CalledProcessError) as e:
        _fail(e)


# PEP 660 hooks (`pip install -e .`)


def get_requires_for_build_editable(config_settings=None):
    return []


def prepare_metadata_for_build_editable(metadata_directory, config_settings=None):
    return _write_metadata_dir(metadata_directory)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    source_package = SOURCE_DIR / "python" / PACKAGE
    try:
        with tempfile.TemporaryDirectory(prefix="mavmpc-editable-") as stage:
            built = build_package(config_settings, pathlib.Path(stage))
            suffix = sysconfig.get_config_var("EXT_SUFFIX")
            shutil.copy2(built / f"_mavmpc{suffix}", source_package / f"_mavmpc{suffix}")
        data = source_package / "data"
        if not data.is_symlink():
            if data.exists():
                raise BuildError(f"{data} exists and is not the link to config/ that an "
                                 f"editable install makes; remove it")
            data.symlink_to(os.path.relpath(SOURCE_DIR / "config", source_package))
    except (BuildError, subprocess.CalledProcessError, OSError) as e:
        _fail(e)
    pth = f"{source_package.parent}\n".encode()
    return _write_wheel(wheel_directory, {f"_{PACKAGE}_editable.pth": pth}, wheel_tag())
