"""Builds grft's Python module with the project's own CMake build (pyproject.toml).

The extension is CMake's target grft_python (python/grft_module.cpp), built for the interpreter
that runs pip. GRFT_CMAKE_BUILD_DIR names a build tree to reuse (configured already, e.g.
build/release); without it one is configured in build/pip (Release; no tests, benchmarks,
examples or command). The shipped data (data/tables, media, coefficients, shapes) is installed
under the environment's share/grft, where the module finds it by name
(grft.data_path, grft/front/model.hpp find_data_file).
"""
import glob
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("GRFT_CMAKE_BUILD_DIR") or os.path.join(ROOT, "build", "pip")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DPython_EXECUTABLE=" + sys.executable, "-DGRFT_BUILD_TESTS=OFF",
                                   "-DGRFT_BUILD_BENCH=OFF", "-DGRFT_BUILD_EXAMPLES=OFF", "-DGRFT_BUILD_CLI=OFF"])
        jobs = str(os.cpu_count() or 2)
        subprocess.check_call(["cmake", "--build", build, "--target", "grft_python", "--parallel", jobs])
        built = glob.glob(os.path.join(build, "python", "grft*.so"))
        if len(built) != 1:
            raise RuntimeError("expected one grft*.so in %s/python after the build, found %s" % (build, built))
        dest = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copyfile(built[0], dest)
        # The type stubs beside the module (PEP 561; scripts/python-stubs).
        shutil.copyfile(os.path.join(ROOT, "python", "grft.pyi"), os.path.join(os.path.dirname(dest), "grft.pyi"))


def shipped_data():
    """(share/grft/<folder>, [files]) for the library's shipped data; run caches stay behind."""
    out = []
    for folder in ("tables", "media", "coefficients", "shapes"):
        files = sorted(glob.glob(os.path.join("data", folder, "*")))
        out.append((os.path.join("share", "grft", folder), [f for f in files if os.path.isfile(f)]))
    return out


setup(ext_modules=[CMakeExtension("grft")], cmdclass={"build_ext": CMakeBuild}, data_files=shipped_data())
