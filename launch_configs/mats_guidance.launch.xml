<?xml version="1.0"?>
<!-- mats in lockstep with an external guidance node.
     ros2 launch launch_configs/mats_guidance.launch.xml deck:=launch_configs/leo_j2.toml vehicle:=ascent
     mats publishes /clock, <namespace>/<vehicle>/state, odom, /tf, <namespace>/events, and at each
     guidance interrupt waits for the guidance node's answer (mats_msgs/GuidanceQuery →
     mats_msgs/GuidanceCommand). The run ends when mats exits; the launch then shuts down. -->
<launch>
  <arg name="deck" description="Mission deck (TOML) that mats runs."/>
  <arg name="vehicle" default="ascent" description="Vehicle the guidance node steers (its name in the deck)."/>
  <arg name="namespace" default="/mats" description="Namespace of the mats topics (absolute, no trailing slash); both processes must agree."/>
  <arg name="domain" default="0" description="DDS domain (ROS_DOMAIN_ID, 0-232) of both processes."/>
  <arg name="realtime" default="0" description="Pace the simulation at this multiple of wall-clock time (queries then do not block: the newest valid command is applied at the next interrupt); 0 is lockstep, as fast as the guidance answers."/>
  <arg name="timeout" default="5.0" description="Wall-clock seconds mats waits for each guidance answer (real-time: without any answer) before the phase's timeout policy applies; replaces every guided phase's timeout_s; 0 waits without limit."/>
  <arg name="mats" default="mats" description="The mats executable (e.g. target/release/mats)."/>
  <arg name="guidance" default="target/release/examples/guidance_node" description="The guidance node executable: the Rust example (cargo build --release --example guidance_node); it takes --namespace, --vehicle and --domain."/>

  <executable name="mats" output="screen" on_exit="shutdown"
      cmd="$(var mats) run $(var deck) --ros --ros-namespace $(var namespace) --ros-domain $(var domain) --realtime $(var realtime) --ros-timeout-s $(var timeout)">
    <env name="ROS_DOMAIN_ID" value="$(var domain)"/>
  </executable>
  <executable name="guidance" output="screen"
      cmd="$(var guidance) --namespace $(var namespace) --vehicle $(var vehicle) --domain $(var domain)">
    <env name="ROS_DOMAIN_ID" value="$(var domain)"/>
  </executable>
</launch>
