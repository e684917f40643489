"""The study behind run_study (scripts/run_study is its command line), one
purpose per module:

  study           Study: the state the parts share, and one invocation
                  (plan, skip what is finished, run the rest, report)
  datasets        each task's episodes recorded through ROS, and the split
                  variants of their bags
  runs            a job, its training and the evaluation of its snapshots
  finished_runs   the settings a run's record must match to count as done
  plan            the jobs of each experiment, the expert's references
  results_folder  the run records read at the start, the report written
  checkout        the source checkout: its commit, its results folder
  console         the "[run_study] ..." lines and StudyError
  study_report    the tables, plots, records and the claims check
  study_stats     the significance tests of the claims (plain Python)

Study's parts (Datasets, Runs, FinishedRuns, Plan, ResultsFolder) are
classes Study derives from; each names what it reads of Study and uses of
the others. study_report and study_stats need nothing but Python (and
matplotlib for the plot); the rest imports oril_bringup's package.

run_study imports these from the sourced workspace (catkin_python_setup);
it falls back to this source folder when run unsourced (`--help`).
"""
