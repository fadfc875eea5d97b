#!/usr/bin/env python3
"""beliefnav_goal: turn a spoken/typed destination into a nav2 NavigateToPose goal.

Subscribes to a std_msgs/String topic (default `/destination`), sends each phrase to a running
`beliefnav serve` (POST /v1/ground), and, when the answer is unambiguous, sends the returned
goal pose to nav2's `navigate_to_pose` action. Ambiguous phrases and no-match answers are
published on `/destination/question` instead of being driven to.

Only the Python standard library and ROS 2 (rclpy, nav2_msgs) are used.
"""

import json
import math
import urllib.error
import urllib.request

import rclpy
from geometry_msgs.msg import PoseStamped
from nav2_msgs.action import NavigateToPose
from rclpy.action import ActionClient
from rclpy.node import Node
from std_msgs.msg import String


class BeliefnavGoal(Node):
    def __init__(self):
        super().__init__("beliefnav_goal")
        self.url = self.declare_parameter("url", "http://127.0.0.1:8080").value
        self.timeout = float(self.declare_parameter("timeout_s", 2.0).value)
        # Send the robot's pose as `at` (from /amcl_pose etc.) when you have it; left out here.
        topic = self.declare_parameter("topic", "/destination").value
        self.questions = self.create_publisher(String, topic + "/question", 10)
        self.nav = ActionClient(self, NavigateToPose, "navigate_to_pose")
        self.create_subscription(String, topic, self.on_command, 10)
        self.get_logger().info(f"listening on {topic}, grounding with {self.url}")

    def ground(self, text):
        body = json.dumps({"text": text}).encode()
        req = urllib.request.Request(
            self.url + "/v1/ground", data=body, headers={"content-type": "application/json"}
        )
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as res:
                return json.load(res)
        except urllib.error.HTTPError as e:
            # beliefnav answers errors as JSON {code, message, help?, span?}
            err = json.load(e)
            raise RuntimeError(f"{err['code']}: {err['message']} ({err.get('help', '')})")

    def on_command(self, msg):
        try:
            answer = self.ground(msg.data)
        except (RuntimeError, urllib.error.URLError, TimeoutError) as e:
            self.get_logger().error(f"cannot ground {msg.data!r}: {e}")
            return
        if answer["status"] != "ok" or "pose" not in answer:
            question = answer.get("question", "no goal found")
            self.get_logger().warn(f"{msg.data!r}: {answer['status']}: {question}")
            self.questions.publish(String(data=question))
            return
        p = answer["pose"]["pose"]
        goal = NavigateToPose.Goal()
        goal.pose = PoseStamped()
        goal.pose.header.frame_id = p["frame_id"]
        goal.pose.header.stamp = self.get_clock().now().to_msg()
        goal.pose.pose.position.x = p["position"]["x"]
        goal.pose.pose.position.y = p["position"]["y"]
        goal.pose.pose.position.z = p["position"]["z"]
        goal.pose.pose.orientation.x = p["orientation"]["x"]
        goal.pose.pose.orientation.y = p["orientation"]["y"]
        goal.pose.pose.orientation.z = p["orientation"]["z"]
        goal.pose.pose.orientation.w = p["orientation"]["w"]
        yaw = math.degrees(2 * math.atan2(p["orientation"]["z"], p["orientation"]["w"]))
        self.get_logger().info(
            f"{msg.data!r} -> {answer['goal']['label']} at "
            f"({p['position']['x']:.2f}, {p['position']['y']:.2f}) yaw {yaw:.0f} deg"
        )
        if not self.nav.wait_for_server(timeout_sec=5.0):
            self.get_logger().error("nav2's navigate_to_pose action server is not up")
            return
        self.nav.send_goal_async(goal).add_done_callback(self.on_accepted)

    def on_accepted(self, future):
        handle = future.result()
        if not handle.accepted:
            self.get_logger().warn("nav2 rejected the goal")
            return
        handle.get_result_async().add_done_callback(
            lambda f: self.get_logger().info(f"navigation finished with status {f.result().status}")
        )


def main():
    rclpy.init()
    node = BeliefnavGoal()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
