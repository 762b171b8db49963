#!/usr/bin/env python3
"""rclpy version of examples/guidance_node.rs: answers each mats_msgs/GuidanceQuery on
<ns>/<vehicle>/guidance/query with a GuidanceCommand of the same sequence number on
<ns>/<vehicle>/guidance/command, steering by the same linear-tangent pitch program
(tan θ = tan θ0 − k·t, nose = cos θ·h + sin θ·u, h the launch-azimuth horizontal).
Needs a sourced ROS 2 (Humble or Jazzy) with mats_msgs built (colcon build --base-paths msg).
  ros2 run -- python3 examples/guidance_node.py --ros-args -p vehicle:=ascent
"""
import math
import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
from mats_msgs.msg import GuidanceQuery, GuidanceCommand

LOCKSTEP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                          reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def quat_from_axes(x, y, z):
    """(x, y, z, w) of the rotation whose matrix has columns x, y, z (Shepperd's method)."""
    m = np.column_stack([x, y, z])
    if np.trace(m) > 0.0:
        s = 2.0 * math.sqrt(1.0 + np.trace(m))
        return (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4.0
    i = int(np.argmax(np.diag(m)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
    q = [0.0, 0.0, 0.0]
    q[i], q[j], q[k] = s / 4.0, (m[j, i] + m[i, j]) / s, (m[k, i] + m[i, k]) / s
    return q[0], q[1], q[2], (m[k, j] - m[j, k]) / s


class Guidance(Node):
    def __init__(self):
        super().__init__("guidance")
        ns, vehicle = self.declare_parameter("namespace", "/mats").value, self.declare_parameter("vehicle", "ascent").value
        self.theta0 = math.radians(self.declare_parameter("pitch0_deg", 85.0).value)
        self.k = self.declare_parameter("tan_rate_per_s", 0.05).value
        self.az = math.radians(self.declare_parameter("azimuth_deg", 90.0).value)
        self.pub = self.create_publisher(GuidanceCommand, f"{ns}/{vehicle}/guidance/command", LOCKSTEP_QOS)
        self.create_subscription(GuidanceQuery, f"{ns}/{vehicle}/guidance/query", self.on_query, LOCKSTEP_QOS)

    def on_query(self, q):
        c = GuidanceCommand(header=q.header, sequence=q.sequence)  # handshake: ATTITUDE_NONE
        if q.interrupt != GuidanceQuery.HANDSHAKE:
            up = np.asarray(q.state.position_m, dtype=float)
            up /= np.linalg.norm(up)
            east = np.cross([0.0, 0.0, 1.0], up)
            east = east / np.linalg.norm(east) if np.linalg.norm(east) > 1e-9 else np.array([1.0, 0.0, 0.0])
            h = math.cos(self.az) * np.cross(up, east) + math.sin(self.az) * east
            th = min(max(math.atan(math.tan(self.theta0) - self.k * q.state.time_since_phase_start_s), 0.0), math.pi / 2)
            x = math.cos(th) * h + math.sin(th) * up
            y = np.cross(x, up)
            y /= np.linalg.norm(y)
            c.attitude_mode = GuidanceCommand.ATTITUDE_QUATERNION
            c.attitude.x, c.attitude.y, c.attitude.z, c.attitude.w = quat_from_axes(x, y, np.cross(x, y))
        self.pub.publish(c)


def main():
    rclpy.init()
    try:
        rclpy.spin(Guidance())
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
