"""Builds kinvis._kinvis with CMake for `pip install --no-build-isolation .` (pyproject.toml).

The extension is the CMake target kinvis_python, with its type stubs (kinvis_python_stubs). KINVIS_BUILD_DIR names a build directory to use
(an existing `make` build is reused, so only what changed is compiled); the default is
build/python-package. Nothing is downloaded: every dependency is a Debian package.
"""

import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("KINVIS_BUILD_DIR", os.path.join(ROOT, "build", "python-package"))
        jobs = str(os.cpu_count() or 2)
        subprocess.check_call(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                               "-DKINVIS_BUILD_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "kinvis_python_stubs", "-j", jobs])
        built = os.path.join(build_dir, "python", "kinvis")
        module = next(f for f in os.listdir(built) if f.startswith("_kinvis") and f.endswith(".so"))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(built, module), target)
        # The type stubs, written from the option schema when the module was built.
        shutil.copyfile(os.path.join(built, "_kinvis.pyi"), os.path.join(os.path.dirname(target), "_kinvis.pyi"))


setup(ext_modules=[Extension("kinvis._kinvis", sources=[])], cmdclass={"build_ext": CMakeBuild})
