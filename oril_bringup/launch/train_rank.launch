<!-- One rank of a data-parallel training job: a learner node named
     learner_<rank>. Included once per rank by train_distributed.launch; the
     arguments are documented there. -->
<launch>
  <arg name="rank" doc="this process's data-parallel rank (0 = the store and the writer)"/>
  <arg name="ranks" doc="number of ranks in the job"/>
  <arg name="config" doc="training config YAML (dataset, agent, training)"/>
  <arg name="demonstrations" doc="space-separated demonstration bag globs (empty = the config's)"/>
  <arg name="unlabeled" doc="space-separated unlabeled bag globs (empty = the config's)"/>
  <arg name="output_dir" doc="run folder (empty = the config's training.output_dir)"/>
  <arg name="steps" doc="total updates (0 = the config's training.steps)"/>
  <arg name="master_addr" doc="host of rank 0's rendezvous store"/>
  <arg name="master_port" doc="port of rank 0's rendezvous store"/>
  <arg name="timeout" doc="[s] a rank that hangs fails the others after this long"/>
  <arg name="output" doc="where node output goes: screen | log"/>

  <!-- Rank 0 hosts the store and writes the run: when it ends, the job ends. -->
  <node pkg="oril_learning" type="learner_node" name="learner_$(arg rank)"
        output="$(arg output)" required="$(eval int(rank) == 0)">
    <param name="config" value="$(arg config)" />
    <param name="demonstrations" value="$(arg demonstrations)" />
    <param name="unlabeled" value="$(arg unlabeled)" />
    <param name="output_dir" value="$(arg output_dir)" />
    <param name="steps" value="$(arg steps)" />
    <param name="rank" value="$(arg rank)" />
    <param name="world_size" value="$(arg ranks)" />
    <param name="master_addr" value="$(arg master_addr)" />
    <param name="master_port" value="$(arg master_port)" />
    <param name="dist_timeout" value="$(arg timeout)" />
  </node>
</launch>
