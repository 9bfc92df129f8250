"""Builds voussoir._core with the project's CMake (the module target only) for pip; the
package's version is the one of project() in CMakeLists.txt."""

import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    """VERSION of project(voussoir VERSION x.y.z ...) in CMakeLists.txt, the version's one source."""
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"^project\(voussoir VERSION ([0-9][0-9.]*)", f.read(), re.MULTILINE)
    if not m:
        sys.exit("setup.py: no project(voussoir VERSION ...) in CMakeLists.txt")
    return m.group(1)


class CMakeBuild(build_ext):
    """Configures and builds the voussoir_python target, then copies the module into place."""

    def build_extension(self, ext):
        build_dir = os.path.join(ROOT, "build-pip")
        subprocess.run(["cmake", "-S", ROOT, "-B", build_dir, "-G", "Ninja",
                        "-DCMAKE_BUILD_TYPE=Release", "-DVOUSSOIR_BUILD_TESTS=OFF",
                        "-DVOUSSOIR_BUILD_BENCHMARKS=OFF",
                        f"-DPython3_EXECUTABLE={sys.executable}",
                        f"-DPYTHON_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build_dir, "--target", "voussoir_python"], check=True)
        built = os.path.join(build_dir, "python", "voussoir")
        module = next(f for f in os.listdir(built) if f.startswith("_core") and f.endswith(".so"))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(built, module), target)


setup(version=project_version(), packages=["voussoir"], package_dir={"": "python"},
      ext_modules=[Extension("voussoir._core", sources=[])],
      cmdclass={"build_ext": CMakeBuild})
