#!/usr/bin/env python3
"""beliefnav_goal_direct: beliefnav_goal.py without the server, grounding in-process.

The same node as beliefnav_goal.py (std_msgs/String phrases in on `/destination`, nav2
NavigateToPose goals out, questions on `/destination/question`), but the engine runs inside the
node through the `beliefnav` Python package (`pip install ./python` or `maturin develop`), so
there is no `beliefnav serve` to start and no HTTP. Grounding releases the GIL, so a
multi-threaded executor keeps serving other callbacks meanwhile.

The goal pose is in the beliefnav map's own frame (frame_id "map"): use this node when your
SLAM map and the beliefnav map share their metres; otherwise use beliefnav_goal.py with
`beliefnav serve --robot-frame`.
"""

import beliefnav
import rclpy
from geometry_msgs.msg import PoseStamped
from nav2_msgs.action import NavigateToPose
from rclpy.action import ActionClient
from rclpy.node import Node
from std_msgs.msg import String


class BeliefnavGoalDirect(Node):
    def __init__(self):
        super().__init__("beliefnav_goal_direct")
        rules = self.declare_parameter("rules", "rules/default.ron").value
        map_path = self.declare_parameter("map", "maps/office.ron").value
        embedder = self.declare_parameter("embedder", "auto").value
        topic = self.declare_parameter("topic", "/destination").value
        # Errors (a missing map, a broken rule file) raise here, with their help text.
        self.engine = beliefnav.Engine(rules, map_path, embedder=embedder)
        self.questions = self.create_publisher(String, topic + "/question", 10)
        self.nav = ActionClient(self, NavigateToPose, "navigate_to_pose")
        self.create_subscription(String, topic, self.on_command, 10)
        self.get_logger().info(f"listening on {topic}: {self.engine!r}")

    def on_command(self, msg):
        try:
            # Pass at=(x, y, heading_deg) from your localisation for "the room on your left".
            answer = self.engine.ground(msg.data)
        except beliefnav.Error as e:
            self.get_logger().error(f"cannot ground {msg.data!r}: {e.message} ({e.help or ''})")
            return
        if answer["status"] != "ok" or "pose" not in answer:
            question = answer.get("question") or "no goal found"
            self.get_logger().warn(f"{msg.data!r}: {answer['status']}: {question}")
            self.questions.publish(String(data=question))
            return
        p = answer["pose"]["pose"]
        goal = NavigateToPose.Goal()
        goal.pose = PoseStamped()
        goal.pose.header.frame_id = p["frame_id"]
        goal.pose.header.stamp = self.get_clock().now().to_msg()
        for axis in ("x", "y", "z"):
            setattr(goal.pose.pose.position, axis, p["position"][axis])
        for axis in ("x", "y", "z", "w"):
            setattr(goal.pose.pose.orientation, axis, p["orientation"][axis])
        self.get_logger().info(f"{msg.data!r} -> {answer['goal']['label']}")
        if not self.nav.wait_for_server(timeout_sec=5.0):
            self.get_logger().error("nav2's navigate_to_pose action server is not up")
            return
        self.nav.send_goal_async(goal)


def main():
    rclpy.init()
    node = BeliefnavGoalDirect()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
