<!-- Data-parallel training: N learner ranks on this machine (N = 1..4), one
     process each, rendezvous at rank 0 (c10d TCPStore + Gloo on loopback):
       roslaunch oril_bringup train_distributed.launch ranks:=2 \
         config:=/path/train.yaml output_dir:=/tmp/run
     The global batch of the config is split over the ranks (each batch size
     must be divisible by N); each rank samples its own shard of the
     episodes. Rank 0 (node learner_0) alone writes the run folder and
     publishes /learner_0/progress and /learner_0/metrics/<name>. Ctrl-C
     stops every rank after the same update and rank 0 checkpoints;
     launching again resumes. If a rank dies, the others fail after
     `timeout` seconds at most and roslaunch ends (rank 0 is required).
     Several machines: run `rosrun oril_learning train` per rank with RANK,
     WORLD_SIZE, MASTER_ADDR, MASTER_PORT set (see oril_learning/README.md).
     roslaunch has no loops: ranks above 4 need more include lines below. -->
<launch>
  <arg name="ranks" default="2" doc="Ranks on this machine: 1, 2, 3 or 4."/>
  <arg name="config" default="$(find oril_bringup)/config/train_sim.yaml" doc="Training config YAML (dataset, agent, training)."/>
  <arg name="demonstrations" default="" doc="Space-separated bag globs overriding the dataset's selection (empty = keep)."/>
  <arg name="unlabeled" default="" doc="space-separated unlabeled bag globs overriding the dataset's (empty = keep)"/>
  <arg name="output_dir" default="" doc="Run folder overriding training.output_dir (empty = keep); shared by all ranks."/>
  <arg name="steps" default="0" doc="Total updates overriding training.steps (0 = keep)."/>
  <arg name="master_addr" default="127.0.0.1" doc="Rendezvous: rank 0 serves the store at master_addr:master_port [TCP]."/>
  <arg name="master_port" default="29500" doc="port of rank 0's rendezvous store"/>
  <arg name="timeout" default="300" doc="[s] joining the group and every collective; a dead rank fails the rest after this."/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <include file="$(find oril_bringup)/launch/train_rank.launch">
    <arg name="rank" value="0" />
    <arg name="ranks" value="$(arg ranks)" />
    <arg name="config" value="$(arg config)" />
    <arg name="demonstrations" value="$(arg demonstrations)" />
    <arg name="unlabeled" value="$(arg unlabeled)" />
    <arg name="output_dir" value="$(arg output_dir)" />
    <arg name="steps" value="$(arg steps)" />
    <arg name="master_addr" value="$(arg master_addr)" />
    <arg name="master_port" value="$(arg master_port)" />
    <arg name="timeout" value="$(arg timeout)" />
    <arg name="output" value="$(arg output)" />
  </include>
  <include if="$(eval int(ranks) > 1)" file="$(find oril_bringup)/launch/train_rank.launch">
    <arg name="rank" value="1" />
    <arg name="ranks" value="$(arg ranks)" />
    <arg name="config" value="$(arg config)" />
    <arg name="demonstrations" value="$(arg demonstrations)" />
    <arg name="unlabeled" value="$(arg unlabeled)" />
    <arg name="output_dir" value="$(arg output_dir)" />
    <arg name="steps" value="$(arg steps)" />
    <arg name="master_addr" value="$(arg master_addr)" />
    <arg name="master_port" value="$(arg master_port)" />
    <arg name="timeout" value="$(arg timeout)" />
    <arg name="output" value="$(arg output)" />
  </include>
  <include if="$(eval int(ranks) > 2)" file="$(find oril_bringup)/launch/train_rank.launch">
    <arg name="rank" value="2" />
    <arg name="ranks" value="$(arg ranks)" />
    <arg name="config" value="$(arg config)" />
    <arg name="demonstrations" value="$(arg demonstrations)" />
    <arg name="unlabeled" value="$(arg unlabeled)" />
    <arg name="output_dir" value="$(arg output_dir)" />
    <arg name="steps" value="$(arg steps)" />
    <arg name="master_addr" value="$(arg master_addr)" />
    <arg name="master_port" value="$(arg master_port)" />
    <arg name="timeout" value="$(arg timeout)" />
    <arg name="output" value="$(arg output)" />
  </include>
  <include if="$(eval int(ranks) > 3)" file="$(find oril_bringup)/launch/train_rank.launch">
    <arg name="rank" value="3" />
    <arg name="ranks" value="$(arg ranks)" />
    <arg name="config" value="$(arg config)" />
    <arg name="demonstrations" value="$(arg demonstrations)" />
    <arg name="unlabeled" value="$(arg unlabeled)" />
    <arg name="output_dir" value="$(arg output_dir)" />
    <arg name="steps" value="$(arg steps)" />
    <arg name="master_addr" value="$(arg master_addr)" />
    <arg name="master_port" value="$(arg master_port)" />
    <arg name="timeout" value="$(arg timeout)" />
    <arg name="output" value="$(arg output)" />
  </include>
</launch>
