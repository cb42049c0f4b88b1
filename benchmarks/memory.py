"""Peak memory of one call, measured so that the figure can fail: the growth of the resident set's
high-water mark during the call over the resident set just before it. On Linux the high-water mark
(VmHWM) is reset before the call (writing 5 to /proc/self/clear_refs), so a peak reached while the
input was being built cannot hide the call's own (ru_maxrss alone reads 0 then). Elsewhere it falls
back to ru_maxrss, which is only a lower bound of the growth."""
from __future__ import annotations

import resource
from pathlib import Path

_STATUS, _CLEAR = Path("/proc/self/status"), Path("/proc/self/clear_refs")


def _status_bytes(field: str) -> int | None:
    try:
        for line in _STATUS.read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


class PeakGrowth:
    """``with PeakGrowth() as peak: call()`` then ``peak.bytes``: the growth of the peak resident set
    during the block over the resident set at its start."""

    def __enter__(self):
        self.exact = False
        try:
            _CLEAR.write_text("5")
            self.exact = _status_bytes("VmHWM") is not None
        except OSError:
            pass
        self.before = _status_bytes("VmRSS") if self.exact else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        self.bytes = 0
        return self

    def __exit__(self, *exc):
        after = _status_bytes("VmHWM") if self.exact else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        self.bytes = max(0, after - self.before)
        return False
