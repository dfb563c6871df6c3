#!/usr/bin/env python3
"""A ROS 2 node between a robot and `xnav run` (protocol v1, docs/protocol.md).

It subscribes to a depth image (sensor_msgs/Image, 32FC1 or 16UC1), its CameraInfo, odometry
(nav_msgs/Odometry) and a goal (geometry_msgs/PoseStamped in the odometry frame), sends one
frame per depth image to `xnav run`, and publishes each reply as geometry_msgs/Twist on
cmd_vel. An example for users, not part of xnav's tests (ROS 2 is not installed there).

    xnav run --robot jackal --listen 127.0.0.1:7000 &
    python3 tools/xnav_ros2_bridge.py --ros-args \
        -p mount:="[0.2, 0.0, 0.35, 0.0]" -p v_ref:=0.6 \
        -r depth:=/camera/depth/image_rect_raw -r camera_info:=/camera/depth/camera_info \
        -r odom:=/odom -r goal:=/goal_pose -r cmd_vel:=/cmd_vel
"""

import json
import math
import socket
import struct

import rclpy
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image


def send(sock, header, payload=b""):
    h = json.dumps(header).encode()
    sock.sendall(struct.pack("<I", len(h)) + h + struct.pack("<I", len(payload)) + payload)


def read_exact(sock, n):
    buf = b""
    while len(buf) < n:
        chunk = sock.recv(n - len(buf))
        if not chunk:
            raise ConnectionError("xnav run closed the connection")
        buf += chunk
    return buf


def receive(sock):
    (h,) = struct.unpack("<I", read_exact(sock, 4))
    header = json.loads(read_exact(sock, h))
    (p,) = struct.unpack("<I", read_exact(sock, 4))
    read_exact(sock, p)
    return header


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class Bridge(Node):
    def __init__(self):
        super().__init__("xnav_bridge")
        self.declare_parameter("address", "127.0.0.1:7000")
        # The camera in the base frame: x, y, z (m, origin on the floor under the base), pitch (rad, down).
        self.declare_parameter("mount", [0.2, 0.0, 0.35, 0.0])
        self.declare_parameter("v_ref", 0.6)
        host, port = self.get_parameter("address").value.rsplit(":", 1)
        self.sock = socket.create_connection((host, int(port)))
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.fx = None
        self.odom = None
        self.goal = None
        self.episode = 0
        self.seq = 0
        self.cmd = self.create_publisher(Twist, "cmd_vel", 10)
        self.create_subscription(CameraInfo, "camera_info", self.on_info, 10)
        self.create_subscription(Odometry, "odom", self.on_odom, 10)
        self.create_subscription(PoseStamped, "goal", self.on_goal, 10)
        self.create_subscription(Image, "depth", self.on_depth, 10)

    def on_info(self, msg):
        self.fx = msg.k[0]

    def on_odom(self, msg):
        p = msg.pose.pose
        t = msg.twist.twist
        self.odom = {"x": p.position.x, "y": p.position.y, "yaw": yaw_of(p.orientation),
                     "v": t.linear.x, "w": t.angular.z}

    def on_goal(self, msg):
        self.goal = [msg.pose.position.x, msg.pose.position.y]
        self.episode += 1

    def on_depth(self, msg):
        if self.fx is None or self.odom is None or self.goal is None:
            return
        encoding = {"32FC1": "32FC1", "16UC1": "16UC1", "mono16": "16UC1"}.get(msg.encoding)
        if encoding is None or msg.is_bigendian:
            self.get_logger().error(f"depth encoding {msg.encoding} is not 32FC1 or 16UC1 little-endian")
            return
        bpp = 4 if encoding == "32FC1" else 2
        data = bytes(msg.data)
        if msg.step != msg.width * bpp:  # drop row padding
            data = b"".join(data[r * msg.step:r * msg.step + msg.width * bpp] for r in range(msg.height))
        x, y, z, pitch = self.get_parameter("mount").value
        self.seq += 1
        send(self.sock, {
            "type": "frame", "version": 1, "seq": self.seq,
            "stamp": msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec,
            "episode": self.episode, "goal": self.goal, "goal_frame": "odom",
            "v_ref": self.get_parameter("v_ref").value, "odom": self.odom,
            "depth": {"width": msg.width, "height": msg.height, "encoding": encoding, "fx": self.fx,
                      "mount": {"x": x, "y": y, "z": z, "pitch": pitch}},
        }, data)
        while True:
            reply = receive(self.sock)
            if reply["type"] == "command" and reply["seq"] is None:
                continue  # a stop sent while no frame came; this frame's reply follows
            break
        twist = Twist()
        if reply["type"] == "command":
            twist.linear.x = reply["v"]
            twist.angular.z = reply["w"]
        else:
            self.get_logger().warn(f"frame {reply['seq']} refused: {reply['code']}: {reply['message']}")
        self.cmd.publish(twist)


def main():
    rclpy.init()
    rclpy.spin(Bridge())


if __name__ == "__main__":
    main()
