#!/usr/bin/python3
"""Converts every map of Debian's openarena-081-maps package with
`lightopt convert` and prints a Markdown table: map, vertices, triangles,
patch faces, seconds, and OK or the error.

    /usr/bin/python3 blender_scenes/convert_openarena_maps.py [--lightopt PATH]

The maps are extracted from the package's pk3 (zip) files into a temporary
directory, converted to .glb there, and deleted with it: no map data is kept.
"seconds" is the wall time of one whole `lightopt convert` run (reading the
map, building the scene, writing the .glb); benchmarks belong elsewhere.
Exits 1 if any map fails.
"""
import argparse
import re
import struct
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

PACKAGE = "openarena-081-maps"
FACES_LUMP, FACE_SIZE, PATCH = 13, 104, 2


def package_pk3_files():
    listing = subprocess.run(["dpkg", "-L", PACKAGE], capture_output=True, text=True)
    if listing.returncode != 0:
        sys.exit(f"{PACKAGE} is not installed (apt-get install {PACKAGE})")
    return sorted(Path(line) for line in listing.stdout.splitlines() if line.endswith(".pk3"))


def extract_maps(pk3_files, directory):
    maps = []
    for pk3 in pk3_files:
        with zipfile.ZipFile(pk3) as archive:
            for name in archive.namelist():
                if name.lower().endswith(".bsp"):
                    target = directory / Path(name).name
                    target.write_bytes(archive.read(name))
                    maps.append(target)
    return sorted(maps)


def patch_faces(bsp):
    """Type-2 faces in the file's faces lump (the reader may drop some)."""
    data = bsp.read_bytes()
    offset, length = struct.unpack_from("<ii", data, 8 + 8 * FACES_LUMP)
    return sum(1 for f in range(length // FACE_SIZE)
               if struct.unpack_from("<i", data, offset + f * FACE_SIZE + 8)[0] == PATCH)


def convert(lightopt, bsp):
    start = time.monotonic()
    run = subprocess.run([lightopt, "convert", str(bsp), str(bsp.with_suffix(".glb"))],
                         capture_output=True, text=True)
    seconds = time.monotonic() - start
    counts = re.search(r"\((\d+) vertices, (\d+) triangles\)", run.stdout)
    if run.returncode != 0 or not counts:
        lines = (run.stderr or run.stdout).strip().splitlines()
        return None, None, seconds, lines[-1] if lines else f"exit status {run.returncode}"
    return int(counts[1]), int(counts[2]), seconds, "OK"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lightopt", default="build/native/lightopt", help="the lightopt tool")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="lightopt_maps_") as directory:
        maps = extract_maps(package_pk3_files(), Path(directory))
        print("| map | vertices | triangles | patches | seconds | result |")
        print("|---|---:|---:|---:|---:|---|")
        failed = 0
        for bsp in maps:
            vertices, triangles, seconds, result = convert(args.lightopt, bsp)
            failed += result != "OK"
            print(f"| {bsp.stem} | {vertices if vertices is not None else '-'} | "
                  f"{triangles if triangles is not None else '-'} | {patch_faces(bsp)} | "
                  f"{seconds:.2f} | {result} |")
        print(f"\n{len(maps)} maps, {len(maps) - failed} OK, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
