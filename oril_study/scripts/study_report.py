"""The claims check of a results folder made by an older run_study,
re-evaluated from its runs.csv (oril_study.study_report's main):

  python3 oril_study/scripts/study_report.py <results> --config <study.yaml>
"""

import os
import sys

try:
    from oril_study import study_report
except ImportError:
    # Unsourced (from a checkout): the package's source folder beside this
    # script's folder.
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(
        os.path.realpath(__file__))), "src"))
    from oril_study import study_report

study_report.main()
