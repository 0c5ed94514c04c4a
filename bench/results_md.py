"""docs/RESULTS.md for the Python benchmarks: each owns one section between
its own markers, which a new run replaces and nothing else."""
from __future__ import annotations

import os
from pathlib import Path


def write_section(results_md: Path, begin: str, end: str, section: str) -> None:
    """Replaces the text from begin to end (markers included) with section,
    which holds both markers; appends it to a file without them."""
    text = results_md.read_text() if results_md.exists() else "# lightopt results\n\n"
    if begin in text and end in text:
        text = text[:text.index(begin)] + section + text[text.index(end) + len(end):].lstrip("\n")
    else:
        text = text.rstrip("\n") + "\n\n" + section
    results_md.write_text(text)


def machine() -> str:
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    return f"{cpu}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the end"
