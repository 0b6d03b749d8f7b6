"""CDR bytes of messages, by rosbags: the independent serializer the Rust tests compare with.

stdin: JSON `[{"type": "pkg/msg/Name", "value": {...}, "little_endian": true}, ...]`, a case
optionally with `"msgdef"`: the type's rosbag2 schema text, registered first (for types not in
`ros/msg/`);
stdout: one line per case, the hex of `typestore.serialize_cdr(message, type, little_endian)`
(encapsulation header included).
"""

import json
import sys

import rosmsgs


def main():
    cases = json.load(sys.stdin)
    ts = rosmsgs.typestore({c['type']: c['msgdef'] for c in cases if 'msgdef' in c})
    for case in cases:
        msg = rosmsgs.build(ts, case['type'], case['value'])
        data = ts.serialize_cdr(msg, case['type'], little_endian=case['little_endian'])
        print(bytes(data).hex())


if __name__ == '__main__':
    main()
