# The oril_bringup Python package (src/oril_bringup: what run_demo and
# oril_study's run_study share), installed by catkin_python_setup(); never
# run this by hand.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["oril_bringup"],
                                 package_dir={"": "src"}))
