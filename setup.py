"""Builds the raypack Python module with CMake (python/CMakeLists.txt).

The library is linked in statically, so the installed package is one
extension module with no run-time path to the build. CMAKE_ARGS adds CMake
options (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache); CMAKE_BUILD_PARALLEL_LEVEL
sets the build's jobs (default: every core).
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(raypack VERSION ([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(self.build_temp).resolve() / "cmake"
        args = [
            f"-DPython_EXECUTABLE={sys.executable}",
            "-DCMAKE_BUILD_TYPE=Release",
            "-DRAYPACK_BUILD_PYTHON=ON",
            "-DRAYPACK_BUILD_TOOLS=OFF",
            "-DRAYPACK_BUILD_TESTS=OFF",
            "-DRAYPACK_BUILD_BENCH=OFF",
            "-DRAYPACK_SHARED=OFF",
            "-DRAYPACK_INSTALL=OFF",
        ] + shlex.split(os.environ.get("CMAKE_ARGS", ""))
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build)] + args)
        subprocess.check_call(["cmake", "--build", str(build), "--target", "raypack_python", "-j", jobs])
        built = sorted((build / "python" / "raypack").glob("_raypack*.so"))
        if not built:
            raise RuntimeError(f"CMake built no _raypack module in {build / 'python' / 'raypack'}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], target)


setup(
    name="raypack",
    version=project_version(),
    description="A SIMD ray/sphere kernel: numpy rays in, hits and images out",
    packages=["raypack"],
    package_dir={"": "python"},
    ext_modules=[CMakeExtension("raypack._raypack")],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.9",
    zip_safe=False,
    # Not build/: that is the CMake build tree of tools/run.sh and tools/test.sh.
    options={"build": {"build_base": "build-python"}},
)
