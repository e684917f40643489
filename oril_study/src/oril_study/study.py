"""The study: one invocation of run_study over the datasets, runs, plan and
results folder of its config."""

import concurrent.futures
import os
import time

from oril_bringup import console, learner_defaults, paths
from oril_study.checkout import code_version
from oril_study.console import StudyError, log
from oril_study.datasets import Datasets
from oril_study.finished_runs import FinishedRuns
from oril_study.plan import Plan
from oril_study.results_folder import ResultsFolder
from oril_study.runs import Runs


class Study(Datasets, Runs, FinishedRuns, Plan, ResultsFolder):
    """The state the parts share (the config `c`, the folders, the learner
    defaults' fingerprint, the records) and `main`, the invocation: plan,
    skip what is finished, run the rest in parallel, report."""

    def __init__(self, config, work, results, settings):
        self.c = config
        self.settings = settings  # the config file, as reports name it
        self.work = os.path.abspath(work)
        self.results = os.path.abspath(results)
        self.bringup = paths.package_path("oril_bringup")
        self.study_pkg = paths.package_path("oril_study")
        self.learner_defaults = learner_defaults.fingerprint()
        self.code = code_version()
        self.started = time.time()
        self.runs_done = 0
        self.records = self.read_records()
        self.planned = set()  # the keys of this invocation's runs

    def main(self, only, max_runs):
        jobs = self.plan(only)
        results = []
        to_run = []
        # Experiments share runs (e.g. Table 2's in Figure 1).
        seen = self.planned
        for j in jobs:
            if j["key"] in seen:
                continue
            seen.add(j["key"])
            record = self.finished(j)
            if record is not None:
                results.append(record)
            else:
                to_run.append(j)
        if max_runs is not None:
            to_run = to_run[:max_runs]
        log("%d runs planned: %d done, %d to run now (%d in parallel)" % (
            len(seen), len(results), len(to_run), self.c["jobs"]))
        references = self.references()
        self.report(results, references)
        failures = []
        with concurrent.futures.ThreadPoolExecutor(self.c["jobs"]) as pool:
            futures = {pool.submit(self.run, j): j for j in to_run}
            try:
                for future in concurrent.futures.as_completed(futures):
                    try:
                        results.append(future.result())
                        self.runs_done += 1
                    except StudyError as error:
                        failures.append(str(error))
                        log(str(error))
                    with console.LOCK:
                        self.report(results, references)
            except BaseException:
                # Ctrl-C: start none of the queued runs (leaving the pool
                # waits for them all otherwise). The running trainings got
                # the signal too: they checkpoint and stop.
                for future in futures:
                    future.cancel()
                raise
        self.report(results, references, final=True)
        if failures:
            raise StudyError("%d run(s) failed:\n  " % len(failures) +
                             "\n  ".join(failures))
