"""mats in lockstep with an external guidance node (the Python form of mats_guidance.launch.xml).

    ros2 launch launch_configs/mats_guidance.launch.py deck:=launch_configs/leo_j2.toml vehicle:=ascent

mats publishes /clock, <namespace>/<vehicle>/state, odom, /tf, <namespace>/events, and at each
guidance interrupt waits for the guidance node's answer (mats_msgs/GuidanceQuery ->
mats_msgs/GuidanceCommand). The launch shuts down when mats exits.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, ExecuteProcess, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration as Var

ARGUMENTS = [
    ("deck", None, "Mission deck (TOML) that mats runs."),
    ("vehicle", "ascent", "Vehicle the guidance node steers (its name in the deck)."),
    ("namespace", "/mats", "Namespace of the mats topics (absolute, no trailing slash); both processes must agree."),
    ("domain", "0", "DDS domain (ROS_DOMAIN_ID, 0-232) of both processes."),
    ("realtime", "0", "Pace the simulation at this multiple of wall-clock time (queries then do not block: the newest "
                      "valid command is applied at the next interrupt); 0 is lockstep, as fast as the guidance answers."),
    ("timeout", "5.0", "Wall-clock seconds mats waits for each guidance answer (real-time: without any answer) "
                       "before the phase's timeout policy applies; replaces every guided phase's timeout_s; "
                       "0 waits without limit."),
    ("mats", "mats", "The mats executable (e.g. target/release/mats)."),
    ("guidance", "target/release/examples/guidance_node",
     "The guidance node executable: the Rust example (cargo build --release --example guidance_node); "
     "it takes --namespace, --vehicle and --domain."),
]


def generate_launch_description():
    args = [DeclareLaunchArgument(name, description=doc, **({} if default is None else {"default_value": default}))
            for name, default, doc in ARGUMENTS]
    env = {"ROS_DOMAIN_ID": Var("domain")}
    mats = ExecuteProcess(
        name="mats", output="screen", additional_env=env,
        cmd=[Var("mats"), "run", Var("deck"), "--ros", "--ros-namespace", Var("namespace"),
             "--ros-domain", Var("domain"), "--realtime", Var("realtime"), "--ros-timeout-s", Var("timeout")])
    guidance = ExecuteProcess(
        name="guidance", output="screen", additional_env=env,
        cmd=[Var("guidance"), "--namespace", Var("namespace"), "--vehicle", Var("vehicle"), "--domain", Var("domain")])
    stop_with_mats = RegisterEventHandler(OnProcessExit(target_action=mats, on_exit=[EmitEvent(event=Shutdown())]))
    return LaunchDescription(args + [mats, guidance, stop_with_mats])
