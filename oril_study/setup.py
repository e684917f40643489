# The oril_study Python package (src/oril_study: the study behind run_study,
# and its report modules), installed by catkin_python_setup(); never run
# this by hand.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["oril_study"],
                                 package_dir={"": "src"}))
