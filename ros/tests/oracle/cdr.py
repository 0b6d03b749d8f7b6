"""CDR bytes of messages, by rosbags: the independent serializer the Rust tests compare with.

stdin: JSON `[{"type": "pkg/msg/Name", "value": {...}, "little_endian": true}, ...]`;
stdout: one line per case, the hex of `typestore.serialize_cdr(message, type, little_endian)`
(encapsulation header included).
"""

import json
import sys

import rosmsgs


def main():
    ts = rosmsgs.typestore()
    for case in json.load(sys.stdin):
        msg = rosmsgs.build(ts, case['type'], case['value'])
        data = ts.serialize_cdr(msg, case['type'], little_endian=case['little_endian'])
        print(bytes(data).hex())


if __name__ == '__main__':
    main()
