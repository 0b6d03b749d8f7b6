"""Unit tests of the harness's plumbing (no torch, no jam): argument parsing, the interleaved
rounds, medians and ratios, reading a command's JSON line.

    python3 -m unittest discover -s benches/reference -p 'test_*.py'
"""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import side_by_side as sbs  # noqa: E402

REQUIRED = ["--reference", "R", "--weights", "W.safetensors", "--scenario", "S.tfrecord"]


class Arguments(unittest.TestCase):
    def test_several_jam_commands_keep_their_order_and_words(self):
        a = sbs.parse_args(REQUIRED + ["--jam", "f32=target/release/jam bench",
                                       "--jam", "int8=target/release/jam bench --precision int8"])
        self.assertEqual(a.jam, [("f32", ["target/release/jam", "bench"]),
                                 ("int8", ["target/release/jam", "bench", "--precision", "int8"])])
        self.assertEqual(a.engines, ["torch", "ort"])

    def test_engines_run_in_a_fixed_order_and_none_means_none(self):
        a = sbs.parse_args(REQUIRED + ["--jam", "j=jam bench", "--engines", "ort_int8,torch"])
        self.assertEqual(a.engines, ["torch", "ort_int8"])
        a = sbs.parse_args(REQUIRED + ["--jam", "j=jam bench", "--engines", "none"])
        self.assertEqual(a.engines, [])

    def test_bad_arguments_are_refused(self):
        for bad in (["--jam", "jam bench"],                     # no NAME=
                    ["--jam", "torch=jam bench"],               # a reference engine's name
                    ["--jam", "a=jam", "--jam", "a=jam"],       # the same name twice
                    ["--jam", "a=jam", "--engines", "tf"],      # an unknown engine
                    ["--jam", "a=jam", "--batch", "0"]):
            with self.subTest(bad=bad), self.assertRaises(SystemExit):
                with open(os.devnull, "w") as null:
                    stderr, sys.stderr = sys.stderr, null
                    try:
                        sbs.parse_args(REQUIRED + bad)
                    finally:
                        sys.stderr = stderr


class Rounds(unittest.TestCase):
    def test_each_round_runs_every_engine_once_in_order(self):
        calls = []
        times = {"a": iter([10, 30, 20]), "b": iter([5, 6, 7]), "torch": iter([40, 80, 60])}

        def measure(name):
            calls.append(name)
            return next(times[name])

        per_round = sbs.rounds(["a", "b", "torch"], 3, measure)
        self.assertEqual(calls, ["a", "b", "torch"] * 3)
        self.assertEqual(per_round, {"a": [10, 30, 20], "b": [5, 6, 7], "torch": [40, 80, 60]})

    def test_medians_over_rounds_and_ratios_to_the_first_jam_and_each_reference(self):
        per_round = {"a": [10, 30, 20], "b": [5, 6, 7], "torch": [40, 80, 60],
                     "ort": [100, 25, 50, 75]}
        medians, ratios = sbs.summary(per_round, ["a", "b"], ["torch", "ort"])
        self.assertEqual(medians, {"a": 20, "b": 6, "torch": 60, "ort": 62.5})
        self.assertEqual(ratios, {
            "a_over_torch": 20 / 60, "a_over_ort": 20 / 62.5,
            "b_over_a": 6 / 20, "b_over_torch": 6 / 60, "b_over_ort": 6 / 62.5,
        })


class JsonLine(unittest.TestCase):
    def test_the_last_json_line_gives_the_median(self):
        out = 'jam bench: ...\n  forward  median 12.0 ms\n{"median_ms": 12.5, "min_ms": 11}\n'
        self.assertEqual(sbs.median_of(out, "jam"), 12.5)
        # A wrapper's words after it, or an earlier JSON line, do not hide it.
        out = '{"median_ms": 1}\n{"median_ms": 2}\nboth done\n'
        self.assertEqual(sbs.median_of(out, "jam"), 2)

    def test_no_json_line_is_an_error_naming_the_engine(self):
        for out in ("no json here\n", '{"min_ms": 3}\n', '{"median_ms": "fast"}\n'):
            with self.subTest(out=out), self.assertRaisesRegex(RuntimeError, "int8"):
                sbs.median_of(out, "int8")


if __name__ == "__main__":
    unittest.main()
