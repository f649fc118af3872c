"""The checkpoint file: resumable campaigns.

JSON lines: a header ``{"checkpoint": 1, "fingerprint": ..., "spec": ...}``, then one line
``{"chunk": id, "result": {...}}`` per finished chunk, appended, flushed and fsynced as soon
as the chunk's result arrives.  A run killed at any point (SIGKILL included) leaves at most a
torn last line; ``load`` drops it (and truncates the file to the last whole line), keeps the
first result of any chunk listed twice, and refuses a file written for another campaign.
A resumed run computes only the chunks the file does not hold: no chunk is counted twice.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

VERSION = 1


class CheckpointMismatch(ValueError):
    pass


class Checkpoint:
    def __init__(self, path, spec: dict, fingerprint: str):
        self.path = Path(path)
        self.fingerprint = fingerprint
        self.done: dict[str, dict] = {}
        if self.path.exists() and self.path.stat().st_size:
            self._load()
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with open(self.path, "w") as f:
                self._write(f, {"checkpoint": VERSION, "fingerprint": fingerprint, "spec": spec})
        self._file = open(self.path, "a")

    def _load(self):
        data = self.path.read_bytes()
        good = data.rfind(b"\n") + 1          # a torn last line (no newline) is dropped
        lines = data[:good].decode().splitlines()
        head = json.loads(lines[0]) if lines else {}
        if head.get("fingerprint") != self.fingerprint:
            raise CheckpointMismatch(
                f"checkpoint {self.path} belongs to another campaign (fingerprint "
                f"{str(head.get('fingerprint'))[:12]}..., this one {self.fingerprint[:12]}...); "
                "remove it or give another --checkpoint path")
        for line in lines[1:]:
            rec = json.loads(line)
            self.done.setdefault(rec["chunk"], rec["result"])
        if good < len(data):
            with open(self.path, "r+b") as f:
                f.truncate(good)

    @staticmethod
    def _write(f, record):
        f.write(json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n")
        f.flush()
        os.fsync(f.fileno())

    def add(self, chunk_id: str, result: dict) -> None:
        if chunk_id in self.done:
            return
        self.done[chunk_id] = result
        self._write(self._file, {"chunk": chunk_id, "result": result})

    def close(self):
        self._file.close()
