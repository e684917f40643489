<!-- One rank of a data-parallel training job: a learner node named
     learner_<rank>. Included once per rank by train_distributed.launch; the
     arguments are documented there. -->
<launch>
  <arg name="rank" />
  <arg name="ranks" />
  <arg name="config" />
  <arg name="demonstrations" />
  <arg name="unlabeled" />
  <arg name="output_dir" />
  <arg name="steps" />
  <arg name="master_addr" />
  <arg name="master_port" />
  <arg name="timeout" />
  <arg name="output" />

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
