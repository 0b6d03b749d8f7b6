"""rosbag2 message definitions (`ros2msg`), by rosbags' rosbag2 writer's generator.

args: type names `pkg/msg/Name`; stdin: empty, or a JSON object name -> schema text of types
not in `ros/msg/`, parsed by rosbags and registered first; stdout: a JSON object, name -> the
text rosbags' rosbag2 writer puts in the MCAP schema
(`typestore.generate_msgdef(name, ros_version=2)`).
"""

import json
import sys

import rosmsgs


def main():
    stdin = sys.stdin.read().strip()
    ts = rosmsgs.typestore(json.loads(stdin) if stdin else None)
    out = {name: ts.generate_msgdef(name, ros_version=2)[0] for name in sys.argv[1:]}
    json.dump(out, sys.stdout)


if __name__ == '__main__':
    main()
