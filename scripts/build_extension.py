"""Run by scripts/build-extension.sh:
    python3 scripts/build_extension.py ADDON_DIR LIBRARY OUT.zip
Packs the add-on as a Blender 4.2+ extension: blender_manifest.toml at the
zip's root with this machine's platform, the add-on's files beside it, the
library as lib/<the platform's file name>. Prints the zip's path."""
import sys
import zipfile
from pathlib import Path

source, library, out = (Path(a) for a in sys.argv[1:4])
sys.path.insert(0, str(source.parent))
from lightopt.core.platforms import extension_platform, library_file_name  # noqa: E402

SKIPPED = {"__pycache__", "lib"}

manifest = (source / "blender_manifest.toml").read_text()
platform_line = next(line for line in manifest.splitlines() if line.startswith("platforms ="))
manifest = manifest.replace(platform_line, f'platforms = ["{extension_platform()}"]')
out.parent.mkdir(parents=True, exist_ok=True)
partial = out.with_name(out.name + ".partial")
with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
    archive.writestr("blender_manifest.toml", manifest)
    for path in sorted(source.rglob("*")):
        relative = path.relative_to(source)
        if path.is_file() and not SKIPPED & set(relative.parts) and relative.suffix != ".pyc" \
                and relative.name != "blender_manifest.toml":
            archive.write(path, relative.as_posix())
    archive.write(library, f"lib/{library_file_name()}")
partial.replace(out)  # whole or not at all
print(f"build-extension: wrote {out}")
