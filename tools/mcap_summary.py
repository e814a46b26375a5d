#!/usr/bin/env python3
"""Summary of a mousetwin MCAP file by the Python `mcap` reader (PyPI).

Prints the metadata, then each channel with its schema, encoding and
message count, and exits non-zero if a channel mousetwin writes is missing,
has no messages or has the wrong schema.

Usage: tools/mcap_summary.py RUN.mcap     (pip install mcap)
"""

import sys

from mcap.reader import make_reader

EXPECTED = {
    "/maze": "foxglove.SceneUpdate",
    "/mouse/pose": "foxglove.PoseInFrame",
    "/firmware/pose": "foxglove.PoseInFrame",
    "/tf": "foxglove.FrameTransform",
    "/mouse/outline": "foxglove.SceneUpdate",
    "/wheels": "foxglove.JointStates",
    "/drive": "drive.Drive",
    "/ir": "foxglove.SceneUpdate",
    "/firmware/wall_map": "foxglove.Grid",
    "/firmware/walls": "foxglove.SceneUpdate",
    "/firmware/step_map": "foxglove.Grid",
    "/events": "foxglove.Log",
}


def main(path: str) -> int:
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            print(f"{path}: no summary section", file=sys.stderr)
            return 1
        for m in reader.iter_metadata():
            print(f"metadata {m.name}: " + ", ".join(f"{k}={v}" for k, v in sorted(m.metadata.items())))
        stats = summary.statistics
        print(
            f"{stats.message_count} messages, {len(summary.channels)} channels, "
            f"{stats.chunk_count} chunks, "
            f"{(stats.message_end_time - stats.message_start_time) / 1e9:.2f} s of log time"
        )
        problems = []
        seen = {}
        for cid, ch in sorted(summary.channels.items()):
            schema = summary.schemas.get(ch.schema_id)
            name = schema.name if schema else "-"
            count = stats.channel_message_counts.get(cid, 0)
            seen[ch.topic] = (name, count)
            print(f"  {ch.topic:<22} {name:<26} {ch.message_encoding:<9} {count:>7}")
        for topic, schema in EXPECTED.items():
            if topic not in seen:
                problems.append(f"missing channel {topic}")
            elif seen[topic][0] != schema:
                problems.append(f"{topic}: schema {seen[topic][0]}, expected {schema}")
            elif seen[topic][1] == 0:
                problems.append(f"{topic}: no messages")
        for p in problems:
            print(f"{path}: {p}", file=sys.stderr)
        return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
