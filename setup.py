"""Builds limbmatch's extension with the project's CMake (pyproject.toml holds
the metadata): configures a Release tree without tests or benchmarks, builds
the _limbmatch target and installs the python component into the wheel.
LIMBMATCH_CMAKE_ARGS adds configure options (e.g. -DLIMBMATCH_WITH_IPOPT=OFF)."""

import os
import pathlib
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        source = pathlib.Path(__file__).resolve().parent
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        package = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve().parent
        configure = [
            "cmake", "-S", str(source), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DLIMBMATCH_PYTHON=ON", "-DLIMBMATCH_BUILD_TESTS=OFF",
            "-DLIMBMATCH_BUILD_BENCHMARKS=OFF", "-DLIMBMATCH_INSTALL=OFF",
            f"-DPython_EXECUTABLE={sys.executable}",
            f"-DLIMBMATCH_PYTHON_INSTALL_DIR={package.parent}",
            *shlex.split(os.environ.get("LIMBMATCH_CMAKE_ARGS", "")),
        ]
        subprocess.run(configure, check=True)
        jobs = str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build), "--target", "_limbmatch", "-j", jobs],
                       check=True)
        subprocess.run(["cmake", "--install", str(build), "--component", "python"], check=True)


# build-python/, not build/: that is the CMake tree of README "Building by hand".
setup(ext_modules=[Extension("limbmatch._limbmatch", sources=[])],
      cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-python"}})
