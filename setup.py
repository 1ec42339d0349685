"""Builds the Python package dfnkit with CMake (pyproject.toml says how to call it).

The extension _dfnkit is the CMake target of python/CMakeLists.txt; this script configures
the repository with the tests, benchmarks and examples off, builds that target only, and
puts it next to python/dfnkit/*.py in the wheel. DFNKIT_CMAKE_ARGS adds CMake arguments
(e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache); DFNKIT_BUILD_JOBS sets the parallel jobs (2).
"""
import os
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        out_dir = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        build_dir = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        os.makedirs(build_dir, exist_ok=True)
        configure = ["cmake", "-S", HERE, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DDFNKIT_BUILD_TESTS=OFF", "-DDFNKIT_BUILD_BENCH=OFF", "-DDFNKIT_BUILD_EXAMPLES=OFF",
                     "-DDFNKIT_BUILD_PYTHON=ON", "-DPython_EXECUTABLE=" + sys.executable]
        configure += shlex.split(os.environ.get("DFNKIT_CMAKE_ARGS", ""))
        subprocess.run(configure, check=True)
        jobs = os.environ.get("DFNKIT_BUILD_JOBS", "2")
        subprocess.run(["cmake", "--build", build_dir, "--target", "_dfnkit", "-j", jobs], check=True)
        built = os.path.join(build_dir, "python", "dfnkit", os.path.basename(self.get_ext_fullpath(ext.name)))
        os.makedirs(out_dir, exist_ok=True)
        self.copy_file(built, self.get_ext_fullpath(ext.name))


setup(
    package_dir={"": "python"},
    packages=["dfnkit"],
    ext_modules=[CMakeExtension("dfnkit._dfnkit")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
