"""rosbag2 message definitions (`ros2msg`), by rosbags' rosbag2 writer's generator.

args: type names `pkg/msg/Name`; stdout: a JSON object, name -> the text rosbags' rosbag2
writer puts in the MCAP schema (`typestore.generate_msgdef(name, ros_version=2)`).
"""

import json
import sys

import rosmsgs


def main():
    ts = rosmsgs.typestore()
    out = {name: ts.generate_msgdef(name, ros_version=2)[0] for name in sys.argv[1:]}
    json.dump(out, sys.stdout)


if __name__ == '__main__':
    main()
