"""The results folder (--results): the run records read at the start, and
the report (tables, plots, records) written again after every finished
run by study_report."""

import os
import time

from oril_bringup import splits
from oril_study import study_report
from oril_study.console import StudyError


class ResultsFolder:
    """Part of Study (study.py): reads its config `c`, `results`,
    `settings`, `started`, `runs_done`, `records` and `planned`; uses
    Datasets' dataset_dir and split_rows."""

    def read_records(self):
        """The results folder's run records (study_report.RECORDS). A
        folder with a runs.csv but no records is an older run_study's
        report: refused, so that this study never writes over it."""
        try:
            records = study_report.read_records(self.results)
        except ValueError as error:
            raise StudyError(str(error))
        # study_report writes the records before the table, so the records
        # hold at least the table's runs.
        table = os.path.join(self.results, "runs.csv")
        if os.path.isfile(table):
            with open(table) as f:
                rows = sum(1 for line in f if line.strip()) - 1
            if rows > len(records):
                raise StudyError(
                    "%s holds %d runs, its records (%s) %d: a report of an "
                    "older run_study, or records cut short; move that "
                    "report away or use another --results" % (
                        table, rows, study_report.RECORDS, len(records)))
        return records

    def datasets_summary(self):
        out = {}
        for task in self.c["tasks"]:
            folder = self.dataset_dir(task)
            if not os.path.isfile(os.path.join(folder, "split",
                                               splits.TABLE)):
                continue
            rows = self.split_rows(folder)
            out[task] = {
                "episodes": len(rows),
                "successes": sum(r["outcome"] == "success" for r in rows),
                "demos": sum(r["label"] == splits.DEMONSTRATION
                             for r in rows)}
        return out

    def report(self, results, references, final=False):
        seconds = time.time() - self.started
        study_report.write(self.results, self.c, results, references,
                           self.datasets_summary(), seconds, self.runs_done,
                           final, self.started, self.settings,
                           [r for key, r in sorted(self.records.items())
                            if key not in self.planned])
