<!-- Trains an agent offline from episode bags (no robot needed):
       roslaunch oril_bringup train.launch config:=/path/train.yaml \
         demonstrations:='/data/demos/*.bag' unlabeled:='/data/all/*.bag' output_dir:=/tmp/run
     Progress on /learner/progress, each metric on /learner/metrics/<name>
     (rqt_plot /learner/metrics/critic_loss/data). Ctrl-C checkpoints;
     launching again resumes. The same run without a master:
       rosrun oril_learning train -(-)config ... -d ... -u ... -o ... -->
<launch>
  <arg name="config" default="$(find oril_bringup)/config/train_sim.yaml" doc="Training config YAML (dataset, agent, training); see oril_learning/README.md."/>
  <arg name="demonstrations" default="" doc="Space-separated bag globs overriding the dataset's selection (empty = keep)."/>
  <arg name="unlabeled" default="" doc="space-separated unlabeled bag globs overriding the dataset's (empty = keep)"/>
  <arg name="output_dir" default="" doc="Run folder overriding training.output_dir (empty = keep)."/>
  <arg name="steps" default="0" doc="Total updates overriding training.steps (0 = keep)."/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <node pkg="oril_learning" type="learner_node" name="learner" output="$(arg output)"
        required="true">
    <param name="config" value="$(arg config)" />
    <param name="demonstrations" value="$(arg demonstrations)" />
    <param name="unlabeled" value="$(arg unlabeled)" />
    <param name="output_dir" value="$(arg output_dir)" />
    <param name="steps" value="$(arg steps)" />
    <!-- A finished run ends the launch cleanly (required: a failure ends it
         too, reported as the death it is). -->
    <param name="end_launch_when_done" value="true" />
  </node>
</launch>
