#!/usr/bin/env python3
"""Tiles a Lanelet2 map into a city-sized one for `cargo bench --bench preprocess`:
N x N copies of the input, each shifted by the input's extent (lat/lon) and with its ids
renumbered (id k of the input becomes k-th id + tile * count, so ids stay unique and small).

    python3 benches/tile_lanelet2.py tests/data/lanelet2/mapping_example.osm 10 /tmp/city.osm
    JAM_LANELET2_CITY=/tmp/city.osm cargo bench --bench preprocess -- lanelet2
"""

import re
import sys


def main() -> None:
    src, n, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    text = open(src, encoding="utf-8").read()
    body = text[text.index("<node") : text.rindex("</osm>")]
    ids = sorted({int(m) for m in re.findall(r"\b(?:id|ref)='(-?\d+)'", body)})
    index = {v: i + 1 for i, v in enumerate(ids)}
    lats = [float(v) for v in re.findall(r"lat='([-\d.]+)'", body)]
    lons = [float(v) for v in re.findall(r"lon='([-\d.]+)'", body)]
    dlat = (max(lats) - min(lats)) * 1.05
    dlon = (max(lons) - min(lons)) * 1.05
    with open(out, "w", encoding="utf-8") as f:
        f.write("<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='tile_lanelet2.py'>\n")
        for t in range(n * n):
            offset = t * len(ids)
            sy, sx = divmod(t, n)
            tile = re.sub(
                r"\b(id|ref)='(-?\d+)'",
                lambda m: f"{m.group(1)}='{index[int(m.group(2))] + offset}'",
                body,
            )
            tile = re.sub(r"lat='([-\d.]+)'", lambda m: f"lat='{float(m.group(1)) + sy * dlat:.11f}'", tile)
            tile = re.sub(r"lon='([-\d.]+)'", lambda m: f"lon='{float(m.group(1)) + sx * dlon:.11f}'", tile)
            f.write(tile)
        f.write("</osm>\n")


if __name__ == "__main__":
    main()
